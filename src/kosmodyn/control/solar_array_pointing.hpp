#pragma once
// Solar-array pointing: geometry, tracking laws, efficiency and the book's start-stop logics
// (book ch. 7, §7.2-§7.5; digest reference/book_ch6_8.md §1.10-§1.14, §2.9-§2.12, §3.2, §5).
//
// Frame: everything here is in the book's chapter-7 orbital frame F_orb-B (digest §0.2,
// models/orbit/frames.hpp book_b_from_orbital): z0 radial (up), x0 along the flight, y0 = +orbit
// normal (binormal), so omega0 is along +y0. The body frame coincides with it when the spacecraft
// is orbit-stabilised; any other body attitude is the caller's rotation of s into body axes.
// The Sun direction itself comes from models/environment/sun.hpp (the book's cone model (2.26) or
// an ephemeris with sun_cone_angles); this file does not duplicate it.
//
// Angles: SI radians, rates rad/s, times s. The drive angle of a single-axis array about the unit
// axis a is theta, with the array normal n(theta) = cos theta n0 + sin theta (a x n0) and n0 the
// normal at theta = 0 (n0 perpendicular to a). Positive theta is a right-hand turn about a.
//
// Pure functions over plain structs; the state machines (start-stop, Mir sectors, Elektro, the
// speed profile) keep their state in a small struct the caller holds and passes to a step
// function at its sample times (design.md: discrete state changes only at sample times).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Vec3;

// ---- Sun direction (§7.2, eq. (2.26), F_orb-B) -------------------------------------------------

/// s = (sin i cos u, cos i, sin i sin u) with u = omega0 t, t from sunrise over the local horizon
/// plane Ox0y0 (digest §1.10, §5 item 32). Calls models::environment::sun_direction_cone_book_b.
Vec3 sun_direction_orbital_b(double i_sun_binormal_rad, double orbital_rate_rad_s, double time_since_sunrise_s);

/// The Sun direction in F_orb-B from an inertial Sun direction (ephemeris) and the orbit state:
/// models::orbit::book_b_from_inertial(r_I, v_I) s_I / |s_I|. Throws for a zero s_I.
Vec3 sun_direction_orbital_b(const Vec3& s_I, const Vec3& r_I, const Vec3& v_I);

/// gamma = arccos(cos beta cos i + sin beta sin i sin u): the Sun's incidence on an array whose
/// normal is n = (0, cos beta, sin beta) (book eq. (2.26); the OCR's "n x s" is a dot product,
/// digest §5 item 21).
double incidence_angle_book_226(double beta_rad, double i_sun_binormal_rad, double u_rad);

/// Angle between two directions (unit or not): arccos of the normalised dot product.
double incidence_angle(const Vec3& n, const Vec3& s);

// ---- single-axis pointing (§7.2-§7.3, (7.1), digest §1.11) ---------------------------------------

struct SingleAxisMount {
  Vec3 axis = Vec3::UnitZ();         ///< a: array rotation axis (unit), F_orb-B / body
  Vec3 zero_normal = Vec3::UnitX();  ///< n0: the array normal at theta = 0, perpendicular to a
};
/// Throws std::invalid_argument unless a and n0 are finite unit vectors (1e-9) and a . n0 = 0 (1e-9).
void validate(const SingleAxisMount& m);

/// The book's mounting schemes (§7.3, digest §1.11 table), F_orb-B:
///  * yaw (Meteor, Resurs, panels not tilted): a = +z0, n0 = +x0; theta = atan2(cos i, sin i cos u);
///  * roll (Meteor-M): a = +x0, n0 = +y0; theta = beta of (2.26);
///  * pitch (Mir base block, Zarya, Zvezda): a = -y0 (the Sun turns about -y0 in F_orb-B because the
///    frame turns about +y0), n0 = +x0; then theta = u: the uniform rotation of the book.
SingleAxisMount mount_yaw_meteor();
SingleAxisMount mount_roll_meteor_m();
SingleAxisMount mount_pitch_mir();

/// n(theta) = cos theta n0 + sin theta (a x n0).
Vec3 array_normal(const SingleAxisMount& m, double drive_angle_rad);

struct SingleAxisPointing {
  double drive_angle_rad = 0.0;   ///< theta* in (-pi, pi]: n(theta*) on the projection of s onto the plane perpendicular to a
  double residual_angle_rad = 0.0;  ///< delta_min = asin|s . a|: the incidence no turn about a can remove
  double cos_incidence = 0.0;     ///< cos delta_min = sqrt(1 - (s . a)^2), the best power factor
  bool sun_along_axis = false;    ///< |s x a| < 1e-12: every theta is equally good (then theta* = 0)
};
/// The drive angle that minimises the angle between n and s (digest §1.11, DERIVED formula).
/// s need not be unit; throws for a zero or non-finite s.
SingleAxisPointing single_axis_pointing(const SingleAxisMount& m, const Vec3& s);

/// alpha: the tracking misalignment of digest §1.11 / §5 item 31, wrap(theta* - theta) in (-pi, pi]:
/// positive when the Sun's projection is ahead of the normal in the +theta sense. The power factor
/// is cos alpha cos delta_min.
double tracking_misalignment(const SingleAxisMount& m, double drive_angle_rad, const Vec3& s);

/// d theta*/dt for a moving Sun (s_dot = ds/dt in the same frame): the feed-forward rate of the
/// ideal single-axis law, (p1 pd2 - p2 pd1)/(p1^2 + p2^2) with p_k the components of s in (n0, a x n0).
double ideal_drive_rate(const SingleAxisMount& m, const Vec3& s, const Vec3& s_dot);

/// Tracking law (closed loop): rate command = clamp(gain alpha + feed_forward, -max_rate, max_rate).
struct ProportionalTrackingLaw {
  double gain_per_s = 0.0;      ///< > 0
  double max_rate_rad_s = 0.0;  ///< > 0
};
double tracking_rate_command(const ProportionalTrackingLaw& law, double misalignment_rad, double feed_forward_rad_s);

/// Open-loop uniform tracking (Mir pitch, ISS US root, §7.3): theta(t) = theta0 + rate t.
double uniform_tracking_angle(double theta0_rad, double rate_rad_s, double t_s);

// ---- two-axis pointing (Fig. 7.4, 7.9, 7.10) ---------------------------------------------------

/// Root drive about a (body), side drive about b = n0 x a carried by the root; n0 the normal at
/// zero angles. After the root turn theta1 and the side turn theta2 the normal is
///   n = cos theta2 n1 + sin theta2 a,  n1 = n(theta1) of the single-axis mount (a, n0).
struct TwoAxisPointing {
  double root_angle_rad = 0.0;
  double side_angle_rad = 0.0;  ///< in [-pi/2, pi/2]
};
/// Exact n = s (book (7.1)). Root yaw (a = z0, n0 = x0): root = atan2(s_y, s_x), side = asin(s_z)
/// (digest §1.11 DERIVED).
TwoAxisPointing two_axis_pointing(const SingleAxisMount& root, const Vec3& s);
Vec3 two_axis_normal(const SingleAxisMount& root, const TwoAxisPointing& angles);

// ---- power and efficiency (§7.5, (7.2), (7.3), digest §1.13-§1.14) -----------------------------

/// Delta N / N = 1 - cos delta (7.3, exact) and its small-angle form delta^2 / 2.
double power_loss_fraction(double incidence_rad);
double power_loss_fraction_small_angle(double incidence_rad);
/// Array power: specific power [W/m^2] x area [m^2] x illumination [0, 1] x max(0, cos delta)
/// (book §7.5: power proportional to the cosine of the incidence, digest §5 item 23; the book's
/// specific power near the Earth is 50-120 W/m^2).
double array_power_W(double specific_power_W_m2, double area_m2, double illumination, double incidence_rad);

/// E = (1/T) int_0^T cos alpha(t) dt (7.2) by composite Simpson with an even number of panels.
double pointing_efficiency(const std::function<double(double)>& misalignment_rad_of_t, double duration_s, int panels);
/// The sunlit arc of a circular orbit in the cone model (2.26) with the book's cylindrical shadow
/// (models/environment/eclipse.hpp, §2.8.3): in shadow when s_z < -sqrt(1 - R^2/r^2), i.e. for
/// u in (pi + phi, 2 pi - phi), sin phi = sqrt(1 - R^2/r^2)/sin i; no shadow when that exceeds 1.
struct SunlitArc {
  bool has_shadow = false;
  double shadow_fraction = 0.0;        ///< of the orbit; = eclipse_duration_book / T
  double sunlit_start_u_rad = 0.0;     ///< -phi (the sunlit arc is [-phi, pi + phi]); 0 without shadow
  double sunlit_end_u_rad = 0.0;       ///< pi + phi; 2 pi without shadow
};
SunlitArc sunlit_arc_cone(double i_sun_binormal_rad, double earth_radius_m, double orbit_radius_m);
/// (7.2) for ideal single-axis tracking over the sunlit arc: the mean of cos delta_min(u) over
/// the arc (composite Simpson with an even number of panels). Pitch mount: sin i.
double sunlit_power_factor(const SingleAxisMount& m, double i_sun_binormal_rad, double earth_radius_m, double orbit_radius_m,
                           int panels);

/// Start-stop efficiency E = sin(alpha_max)/alpha_max (book §7.5 [3]; (7.2) with alpha swept
/// linearly over [-alpha_max, alpha_max]); alpha_max in (0, pi].
double start_stop_efficiency(double alpha_max_rad);

/// Time shares of one start-stop cycle with the Sun moving at sun_rate relative to the spacecraft
/// and the arrays slewing at slew_rate (> sun_rate) when they move: stopped 2 alpha_max/sun_rate,
/// moving 2 alpha_max/(slew_rate - sun_rate) + overhead (acceleration, creep, settling; the book
/// gives none, digest §5 item 19: pure kinematics gives 0.00705 for the GEO data, the book prints
/// 0.011 and 0.0088).
struct StartStopDuty {
  double moving_s = 0.0;    ///< t_d
  double stopped_s = 0.0;   ///< t_n
  double ratio = 0.0;       ///< t_d / t_n
  double period_s = 0.0;    ///< t_d + t_n
};
StartStopDuty start_stop_duty(double alpha_max_rad, double sun_rate_rad_s, double slew_rate_rad_s, double overhead_s = 0.0);

/// The averaged error of the sensor characteristics (book §7.5): small hysteresis (sigma1 + sigma2)/2,
/// large hysteresis (sigma2 - sigma1)/2 (digest §1.14, reading of §5 item 20).
double mean_error_small_hysteresis(double sigma1_rad, double sigma2_rad);
double mean_error_large_hysteresis(double sigma1_rad, double sigma2_rad);

// ---- start-stop tracking with the three-field Sun sensor (§7.5, Fig. 7.11, digest §2.9) -------

/// The sensor's fields over the misalignment alpha (optical axis perpendicular to the array):
///   В (forward) lit for  sigma1 <= alpha <= fov,
///   Н (back)    lit for -fov <= alpha <= -sigma1,
///   ЗН (dead zone) lit for |alpha| < sigma2,
/// with 0 < sigma1 < sigma2 < fov. Between sigma1 and sigma2 the Sun is in two fields (В and ЗН),
/// as the book says it can be. Figure 7.11 is missing from the seed: this layout is our reading,
/// chosen so that the two characteristics give the book's averaged errors (docs/solar_arrays.md).
struct ThreeFieldSunSensor {
  double sigma1_rad = 0.0;
  double sigma2_rad = 0.0;
  double field_of_view_rad = 0.0;
};
void validate(const ThreeFieldSunSensor& s);
struct SunSensorFields {
  bool forward = false;    ///< В
  bool back = false;       ///< Н
  bool dead_zone = false;  ///< ЗН
};
SunSensorFields three_field_sun_sensor(const ThreeFieldSunSensor& sensor, double misalignment_rad);

enum class DriveCommand { Stop, Forward, Back };
enum class Hysteresis {
  Small,  ///< Δ1: start at +sigma2 (В alone), stop when В goes dark (alpha < sigma1): alpha stays in [sigma1, sigma2]
  Large,  ///< Δ2: start at +sigma2, stop when Н lights (alpha <= -sigma1): alpha swings over [-sigma1, sigma2]
};
/// The held command; start it at Stop.
struct StartStopState {
  DriveCommand command = DriveCommand::Stop;
};
/// One sample of the autonomous start-stop logic (§7.5 cycle, digest §2.9): from Stop, В alone
/// (В lit, ЗН dark) commands Forward and Н alone commands Back; Forward stops when В goes dark
/// (small hysteresis) or when Н lights (large); Back symmetrically. No field lit (Sun outside the
/// field of view): Stop.
StartStopState step_start_stop(Hysteresis h, const StartStopState& state, const SunSensorFields& fields);

/// The central-computer variant (§7.5 [3], Fig. 7.12): commands from the misalignment itself.
/// Stop -> Forward when alpha >= alpha_max; Forward -> Stop when alpha <= -alpha_max (the arrays
/// overtake the Sun). Back is for a Sun left far behind (after a cable-drum reversal, a manoeuvre):
/// Stop -> Back when alpha <= -back_threshold (> alpha_max, so that the overtaking stop does not
/// start it), Back -> Stop when alpha >= -alpha_max, where the normal cycle resumes.
struct CommandedStartStop {
  double alpha_max_rad = 0.0;       ///< > 0
  double back_threshold_rad = 0.0;  ///< > alpha_max (and beyond the stop's overshoot)
};
StartStopState step_commanded_start_stop(const CommandedStartStop& p, const StartStopState& state, double misalignment_rad);

// ---- Mir 16-sector logic (§7.5, digest §2.10) ---------------------------------------------------

struct MirSectorLogic {
  int sectors = 16;                              ///< book: 16 sectors over 360 deg (22.5 deg each)
  double slew_rate_rad_s = 0.8 * 3.14159265358979323846 / 180.0;  ///< book: 0.8 deg/s
  double arrival_tolerance_rad = 1e-9;           ///< stop when |target - theta| <= this
};
void validate(const MirSectorLogic& l);
/// Sector number 1..sectors of the Sun azimuth (body-fixed sensor ring; sector k covers
/// [(k-1) w, k w) with w = 2 pi / sectors, azimuth wrapped to [0, 2 pi)).
int mir_sector(const MirSectorLogic& l, double sun_azimuth_rad);
/// The middle of sector k, (k - 1/2) w.
double mir_sector_middle(const MirSectorLogic& l, int sector);
struct MirSectorState {
  int tracked_sector = 0;  ///< 0: none yet (the first sample starts a slew)
  bool moving = false;
};
struct MirSectorOutput {
  MirSectorState state;
  double target_angle_rad = 0.0;  ///< middle of the tracked sector
  double rate_command_rad_s = 0.0;  ///< +-slew rate toward the target (shortest way), 0 when stopped
};
/// One sample of period dt: a new sector starts the drive toward its middle at the slew rate (the
/// last sample's rate is cut to |error|/dt so that a zero-order hold lands on the middle); the drive
/// stops on arrival.
MirSectorOutput step_mir_sector(const MirSectorLogic& l, const MirSectorState& state, int measured_sector,
                                double drive_angle_rad, double sample_period_s);

// ---- Elektro two-position logic (§7.5, digest §2.11) --------------------------------------------

/// Two-sided arrays, axis parallel to pitch, two positions 0 and 90 deg. Fig. 7.13 (the rule) is
/// missing: our rule takes the position whose normal line is nearer the Sun's direction in the
/// plane perpendicular to the axis (power proportional to |cos| for a two-sided array), switching
/// when the Sun is 45 deg + hysteresis from the current normal line.
struct ElektroLogic {
  double hysteresis_rad = 0.0;  ///< >= 0, < pi/4
};
/// position 0 (0 deg) or 1 (90 deg); sun_angle = the Sun's angle in the plane perpendicular to the
/// axis, measured from the position-0 normal in the +theta sense.
int step_elektro(const ElektroLogic& l, int position, double sun_angle_rad);
/// The position's drive angle: 0 or pi/2.
double elektro_position_angle(int position);
/// Mean power factor over a uniform turn of the Sun with zero hysteresis: sin(pi/4)/(pi/4) = 0.9003
/// (the start-stop formula with alpha_max = 45 deg).
double elektro_efficiency();

// ---- drive speed profile (§7.5, Fig. 7.14, digest §2.12) ----------------------------------------

/// Creep until the backlash is taken up (output at rest), accelerate from the creep rate to the
/// working rate, turn at the working rate, coast down at a constant deceleration to rest.
/// Rates are of the output shaft; the backlash is counted at the output.
struct SpeedProfileParams {
  double creep_rate_rad_s = 0.0;      ///< > 0
  double backlash_rad = 0.0;          ///< >= 0
  double acceleration_rad_s2 = 0.0;   ///< > 0
  double working_rate_rad_s = 0.0;    ///< >= creep rate
  double coast_deceleration_rad_s2 = 0.0;  ///< > 0
};
void validate(const SpeedProfileParams& p);
enum class ProfilePhase { Creep, Accelerate, Cruise, Coast, Done };
struct SpeedProfilePlan {
  SpeedProfileParams params;
  double direction = 1.0;        ///< sign of the commanded turn
  double angle_rad = 0.0;        ///< |commanded output turn|
  double peak_rate_rad_s = 0.0;  ///< the working rate, or less for a short turn (no cruise)
  double t_creep_s = 0.0, t_accel_s = 0.0, t_cruise_s = 0.0, t_coast_s = 0.0;
  double total_s() const { return t_creep_s + t_accel_s + t_cruise_s + t_coast_s; }
};
/// Plans a turn of the output by commanded_angle (sign = direction). Throws when the turn is smaller
/// than the coast-down from the creep rate, creep^2 / (2 decel).
SpeedProfilePlan plan_speed_profile(const SpeedProfileParams& p, double commanded_angle_rad);
struct SpeedProfileSample {
  ProfilePhase phase = ProfilePhase::Done;
  double rate_rad_s = 0.0;     ///< output rate (signed); during Creep the motor side's rate at the output
  double output_angle_rad = 0.0;  ///< output turn since the start (signed); 0 during Creep
};
/// The profile at time t since the start (t < 0: before the start, phase Creep at rate 0 is not
/// meaningful: throws). The caller steps t.
SpeedProfileSample sample_speed_profile(const SpeedProfilePlan& plan, double t_s);
/// The same as a state machine stepped by the caller: the state is the time since the start and
/// the phase; each step advances it by dt and returns the sample at the new time (a new turn is a
/// new plan and a fresh state).
struct SpeedProfileState {
  double t_s = 0.0;
  ProfilePhase phase = ProfilePhase::Creep;
};
struct SpeedProfileStep {
  SpeedProfileState state;
  SpeedProfileSample sample;
};
SpeedProfileStep step_speed_profile(const SpeedProfilePlan& plan, const SpeedProfileState& state, double dt_s);

}  // namespace kosmodyn::control
