#include "kosmodyn/models/environment/sun.hpp"

#include <erfa.h>
#include <erfam.h>

#include <algorithm>
#include <cmath>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

namespace kosmodyn::models::environment {

SunEphemeris make_sun_ephemeris(const Epoch& epoch) {
  SunEphemeris eph;
  eph.epoch = epoch;
  double rbp[3][3];
  eraPmat06(epoch.tt_jd1, epoch.tt_jd2, rbp);  // GCRS -> mean of date
  Mat3 P;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P(i, j) = rbp[i][j];
  eph.C_IM = P.transpose();
  return eph;
}

Vec3 sun_position_low_precision_I(const SunEphemeris& eph, double t_s) {
  // The Astronomical Almanac low-precision Sun (Vallado Algorithm 29); T in Julian centuries of
  // TT (the almanac uses UT1; the 69 s difference moves the Sun by 0.0008 deg, below the
  // formula's own 0.01 deg).
  constexpr double deg = math::kPi / 180.0;
  const double T = tt_centuries_since_j2000(eph.epoch, t_s);
  const double lambda_M = (280.460 + 36000.771 * T) * deg;          // mean longitude
  const double M = (357.5291092 + 35999.05034 * T) * deg;            // mean anomaly
  double lambda = lambda_M + (1.914666471 * std::sin(M) + 0.019994643 * std::sin(2.0 * M)) * deg;
  // The formula gives the longitude referred to the equinox of date t; C_IM is held at the
  // epoch, so refer the longitude back to the equinox of the epoch by the general precession in
  // longitude, 5028.796195 arcsec per Julian century (IAU 2006, Capitaine et al. 2003); the
  // ecliptic's own motion (0.47 arcsec/yr) is neglected.
  const double T_epoch = tt_centuries_since_j2000(eph.epoch, 0.0);
  lambda -= (5028.796195 / 3600.0) * deg * (T - T_epoch);
  const double eps = (23.439291 - 0.0130042 * T_epoch) * deg;        // mean obliquity of the epoch
  const double r_au = 1.000140612 - 0.016708617 * std::cos(M) - 0.000139589 * std::cos(2.0 * M);
  const Vec3 r_M = r_au * kAstronomicalUnit_m *
                   Vec3(std::cos(lambda), std::cos(eps) * std::sin(lambda), std::sin(eps) * std::sin(lambda));
  return eph.C_IM * r_M;
}

Vec3 sun_position_erfa_I(const Epoch& epoch, double t_s) {
  double pvh[2][3], pvb[2][3];
  // TDB - TT < 2 ms: TT is used as TDB.
  eraEpv00(epoch.tt_jd1, epoch.tt_jd2 + t_s / ERFA_DAYSEC, pvh, pvb);
  // pvh is the heliocentric Earth; the geocentric Sun is its negative.
  return -kAstronomicalUnit_m * Vec3(pvh[0][0], pvh[0][1], pvh[0][2]);
}

Vec3 sun_direction_cone_book_b(double i, double u) {
  // book §2.8.3 Ex. 2.9 / §7.2, eq. (2.26)
  return Vec3(std::sin(i) * std::cos(u), std::cos(i), std::sin(i) * std::sin(u));
}

SunConeAngles sun_cone_angles(const Vec3& s_I, const Vec3& r_I, const Vec3& v_I) {
  const Vec3 s_B = orbit::book_b_from_inertial(r_I, v_I) * s_I.normalized();
  SunConeAngles a;
  a.i_rad = std::acos(std::clamp(s_B.y(), -1.0, 1.0));
  a.u_rad = std::atan2(s_B.z(), s_B.x());
  return a;
}

}  // namespace kosmodyn::models::environment
