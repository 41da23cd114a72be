// Earth acquisition mode logic (issue 13): see earth_acquisition.hpp.
#include "kosmodyn/control/earth_acquisition.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kosmodyn::control {

namespace {
constexpr double kTwoPi = 6.283185307179586;

void check_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("earth acquisition: ") + name + " must be positive and finite");
}
void check_unit(const Vec3& v, const char* name) {
  if (!(std::abs(v.norm() - 1.0) < 1e-9)) throw std::invalid_argument(std::string("earth acquisition: ") + name + " must be a unit vector");
}
double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }
Vec3 limited(const Vec3& u, double max) {
  const double n = u.norm();
  return n > max ? Vec3(u * (max / n)) : u;
}
}  // namespace

void validate(const EarthAcquisitionParams& p) {
  for (int i = 0; i < 3; ++i) {
    if (!(p.kp_Nm_rad[i] > 0.0)) throw std::invalid_argument("earth acquisition: kp must be positive on every axis");
    if (!(p.kd_Nms_rad[i] > 0.0)) throw std::invalid_argument("earth acquisition: kd must be positive on every axis");
    if (!(p.ki_Nm_rad_s[i] >= 0.0)) throw std::invalid_argument("earth acquisition: ki must be non-negative");
  }
  check_positive(p.max_torque_Nm, "max_torque");
  check_unit(p.sun_axis_B, "sun_axis_B");
  check_unit(p.nadir_axis_B, "nadir_axis_B");
  check_unit(p.search_axis_B, "search_axis_B");
  if (p.search_axis_B.cross(p.sun_axis_B).norm() < 1e-3) throw std::invalid_argument("earth acquisition: the search axis must not lie along the Sun sensor's boresight");
  check_positive(p.damped_rate_rad_s, "damped_rate");
  check_positive(p.sun_search_rate_rad_s, "sun_search_rate");
  check_positive(p.capture_angle_rad, "capture_angle");
  check_positive(p.settled_rate_rad_s, "settled_rate");
  check_positive(p.earth_search_rate_rad_s, "earth_search_rate");
  if (!(p.earth_capture_angle_rad > 0.0)) throw std::invalid_argument("earth acquisition: earth_capture_angle must be positive");
  validate(p.yaw, p.nadir_axis_B);  // ---- yaw from the Sun (issue 13)
}

EarthAcquisitionOutput earth_acquisition_step(const EarthAcquisitionParams& p, EarthAcquisitionState& s,
                                              const EarthAcquisitionInputs& in, double t) {
  const double dt = s.last_t_s < 0.0 ? 0.0 : t - s.last_t_s;
  s.last_t_s = t;
  const Vec3& w = in.rate_B;
  const bool sun_ok = in.sun_valid && in.sun_B.norm() > 0.5;
  const Vec3 sun = sun_ok ? Vec3(in.sun_B.normalized()) : Vec3::Zero();
  const bool nadir_ok = in.horizon_valid && in.nadir_B.norm() > 0.5;
  const Vec3 nadir = nadir_ok ? Vec3(in.nadir_B.normalized()) : Vec3::Zero();
  auto enter = [&](AcquisitionMode m) {
    s.mode = m;
    s.mode_start_s = t;
    s.integral.setZero();
    s.search_axis = 0;
    s.yaw_hold_rad = 0.0;
  };
  // transitions, decided at this sample only
  switch (s.mode) {
    case AcquisitionMode::RateDamping:
      if (w.norm() < p.damped_rate_rad_s) enter(AcquisitionMode::SunSearch);
      break;
    case AcquisitionMode::SunSearch:
      if (in.sun_present && sun_ok) enter(AcquisitionMode::SunPointing);
      break;
    case AcquisitionMode::SunPointing:
      if (!sun_ok) enter(AcquisitionMode::SunSearch);
      else if (angle_between(p.sun_axis_B, sun) < p.capture_angle_rad && w.norm() < p.settled_rate_rad_s) enter(AcquisitionMode::EarthSearch);
      break;
    case AcquisitionMode::EarthSearch:
      if (!sun_ok) enter(AcquisitionMode::SunSearch);
      else if (in.earth_present && nadir_ok && angle_between(p.nadir_axis_B, nadir) < p.earth_capture_angle_rad) enter(AcquisitionMode::NadirHold);
      break;
    case AcquisitionMode::NadirHold: break;
  }
  Vec3 u = Vec3::Zero();
  EarthAcquisitionOutput o;
  const Vec3 damp = -p.kd_Nms_rad.cwiseProduct(w);
  switch (s.mode) {
    case AcquisitionMode::RateDamping: u = damp; break;
    case AcquisitionMode::SunSearch: {
      // one full turn about a without the Sun: the Sun lies near a; sweep about a x b instead
      const double turn_s = kTwoPi / p.sun_search_rate_rad_s;
      s.search_axis = static_cast<int>(std::floor((t - s.mode_start_s) / turn_s)) % 2;
      const Vec3 a = s.search_axis == 0 ? p.search_axis_B : Vec3(p.search_axis_B.cross(p.sun_axis_B).normalized());
      u = -p.kd_Nms_rad.cwiseProduct(w - p.sun_search_rate_rad_s * a);
      break;
    }
    case AcquisitionMode::SunPointing: u = p.kp_Nm_rad.cwiseProduct(p.sun_axis_B.cross(sun)) + damp; break;
    case AcquisitionMode::EarthSearch:
      u = p.kp_Nm_rad.cwiseProduct(p.sun_axis_B.cross(sun)) - p.kd_Nms_rad.cwiseProduct(w - p.earth_search_rate_rad_s * sun);
      break;
    case AcquisitionMode::NadirHold:
      if (nadir_ok) {
        const Vec3 e = p.nadir_axis_B.cross(nadir);
        // rectangle rule at the module's period; only near the vertical (|e| < 0.1 rad), so that the
        // saturated approach from a far Earth does not wind it up; from the mode's first sample on
        if (e.norm() < 0.1 && s.mode_start_s < t) s.integral += e * dt;
        Vec3 e_p = e;
        // ---- yaw from the Sun (issue 13): psi n, from the Sun sensor inside the gate, else the gyro hold
        if (p.yaw.enabled && e.norm() < 0.1) {
          SunEarthYawMeasurement ym;
          if (in.yaw_sun_valid && in.yaw_sun_B.norm() > 0.5) {
            ym = sun_earth_yaw_error(p.yaw.sun_plane_axis_B, nadir, in.yaw_sun_B.normalized(), p.yaw.gate_rad);
            o.sun_nadir_angle_rad = ym.sun_nadir_angle_rad;
          }
          if (ym.usable) {
            s.yaw_hold_rad = ym.yaw_error_rad;  // the hold starts from the last measured error
            o.yaw_error_rad = ym.yaw_error_rad;
            o.yaw_source = YawSource::Sun;
          } else {
            s.yaw_hold_rad = sun_earth_yaw_hold(s.yaw_hold_rad, w, nadir, dt);
            o.yaw_error_rad = s.yaw_hold_rad;
            o.yaw_source = YawSource::GyroHold;
          }
          e_p += std::clamp(o.yaw_error_rad, -p.yaw.yaw_error_limit_rad, p.yaw.yaw_error_limit_rad) * nadir;
        } else {
          s.yaw_hold_rad = 0.0;  // no reference to hold
        }
        u = p.kp_Nm_rad.cwiseProduct(e_p) + p.ki_Nm_rad_s.cwiseProduct(s.integral) + damp;
      } else {
        u = damp;
      }
      break;
  }
  o.torque_B = limited(u, p.max_torque_Nm);
  o.mode = s.mode;
  o.sun_error_rad = sun_ok ? angle_between(p.sun_axis_B, sun) : 0.0;
  o.nadir_error_rad = nadir_ok ? angle_between(p.nadir_axis_B, nadir) : 0.0;
  return o;
}

}  // namespace kosmodyn::control
