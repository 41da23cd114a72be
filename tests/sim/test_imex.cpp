// The IMEX integrators (sim/steppers/imex_ark.cpp) on a split problem with a closed form:
// Prothero-Robinson's stiff test y1' = -lambda (y1 - sin t) + cos t (y1 = sin t for y1(0) = 0),
// its whole equation implicit, coupled to an explicit y2' = y1 (y2 = 1 - cos t).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "test_systems.hpp"

namespace kosmodyn::sim {
namespace {

class ProtheroRobinson final : public testing::QuietSystem {
 public:
  explicit ProtheroRobinson(double lambda) : lambda_(lambda) {}
  std::size_t state_size() const override { return 2; }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override {
    xdot[0] = -lambda_ * (x[0] - std::sin(t)) + std::cos(t);
    xdot[1] = x[0];
    return RhsStatus::Ok;
  }
  std::vector<std::size_t> implicit_components() const override { return {0}; }
  bool implicit_part_active() const override { return active_; }
  RhsStatus split_derivatives(double t, const Vector& x, Vector& f, Vector& f_I) const override {
    derivatives(t, x, f);
    f_I.setZero(2);
    f_I[0] = f[0];
    ++splits;
    return RhsStatus::Ok;
  }
  // z1 = a1 + gamma (-lambda (z1 - sin t) + cos t): linear, solved exactly.
  RhsStatus solve_implicit(double t, double gamma, const Vector& a, Vector& z) const override {
    z = a;
    z[0] = (a[0] + gamma * (lambda_ * std::sin(t) + std::cos(t))) / (1.0 + gamma * lambda_);
    return RhsStatus::Ok;
  }
  bool active_ = true;
  mutable long splits = 0;

 private:
  double lambda_;
};

Vector integrate(const HybridSystem& sys, double t_end, const IntegratorOptions& o, StepperStats* stats = nullptr) {
  auto stepper = make_stepper(o);
  Vector x0 = Vector::Zero(2);
  stepper->reset(sys, 0.0, x0);
  while (stepper->t() < t_end) stepper->step(t_end);
  if (stats) *stats = stepper->stats();
  return stepper->x();
}

double error_at(const Vector& x, double t) {
  return std::max(std::abs(x[0] - std::sin(t)), std::abs(x[1] - (1.0 - std::cos(t))));
}

struct PairOrder {
  const char* table;
  double order;
};
class ImexOrder : public ::testing::TestWithParam<PairOrder> {};

// Fixed steps on the non-stiff problem (lambda = 1): the error falls with the pair's order
// (Kennedy & Carpenter: 4 for ARK4(3)6L and ARK4(3)7L, 5 for the ARK5(4)8L pairs).
TEST_P(ImexOrder, FixedStepOrderIsTheTablesOrder) {
  const ProtheroRobinson sys(1.0);
  IntegratorOptions o;
  o.method = "imex-ark";
  o.imex_table = GetParam().table;
  o.adaptive = false;
  double previous = 0.0;
  for (int n : {10, 20, 40}) {
    o.fixed_step_s = 2.0 / n;
    const double e = error_at(integrate(sys, 2.0, o), 2.0);
    if (previous > 0.0) {
      const double order = std::log2(previous / e);
      std::printf("  %s: n %d, error %.3e, observed order %.2f\n", GetParam().table, n, e, order);
      EXPECT_NEAR(order, GetParam().order, 0.35) << GetParam().table << " n = " << n;
    }
    previous = e;
  }
}

INSTANTIATE_TEST_SUITE_P(Tables, ImexOrder,
                         ::testing::Values(PairOrder{"ARK437L2SA", 4.0}, PairOrder{"ARK436L2SA", 4.0},
                                           PairOrder{"ARK548L2SA", 5.0}, PairOrder{"ARK548L2SAb", 5.0}),
                         [](const auto& info) { return std::string(info.param.table); });

// lambda = 1e6: an explicit method is held to h < 3.3e-6 s by stability (3 million steps for
// 10 s); the IMEX method's step follows the smooth solution. Stiffly accurate and L-stable, its
// error stays at the tolerance's scale.
TEST(Imex, StiffProblemAtTheSmoothSolutionsStep) {
  const ProtheroRobinson sys(1e6);
  IntegratorOptions o;
  o.method = "imex-ark";
  o.rtol = 1e-8;
  o.atol = 1e-10;
  StepperStats st;
  const double e = error_at(integrate(sys, 10.0, o, &st), 10.0);
  std::printf("  stiff: %ld steps, %ld rejected, error %.3e\n", st.steps, st.rejected_steps, e);
  EXPECT_LT(st.steps, 2000);
  EXPECT_LT(e, 1e-6);
}

TEST(Imex, UnknownTableIsRejectedWithTheList) {
  IntegratorOptions o;
  o.method = "imex-ark";
  o.imex_table = "ARK999";
  try {
    make_stepper(o);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ARK437L2SA"), std::string::npos) << e.what();
  }
}

// imex-dop853 uses the IMEX pair while the system's stiff part is active and dop853 after a
// restart that finds it inactive (the spatial model: after the reels are held at t2).
TEST(Imex, SwitchesToDop853WhenTheStiffPartIsInactive) {
  ProtheroRobinson sys(1.0);
  IntegratorOptions o;
  o.method = "imex-dop853";
  o.rtol = 1e-10;
  o.atol = 1e-12;
  auto stepper = make_stepper(o);
  stepper->reset(sys, 0.0, Vector::Zero(2));
  while (stepper->t() < 1.0) stepper->step(1.0);
  const long splits_active = sys.splits;
  EXPECT_GT(splits_active, 0);
  sys.active_ = false;
  const Vector x1 = stepper->x();
  stepper->restart(sys, 1.0, x1);
  while (stepper->t() < 2.0) stepper->step(2.0);
  EXPECT_EQ(sys.splits, splits_active);  // dop853 never asks for the split
  EXPECT_LT(error_at(stepper->x(), 2.0), 1e-9);
  EXPECT_EQ(stepper->name(), "imex-dop853");
}

}  // namespace
}  // namespace kosmodyn::sim
