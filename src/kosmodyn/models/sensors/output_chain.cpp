#include "kosmodyn/models/sensors/output_chain.hpp"

#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}
std::string at(const char* field, int i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

/// Does fault f cover the sample at time t? Marks its first sample as seen.
bool fault_active(const FaultParams& f, bool& seen, double t, bool& first) {
  first = false;
  if (t < f.start_s) return false;
  if (f.duration_s == 0.0) {
    if (seen) return false;
    seen = first = true;
    return true;
  }
  if (t >= f.start_s + f.duration_s) return false;
  first = !seen;
  seen = true;
  return true;
}

const char* kind_name(FaultKind k) {
  switch (k) {
    case FaultKind::Stuck: return "stuck";
    case FaultKind::Off: return "off";
    case FaultKind::Spike: return "spike";
    case FaultKind::BiasDrift: return "bias_drift";
  }
  return "?";
}

}  // namespace

void validate(const OutputChainParams& p, const std::string& who) {
  require(p.axes >= 1 && p.axes <= kMaxAxes, who, "axes", "1, 2 or 3");
  require(std::isfinite(p.period_s) && p.period_s > 0.0, who, "period", "finite and > 0 s");
  require(p.delay_samples >= 0 && p.delay_samples <= kMaxDelaySamples, who, "delay",
          "0 to " + std::to_string(kMaxDelaySamples) + " sample periods");
  require(p.C_SB.allFinite() && (p.C_SB.transpose() * p.C_SB - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
              p.C_SB.determinant() > 0.0,
          who, "mounting (C_SB)", "a rotation matrix (orthonormal to 1e-9, determinant +1)");
  require(p.misalignment.allFinite(), who, "misalignment", "finite");
  for (int i = 0; i < 3; ++i) require(p.misalignment(i, i) == 0.0, who, "misalignment", "zero on its diagonal (the scale-factor errors are scale_factor)");
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(p.scale_factor[i]) && p.scale_factor[i] > -1.0, who, at("scale_factor", i), "finite and > -1");
    require(p.loss_limit[i] > 0.0 && !std::isnan(p.loss_limit[i]), who, at("loss_limit", i), "> 0 (inf: never lost)");
    require(p.linear_limit[i] > 0.0 && !std::isnan(p.linear_limit[i]), who, at("linear_limit", i), "> 0 (inf: no saturation)");
    require(std::isfinite(p.bias[i]), who, at("bias", i), "finite");
    require(std::isfinite(p.white_sigma[i]) && p.white_sigma[i] >= 0.0, who, at("white_sigma", i), "finite and >= 0");
    require(std::isfinite(p.gm_sigma[i]) && p.gm_sigma[i] >= 0.0, who, at("gm_sigma", i), "finite and >= 0");
    require(p.gm_tau_s[i] > 0.0 && !std::isnan(p.gm_tau_s[i]), who, at("gm_tau", i), "> 0 s (inf: a constant bias drawn once)");
    require(std::isfinite(p.rw_density[i]) && p.rw_density[i] >= 0.0, who, at("rw_density", i), "finite and >= 0");
    require(std::isfinite(p.lsb[i]) && p.lsb[i] >= 0.0, who, at("lsb", i), "finite and >= 0 (0: no quantisation)");
    require(p.range[i] > 0.0 && !std::isnan(p.range[i]), who, at("range", i), "> 0 (inf: no range limit)");
  }
  require(p.fault_count >= 0 && p.fault_count <= kMaxFaults, who, "faults", "at most " + std::to_string(kMaxFaults));
  for (int j = 0; j < p.fault_count; ++j) {
    const FaultParams& f = p.faults[static_cast<std::size_t>(j)];
    const std::string name = "faults[" + std::to_string(j) + "] (" + kind_name(f.kind) + ")";
    require(std::isfinite(f.start_s), who, name + ".start", "finite");
    require(f.duration_s >= 0.0 && !std::isnan(f.duration_s), who, name + ".duration", ">= 0 s (0: one sample, inf: for ever)");
    require(f.value.allFinite(), who, name + ".value", "finite");
  }
}

OutputChainState make_chain_state(const NoiseStream& noise) {
  OutputChainState s;
  s.noise = noise;
  s.stuck_value.fill(Vec4::Zero());  // Eigen leaves its members uninitialised
  s.ring_value.fill(Vec4::Zero());
  return s;
}

Vec3 sample_errors(const OutputChainParams& p, OutputChainState& s, double t_s, std::uint32_t& flags) {
  const std::uint64_t k = s.sample_index;
  Vec3 e = Vec3::Zero();
  for (int i = 0; i < p.axes; ++i) {
    const auto ui = static_cast<std::uint32_t>(i);
    double g = 0.0, w = 0.0, n = 0.0;
    if (p.gm_sigma[i] > 0.0) {
      const double draw = standard_normal(s.noise, k, kDrawGaussMarkov + ui);
      if (k == 0) {
        g = p.gm_sigma[i] * draw;  // stationary from the first sample
      } else {
        const double phi = std::exp(-p.period_s / p.gm_tau_s[i]);
        g = phi * s.gm_bias[i] + p.gm_sigma[i] * std::sqrt(1.0 - phi * phi) * draw;
      }
    }
    if (p.rw_density[i] > 0.0 && k > 0)
      w = s.rw_bias[i] + p.rw_density[i] * std::sqrt(p.period_s) * standard_normal(s.noise, k, kDrawRandomWalk + ui);
    if (p.white_sigma[i] > 0.0) n = p.white_sigma[i] * standard_normal(s.noise, k, kDrawWhite + ui);
    s.gm_bias[i] = g;
    s.rw_bias[i] = w;
    e[i] = p.bias[i] + g + w + n;
  }
  for (int j = 0; j < p.fault_count; ++j) {
    const FaultParams& f = p.faults[static_cast<std::size_t>(j)];
    if (f.kind != FaultKind::Spike && f.kind != FaultKind::BiasDrift) continue;
    bool first = false;
    if (!fault_active(f, s.fault_seen[static_cast<std::size_t>(j)], t_s, first)) continue;
    if (f.kind == FaultKind::Spike) {
      e += f.value;
      flags |= kFlagSpike;
    } else {
      e += f.value * (t_s - f.start_s);
      flags |= kFlagBiasDrift;
    }
  }
  for (int i = p.axes; i < kMaxAxes; ++i) e[i] = 0.0;
  return e;
}

ChainOutput finish(const OutputChainParams& p, OutputChainState& s, double t_s, const Vec4& value, bool valid,
                   std::uint32_t flags) {
  Vec4 v = valid ? value : Vec4::Zero();
  bool ok = valid;
  for (int j = 0; j < p.fault_count; ++j) {
    const FaultParams& f = p.faults[static_cast<std::size_t>(j)];
    if (f.kind != FaultKind::Stuck) continue;
    const auto uj = static_cast<std::size_t>(j);
    bool first = false;
    if (!fault_active(f, s.fault_seen[uj], t_s, first)) continue;
    if (first) {
      s.stuck_value[uj] = v;
      s.stuck_valid[uj] = ok;
      s.stuck_flags[uj] = flags;
    }
    v = s.stuck_value[uj];
    ok = s.stuck_valid[uj];
    flags = s.stuck_flags[uj] | kFlagStuck;
  }
  for (int j = 0; j < p.fault_count; ++j) {
    const FaultParams& f = p.faults[static_cast<std::size_t>(j)];
    if (f.kind != FaultKind::Off) continue;
    bool first = false;
    if (!fault_active(f, s.fault_seen[static_cast<std::size_t>(j)], t_s, first)) continue;
    v.setZero();
    ok = false;
    flags |= kFlagOff;
  }
  constexpr std::uint64_t kRing = kMaxDelaySamples + 1;
  const std::uint64_t k = s.sample_index;
  const auto w = static_cast<std::size_t>(k % kRing);
  s.ring_value[w] = v;
  s.ring_valid[w] = ok;
  s.ring_flags[w] = flags;
  s.ring_time_s[w] = t_s;
  ++s.sample_index;
  ChainOutput out;
  const auto d = static_cast<std::uint64_t>(p.delay_samples);
  if (k < d) {
    out.flags = kFlagNoSampleYet;
    out.measured_at_s = t_s;
    return out;
  }
  const auto r = static_cast<std::size_t>((k - d) % kRing);
  out.value = s.ring_value[r];
  out.valid = s.ring_valid[r];
  out.flags = s.ring_flags[r];
  out.measured_at_s = s.ring_time_s[r];
  return out;
}

ChainOutput sample(const OutputChainParams& p, OutputChainState& s, double t_s, const Vec3& u_S, bool available) {
  std::uint32_t flags = available ? 0u : kFlagUnavailable;
  bool valid = available;
  for (int i = 0; i < p.axes; ++i)
    if (!(std::abs(u_S[i]) <= p.loss_limit[i])) {
      valid = false;
      flags |= kFlagLost;
    }
  Vec3 y = u_S;
  for (int i = 0; i < p.axes; ++i) {
    double yi = (1.0 + p.scale_factor[i]) * u_S[i];
    for (int j = 0; j < p.axes; ++j)
      if (j != i) yi += p.misalignment(i, j) * u_S[j];
    y[i] = yi;
  }
  for (int i = 0; i < p.axes; ++i)
    if (std::abs(y[i]) > p.linear_limit[i]) {
      y[i] = std::copysign(p.linear_limit[i], y[i]);
      flags |= kFlagSaturated;
    }
  // The error processes advance whether or not this sample is valid: they are the hardware's.
  y += sample_errors(p, s, t_s, flags);
  Vec4 v = Vec4::Zero();
  for (int i = 0; i < p.axes; ++i) {
    double yi = quantize(y[i], p.lsb[i]);
    if (std::abs(yi) > p.range[i]) {
      yi = std::copysign(p.range[i], yi);
      flags |= kFlagRangeClipped;
    }
    v[i] = yi;
  }
  return finish(p, s, t_s, v, valid, flags);
}

}  // namespace kosmodyn::models::sensors
