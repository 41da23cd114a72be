#pragma once
// The common output chain of every sensor (book §1.5 Fig. 1.23, §1.6, §1.8; digest book_ch1 §6 S1;
// issue 13 "A common output chain"). Plain parameters, a plain fixed-size State, pure functions:
// nothing here allocates, and a sensor's State is all it remembers between samples.
//
// One sample k at time t (the sensor's tick; sample period T = period_s), per axis i of the
// sensor frame S, in this order:
//
//   u      = C_SB x_B                     mounting (book §1.7 L737, G5)    [the vector sensors]
//   loss:    |u_i| > loss_limit_i  ->  signal lost, the sample is invalid (book Fig. 1.23: "the
//            signal disappears" beyond the sensor's reach); so is a sample the model's geometry
//            marks unavailable (out of the field of view, eclipse, occultation ...)
//   y      = (I + diag(s) + N) u          scale-factor errors s, misalignment N (zero diagonal)
//   y_i    = clamp(y_i, +-linear_limit_i) the static characteristic: a linear zone, then
//                                          saturation (book Fig. 1.23, §1.5 L576)
//   y     += b + g_k + w_k + n_k + faults bias b, Gauss-Markov g, random walk w, white noise n,
//                                          drifting-bias and spike faults
//   y_i    = LSB_i round(y_i / LSB_i)     quantisation (book §1.6 L663, §1.8 L935), mid-tread,
//                                          half away from zero
//   y_i    = clamp(y_i, +-range_i)        the output word's range (book §1.8 L935)
//   stuck / off faults, then the output delay of d whole sample periods (a ring of d + 1
//   samples): the output at sample k is the measurement of sample k - d.
//
// The error processes (exact discrete forms for the sample period T):
//   white    n_k = sigma_n e_k                                          (e_k ~ N(0, 1), iid)
//   Gauss-Markov (first order, stationary std sigma_g, correlation time tau):
//            g_0 = sigma_g e,  g_k = phi g_(k-1) + sigma_g sqrt(1 - phi^2) e_k,  phi = exp(-T/tau)
//            so E[g_k g_(k+m)] = sigma_g^2 phi^m at every k (stationary from the first sample);
//            tau = +inf gives a constant bias drawn once per run (turn-on bias).
//   random walk (density K, unit/sqrt(s)):  w_0 = 0,  w_k = w_(k-1) + K sqrt(T) e_k,
//            so Var(w_k) = K^2 k T.
// For a rate gyro: angle random walk N [rad/sqrt(s)] gives white_sigma = N / sqrt(T) for a rate
// averaged over T, and rate random walk K [rad/s/sqrt(s)] is rw_density (white_sigma_from_arw()).
//
// Faults (issue 13: "on any sensor, at times in the scenario"): each covers the samples whose time
// t is in [start, start + duration); duration 0 means the first sample at or after start only.
//   Stuck       the output repeats the measurement of the first sample in the window (value and
//               validity), the insidious failure: it still says valid
//   Off         invalid, value 0
//   Spike       + value_i on axis i (before quantisation and range: a glitch of the electronics)
//   BiasDrift   + value_i (t - start) on axis i (value in unit/s)
// Faults act where the measurement is made, so the output delay delays them too.
//
// Randomness: noise_stream.hpp. Each error term has fixed draw slots (kDraw*), so switching one
// term off or changing its size leaves the realisations of the others unchanged.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/sensors/noise_stream.hpp"

namespace kosmodyn::models::sensors {

using math::Mat3;
using math::Vec3;
using Vec4 = Eigen::Vector4d;

inline constexpr int kMaxAxes = 3;            ///< error channels of one chain
inline constexpr int kMaxDelaySamples = 16;   ///< longest output delay, in sample periods
inline constexpr int kMaxFaults = 4;          ///< faults per sensor
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Draw slots of the chain's terms (axis i adds i). Sensor models draw from kDrawModel on.
inline constexpr std::uint32_t kDrawWhite = 0;
inline constexpr std::uint32_t kDrawGaussMarkov = 4;
inline constexpr std::uint32_t kDrawRandomWalk = 8;
inline constexpr std::uint32_t kDrawModel = 16;

/// Why an output is what it is (bits of ChainOutput::flags). Models add their own from kFlagModel.
enum ChainFlag : std::uint32_t {
  kFlagUnavailable = 1u << 0,  ///< the model's geometry says no (field of view, eclipse, ...)
  kFlagLost = 1u << 1,         ///< |input| beyond loss_limit: no signal
  kFlagSaturated = 1u << 2,    ///< an axis in the saturation zone of the static characteristic
  kFlagRangeClipped = 1u << 3, ///< an axis clipped to the output range
  kFlagOff = 1u << 4,          ///< an Off fault
  kFlagStuck = 1u << 5,        ///< a Stuck fault holds the output
  kFlagSpike = 1u << 6,        ///< a Spike fault acts
  kFlagBiasDrift = 1u << 7,    ///< a BiasDrift fault acts
  kFlagNoSampleYet = 1u << 8,  ///< the output delay has not been filled yet
  kFlagModel = 1u << 12,       ///< first bit free for a sensor model's own reasons
};

enum class FaultKind : std::uint8_t { Stuck, Off, Spike, BiasDrift };

struct FaultParams {
  FaultKind kind = FaultKind::Off;
  double start_s = 0.0;
  double duration_s = kInf;  ///< 0: the single first sample at or after start
  Vec3 value = Vec3::Zero(); ///< Spike: added value [unit]; BiasDrift: drift rate [unit/s]
};

struct OutputChainParams {
  int axes = 3;                 ///< error channels used, 1..3 (the others stay 0)
  double period_s = 0.1;        ///< sample period T [s]
  int delay_samples = 0;        ///< output delay d, whole sample periods, 0..kMaxDelaySamples
  Mat3 C_SB = Mat3::Identity(); ///< mounting: body to sensor axes (vector sensors)
  Vec3 scale_factor = Vec3::Zero();    ///< relative scale-factor error per axis [-]
  Mat3 misalignment = Mat3::Zero();    ///< off-diagonal small-angle cross-coupling [-], zero diagonal
  Vec3 loss_limit = Vec3::Constant(kInf);    ///< |true input| beyond this: no signal [unit]
  Vec3 linear_limit = Vec3::Constant(kInf);  ///< end of the linear zone, saturation level [unit]
  Vec3 bias = Vec3::Zero();             ///< constant bias [unit]
  Vec3 white_sigma = Vec3::Zero();      ///< white noise, std per sample [unit]
  Vec3 gm_sigma = Vec3::Zero();         ///< Gauss-Markov bias, stationary std [unit]
  Vec3 gm_tau_s = Vec3::Constant(kInf); ///< Gauss-Markov correlation time [s] (inf: constant)
  Vec3 rw_density = Vec3::Zero();       ///< random-walk bias density K [unit/sqrt(s)]
  Vec3 lsb = Vec3::Zero();              ///< quantisation step (0: none) [unit]
  Vec3 range = Vec3::Constant(kInf);    ///< output range, clipped to +-range [unit]
  int fault_count = 0;
  std::array<FaultParams, kMaxFaults> faults{};
};

/// Everything a chain remembers between samples: fixed size, plain data.
struct OutputChainState {
  NoiseStream noise;
  std::uint64_t sample_index = 0;  ///< samples taken so far (the next sample is this one)
  Vec3 gm_bias = Vec3::Zero();     ///< g_(k-1)
  Vec3 rw_bias = Vec3::Zero();     ///< w_(k-1)
  std::array<bool, kMaxFaults> fault_seen{};  ///< the fault's first sample has been taken
  std::array<Vec4, kMaxFaults> stuck_value{};
  std::array<bool, kMaxFaults> stuck_valid{};
  std::array<std::uint32_t, kMaxFaults> stuck_flags{};
  std::array<Vec4, kMaxDelaySamples + 1> ring_value{};
  std::array<double, kMaxDelaySamples + 1> ring_time_s{};
  std::array<bool, kMaxDelaySamples + 1> ring_valid{};
  std::array<std::uint32_t, kMaxDelaySamples + 1> ring_flags{};
};

/// One output of the chain. Vector sensors use value[0..2]; the star tracker a quaternion.
struct ChainOutput {
  Vec4 value = Vec4::Zero();
  bool valid = false;
  std::uint32_t flags = 0;
  double measured_at_s = 0.0;  ///< time of the measurement this output carries (t - d T)
};

/// Throws std::invalid_argument naming `who` and the field ("gyro 'g1': white_sigma[2] must be
/// finite and >= 0").
void validate(const OutputChainParams& p, const std::string& who);

/// The State at the start of a run, with the sensor's stream.
OutputChainState make_chain_state(const NoiseStream& noise);

/// The whole chain for a vector quantity already in sensor axes (u = C_SB x_B, sensor_from_body()).
/// `available`: the model's own validity (geometry). Advances the State by one sample.
ChainOutput sample(const OutputChainParams& p, OutputChainState& s, double t_s, const Vec3& u_S, bool available);

/// Mounting: body to sensor axes.
inline Vec3 sensor_from_body(const OutputChainParams& p, const Vec3& x_B) { return p.C_SB * x_B; }

// ---- the chain in two halves, for a sensor whose output is not a vector (star tracker) --------

/// First half: advances the bias processes to the current sample and returns the additive error
/// b + g_k + w_k + n_k + drifting-bias and spike faults, per axis; ORs the fault flags into
/// `flags`. Does not advance the sample index (finish() does): call once per sample, then finish().
Vec3 sample_errors(const OutputChainParams& p, OutputChainState& s, double t_s, std::uint32_t& flags);

/// Second half: the Stuck and Off faults and the output delay; advances the sample index.
ChainOutput finish(const OutputChainParams& p, OutputChainState& s, double t_s, const Vec4& value, bool valid,
                   std::uint32_t flags);

/// Quantisation to a step (0: none): lsb round(x / lsb), half away from zero.
inline double quantize(double x, double lsb) { return lsb > 0.0 ? lsb * std::round(x / lsb) : x; }

/// White-noise std per sample of a rate averaged over T for angle random walk N [rad/sqrt(s)]:
/// sigma = N / sqrt(T). (The Allan deviation of such a rate is N / sqrt(tau).)
inline double white_sigma_from_arw(double arw_rad_sqrt_s, double period_s) { return arw_rad_sqrt_s / std::sqrt(period_s); }

/// Unit conversions of the usual gyro data-sheet figures.
inline constexpr double kDegPerHour = math::kPi / 180.0 / 3600.0;  ///< 1 deg/h in rad/s
inline double arw_from_deg_per_sqrt_hour(double v) { return v * math::kPi / 180.0 / 60.0; }  ///< deg/sqrt(h) -> rad/sqrt(s)
inline double rrw_from_deg_per_hour_sqrt_hour(double v) { return v * kDegPerHour / 60.0; }  ///< deg/h/sqrt(h) -> rad/s/sqrt(s)

}  // namespace kosmodyn::models::sensors
