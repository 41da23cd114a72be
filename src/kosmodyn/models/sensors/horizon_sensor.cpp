#include "kosmodyn/models/sensors/horizon_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}

}  // namespace

void validate(const ChordHorizonSensorParams& p) {
  const std::string who = "horizon sensor '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (roll, pitch)");
  require(p.chords >= 3 && p.chords <= kMaxChords, who, "chords", "3 to " + std::to_string(kMaxChords));
  require(std::isfinite(p.first_azimuth_rad), who, "first_azimuth", "finite");
  require(std::isfinite(p.scan_radius_rad) && p.scan_radius_rad > 0.0 && p.scan_radius_rad < 0.5 * math::kPi, who,
          "scan_radius", "in (0, 90) deg");
  require(std::isfinite(p.window_rad) && p.window_rad > 0.0 && p.window_rad <= p.scan_radius_rad, who, "window",
          "in (0, scan_radius] (the chord cannot pass the boresight)");
  require(std::isfinite(p.chord_noise_rad) && p.chord_noise_rad >= 0.0, who, "chord_noise", "finite and >= 0 rad");
  require(std::isfinite(p.chord_lsb_rad) && p.chord_lsb_rad >= 0.0, who, "chord_lsb", "finite and >= 0 rad");
  require(std::isfinite(p.horizon_radius_m) && p.horizon_radius_m > 0.0, who, "horizon_radius", "finite and > 0 m");
  require(std::isfinite(p.glint_margin_rad) && p.glint_margin_rad >= 0.0, who, "glint_margin", "finite and >= 0 rad");
  require(std::isfinite(p.glint_half_width_rad) && p.glint_half_width_rad >= 0.0 && p.glint_half_width_rad <= math::kPi, who,
          "glint_half_width", "in [0, 180] deg");
  require(p.min_chords >= 3 && p.min_chords <= p.chords, who, "min_chords", "in [3, chords] (three unknowns r, x, y)");
}

HorizonSensorState make_horizon_sensor_state(const NoiseStream& noise) { return {make_chain_state(noise)}; }

Chords chord_geometry(const ChordHorizonSensorParams& p, const Vec3& n, double beta) {
  Chords c;
  const double cos_beta = std::cos(beta), R = p.scan_radius_rad, inner = R - p.window_rad;
  for (int i = 0; i < p.chords; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double psi = p.first_azimuth_rad + math::kTwoPi * i / p.chords;
    c.azimuth_rad[ui] = psi;
    const double a = n.x() * std::cos(psi) + n.y() * std::sin(psi), b = n.z();
    const double A = std::hypot(a, b);
    c.reading[ui] = ChordReading::NoEarth;
    c.length_rad[ui] = p.window_rad;
    if (A < cos_beta) continue;  // this chord's great circle misses the Earth
    const double phi = std::atan2(a, b), delta = std::acos(std::min(1.0, cos_beta / A));
    const double lo = phi - delta, hi = phi + delta;  // the Earth on this great circle (rho <= 90 deg)
    if (R >= lo && R <= hi) {
      c.reading[ui] = ChordReading::StartsOnEarth;
      c.length_rad[ui] = 0.0;
    } else if (hi < R && hi >= inner) {
      c.reading[ui] = ChordReading::Crossing;
      c.length_rad[ui] = R - hi;
    }
  }
  return c;
}

bool symmetric_pattern(const std::array<double, kMaxChords>& psi, int n) {
  double sc = 0.0, ss = 0.0, scs = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = psi[static_cast<std::size_t>(i)];
    sc += std::cos(a);
    ss += std::sin(a);
    scs += std::sin(a) * std::cos(a);
  }
  return std::abs(sc) < 1e-12 && std::abs(ss) < 1e-12 && std::abs(scs) < 1e-12;
}

HorizonEstimate estimate_least_squares(const std::array<double, kMaxChords>& psi, const std::array<double, kMaxChords>& c,
                                       const std::array<bool, kMaxChords>& use, int n, double R) {
  // The normal equations of F = sum (c_i - f_i)^2, f_i = R - (r + x cos psi_i + y sin psi_i)
  // (book [E5.3]), unknowns (r, x, y).
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  HorizonEstimate e;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (!use[ui]) continue;
    const Vec3 g(1.0, std::cos(psi[ui]), std::sin(psi[ui]));
    A += g * g.transpose();
    b += (R - c[ui]) * g;
    ++e.chords_used;
  }
  if (e.chords_used < 3) return e;
  const double det = A.determinant();
  if (!(std::abs(det) > 1e-10 * std::pow(static_cast<double>(e.chords_used), 3))) return e;
  const Vec3 sol = A.inverse() * b;
  e.r_rad = sol[0];
  e.x_rad = sol[1];
  e.y_rad = sol[2];
  e.ok = sol.allFinite();
  return e;
}

HorizonEstimate estimate_symmetric(const std::array<double, kMaxChords>& psi, const std::array<double, kMaxChords>& c, int n,
                                   double R) {
  // Book [E5.4].
  double sum = 0.0, sc = 0.0, ss = 0.0, cc2 = 0.0, ss2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double co = std::cos(psi[ui]), si = std::sin(psi[ui]);
    sum += c[ui];
    sc += c[ui] * co;
    ss += c[ui] * si;
    cc2 += co * co;
    ss2 += si * si;
  }
  HorizonEstimate e;
  e.r_rad = R - sum / n;
  e.x_rad = -sc / cc2;
  e.y_rad = -ss / ss2;
  e.chords_used = n;
  e.closed_form = true;
  e.ok = n >= 3;
  return e;
}

HorizonSensorOutput sample_chord_horizon_sensor(const ChordHorizonSensorParams& p, HorizonSensorState& s, double t_s,
                                                const Vec3& earth_B, const Vec3& sun_B) {
  HorizonSensorOutput out;
  const double distance = earth_B.norm();
  const Vec3 n_S = p.chain.C_SB * (earth_B / distance);
  const double beta = std::asin(std::min(1.0, p.horizon_radius_m / distance));
  const Chords truth = chord_geometry(p, n_S, beta);
  // Sun glint: the sector of each chord's slit photodiode.
  const bool sun_visible = !sun_occulted_by_earth(sun_B, earth_B, p.horizon_radius_m);
  const Vec3 s_S = p.chain.C_SB * sun_B;
  const double sun_rho = angle_between(Vec3::UnitZ(), s_S), sun_psi = std::atan2(s_S.y(), s_S.x());
  Chords& m = out.chords;
  m = truth;
  std::array<bool, kMaxChords> use{};
  const std::uint64_t k = s.chain.sample_index;
  for (int i = 0; i < p.chords; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (truth.reading[ui] != ChordReading::NoEarth) out.earth_present = true;
    m.glint[ui] = sun_visible && sun_rho <= p.scan_radius_rad + p.glint_margin_rad &&
                  std::abs(math::wrap_pi(sun_psi - truth.azimuth_rad[ui])) <= p.glint_half_width_rad;
    if (m.glint[ui]) out.sun_present = true;
    double c = truth.length_rad[ui];
    if (p.chord_noise_rad > 0.0) c += p.chord_noise_rad * standard_normal(s.chain.noise, k, kDrawModel + static_cast<std::uint32_t>(i));
    m.length_rad[ui] = std::clamp(quantize(c, p.chord_lsb_rad), 0.0, p.window_rad);
    use[ui] = !m.glint[ui] && (!p.exclude_saturated || truth.reading[ui] == ChordReading::Crossing);
  }
  int kept = 0;
  for (int i = 0; i < p.chords; ++i) kept += use[static_cast<std::size_t>(i)] ? 1 : 0;
  HorizonEstimate est;
  if (kept >= p.min_chords) {
    est = (p.estimator == HorizonEstimator::Auto && kept == p.chords && symmetric_pattern(m.azimuth_rad, p.chords))
              ? estimate_symmetric(m.azimuth_rad, m.length_rad, p.chords, p.scan_radius_rad)
              : estimate_least_squares(m.azimuth_rad, m.length_rad, use, p.chords, p.scan_radius_rad);
  }
  out.chords_used = est.chords_used;
  out.closed_form = est.closed_form;
  out.r_estimate_rad = est.r_rad;
  std::uint32_t flags = 0;
  if (!out.earth_present) flags |= kFlagEarthAbsent;
  if (kept < p.min_chords) flags |= kFlagTooFewChords;
  if (out.sun_present) flags |= kFlagSunInField;
  const bool valid = out.earth_present && est.ok;
  Vec3 angles = Vec3::Zero();
  if (valid) {
    const RollPitch rp = roll_pitch_from_nadir_B(p.chain.C_SB.transpose() * direction_from_boresight_offset(est.x_rad, est.y_rad));
    angles = Vec3(rp.roll_rad, rp.pitch_rad, 0.0);
  }
  out.attitude = sample(p.chain, s.chain, t_s, angles, valid);
  out.attitude.flags |= flags;
  return out;
}

ChordHorizonSensorParams chord_horizon_sensor_preset(const std::string& name, int chords, double H_min, double H_max,
                                                     double margin, double accuracy, double period_s, double horizon_radius_m) {
  ChordHorizonSensorParams p;
  p.name = name;
  p.chords = chords;
  p.horizon_radius_m = horizon_radius_m;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  p.chain.C_SB = nadir_pointing_mounting();
  p.scan_radius_rad = earth_angular_radius(horizon_radius_m, H_min) + margin;
  p.window_rad = p.scan_radius_rad - earth_angular_radius(horizon_radius_m, H_max) + margin;
  p.chord_noise_rad = accuracy * std::sqrt(0.5 * chords);
  p.glint_margin_rad = 5.0 * math::kPi / 180.0;
  p.glint_half_width_rad = math::kPi / chords;
  return p;
}

}  // namespace kosmodyn::models::sensors
