#include "kosmodyn/control/solar_array_pointing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/control/argument_checks.hpp"
#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

namespace kosmodyn::control {

namespace {

constexpr double kPi = 3.14159265358979323846;
using detail::fail;
using detail::require_finite;
using detail::require_positive;

void require_finite_vec(const char* f, const char* arg, const Vec3& v) {
  for (int k = 0; k < 3; ++k) require_finite(f, arg, v[k]);
}
void require_unit(const char* f, const char* arg, const Vec3& v) {
  require_finite_vec(f, arg, v);
  if (std::abs(v.norm() - 1.0) > 1e-9) fail(f, arg, "a unit vector (|v| = 1 within 1e-9); |v|", v.norm());
}
void require_nonzero(const char* f, const char* arg, const Vec3& v) {
  require_finite_vec(f, arg, v);
  if (!(v.norm() > 0.0)) fail(f, arg, "a non-zero vector; |v|", v.norm());
}

}  // namespace

// ---- Sun direction ---------------------------------------------------------------------------

Vec3 sun_direction_orbital_b(double i, double omega0, double t) {
  require_finite("sun_direction_orbital_b", "i_sun_binormal_rad", i);
  require_finite("sun_direction_orbital_b", "orbital_rate_rad_s", omega0);
  require_finite("sun_direction_orbital_b", "time_since_sunrise_s", t);
  // book §7.2, eq. (2.26): u = omega0 t from sunrise (digest §1.10)
  return models::environment::sun_direction_cone_book_b(i, omega0 * t);
}

Vec3 sun_direction_orbital_b(const Vec3& s_I, const Vec3& r_I, const Vec3& v_I) {
  require_nonzero("sun_direction_orbital_b", "s_I", s_I);
  require_finite_vec("sun_direction_orbital_b", "r_I", r_I);
  require_finite_vec("sun_direction_orbital_b", "v_I", v_I);
  return models::orbit::book_b_from_inertial(r_I, v_I) * s_I.normalized();  // F_orb-B, digest §0.2
}

double incidence_angle_book_226(double beta, double i, double u) {
  require_finite("incidence_angle_book_226", "beta_rad", beta);
  require_finite("incidence_angle_book_226", "i_sun_binormal_rad", i);
  require_finite("incidence_angle_book_226", "u_rad", u);
  // book (2.26): gamma = arccos(cos beta cos i + sin beta sin i sin omega0 t)
  const double c = std::cos(beta) * std::cos(i) + std::sin(beta) * std::sin(i) * std::sin(u);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double incidence_angle(const Vec3& n, const Vec3& s) {
  require_nonzero("incidence_angle", "n", n);
  require_nonzero("incidence_angle", "s", s);
  // atan2 of |n x s| and n . s keeps full accuracy near 0 and pi (acos does not)
  const Vec3 nu = n.normalized(), su = s.normalized();
  return std::atan2(nu.cross(su).norm(), nu.dot(su));
}

// ---- single axis -------------------------------------------------------------------------------

void validate(const SingleAxisMount& m) {
  require_unit("SingleAxisMount", "axis", m.axis);
  require_unit("SingleAxisMount", "zero_normal", m.zero_normal);
  if (std::abs(m.axis.dot(m.zero_normal)) > 1e-9)
    fail("SingleAxisMount", "zero_normal", "perpendicular to axis (|a . n0| <= 1e-9); a . n0", m.axis.dot(m.zero_normal));
}

SingleAxisMount mount_yaw_meteor() { return {Vec3::UnitZ(), Vec3::UnitX()}; }     // §7.3 Fig. 7.5
SingleAxisMount mount_roll_meteor_m() { return {Vec3::UnitX(), Vec3::UnitY()}; }  // §7.3 Fig. 7.6, (2.26)
SingleAxisMount mount_pitch_mir() { return {-Vec3::UnitY(), Vec3::UnitX()}; }    // §7.3 Fig. 7.8

Vec3 array_normal(const SingleAxisMount& m, double theta) {
  validate(m);
  require_finite("array_normal", "drive_angle_rad", theta);
  return std::cos(theta) * m.zero_normal + std::sin(theta) * m.axis.cross(m.zero_normal);
}

SingleAxisPointing single_axis_pointing(const SingleAxisMount& m, const Vec3& s) {
  validate(m);
  require_nonzero("single_axis_pointing", "s", s);
  const Vec3 su = s.normalized();
  const Vec3 e2 = m.axis.cross(m.zero_normal);
  const double p1 = su.dot(m.zero_normal), p2 = su.dot(e2), pa = su.dot(m.axis);
  SingleAxisPointing r;
  const double in_plane = std::hypot(p1, p2);  // = sqrt(1 - (s.a)^2), better conditioned
  r.sun_along_axis = in_plane < 1e-12;
  // digest §1.11 (DERIVED): n* = (s - (s.a)a)/|...|, theta* = atan2 in the plane perpendicular to a
  r.drive_angle_rad = r.sun_along_axis ? 0.0 : std::atan2(p2, p1);
  r.residual_angle_rad = std::atan2(std::abs(pa), in_plane);
  r.cos_incidence = in_plane;
  return r;
}

double tracking_misalignment(const SingleAxisMount& m, double theta, const Vec3& s) {
  require_finite("tracking_misalignment", "drive_angle_rad", theta);
  const SingleAxisPointing p = single_axis_pointing(m, s);
  if (p.sun_along_axis) fail("tracking_misalignment", "s", "not along the array axis (|s x a| >= 1e-12); |s x a|", 0.0);
  return math::wrap_pi(p.drive_angle_rad - theta);
}

double ideal_drive_rate(const SingleAxisMount& m, const Vec3& s, const Vec3& s_dot) {
  validate(m);
  require_nonzero("ideal_drive_rate", "s", s);
  require_finite_vec("ideal_drive_rate", "s_dot", s_dot);
  const Vec3 e2 = m.axis.cross(m.zero_normal);
  const double p1 = s.dot(m.zero_normal), p2 = s.dot(e2);
  const double q1 = s_dot.dot(m.zero_normal), q2 = s_dot.dot(e2);
  const double rho2 = p1 * p1 + p2 * p2;
  if (!(rho2 > 1e-24 * s.squaredNorm())) fail("ideal_drive_rate", "s", "not along the array axis; (s x a)^2", rho2);
  return (p1 * q2 - p2 * q1) / rho2;  // d/dt atan2(p2, p1)
}

double tracking_rate_command(const ProportionalTrackingLaw& law, double alpha, double ff) {
  require_positive("tracking_rate_command", "gain_per_s", law.gain_per_s);
  require_positive("tracking_rate_command", "max_rate_rad_s", law.max_rate_rad_s);
  require_finite("tracking_rate_command", "misalignment_rad", alpha);
  require_finite("tracking_rate_command", "feed_forward_rad_s", ff);
  return std::clamp(law.gain_per_s * alpha + ff, -law.max_rate_rad_s, law.max_rate_rad_s);
}

double uniform_tracking_angle(double theta0, double rate, double t) {
  require_finite("uniform_tracking_angle", "theta0_rad", theta0);
  require_finite("uniform_tracking_angle", "rate_rad_s", rate);
  require_finite("uniform_tracking_angle", "t_s", t);
  return theta0 + rate * t;
}

// ---- two axes ----------------------------------------------------------------------------------

TwoAxisPointing two_axis_pointing(const SingleAxisMount& root, const Vec3& s) {
  const SingleAxisPointing p = single_axis_pointing(root, s);
  const Vec3 su = s.normalized();
  TwoAxisPointing r;
  r.root_angle_rad = p.drive_angle_rad;
  // s = cos theta2 n1 + sin theta2 a with n1 = n(theta1): theta2 = atan2(s.a, s.n1), s.n1 >= 0
  r.side_angle_rad = std::atan2(su.dot(root.axis), p.cos_incidence);
  return r;
}

Vec3 two_axis_normal(const SingleAxisMount& root, const TwoAxisPointing& a) {
  require_finite("two_axis_normal", "side_angle_rad", a.side_angle_rad);
  const Vec3 n1 = array_normal(root, a.root_angle_rad);
  return std::cos(a.side_angle_rad) * n1 + std::sin(a.side_angle_rad) * root.axis;
}

// ---- power and efficiency ----------------------------------------------------------------------

double power_loss_fraction(double delta) {
  require_finite("power_loss_fraction", "incidence_rad", delta);
  return 1.0 - std::cos(delta);  // book (7.3), exact form
}
double power_loss_fraction_small_angle(double delta) {
  require_finite("power_loss_fraction_small_angle", "incidence_rad", delta);
  return 0.5 * delta * delta;  // book (7.3)
}

double array_power_W(double p, double area, double illumination, double delta) {
  require_positive("array_power_W", "specific_power_W_m2", p);
  require_positive("array_power_W", "area_m2", area);
  require_finite("array_power_W", "illumination", illumination);
  if (illumination < 0.0 || illumination > 1.0) fail("array_power_W", "illumination", "in [0, 1]", illumination);
  require_finite("array_power_W", "incidence_rad", delta);
  return p * area * illumination * std::max(0.0, std::cos(delta));
}

double pointing_efficiency(const std::function<double(double)>& alpha_of_t, double T, int panels) {
  if (!alpha_of_t) throw std::invalid_argument("control::pointing_efficiency: misalignment_rad_of_t must be a callable, got an empty function");
  require_positive("pointing_efficiency", "duration_s", T);
  if (panels < 2 || panels % 2 != 0) fail("pointing_efficiency", "panels", "an even number >= 2", panels);
  // book (7.2) by composite Simpson
  const double h = T / panels;
  double sum = 0.0;
  for (int k = 0; k <= panels; ++k) {
    const double a = alpha_of_t(k * h);
    if (!std::isfinite(a)) fail("pointing_efficiency", "misalignment_rad_of_t(t)", "finite", a);
    const double w = (k == 0 || k == panels) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    sum += w * std::cos(a);
  }
  return sum * h / 3.0 / T;
}

SunlitArc sunlit_arc_cone(double i, double R, double r) {
  require_finite("sunlit_arc_cone", "i_sun_binormal_rad", i);
  if (i < 0.0 || i > kPi) fail("sunlit_arc_cone", "i_sun_binormal_rad", "in [0, pi]", i);
  require_positive("sunlit_arc_cone", "earth_radius_m", R);
  require_positive("sunlit_arc_cone", "orbit_radius_m", r);
  if (!(r > R)) fail("sunlit_arc_cone", "orbit_radius_m", "> earth_radius_m", r);
  const double c = std::sqrt(1.0 - (R / r) * (R / r));  // cosine of the horizon dip below the local horizontal
  const double si = std::sin(i);
  SunlitArc a;
  a.has_shadow = si > c;
  if (!a.has_shadow) {  // book Ex. 2.9: no shadow when i < arccos(R/r) (or pi - i, by symmetry)
    a.sunlit_end_u_rad = 2.0 * kPi;
    return a;
  }
  const double phi = std::asin(c / si);
  a.sunlit_start_u_rad = -phi;
  a.sunlit_end_u_rad = kPi + phi;
  a.shadow_fraction = (kPi - 2.0 * phi) / (2.0 * kPi);
  return a;
}

double sunlit_power_factor(const SingleAxisMount& m, double i, double R, double r, int panels) {
  validate(m);
  if (panels < 2 || panels % 2 != 0) fail("sunlit_power_factor", "panels", "an even number >= 2", panels);
  const SunlitArc arc = sunlit_arc_cone(i, R, r);
  const double L = arc.sunlit_end_u_rad - arc.sunlit_start_u_rad, h = L / panels;
  double sum = 0.0;
  for (int k = 0; k <= panels; ++k) {
    const double u = arc.sunlit_start_u_rad + k * h;
    const double w = (k == 0 || k == panels) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    sum += w * single_axis_pointing(m, models::environment::sun_direction_cone_book_b(i, u)).cos_incidence;
  }
  return sum * h / 3.0 / L;
}

double start_stop_efficiency(double alpha_max) {
  require_positive("start_stop_efficiency", "alpha_max_rad", alpha_max);
  if (alpha_max > kPi) fail("start_stop_efficiency", "alpha_max_rad", "<= pi", alpha_max);
  return std::sin(alpha_max) / alpha_max;  // book §7.5 [3]
}

StartStopDuty start_stop_duty(double alpha_max, double sun_rate, double slew_rate, double overhead) {
  require_positive("start_stop_duty", "alpha_max_rad", alpha_max);
  require_positive("start_stop_duty", "sun_rate_rad_s", sun_rate);
  require_positive("start_stop_duty", "slew_rate_rad_s", slew_rate);
  if (!(slew_rate > sun_rate)) fail("start_stop_duty", "slew_rate_rad_s", "> sun_rate_rad_s", slew_rate);
  require_finite("start_stop_duty", "overhead_s", overhead);
  if (overhead < 0.0) fail("start_stop_duty", "overhead_s", ">= 0", overhead);
  StartStopDuty d;
  d.stopped_s = 2.0 * alpha_max / sun_rate;
  d.moving_s = 2.0 * alpha_max / (slew_rate - sun_rate) + overhead;
  d.ratio = d.moving_s / d.stopped_s;
  d.period_s = d.moving_s + d.stopped_s;
  return d;
}

double mean_error_small_hysteresis(double s1, double s2) {
  require_finite("mean_error_small_hysteresis", "sigma1_rad", s1);
  require_finite("mean_error_small_hysteresis", "sigma2_rad", s2);
  return 0.5 * (s1 + s2);
}
double mean_error_large_hysteresis(double s1, double s2) {
  require_finite("mean_error_large_hysteresis", "sigma1_rad", s1);
  require_finite("mean_error_large_hysteresis", "sigma2_rad", s2);
  return 0.5 * (s2 - s1);
}

// ---- three-field sensor and start-stop -------------------------------------------------------

void validate(const ThreeFieldSunSensor& s) {
  require_positive("ThreeFieldSunSensor", "sigma1_rad", s.sigma1_rad);
  require_positive("ThreeFieldSunSensor", "sigma2_rad", s.sigma2_rad);
  require_positive("ThreeFieldSunSensor", "field_of_view_rad", s.field_of_view_rad);
  if (!(s.sigma2_rad > s.sigma1_rad)) fail("ThreeFieldSunSensor", "sigma2_rad", "> sigma1_rad", s.sigma2_rad);
  if (!(s.field_of_view_rad > s.sigma2_rad)) fail("ThreeFieldSunSensor", "field_of_view_rad", "> sigma2_rad", s.field_of_view_rad);
  if (s.field_of_view_rad > kPi) fail("ThreeFieldSunSensor", "field_of_view_rad", "<= pi", s.field_of_view_rad);
}

SunSensorFields three_field_sun_sensor(const ThreeFieldSunSensor& s, double alpha) {
  validate(s);
  require_finite("three_field_sun_sensor", "misalignment_rad", alpha);
  SunSensorFields f;
  f.forward = alpha >= s.sigma1_rad && alpha <= s.field_of_view_rad;
  f.back = alpha <= -s.sigma1_rad && alpha >= -s.field_of_view_rad;
  f.dead_zone = std::abs(alpha) < s.sigma2_rad;
  return f;
}

StartStopState step_start_stop(Hysteresis h, const StartStopState& st, const SunSensorFields& f) {
  StartStopState n = st;
  if (!f.forward && !f.back && !f.dead_zone) {  // Sun lost: do not drive blind
    n.command = DriveCommand::Stop;
    return n;
  }
  switch (st.command) {
    case DriveCommand::Stop:
      if (f.forward && !f.dead_zone) n.command = DriveCommand::Forward;
      else if (f.back && !f.dead_zone) n.command = DriveCommand::Back;
      break;
    case DriveCommand::Forward:
      if (h == Hysteresis::Small ? !f.forward : f.back) n.command = DriveCommand::Stop;
      break;
    case DriveCommand::Back:
      if (h == Hysteresis::Small ? !f.back : f.forward) n.command = DriveCommand::Stop;
      break;
  }
  return n;
}

StartStopState step_commanded_start_stop(const CommandedStartStop& p, const StartStopState& st, double alpha) {
  require_positive("step_commanded_start_stop", "alpha_max_rad", p.alpha_max_rad);
  require_finite("step_commanded_start_stop", "back_threshold_rad", p.back_threshold_rad);
  if (!(p.back_threshold_rad > p.alpha_max_rad))
    fail("step_commanded_start_stop", "back_threshold_rad", "> alpha_max_rad", p.back_threshold_rad);
  require_finite("step_commanded_start_stop", "misalignment_rad", alpha);
  StartStopState n = st;
  switch (st.command) {
    case DriveCommand::Stop:
      if (alpha >= p.alpha_max_rad) n.command = DriveCommand::Forward;
      else if (alpha <= -p.back_threshold_rad) n.command = DriveCommand::Back;
      break;
    case DriveCommand::Forward:  // overtake the Sun to -alpha_max (Fig. 7.12)
      if (alpha <= -p.alpha_max_rad) n.command = DriveCommand::Stop;
      break;
    case DriveCommand::Back:
      if (alpha >= -p.alpha_max_rad) n.command = DriveCommand::Stop;
      break;
  }
  return n;
}

// ---- Mir sectors -------------------------------------------------------------------------------

void validate(const MirSectorLogic& l) {
  if (l.sectors < 2) fail("MirSectorLogic", "sectors", ">= 2", l.sectors);
  require_positive("MirSectorLogic", "slew_rate_rad_s", l.slew_rate_rad_s);
  require_positive("MirSectorLogic", "arrival_tolerance_rad", l.arrival_tolerance_rad);
}

int mir_sector(const MirSectorLogic& l, double az) {
  validate(l);
  require_finite("mir_sector", "sun_azimuth_rad", az);
  const double w = 2.0 * kPi / l.sectors;
  const int k = static_cast<int>(std::floor(math::wrap_two_pi(az) / w));
  return std::min(k, l.sectors - 1) + 1;  // book §7.5: sectors numbered 1..16
}

double mir_sector_middle(const MirSectorLogic& l, int sector) {
  validate(l);
  if (sector < 1 || sector > l.sectors) fail("mir_sector_middle", "sector", "in 1..sectors", sector);
  return (sector - 0.5) * 2.0 * kPi / l.sectors;
}

MirSectorOutput step_mir_sector(const MirSectorLogic& l, const MirSectorState& st, int measured, double theta, double dt) {
  validate(l);
  require_positive("step_mir_sector", "sample_period_s", dt);
  if (measured < 1 || measured > l.sectors) fail("step_mir_sector", "measured_sector", "in 1..sectors", measured);
  require_finite("step_mir_sector", "drive_angle_rad", theta);
  MirSectorOutput out;
  out.state = st;
  if (measured != st.tracked_sector) {  // the Sun entered another sector: start the drive (§7.5)
    out.state.tracked_sector = measured;
    out.state.moving = true;
  }
  out.target_angle_rad = mir_sector_middle(l, out.state.tracked_sector);
  const double err = math::wrap_pi(out.target_angle_rad - theta);
  if (out.state.moving && std::abs(err) <= l.arrival_tolerance_rad) out.state.moving = false;  // arrived: stop
  out.rate_command_rad_s = out.state.moving ? std::copysign(std::min(l.slew_rate_rad_s, std::abs(err) / dt), err) : 0.0;
  return out;
}

// ---- Elektro -----------------------------------------------------------------------------------

int step_elektro(const ElektroLogic& l, int position, double sun_angle) {
  require_finite("step_elektro", "hysteresis_rad", l.hysteresis_rad);
  if (l.hysteresis_rad < 0.0 || l.hysteresis_rad >= kPi / 4.0) fail("step_elektro", "hysteresis_rad", "in [0, pi/4)", l.hysteresis_rad);
  if (position != 0 && position != 1) fail("step_elektro", "position", "0 or 1", position);
  require_finite("step_elektro", "sun_angle_rad", sun_angle);
  // angle of the Sun from the current position's normal LINE (two-sided array), in [0, pi/2]
  const double off = std::abs(math::wrap_pi(2.0 * (sun_angle - elektro_position_angle(position)))) / 2.0;
  return off > kPi / 4.0 + l.hysteresis_rad ? 1 - position : position;
}

double elektro_position_angle(int position) {
  if (position != 0 && position != 1) fail("elektro_position_angle", "position", "0 or 1", position);
  return position == 0 ? 0.0 : kPi / 2.0;  // book §7.5: 0 and 90 deg
}

double elektro_efficiency() { return start_stop_efficiency(kPi / 4.0); }

// ---- speed profile -----------------------------------------------------------------------------

void validate(const SpeedProfileParams& p) {
  require_positive("SpeedProfileParams", "creep_rate_rad_s", p.creep_rate_rad_s);
  require_finite("SpeedProfileParams", "backlash_rad", p.backlash_rad);
  if (p.backlash_rad < 0.0) fail("SpeedProfileParams", "backlash_rad", ">= 0", p.backlash_rad);
  require_positive("SpeedProfileParams", "acceleration_rad_s2", p.acceleration_rad_s2);
  require_positive("SpeedProfileParams", "working_rate_rad_s", p.working_rate_rad_s);
  if (p.working_rate_rad_s < p.creep_rate_rad_s)
    fail("SpeedProfileParams", "working_rate_rad_s", ">= creep_rate_rad_s", p.working_rate_rad_s);
  require_positive("SpeedProfileParams", "coast_deceleration_rad_s2", p.coast_deceleration_rad_s2);
}

SpeedProfilePlan plan_speed_profile(const SpeedProfileParams& p, double cmd) {
  validate(p);
  require_finite("plan_speed_profile", "commanded_angle_rad", cmd);
  const double c = p.creep_rate_rad_s, a = p.acceleration_rad_s2, d = p.coast_deceleration_rad_s2;
  const double theta = std::abs(cmd);
  const double min_turn = c * c / (2.0 * d);
  if (!(theta >= min_turn)) fail("plan_speed_profile", "commanded_angle_rad", "at least creep^2/(2 decel) in magnitude", cmd);
  SpeedProfilePlan plan;
  plan.params = p;
  plan.direction = cmd < 0.0 ? -1.0 : 1.0;
  plan.angle_rad = theta;
  plan.t_creep_s = p.backlash_rad / c;  // §7.5 Fig. 7.14: creep until the backlash is taken up
  const double w = p.working_rate_rad_s;
  const double ramp = (w * w - c * c) / (2.0 * a) + w * w / (2.0 * d);
  const bool cruise = ramp <= theta;
  // a short turn: the peak v solves (v^2 - c^2)/(2a) + v^2/(2d) = theta, and there is no cruise
  const double v = cruise ? w : std::sqrt((theta + c * c / (2.0 * a)) / (1.0 / (2.0 * a) + 1.0 / (2.0 * d)));
  plan.peak_rate_rad_s = v;
  plan.t_accel_s = (v - c) / a;
  const double th_acc = (v * v - c * c) / (2.0 * a), th_coast = v * v / (2.0 * d);
  plan.t_cruise_s = cruise ? (theta - th_acc - th_coast) / v : 0.0;
  plan.t_coast_s = v / d;
  return plan;
}

SpeedProfileSample sample_speed_profile(const SpeedProfilePlan& plan, double t) {
  require_finite("sample_speed_profile", "t_s", t);
  if (t < 0.0) fail("sample_speed_profile", "t_s", ">= 0", t);
  const SpeedProfileParams& p = plan.params;
  const double c = p.creep_rate_rad_s, a = p.acceleration_rad_s2, d = p.coast_deceleration_rad_s2, v = plan.peak_rate_rad_s;
  SpeedProfileSample s;
  double tau = t;
  double th = 0.0;
  if (tau < plan.t_creep_s) {
    s.phase = ProfilePhase::Creep;
    s.rate_rad_s = plan.direction * c;
    return s;
  }
  tau -= plan.t_creep_s;
  if (tau < plan.t_accel_s) {
    s.phase = ProfilePhase::Accelerate;
    s.rate_rad_s = plan.direction * (c + a * tau);
    s.output_angle_rad = plan.direction * (c * tau + 0.5 * a * tau * tau);
    return s;
  }
  tau -= plan.t_accel_s;
  th += (v * v - c * c) / (2.0 * a);
  if (tau < plan.t_cruise_s) {
    s.phase = ProfilePhase::Cruise;
    s.rate_rad_s = plan.direction * v;
    s.output_angle_rad = plan.direction * (th + v * tau);
    return s;
  }
  tau -= plan.t_cruise_s;
  th += v * plan.t_cruise_s;
  if (tau < plan.t_coast_s) {
    s.phase = ProfilePhase::Coast;
    s.rate_rad_s = plan.direction * (v - d * tau);
    s.output_angle_rad = plan.direction * (th + v * tau - 0.5 * d * tau * tau);
    return s;
  }
  s.phase = ProfilePhase::Done;
  s.rate_rad_s = 0.0;
  s.output_angle_rad = plan.direction * (th + v * v / (2.0 * d));
  return s;
}

SpeedProfileStep step_speed_profile(const SpeedProfilePlan& plan, const SpeedProfileState& st, double dt) {
  require_positive("step_speed_profile", "dt_s", dt);
  require_finite("step_speed_profile", "state.t_s", st.t_s);
  if (st.t_s < 0.0) fail("step_speed_profile", "state.t_s", ">= 0", st.t_s);
  SpeedProfileStep out;
  out.state.t_s = st.t_s + dt;
  out.sample = sample_speed_profile(plan, out.state.t_s);
  out.state.phase = out.sample.phase;
  return out;
}

}  // namespace kosmodyn::control
