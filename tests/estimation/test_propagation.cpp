// Gyro propagation of the attitude (S17): the exact discrete step against RK4 of the kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estimation_helpers.hpp"
#include "kosmodyn/control/attitude_determination.hpp"

namespace {

using namespace kosmodyn;
using math::Quat;
using math::Vec3;

/// RK4 of q' = 1/2 q (x) (0, w(t)) with n steps over [0, T] (math::quat_derivative), no renormalisation.
template <class Rate>
Quat rk4(Quat q, Rate w, double T, int n) {
  const double h = T / n;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Quat k1 = math::quat_derivative(q, w(t));
    const Quat k2 = math::quat_derivative(q + 0.5 * h * k1, w(t + 0.5 * h));
    const Quat k3 = math::quat_derivative(q + 0.5 * h * k2, w(t + 0.5 * h));
    const Quat k4 = math::quat_derivative(q + h * k3, w(t + h));
    q += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return q;
}

double qdist(const Quat& a, const Quat& b) { return std::min((a - b).norm(), (a + b).norm()); }

TEST(Propagation, ConstantRateStepMatchesRk4AndTheAxisAngleClosedForm) {
  test_estimation::Normals n(21, 0);
  for (double angle : {1e-9, 1e-4, 0.05, 0.3, 1.3, 3.0}) {
    const Quat q0 = n.attitude();
    const Vec3 axis = n.unit3();
    const double dt = 0.7;
    const Vec3 w = axis * (angle / dt);
    const Quat q = control::propagate_quat_constant_rate(q0, w, dt);
    const Quat ref = rk4(q0, [&](double) { return w; }, dt, 4000);
    EXPECT_LT(qdist(q, ref), 1e-12) << angle;
    // q0 (x) (rotation by |w| dt about w): the library's axis-angle constructor
    EXPECT_LT(qdist(q, math::quat_multiply(q0, math::quat_from_axis_angle(axis, angle))), 2e-15) << angle;
  }
  // the rotation-vector exponential inverts math::rotation_vector_from_quat
  for (int k = 0; k < 100; ++k) {
    const Vec3 phi = n.unit3() * (k % 2 ? 1e-7 : 3.0 * (k + 1) / 101.0);  // angle < pi
    EXPECT_LT((math::rotation_vector_from_quat(control::quat_from_rotation_vector(phi)) - phi).norm(), 1e-15 * (1.0 + phi.norm()) * 4);
  }
}

TEST(Propagation, ManyStepsOfAConstantRateAddUp) {
  // 10 000 steps of 0.01 s at 0.2 rad/s equal one rotation by 20 rad about the same axis.
  const Vec3 w = Vec3(0.1, -0.12, 0.1);
  Quat q = math::quat_identity();
  for (int i = 0; i < 10000; ++i) q = control::propagate_quat_constant_rate(q, w, 0.01);
  EXPECT_LT(qdist(q, math::quat_from_axis_angle(w.normalized(), w.norm() * 100.0)), 1e-12);
}

TEST(Propagation, LinearRateTwoSampleStepHasLocalErrorOfFifthOrder) {
  // A rate w(t) = w0 + a t with fixed a (not parallel to w0) over one step dt: the mean-rate step
  // misses the coning term (w0 x a) dt^3 / 12 (local error O(dt^3)); the two-sample step keeps it
  // and its O(dt^4) terms cancel: with phi = alpha + 1/2 int alpha x w + ..., alpha = int w, Bortz's
  // (1/12) phi x (phi x w) term gives +(1/96) w0 x (w0 x a) dt^4 and the second-order part of
  // 1/2 int phi x w gives -(1/96) w0 x (w0 x a) dt^4. So its local error is O(dt^5): halving dt
  // divides the mean-rate error by ~8 and the two-sample error by ~32.
  const Vec3 w0(0.3, -0.2, 0.5), a(-0.4, 0.6, 0.1);
  const Quat q0 = math::quat_normalized(Quat(0.9, 0.1, -0.3, 0.2));
  double e_two[2], e_mean[2];
  for (int j = 0; j < 2; ++j) {
    const double dt = j == 0 ? 0.2 : 0.1;
    const Vec3 w1 = w0 + a * dt;
    auto rate = [&](double t) { return Vec3(w0 + a * t); };
    const Quat ref = rk4(q0, rate, dt, 2000);
    e_two[j] = qdist(control::propagate_quat_linear_rate(q0, w0, w1, dt), ref);
    e_mean[j] = qdist(control::propagate_quat_constant_rate(q0, 0.5 * (w0 + w1), dt), ref);
  }
  EXPECT_LT(e_two[0], e_mean[0] / 10.0);
  EXPECT_NEAR(e_mean[0] / e_mean[1], 8.0, 1.0);
  EXPECT_GT(e_two[0] / e_two[1], 26.0);
  EXPECT_LT(e_two[0] / e_two[1], 38.0);
  std::printf("[ two-sample ] error ratios for dt 0.2 -> 0.1: mean-rate %.3f, two-sample %.3f; two-sample error %.2e\n",
              e_mean[0] / e_mean[1], e_two[0] / e_two[1], e_two[0]);
}

}  // namespace
