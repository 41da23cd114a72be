#pragma once
// Shared helpers of the attitude-determination tests: seeded normal draws from the project's
// Philox streams (models/sensors/noise_stream.hpp), random attitudes and directions.
#include <cstdint>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/sensors/noise_stream.hpp"

namespace kosmodyn::test_estimation {

using math::Mat3;
using math::Quat;
using math::Vec3;

/// A stream of standard normal numbers: draw k of stream (seed, run) is Philox sample k, slot 0.
struct Normals {
  models::sensors::NoiseStream stream;
  std::uint64_t k = 0;
  Normals(std::uint64_t seed, std::uint32_t run) : stream(models::sensors::sensor_noise_stream(seed, run, 977)) {}
  double operator()() { return models::sensors::standard_normal(stream, k++, 0); }
  Vec3 vec3() {
    const double a = (*this)(), b = (*this)(), c = (*this)();
    return Vec3(a, b, c);
  }
  Vec3 unit3() { return vec3().normalized(); }
  Quat attitude() {
    const double a = (*this)(), b = (*this)(), c = (*this)(), d = (*this)();
    return math::quat_normalized(Quat(a, b, c, d));
  }
};

/// A unit vector b plus isotropic noise of std sigma perpendicular to it, renormalised (the QUEST
/// measurement model).
inline Vec3 noisy_direction(const Vec3& b, double sigma, Normals& n) {
  const Vec3 e = sigma * n.vec3();
  return (b + e - e.dot(b) * b).normalized();
}

}  // namespace kosmodyn::test_estimation
