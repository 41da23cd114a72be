// Hard cases for the two hand-written solvers: thrusts over seven decades, lever arms up to 50 m,
// exactly repeated thrusters (parallel columns), commands on the boundary of the attainable set
// (every thruster at 0 or P: a vertex, the most degenerate point) and far outside. Checked: bounds,
// exactness inside, the KKT conditions outside, no iteration cap, and the fuel never above that of
// the thrusts the command was made from.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kosmodyn/control/thruster_allocation.hpp"

namespace kosmodyn::control {
namespace {

using models::actuators::ThrusterGeometry;

TEST(ThrusterAllocationStress, BadlyScaledDegenerateLayoutsStayExactOptimalAndBounded) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  std::normal_distribution<double> g;
  int cases = 0, boundary = 0, outside_cases = 0, max_ls = 0, max_lp = 0;
  double worst_exact = 0.0, worst_kkt = 0.0, worst_fuel_excess = 0.0;
  for (int k = 0; k < 600; ++k) {
    const int n_unique = 4 + k % 9;
    const double arm_scale = std::pow(10.0, -1.0 + 2.7 * u01(rng));  // 0.1 .. 50 m
    std::vector<ThrusterGeometry> set;
    for (int i = 0; i < n_unique; ++i) {
      Eigen::Vector3d d, r;
      for (int q = 0; q < 3; ++q) d(q) = g(rng);
      for (int q = 0; q < 3; ++q) r(q) = arm_scale * u(rng);
      d.normalize();
      const double P = std::pow(10.0, -4.0 + 7.0 * u01(rng));  // 1e-4 .. 1e3 N
      std::string name = "T";
      name += std::to_string(i);
      set.push_back({name, r, d, P});
      if (u01(rng) < 0.3) {  // a repeated thruster
        std::string rep = name;
        rep += 'r';
        set.push_back({rep, r, d, P});
      }
    }
    const int n = static_cast<int>(set.size());
    const auto axes = k % 3 == 2 ? AllocationAxes::TorqueAndForce : AllocationAxes::Torque;
    const auto p = make_allocation_problem(set, Eigen::Vector3d::Zero(), axes);
    const Eigen::MatrixXd B(p.B);
    const int m = static_cast<int>(B.rows());
    Eigen::VectorXd c(m), f0 = Eigen::VectorXd::Zero(n);
    const int kind = k % 4;  // 0, 1 inside; 2 on a vertex; 3 outside
    if (kind == 3) {
      const double scale = (B * Eigen::VectorXd(p.max_thrust_N)).norm() + B.norm() * p.max_thrust_N.maxCoeff();
      for (int i = 0; i < m; ++i) c(i) = 3.0 * scale * u(rng);
    } else {
      for (int i = 0; i < n; ++i) f0(i) = p.max_thrust_N(i) * (kind == 2 ? (u01(rng) < 0.5 ? 0.0 : 1.0) : u01(rng));
      c = B * f0;
    }
    const auto r = allocate_thrusts(p, c.head<3>(), m == 6 ? Eigen::Vector3d(c.tail<3>()) : Eigen::Vector3d::Zero());
    ++cases;
    ASSERT_FALSE(r.iteration_limit_hit);
    ASSERT_TRUE(r.fuel_minimised) << k;
    max_ls = std::max(max_ls, r.ls_iterations);
    max_lp = std::max(max_lp, r.lp_iterations);
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(r.thrust_N(i), 0.0);
      ASSERT_LE(r.thrust_N(i), p.max_thrust_N(i));
    }
    const Eigen::VectorXd achieved(r.achieved);
    if (kind != 3) {
      if (kind == 2) ++boundary;
      ASSERT_TRUE(r.exact) << "case " << k << " kind " << kind << " n " << n << " rows " << m << " err " << r.error_norm
                           << " |c| " << c.norm() << " ls " << r.ls_iterations << " lp " << r.lp_iterations
                           << "\nP " << Eigen::VectorXd(p.max_thrust_N).transpose() << "\nf0 " << f0.transpose()
                           << "\nf " << Eigen::VectorXd(r.thrust_N).transpose();
      const double rel = (achieved - c).norm() / std::max(c.norm(), 1e-300);
      worst_exact = std::max(worst_exact, c.norm() > 0 ? rel : 0.0);
      EXPECT_LE((achieved - c).norm(), 1e-12 * std::max(c.norm(), (B * Eigen::VectorXd(p.max_thrust_N)).norm())) << k;
      const double excess = (r.thrust_N.sum() - f0.sum()) / p.max_thrust_N.sum();
      worst_fuel_excess = std::max(worst_fuel_excess, excess);
      EXPECT_LE(excess, 1e-12) << k;
    } else {
      ++outside_cases;
      const Eigen::VectorXd grad = B.transpose() * (achieved - c);
      // the gradient per unit of y = f / P: g_i P_i, against |c| * max column torque * P
      double gscale = 0.0;
      for (int i = 0; i < n; ++i) gscale = std::max(gscale, B.col(i).norm() * p.max_thrust_N(i));
      gscale *= c.norm();
      for (int i = 0; i < n; ++i) {
        const double gi = grad(i) * p.max_thrust_N(i);
        double v;
        if (r.thrust_N(i) <= 1e-12 * p.max_thrust_N(i)) v = std::max(0.0, -gi);
        else if (r.thrust_N(i) >= (1 - 1e-12) * p.max_thrust_N(i)) v = std::max(0.0, gi);
        else v = std::abs(gi);
        if (v / gscale > 1e-10) {
          AllocationOptions o1;
          o1.minimise_fuel = false;
          const auto r1 = allocate_thrusts(p, c.head<3>(), m == 6 ? Eigen::Vector3d(c.tail<3>()) : Eigen::Vector3d::Zero(), o1);
          ADD_FAILURE() << "case " << k << " i " << i << " v " << v / gscale << " f " << r.thrust_N(i) << " P " << p.max_thrust_N(i)
                        << " g " << grad(i) << " err " << r.error_norm << " err(stage 1 only) " << r1.error_norm
                        << " f1 " << r1.thrust_N(i) << " rows " << m << " n " << n;
        }
        worst_kkt = std::max(worst_kkt, v / gscale);
      }
    }
  }
  std::printf("%d cases (%d on a vertex, %d outside): worst exact %.2e, KKT %.2e, fuel excess %.2e; max iterations LS %d, LP %d\n",
              cases, boundary, outside_cases, worst_exact, worst_kkt, worst_fuel_excess, max_ls, max_lp);
  EXPECT_LE(worst_kkt, 1e-10);
}

}  // namespace
}  // namespace kosmodyn::control
