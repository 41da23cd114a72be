#include "kosmodyn/models/sensors/horizon_scanners.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

constexpr double kDeg = math::kPi / 180.0;

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}

}  // namespace

void validate(const NimbusHorizonSensorParams& p) {
  const std::string who = "Nimbus horizon sensor '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (roll, pitch)");
  require(std::isfinite(p.scan_rate_rad_s) && p.scan_rate_rad_s > 0.0, who, "scan_rate", "finite and > 0 rad/s");
  require(std::isfinite(p.timing_noise_s) && p.timing_noise_s >= 0.0, who, "timing_noise", "finite and >= 0 s");
  require(std::isfinite(p.timing_lsb_s) && p.timing_lsb_s >= 0.0, who, "timing_lsb", "finite and >= 0 s");
  require(std::isfinite(p.horizon_radius_m) && p.horizon_radius_m > 0.0, who, "horizon_radius", "finite and > 0 m");
}

void validate(const ConicalHorizonSensorParams& p) {
  const std::string who = "conical horizon sensor '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (roll, pitch)");
  require(std::isfinite(p.cone_half_angle_rad) && p.cone_half_angle_rad > 0.0 && p.cone_half_angle_rad < 0.5 * math::kPi, who,
          "cone_half_angle", "in (0, 90) deg");
  require(std::isfinite(p.ifov_half_width_rad) && p.ifov_half_width_rad > 0.0 && p.ifov_half_width_rad < p.cone_half_angle_rad,
          who, "ifov_half_width", "in (0, cone_half_angle)");
  require(p.phases >= 8 && p.phases <= 1024, who, "phases", "8 to 1024");
  require(std::isfinite(p.signal_noise) && p.signal_noise >= 0.0, who, "signal_noise", "finite and >= 0");
  require(std::isfinite(p.horizon_radius_m) && p.horizon_radius_m > 0.0, who, "horizon_radius", "finite and > 0 m");
}

ScannerState make_scanner_state(const NoiseStream& noise) { return {make_chain_state(noise)}; }

NimbusChannel nimbus_channel(const Vec3& n, double beta, double v, bool pitch) {
  // d(chi) . n = A cos(chi - chi_n).
  // Pitch: d = (-sin chi, cos chi, 0); roll: d = (0, cos chi, sin chi). d . n = px cos chi + py sin chi.
  const double px = n.y(), py = pitch ? -n.x() : n.z();
  NimbusChannel c;
  const double A = std::hypot(px, py), cos_beta = std::cos(beta);
  if (A < cos_beta) return c;
  const double chi_n = math::wrap_two_pi(std::atan2(py, px)), delta = std::acos(std::min(1.0, cos_beta / A));
  const double chi_a = chi_n - delta, chi_b = chi_n + delta;
  if (!(chi_a > 0.0 && chi_b < math::kTwoPi)) return c;  // the scan starts on the Earth
  c.tau1_s = chi_a / v;
  c.tau2_s = (math::kTwoPi - chi_b) / v;
  c.ok = true;
  return c;
}

NimbusOutput sample_nimbus_horizon_sensor(const NimbusHorizonSensorParams& p, ScannerState& s, double t_s, const Vec3& earth_B) {
  NimbusOutput out;
  const double distance = earth_B.norm();
  const Vec3 n_S = p.chain.C_SB * (earth_B / distance);
  const double beta = std::asin(std::min(1.0, p.horizon_radius_m / distance));
  const std::uint64_t k = s.chain.sample_index;
  auto measure = [&](bool pitch, std::uint32_t slot) {
    NimbusChannel c = nimbus_channel(n_S, beta, p.scan_rate_rad_s, pitch);
    if (!c.ok) return c;
    double n1 = 0.0, n2 = 0.0;
    if (p.timing_noise_s > 0.0) standard_normal_pair(s.chain.noise, k, (kDrawModel + slot) / 2, n1, n2);
    c.tau1_s = quantize(c.tau1_s + p.timing_noise_s * n1, p.timing_lsb_s);
    c.tau2_s = quantize(c.tau2_s + p.timing_noise_s * n2, p.timing_lsb_s);
    return c;
  };
  out.pitch = measure(true, 0);
  out.roll = measure(false, 2);
  std::uint32_t flags = 0;
  if (!out.pitch.ok) flags |= kFlagPitchChannelLost;
  if (!out.roll.ok) flags |= kFlagRollChannelLost;
  const bool valid = out.pitch.ok && out.roll.ok;
  const Vec3 angles = valid ? Vec3(0.5 * p.scan_rate_rad_s * (out.roll.tau2_s - out.roll.tau1_s),
                                   0.5 * p.scan_rate_rad_s * (out.pitch.tau2_s - out.pitch.tau1_s), 0.0)
                            : Vec3::Zero();
  out.attitude = sample(p.chain, s.chain, t_s, angles, valid);
  out.attitude.flags |= flags;
  return out;
}

ConicalOutput sample_conical_horizon_sensor(const ConicalHorizonSensorParams& p, ScannerState& s, double t_s, const Vec3& earth_B) {
  ConicalOutput out;
  const double distance = earth_B.norm();
  const Vec3 n_S = p.chain.C_SB * (earth_B / distance);
  const double beta = std::asin(std::min(1.0, p.horizon_radius_m / distance));
  const double sb = std::sin(p.cone_half_angle_rad), cb = std::cos(p.cone_half_angle_rad), alpha = p.ifov_half_width_rad;
  const std::uint64_t k = s.chain.sample_index;
  double a = 0.0, b = 0.0, mean = 0.0;
  bool any_earth = false, any_space = false;
  for (int j = 0; j < p.phases; ++j) {
    const double chi = math::kTwoPi * j / p.phases;
    const Vec3 d(sb * std::cos(chi), sb * std::sin(chi), cb);
    const double gamma = angle_between(d, n_S);
    double sig = 0.5 + (beta - gamma) / (2.0 * alpha);
    if (sig >= 1.0 || sig <= 0.0) out.clipped = true;
    sig = std::clamp(sig, 0.0, 1.0);
    if (sig > 0.0) any_earth = true;
    if (sig < 1.0) any_space = true;
    if (p.signal_noise > 0.0) sig += p.signal_noise * standard_normal(s.chain.noise, k, kDrawModel + static_cast<std::uint32_t>(j));
    a += sig * std::cos(chi);
    b += sig * std::sin(chi);
    mean += sig;
  }
  a *= 2.0 / p.phases;
  b *= 2.0 / p.phases;
  mean /= p.phases;
  out.tilt_x_rad = 2.0 * alpha * a;
  out.tilt_y_rad = 2.0 * alpha * b;
  out.beta_offset_rad = 2.0 * alpha * (mean - 0.5);
  out.earth_present = any_earth;
  std::uint32_t flags = out.clipped ? kFlagSignalClipped : 0u;
  const bool valid = any_earth && any_space;
  Vec3 angles = Vec3::Zero();
  if (valid) {
    const RollPitch rp =
        roll_pitch_from_nadir_B(p.chain.C_SB.transpose() * direction_from_boresight_offset(out.tilt_x_rad, out.tilt_y_rad));
    angles = Vec3(rp.roll_rad, rp.pitch_rad, 0.0);
  }
  out.attitude = sample(p.chain, s.chain, t_s, angles, valid);
  out.attitude.flags |= flags;
  return out;
}

ConicalHorizonSensorParams conical_horizon_sensor_preset(const std::string& name, double H, double period_s, double R) {
  ConicalHorizonSensorParams p;
  p.name = name;
  p.horizon_radius_m = R;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  p.chain.C_SB = nadir_pointing_mounting();
  p.cone_half_angle_rad = earth_angular_radius(R, H);  // book L452: the mirror at pi/2 - beta/2
  p.ifov_half_width_rad = 1.5 * kDeg;                   // book L593 (four-chord unit's 3 x 3 deg)
  p.chain.white_sigma = Vec3(15.0 * kDeg / 60.0, 15.0 * kDeg / 60.0, 0.0);  // book L463: 15'
  return p;
}

}  // namespace kosmodyn::models::sensors
