#include "kosmodyn/models/sensors/sun_coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

void validate_axis(const GimbalAxisParams& a, const std::string& who, const std::string& axis) {
  require(finite_positive(a.step_rad) && a.step_rad < 0.1, who, axis + ".step", "finite, > 0 and < 0.1 rad (motor step / gear ratio)");
  require(finite_positive(a.max_step_rate_hz), who, axis + ".max_step_rate", "finite and > 0 steps/s");
  require(std::isfinite(a.min_rad) && std::isfinite(a.max_rad) && a.min_rad < a.max_rad && a.min_rad >= -math::kPi &&
              a.max_rad <= math::kPi && a.max_rad - a.min_rad >= 2.0 * a.step_rad,
          who, axis + ".range", "an interval min < max within [-180, 180] deg, at least two steps wide");
  require(std::isfinite(a.initial_rad) && a.initial_rad >= a.min_rad && a.initial_rad <= a.max_rad, who, axis + ".initial",
          "within the axis's range");
}

std::int64_t min_steps(const GimbalAxisParams& a) { return static_cast<std::int64_t>(std::ceil(a.min_rad / a.step_rad - 1e-9)); }
std::int64_t max_steps(const GimbalAxisParams& a) { return static_cast<std::int64_t>(std::floor(a.max_rad / a.step_rad + 1e-9)); }

/// Advances one axis over dt at the held rate: whole steps of the accumulated phase, the fraction
/// carried; stops at the axis's limits (the phase dropped there).
void advance_axis(const GimbalAxisParams& a, std::int64_t& steps, double& phase, double rate_hz, double dt) {
  phase += rate_hz * dt;
  const double near = std::round(phase);
  if (std::abs(phase - near) < 1e-9) phase = near;  // a commanded whole number of steps lands on it
  const double whole = std::trunc(phase);
  phase -= whole;
  steps += static_cast<std::int64_t>(whole);
  const std::int64_t lo = min_steps(a), hi = max_steps(a);
  if (steps <= lo || steps >= hi) {
    steps = std::clamp(steps, lo, hi);
    phase = 0.0;
  }
}

double clamp_rate(const GimbalAxisParams& a, double rate_hz) { return std::clamp(rate_hz, -a.max_step_rate_hz, a.max_step_rate_hz); }

/// The raster search: the outer axis swept stop to stop at its max rate; at each stop the inner
/// moves one lane (reversing at its own stops), the outer waiting.
void raster(const SunCoordinatorParams& p, SunCoordinatorState& s) {
  const std::int64_t lo_o = min_steps(p.outer), hi_o = max_steps(p.outer), lo_i = min_steps(p.inner), hi_i = max_steps(p.inner);
  const double T = p.chain.period_s;
  if (!s.lane_change) {
    const bool at_end = (s.scan_dir > 0 && s.steps_outer >= hi_o) || (s.scan_dir < 0 && s.steps_outer <= lo_o);
    if (at_end) {
      s.scan_dir = -s.scan_dir;
      const auto lane = std::max<std::int64_t>(1, std::llround(p.scan_lane_rad / p.inner.step_rad));
      std::int64_t target = s.steps_inner + s.lane_dir * lane;
      if (target > hi_i || target < lo_i) {
        s.lane_dir = -s.lane_dir;
        target = s.steps_inner + s.lane_dir * lane;
      }
      s.lane_target = std::clamp(target, lo_i, hi_i);
      s.lane_change = true;
    }
  }
  if (s.lane_change && s.steps_inner == s.lane_target) s.lane_change = false;
  if (s.lane_change) {
    s.rate_outer_hz = 0.0;
    s.rate_inner_hz = clamp_rate(p.inner, static_cast<double>(s.lane_target - s.steps_inner) / T);
    s.phase_inner = 0.0;
  } else {
    s.rate_outer_hz = s.scan_dir * p.outer.max_step_rate_hz;
    s.rate_inner_hz = 0.0;
  }
}

}  // namespace

void validate(const SunCoordinatorParams& p) {
  const std::string who = "sun coordinator '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (outer, inner gimbal angles)");
  require(p.chain.C_SB.isIdentity(0.0), who, "chain mounting", "identity (the gimbal base C_GB is the mounting)");
  require(p.C_GB.allFinite() && (p.C_GB * p.C_GB.transpose() - Mat3::Identity()).norm() < 1e-9 && p.C_GB.determinant() > 0.0, who,
          "mounting", "a proper rotation (rows = the gimbal base axes in body axes)");
  validate_axis(p.outer, who, "outer");
  validate_axis(p.inner, who, "inner");
  require(p.inner.min_rad >= -0.5 * math::kPi && p.inner.max_rad <= 0.5 * math::kPi, who, "inner.range", "within [-90, 90] deg");
  require(finite_positive(p.loop_gain_1_s) && p.loop_gain_1_s * p.chain.period_s < 2.0, who, "loop_gain",
          "finite, > 0 and below 2 / period (the sampled loop's stability; <= 1 / period for no overshoot)");
  require(finite_positive(p.head_half_fov_rad) && p.head_half_fov_rad < 0.5 * math::kPi, who, "head_half_fov", "in (0, 90) deg");
  require(std::isfinite(p.head_noise_rad) && p.head_noise_rad >= 0.0, who, "head_noise", "finite and >= 0");
  require(finite_positive(p.track_threshold_rad) && p.track_threshold_rad < p.head_half_fov_rad, who, "track_threshold",
          "finite, > 0 and below head_half_fov");
  require(p.track_samples >= 1, who, "track_samples", ">= 1");
  require(std::isfinite(p.hold_s) && p.hold_s >= 0.0, who, "hold_time", "finite and >= 0 s");
  require(finite_positive(p.scan_lane_rad) && p.scan_lane_rad <= 2.0 * p.head_half_fov_rad, who, "scan_lane",
          "finite, > 0 and <= twice head_half_fov (lanes must overlap the head's field or the raster leaves gaps)");
  require(std::isfinite(p.coarse_half_fov_rad) && p.coarse_half_fov_rad >= 0.0 && p.coarse_half_fov_rad <= math::kPi, who,
          "coarse_half_fov", "in [0, 180] deg (0: no coarse channel)");
  require(finite_positive(p.coarse_lsb_rad) && p.coarse_lsb_rad < p.head_half_fov_rad, who, "coarse_lsb",
          "finite, > 0 and below head_half_fov (the slew must end with the Sun in the head)");
  require(finite_positive(p.earth_radius_m), who, "earth_radius", "finite and > 0 m");
}

SunCoordinatorState make_sun_coordinator_state(const SunCoordinatorParams& p, const NoiseStream& noise) {
  SunCoordinatorState s;
  s.chain = make_chain_state(noise);
  s.steps_outer = std::clamp<std::int64_t>(std::llround(p.outer.initial_rad / p.outer.step_rad), min_steps(p.outer), max_steps(p.outer));
  s.steps_inner = std::clamp<std::int64_t>(std::llround(p.inner.initial_rad / p.inner.step_rad), min_steps(p.inner), max_steps(p.inner));
  return s;
}

Vec3 sun_coordinator_line_of_sight_G(double o, double i) {
  return {std::sin(i), -std::sin(o) * std::cos(i), std::cos(o) * std::cos(i)};
}

void sun_coordinator_angles_for(const Vec3& d_G, double& outer_rad, double& inner_rad) {
  inner_rad = std::asin(std::clamp(d_G.x(), -1.0, 1.0));
  outer_rad = std::atan2(-d_G.y(), d_G.z());
}

SunCoordinatorOutput sample_sun_coordinator(const SunCoordinatorParams& p, SunCoordinatorState& s, double t_s, const Vec3& sun_B,
                                            const Vec3& earth_B) {
  using Mode = SunCoordinatorMode;
  // ---- the gimbal since the last sample, at the rates set then
  const double dt = s.started ? t_s - s.last_t_s : 0.0;
  s.started = true;
  s.last_t_s = t_s;
  advance_axis(p.outer, s.steps_outer, s.phase_outer, s.rate_outer_hz, dt);
  advance_axis(p.inner, s.steps_inner, s.phase_inner, s.rate_inner_hz, dt);
  const double o = s.steps_outer * p.outer.step_rad, i = s.steps_inner * p.inner.step_rad;
  const bool at_limit = s.steps_outer <= min_steps(p.outer) || s.steps_outer >= max_steps(p.outer) ||
                        s.steps_inner <= min_steps(p.inner) || s.steps_inner >= max_steps(p.inner);

  // ---- the fine head: the Sun in head axes, C_HG = (R_x(o) R_y(i))^T
  const bool lit = !sun_occulted_by_earth(sun_B, earth_B, p.earth_radius_m);
  const Vec3 s_G = p.C_GB * sun_B;
  const double co = std::cos(o), so = std::sin(o), ci = std::cos(i), si = std::sin(i);
  const Vec3 s_O(s_G.x(), co * s_G.y() + so * s_G.z(), -so * s_G.y() + co * s_G.z());  // R_x(o)^T s_G
  const Vec3 s_H(ci * s_O.x() - si * s_O.z(), s_O.y(), si * s_O.x() + ci * s_O.z());   // R_y(i)^T s_O
  const double alpha = two_axis_alpha(s_H), beta = two_axis_beta(s_H);
  const bool in_head = lit && s_H.z() > 0.0 && std::abs(alpha) <= p.head_half_fov_rad && std::abs(beta) <= p.head_half_fov_rad;
  double alpha_m = 0.0, beta_m = 0.0;
  if (in_head) {
    const std::uint64_t k = s.chain.sample_index;
    alpha_m = alpha + p.head_noise_rad * standard_normal(s.chain.noise, k, kDrawModel);
    beta_m = beta + p.head_noise_rad * standard_normal(s.chain.noise, k, kDrawModel + 1);
  }

  // ---- modes (digest §3.3 item 6: search -> capture -> smooth transition to tracking)
  switch (s.mode) {
    case Mode::Search:
    case Mode::Hold:
      if (in_head) {
        s.mode = Mode::Capture;
        s.below_count = 0;
      } else if (s.mode == Mode::Hold && t_s - s.lost_at_s >= p.hold_s) {
        s.mode = Mode::Search;
        s.lane_change = false;
      }
      break;
    case Mode::Capture:
    case Mode::Track:
      if (!in_head) {
        s.mode = Mode::Hold;
        s.lost_at_s = t_s;
      }
      break;
  }
  if (s.mode == Mode::Capture || s.mode == Mode::Track) {
    // the coordinated servo: inner on alpha, outer on -beta / cos(inner)
    const double e_inner = alpha_m, e_outer = -beta_m / std::max(std::cos(i), 0.05);
    s.rate_inner_hz = clamp_rate(p.inner, p.loop_gain_1_s * e_inner / p.inner.step_rad);
    s.rate_outer_hz = clamp_rate(p.outer, p.loop_gain_1_s * e_outer / p.outer.step_rad);
    if (s.mode == Mode::Capture) {
      s.below_count = std::max(std::abs(alpha_m), std::abs(beta_m)) < p.track_threshold_rad ? s.below_count + 1 : 0;
      if (s.below_count >= p.track_samples) s.mode = Mode::Track;
    }
  } else if (s.mode == Mode::Hold) {
    s.rate_outer_hz = s.rate_inner_hz = 0.0;
    s.phase_outer = s.phase_inner = 0.0;
  } else if (lit && p.coarse_half_fov_rad > 0.0 && std::acos(std::clamp(s_G.z(), -1.0, 1.0)) <= p.coarse_half_fov_rad) {
    // the coarse channel's direction, its angles to coarse_lsb: a slew at up to f_max, landing on
    // the target's whole step (the rate diff / T on the last sample); the raster restarts after it
    double o_c = 0.0, i_c = 0.0;
    sun_coordinator_angles_for(s_G, o_c, i_c);
    o_c = quantize(o_c, p.coarse_lsb_rad);
    i_c = quantize(i_c, p.coarse_lsb_rad);
    const auto to = std::clamp<std::int64_t>(std::llround(o_c / p.outer.step_rad), min_steps(p.outer), max_steps(p.outer));
    const auto ti = std::clamp<std::int64_t>(std::llround(i_c / p.inner.step_rad), min_steps(p.inner), max_steps(p.inner));
    s.rate_outer_hz = clamp_rate(p.outer, static_cast<double>(to - s.steps_outer) / p.chain.period_s);
    s.rate_inner_hz = clamp_rate(p.inner, static_cast<double>(ti - s.steps_inner) / p.chain.period_s);
    s.phase_outer = s.phase_inner = 0.0;
    s.lane_change = false;
  } else {
    raster(p, s);
  }

  // ---- the output: the angles through the common chain (reductosyns, LSB 2'')
  std::uint32_t extra = 0;
  if (!lit) extra |= kFlagSunOcculted;
  if (!in_head) extra |= kFlagSunOutOfField;
  if (at_limit) extra |= kFlagGimbalLimit;
  if (s.mode != Mode::Track) extra |= kFlagNotTracking;
  SunCoordinatorOutput out;
  out.angles = sample(p.chain, s.chain, t_s, Vec3(o, i, 0.0), s.mode == Mode::Track && lit && !at_limit);
  out.angles.flags |= extra;
  if (out.angles.valid)
    out.sun_B = p.C_GB.transpose() * sun_coordinator_line_of_sight_G(out.angles.value[0], out.angles.value[1]);
  out.mode = s.mode;
  out.outer_rad = o;
  out.inner_rad = i;
  out.head_alpha_rad = alpha_m;
  out.head_beta_rad = beta_m;
  out.sun_in_head = in_head;
  out.at_limit = at_limit;
  out.lit = lit;
  return out;
}

SunCoordinatorParams sun_coordinator_preset(const std::string& name, const Mat3& C_GB, double period_s) {
  SunCoordinatorParams p;
  p.name = name;
  p.C_GB = C_GB;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  const double arcsec = math::kPi / 180.0 / 3600.0;
  p.chain.lsb = Vec3(2.0 * arcsec, 2.0 * arcsec, 0.0);  // book §1.6 L663: reductosyn LSB 2''
  // the inner axis kept off the line of sight's singularity at +-90 deg
  p.inner.min_rad = -60.0 * math::kPi / 180.0;
  p.inner.max_rad = 60.0 * math::kPi / 180.0;
  // K T <= 1: no overshoot; 5 1/s at 20 Hz
  p.loop_gain_1_s = std::min(5.0, 1.0 / period_s);
  return p;
}

}  // namespace kosmodyn::models::sensors
