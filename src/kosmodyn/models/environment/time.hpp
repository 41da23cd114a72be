#pragma once
// Scenario epoch and time scales, and the rotation of the Earth, through ERFA (Debian
// liberfa-dev, the IAU SOFA library in C): leap seconds (eraDat), UTC -> TAI -> TT, Earth
// rotation angle (eraEra00, IAU 2000), GMST (eraGmst06) and the celestial-to-intermediate matrix
// (eraC2i06a, IAU 2006/2000A precession-nutation).
//
// Frames:
//  * I, the inertial frame: GCRS axes (the J2000 mean equator and equinox to within 23 mas of
//    frame bias): x towards the vernal equinox, z towards the celestial pole of J2000.
//  * E, the Earth-fixed frame: the terrestrial intermediate frame, C_EI(t) = R3(ERA(t)) C_CI,
//    with polar motion neglected (<= 0.5 arcsec, about 15 m at the surface).
// C_CI (precession-nutation) is evaluated once at the epoch and held: over a scenario of days it
// changes by ~0.05 arcsec per day, far below every model that uses E (dipole field, co-rotating
// atmosphere). ERA(t) is evaluated at every call (it is cheap), so E rotates exactly.
// Simulation time t is seconds since the epoch, on the TT scale; UT1 = UTC + dut1 at the epoch
// and advances at the same rate (a leap second inside a run is not modelled).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace kosmodyn::models::environment {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// The epoch as two-part Julian dates (ERFA's convention: jd1 + jd2) on three scales.
struct Epoch {
  double utc_jd1 = 0.0, utc_jd2 = 0.0;
  double tt_jd1 = 0.0, tt_jd2 = 0.0;
  double ut1_jd1 = 0.0, ut1_jd2 = 0.0;
};

/// From a UTC calendar date and time. dut1_s = UT1 - UTC (|dut1| < 0.9 s; default 0).
/// Throws std::invalid_argument for an invalid date or time, or a year outside 1960-2100
/// (ERFA's leap-second table does not reach further).
Epoch epoch_from_utc(int year, int month, int day, int hour, int minute, double second, double dut1_s = 0.0);
/// From "YYYY-MM-DDTHH:MM:SS[.sss]Z" (UTC, ISO 8601 basic form used in scenarios).
Epoch epoch_from_iso8601_utc(const std::string& text, double dut1_s = 0.0);
/// J2000.0 TT (2000-01-01 12:00 TT), the epoch of the standard frames.
Epoch epoch_j2000();

/// Julian centuries of TT since J2000.0 at t seconds after the epoch.
double tt_centuries_since_j2000(const Epoch& epoch, double t_s);
/// UTC decimal year at t seconds after the epoch: year + (day of year - 1 + fraction of the day)
/// / days in the year (the convention of the World Magnetic Model's dates).
double decimal_year_utc(const Epoch& epoch, double t_s);
/// Earth rotation angle (IAU 2000) at t seconds after the epoch [rad, 0..2pi).
double earth_rotation_angle(const Epoch& epoch, double t_s);
/// Greenwich mean sidereal time (IAU 2006) at t seconds after the epoch [rad, 0..2pi).
double greenwich_mean_sidereal_time(const Epoch& epoch, double t_s);

/// Earth orientation held for a scenario: the epoch and the precession-nutation matrix there.
struct EarthOrientation {
  Epoch epoch;
  Mat3 C_CI = Mat3::Identity();  ///< GCRS -> celestial intermediate frame at the epoch (eraC2i06a)
  Vec3 pole_I = Vec3::UnitZ();   ///< celestial intermediate pole (the Earth's axis) in I
};
EarthOrientation make_earth_orientation(const Epoch& epoch);
/// C_EI(t) = R3(ERA(t)) C_CI (polar motion neglected).
Mat3 earth_fixed_from_inertial(const EarthOrientation& eo, double t_s);
/// Angular velocity of E relative to I, in I: rate * pole_I.
Vec3 earth_angular_velocity_I(const EarthOrientation& eo, double rotation_rate_rad_s);

}  // namespace kosmodyn::models::environment
