#include "kosmodyn/models/sensors/rate_gyro.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

constexpr double kDeg = math::kPi / 180.0;

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}
bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

/// Sliding acceleration with the friction's direction fixed to `direction` (+1, -1) over a step.
double sliding_acceleration(const GyroFrameParams& f, double beta, double beta_dot, double rate, double direction) {
  return (frame_drive_torque(f, beta, rate) - f.damping_Nms_rad * beta_dot - f.dry_friction_Nm * direction) /
         f.inertia_kgm2;
}

/// One RK4 step of the sliding frame, friction direction frozen.
void rk4_sliding(const GyroFrameParams& f, double& beta, double& beta_dot, double r0, double r1, double h,
                 double direction) {
  const double rm = 0.5 * (r0 + r1);
  const double k1b = beta_dot, k1v = sliding_acceleration(f, beta, beta_dot, r0, direction);
  const double k2b = beta_dot + 0.5 * h * k1v, k2v = sliding_acceleration(f, beta + 0.5 * h * k1b, k2b, rm, direction);
  const double k3b = beta_dot + 0.5 * h * k2v, k3v = sliding_acceleration(f, beta + 0.5 * h * k2b, k3b, rm, direction);
  const double k4b = beta_dot + h * k3v, k4v = sliding_acceleration(f, beta + h * k3b, k4b, r1, direction);
  beta += h / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
  beta_dot += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

/// The frictionless equilibrium c beta = G psi' cos(beta) (Newton from the linear (1.5)).
double equilibrium_beta(const GyroFrameParams& f, double rate) {
  double beta = f.momentum_Nms * rate / f.stiffness_Nm_rad;
  if (!f.cos_beta) return beta;
  for (int i = 0; i < 30; ++i) {
    const double g = f.stiffness_Nm_rad * beta - f.momentum_Nms * rate * std::cos(beta);
    const double dg = f.stiffness_Nm_rad + f.momentum_Nms * rate * std::sin(beta);
    const double step = g / dg;
    beta -= step;
    if (std::abs(step) < 1e-15 * (1.0 + std::abs(beta))) break;
  }
  return beta;
}

}  // namespace

double frame_natural_frequency(const GyroFrameParams& f) { return std::sqrt(f.stiffness_Nm_rad / f.inertia_kgm2); }
double frame_damping_ratio(const GyroFrameParams& f) {
  return f.damping_Nms_rad / (2.0 * std::sqrt(f.inertia_kgm2 * f.stiffness_Nm_rad));
}
double frame_gain_s(const GyroFrameParams& f) { return f.momentum_Nms / f.stiffness_Nm_rad; }
double frame_threshold_rate(const GyroFrameParams& f) { return f.dry_friction_Nm / f.momentum_Nms; }

GyroFrameParams frame_for_bandwidth(double nu, double xi, double J, double G) {
  GyroFrameParams f;
  f.inertia_kgm2 = J;
  f.momentum_Nms = G;
  f.stiffness_Nm_rad = J * nu * nu;
  f.damping_Nms_rad = 2.0 * xi * std::sqrt(J * f.stiffness_Nm_rad);
  return f;
}

std::complex<double> frame_frequency_response(const GyroFrameParams& f, double w) {
  // W(s) = k1 / (T^2 s^2 + 2 T xi s + 1) at s = j w (book [E8.7] with "+ 1", digest §5 item 1).
  const double T = 1.0 / frame_natural_frequency(f), xi = frame_damping_ratio(f);
  return f.output_gain / std::complex<double>(1.0 - T * T * w * w, 2.0 * T * xi * w);
}
double frame_magnitude(const GyroFrameParams& f, double w) { return std::abs(frame_frequency_response(f, w)); }
double frame_phase_rad(const GyroFrameParams& f, double w) {
  const double T = 1.0 / frame_natural_frequency(f), xi = frame_damping_ratio(f);
  return -std::atan2(2.0 * T * xi * w, 1.0 - T * T * w * w);  // book [E8.9] by atan2: 0 .. -pi
}

double frame_drive_torque(const GyroFrameParams& f, double beta, double rate) {
  const double gyroscopic = f.momentum_Nms * rate * (f.cos_beta ? std::cos(beta) : 1.0);
  return gyroscopic - f.stiffness_Nm_rad * beta;
}

FrameDerivative frame_derivative(const GyroFrameParams& f, const GyroFrameState& x, double rate) {
  if (x.stuck) return {};
  const double drive = frame_drive_torque(f, x.beta_rad, rate);
  const double direction = x.beta_dot_rad_s != 0.0 ? (x.beta_dot_rad_s > 0 ? 1.0 : -1.0) : (drive > 0 ? 1.0 : (drive < 0 ? -1.0 : 0.0));
  return {x.beta_dot_rad_s, sliding_acceleration(f, x.beta_rad, x.beta_dot_rad_s, rate, direction)};
}

void propagate_frame(const GyroFrameParams& f, GyroFrameState& x, double rate0, double rate1, double dt) {
  if (!(dt > 0.0)) return;
  const double nu = frame_natural_frequency(f);
  const int n = std::max(4, static_cast<int>(std::ceil(dt * nu / 0.05)));
  const double h = dt / n;
  const bool dry = f.dry_friction_Nm > 0.0;
  for (int i = 0; i < n; ++i) {
    const double ra = rate0 + (rate1 - rate0) * (static_cast<double>(i) / n);
    const double rb = rate0 + (rate1 - rate0) * (static_cast<double>(i + 1) / n);
    if (x.stuck) {
      if (frame_sticks(f, x.beta_rad, ra)) continue;  // held by friction over this substep
      x.stuck = false;
      x.beta_dot_rad_s = 0.0;
    }
    double direction = 0.0;
    if (x.beta_dot_rad_s != 0.0) {
      direction = x.beta_dot_rad_s > 0 ? 1.0 : -1.0;
    } else {
      const double d = frame_drive_torque(f, x.beta_rad, ra);
      direction = d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
    }
    rk4_sliding(f, x.beta_rad, x.beta_dot_rad_s, ra, rb, h, dry ? direction : 0.0);
    // The frame came to rest within the substep: it sticks if the friction can hold it there.
    if (dry && x.beta_dot_rad_s * direction <= 0.0 && frame_sticks(f, x.beta_rad, rb)) {
      x.beta_dot_rad_s = 0.0;
      x.stuck = true;
    }
  }
}

void validate(const GyroFrameParams& f, const std::string& who) {
  require(positive_finite(f.inertia_kgm2), who, "frame.inertia", "finite and > 0 kg m^2");
  require(std::isfinite(f.damping_Nms_rad) && f.damping_Nms_rad >= 0.0, who, "frame.damping", "finite and >= 0 N m s/rad");
  require(positive_finite(f.stiffness_Nm_rad), who, "frame.stiffness", "finite and > 0 N m/rad");
  require(positive_finite(f.momentum_Nms), who, "frame.momentum", "finite and > 0 N m s (G = J_p Omega)");
  require(std::isfinite(f.dry_friction_Nm) && f.dry_friction_Nm >= 0.0, who, "frame.dry_friction", "finite and >= 0 N m");
  require(positive_finite(f.output_gain), who, "frame.output_gain", "finite and > 0");
}

void validate(const RateGyroParams& p) {
  const std::string who = "rate gyro '" + p.name + "'";
  validate(p.chain, who);
  if (p.frame_dynamics) validate(p.frame, who);
}

RateGyroState make_rate_gyro_state(const RateGyroParams&, const NoiseStream& noise) {
  RateGyroState s;
  s.chain = make_chain_state(noise);
  return s;
}

ChainOutput sample_rate_gyro(const RateGyroParams& p, RateGyroState& s, double t_s, const Vec3& w_B) {
  const Vec3 u = sensor_from_body(p.chain, w_B);
  Vec3 m = u;
  if (p.frame_dynamics) {
    for (int i = 0; i < p.chain.axes; ++i) {
      GyroFrameState& x = s.frames[static_cast<std::size_t>(i)];
      if (!s.started) {
        // Switched on in flight: the frame starts at its frictionless equilibrium, at rest.
        x.beta_rad = equilibrium_beta(p.frame, u[i]);
        x.beta_dot_rad_s = 0.0;
        x.stuck = p.frame.dry_friction_Nm > 0.0 && frame_sticks(p.frame, x.beta_rad, u[i]);
      } else {
        propagate_frame(p.frame, x, s.last_rate_S[i], u[i], t_s - s.last_t_s);
      }
      m[i] = frame_readout(p.frame, x);
    }
  }
  s.last_rate_S = u;
  s.last_t_s = t_s;
  s.started = true;
  return sample(p.chain, s.chain, t_s, m, true);
}

RateGyroParams digital_rate_sensor_preset(const std::string& name, const Mat3& C_SB, double period_s, bool extended_range) {
  RateGyroParams p;
  p.name = name;
  OutputChainParams& c = p.chain;
  c.axes = 2;
  c.period_s = period_s;
  c.C_SB = C_SB;
  c.bias = Vec3::Constant(0.3 * kDegPerHour);          // book §1.8 L935: bias <= 0.3 deg/h
  c.white_sigma = Vec3::Constant(0.1 * kDegPerHour);   // book §1.8 L935: noise <= 0.1 deg/h
  c.lsb = Vec3::Constant(2e-3 * kDegPerHour);          // book §1.8 L935: LSB 2e-3 deg/h
  c.range = Vec3::Constant((extended_range ? 2.0 : 0.5) * kDeg);  // book §1.8 L935: 0.5 / 2 deg/s
  // Bandwidth 5 Hz (book L911) with xi = 0.707 (book L903). J and G are placeholders, the book
  // gives none: with k1 = 1 the calibrated linear readout depends on nu and xi only.
  p.frame = frame_for_bandwidth(2.0 * math::kPi * 5.0, 0.707, 1e-5, 1e-3);
  return p;
}

std::array<RateGyroParams, 3> digital_rate_sensor_redundant_set(double period_s, bool extended_range) {
  // Rows = the input axes: unit 1 measures (x, y), unit 2 (y, z), unit 3 (z, x): cyclic
  // permutations, proper rotations.
  Mat3 a = Mat3::Identity(), b, c;
  b << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  c << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return {digital_rate_sensor_preset("dus1", a, period_s, extended_range),
          digital_rate_sensor_preset("dus2", b, period_s, extended_range),
          digital_rate_sensor_preset("dus3", c, period_s, extended_range)};
}

}  // namespace kosmodyn::models::sensors
