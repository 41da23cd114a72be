// sim::MemoryRecorder: the rows of the CSV recorder, held in memory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/sim/memory_recorder.hpp"
#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/sim/simulate.hpp"

namespace kosmodyn::sim {
namespace {

/// Ball falling from h0 = 5 m under g = 9.81 m/s^2, bouncing with restitution e; stops after
/// n bounces. Outputs h, v, and a probe that is NaN after `nan_after_s`.
class Ball final : public HybridSystem {
 public:
  Ball(int n, double nan_after_s = 1e300) : n_(n), nan_after_s_(nan_after_s) {}
  std::size_t state_size() const override { return 2; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -kG;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"ball.impact", Crossing::Falling}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0]; }
  EventOutcome handle_event(std::size_t, double, Vector& x) override {
    x[1] = -kE * x[1];
    return ++bounces_ >= n_ ? EventOutcome::Stop : EventOutcome::Continue;
  }
  std::vector<SignalDecl> signals() const override { return {{"h", "m"}, {"v", "m/s"}, {"probe", "1"}}; }
  void outputs(double t, const Vector& x, Vector& y) const override {
    y[0] = x[0];
    y[1] = x[1];
    y[2] = t > nan_after_s_ ? std::nan("") : 1.0;
  }
  static constexpr double kG = 9.81, kE = 0.5, kH0 = 5.0;

 private:
  int n_;
  double nan_after_s_;
  int bounces_ = 0;
};

RunOptions options(double t_final, double dt) {
  RunOptions o;
  o.t_final_s = t_final;
  o.output_interval_s = dt;
  o.integrator.method = "dop853";
  o.integrator.rtol = 1e-12;
  o.integrator.atol = 1e-12;
  return o;
}

Vector x0() { return (Vector(2) << Ball::kH0, 0.0).finished(); }

TEST(MemoryRecorder, FreeFallMatchesClosedForm) {
  // Before the first impact (t1 = sqrt(2 h0 / g) = 1.0096 s) h = h0 - g t^2 / 2 exactly
  // (a polynomial of degree 2: dop853 integrates it to rounding).
  Ball ball(1);
  MemoryRecorder rec(ball);
  const RunOptions o = options(0.9, 0.1);
  rec.reserve_for(o);
  const RunResult r = simulate(ball, x0(), o, {&rec});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(rec.rows(), 10u);  // t = 0, 0.1, ..., 0.9
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    const double t = rec.time()[i];
    EXPECT_NEAR(t, 0.1 * static_cast<double>(i), 1e-15);
    EXPECT_NEAR(rec.column("h")[i], Ball::kH0 - 0.5 * Ball::kG * t * t, 1e-12);
    EXPECT_NEAR(rec.column(1)[i], -Ball::kG * t, 1e-12);
  }
  EXPECT_EQ(rec.reasons().front(), OutputReason::Initial);
  EXPECT_EQ(rec.find("v"), 1u);
  EXPECT_EQ(rec.find("nothing"), 3u);
  EXPECT_THROW(rec.column("nothing"), std::out_of_range);
}

TEST(MemoryRecorder, SameRowsAsTheCsvRecorderWithEvents) {
  // Three bounces: impact times t1 = sqrt(2 h0/g), t_{k+1} = t_k + 2 e^k v1 / g (closed form).
  Ball ball_a(3), ball_b(3);
  const RunOptions o = options(10.0, 0.25);
  const std::string path = (std::filesystem::temp_directory_path() / "kosmodyn_memrec_test.csv").string();
  MemoryRecorder mem(ball_a);
  {
    CsvRecorder csv(ball_b, path);
    ASSERT_TRUE(simulate(ball_a, x0(), o, {&mem}).ok);
    ASSERT_TRUE(simulate(ball_b, x0(), o, {&csv}).ok);
    csv.close();
    EXPECT_EQ(csv.rows(), mem.rows());
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t [s],h [m],v [m/s],probe [1]");
  std::size_t i = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(i, mem.rows());
    EXPECT_EQ(std::stod(line.substr(0, line.find(','))), mem.time()[i]) << "row " << i;
    ++i;
  }
  EXPECT_EQ(i, mem.rows());
  std::filesystem::remove(path);

  const double v1 = std::sqrt(2.0 * Ball::kG * Ball::kH0);
  double t_impact = std::sqrt(2.0 * Ball::kH0 / Ball::kG), v = v1;
  int impacts = 0;
  for (std::size_t k = 0; k + 1 < mem.rows(); ++k) {
    if (mem.reasons()[k] != OutputReason::EventBefore) continue;
    EXPECT_EQ(mem.reasons()[k + 1], OutputReason::EventAfter);
    EXPECT_NEAR(mem.time()[k], t_impact, 1e-9);
    EXPECT_NEAR(mem.column("v")[k], -v, 1e-8);                // just before: falling at v_k
    EXPECT_NEAR(mem.column("v")[k + 1], Ball::kE * v, 1e-8);  // just after: e v_k upwards
    v *= Ball::kE;
    t_impact += 2.0 * v / Ball::kG;
    ++impacts;
  }
  EXPECT_EQ(impacts, 3);
}

TEST(MemoryRecorder, RefusesNonFiniteOutputsLikeTheCsvRecorder) {
  Ball ball(1, 0.35);
  MemoryRecorder rec(ball);
  // The loop reports the recorder's refusal as a failed run at t = 0.4 s.
  const RunResult r = simulate(ball, x0(), options(0.9, 0.1), {&rec});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("t = 0.400000 s: output 'probe [1]' is NaN"), std::string::npos) << r.failure;
  // 0, 0.1, 0.2, 0.3 kept; 0.4 refused; the failed run's final state (the last accepted step,
  // before the dense-output rows already kept) is not appended out of time order.
  ASSERT_EQ(rec.rows(), 4u);
  EXPECT_DOUBLE_EQ(rec.time().back(), 0.3);
  rec.clear();
  EXPECT_EQ(rec.rows(), 0u);
  EXPECT_EQ(rec.column(0).size(), 0u);
}

}  // namespace
}  // namespace kosmodyn::sim
