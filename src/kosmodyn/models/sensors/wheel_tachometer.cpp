#include "kosmodyn/models/sensors/wheel_tachometer.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {

void validate(const WheelTachometerParams& p) {
  const std::string who = "wheel tachometer '" + p.name + "'";
  validate(p.chain, who);
  if (p.chain.axes != 1) throw std::invalid_argument(who + ": axes must be 1 (the wheel speed)");
  if (p.slots < 1 || p.slots > 1000000) throw std::invalid_argument(who + ": slots must be 1 to 1000000");
}

WheelTachometerState make_tachometer_state(const NoiseStream& noise) {
  WheelTachometerState s;
  s.chain = make_chain_state(noise);
  return s;
}

std::int64_t encoder_count(const WheelTachometerParams& p, double gamma) {
  return static_cast<std::int64_t>(std::floor(gamma * p.counts_per_revolution() / math::kTwoPi));
}

ChainOutput sample_tachometer_angle(const WheelTachometerParams& p, WheelTachometerState& s, double t_s, double gamma) {
  const std::int64_t count = encoder_count(p, gamma);
  const bool have_previous = s.started;
  std::int64_t dn = count - s.last_count;
  if (!p.quadrature && dn < 0) dn = -dn;  // one channel: edges counted either way
  s.last_count = count;
  s.started = true;
  const double speed = static_cast<double>(dn) * math::kTwoPi / p.counts_per_revolution() / p.chain.period_s;
  ChainOutput o = sample(p.chain, s.chain, t_s, have_previous ? Vec3(speed, 0, 0) : Vec3::Zero(), have_previous);
  if (!have_previous) o.flags |= kFlagNoSampleYet;
  return o;
}

ChainOutput sample_tachometer_speed(const WheelTachometerParams& p, WheelTachometerState& s, double t_s, double Omega) {
  if (s.started) s.angle_rad += 0.5 * (s.last_speed_rad_s + Omega) * (t_s - s.last_t_s);
  s.last_speed_rad_s = Omega;
  s.last_t_s = t_s;
  return sample_tachometer_angle(p, s, t_s, s.angle_rad);
}

}  // namespace kosmodyn::models::sensors
