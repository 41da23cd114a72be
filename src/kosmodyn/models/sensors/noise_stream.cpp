#include "kosmodyn/models/sensors/noise_stream.hpp"

#include <Random123/philox.h>

#include <cmath>

namespace kosmodyn::models::sensors {
namespace {

// "sensors" in ASCII: the constant that separates the sensors' key from the Monte Carlo key.
constexpr std::uint64_t kSensorDomain = 0x73656e736f727300ULL;
// Uniform draws use blocks from here on, normal draws below (both keyed by the slot).
constexpr std::uint32_t kUniformBlockOffset = 0x8000u;

r123::Philox4x32::ctr_type philox(const NoiseStream& s, std::uint64_t k, std::uint32_t block) {
  using G = r123::Philox4x32;
  const G::key_type key = {{static_cast<std::uint32_t>(s.key), static_cast<std::uint32_t>(s.key >> 32)}};
  // Counter: stream in words 0-1, the sample index in word 2 and the top 16 bits of word 3, the
  // block in the low 16 bits of word 3: injective for k < 2^48 and block < 2^16.
  const G::ctr_type ctr = {{static_cast<std::uint32_t>(s.stream), static_cast<std::uint32_t>(s.stream >> 32),
                            static_cast<std::uint32_t>(k),
                            (static_cast<std::uint32_t>(k >> 32) << 16) | (block & 0xffffu)}};
  return G()(ctr, key);
}

/// 53 random bits to (0, 1): never 0 (the logarithm of Box-Muller) and never 1.
double open01(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t bits = ((static_cast<std::uint64_t>(hi) << 32) | lo) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
}

}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

NoiseStream sensor_noise_stream(std::uint64_t campaign_seed, std::uint32_t run_index, std::uint32_t sensor_index) {
  NoiseStream s;
  s.key = splitmix64(campaign_seed ^ kSensorDomain);
  s.stream = (static_cast<std::uint64_t>(run_index) << 32) | sensor_index;
  return s;
}

void standard_normal_pair(const NoiseStream& s, std::uint64_t k, std::uint32_t block, double& n0, double& n1) {
  const auto r = philox(s, k, block);
  const double u1 = open01(r[0], r[1]), u2 = open01(r[2], r[3]);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 6.283185307179586476925 * u2;
  n0 = radius * std::cos(angle);
  n1 = radius * std::sin(angle);
}

double standard_normal(const NoiseStream& s, std::uint64_t k, std::uint32_t slot) {
  double n0 = 0.0, n1 = 0.0;
  standard_normal_pair(s, k, slot / 2, n0, n1);
  return (slot % 2 == 0) ? n0 : n1;
}

double uniform01(const NoiseStream& s, std::uint64_t k, std::uint32_t slot) {
  const auto r = philox(s, k, kUniformBlockOffset + slot / 2);
  return (slot % 2 == 0) ? open01(r[0], r[1]) : open01(r[2], r[3]);
}

}  // namespace kosmodyn::models::sensors
