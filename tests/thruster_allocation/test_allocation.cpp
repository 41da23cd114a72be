// Force/torque allocation (control/thruster_allocation) against independent brute force:
//  * the least-squares stage against the enumeration of every active set (each thruster at 0, at P
//    or free; the free ones by an SVD least squares): the optimum of a convex problem is one of
//    these candidates, so the best feasible candidate is the true minimum error;
//  * the minimum-fuel stage against the enumeration of every vertex of {B f = a, 0 <= f <= P}
//    (m basic thrusters solved by LU, the others at 0 or P): a linear programme's optimum is at a
//    vertex;
//  * the Fig. 3.1 layout against its closed form (per axis the pair of the right sign at |M|/L).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/control/thruster_allocation.hpp"

namespace kosmodyn::control {
namespace {

using models::actuators::ThrusterGeometry;
using Eigen::MatrixXd;
using Eigen::VectorXd;

template <class E, class F>
void expect_throw_with(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// ---- brute force (independent of the library's solvers) -------------------------------------------

struct BruteLs {
  double error = std::numeric_limits<double>::infinity();
  VectorXd achieved;  // B f at the optimum (unique: the projection onto the attainable set)
};
// min |B f - c| over 0 <= f <= P by enumerating 3^n active sets.
BruteLs brute_least_squares(const MatrixXd& B, const VectorXd& c, const VectorXd& P) {
  const int n = static_cast<int>(B.cols());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  BruteLs best;
  std::vector<int> code(n);
  for (int k = 0; k < total; ++k) {
    int r = k;
    std::vector<int> free_idx;
    VectorXd f = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      code[i] = r % 3;
      r /= 3;
      if (code[i] == 1) f(i) = P(i);
      if (code[i] == 2) free_idx.push_back(i);
    }
    VectorXd rhs = c - B * f;
    if (!free_idx.empty()) {
      MatrixXd BF(B.rows(), free_idx.size());
      for (std::size_t q = 0; q < free_idx.size(); ++q) BF.col(q) = B.col(free_idx[q]);
      const VectorXd z = BF.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(rhs);
      bool ok = true;
      for (std::size_t q = 0; q < free_idx.size(); ++q) {
        const int i = free_idx[q];
        if (z(q) < -1e-12 * P(i) || z(q) > P(i) * (1 + 1e-12)) ok = false;
        f(i) = std::clamp(z(q), 0.0, P(i));
      }
      if (!ok) continue;
    }
    const double e = (B * f - c).norm();
    if (e < best.error) {
      best.error = e;
      best.achieved = B * f;
    }
  }
  return best;
}

// min w.f over B f = a, 0 <= f <= P, by enumerating the vertices (B full row rank assumed).
double brute_min_fuel(const MatrixXd& B, const VectorXd& a, const VectorXd& P, const VectorXd& w, double feas_tol) {
  const int m = static_cast<int>(B.rows()), n = static_cast<int>(B.cols());
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> sel(n, 0);
  std::fill(sel.begin(), sel.begin() + m, 1);
  std::sort(sel.begin(), sel.end());
  do {  // every m-subset of basic columns
    std::vector<int> basic, nonbasic;
    for (int i = 0; i < n; ++i) (sel[i] ? basic : nonbasic).push_back(i);
    MatrixXd BS(m, m);
    for (int q = 0; q < m; ++q) BS.col(q) = B.col(basic[q]);
    Eigen::FullPivLU<MatrixXd> lu(BS);
    if (lu.rank() < m) continue;
    const int nn = static_cast<int>(nonbasic.size());
    for (int mask = 0; mask < (1 << nn); ++mask) {
      VectorXd f = VectorXd::Zero(n);
      for (int q = 0; q < nn; ++q) {
        if (mask & (1 << q)) f(nonbasic[q]) = P(nonbasic[q]);
      }
      const VectorXd xs = lu.solve(a - B * f);
      bool ok = true;
      for (int q = 0; q < m; ++q) {
        const int i = basic[q];
        if (xs(q) < -feas_tol * P(i) || xs(q) > P(i) * (1 + feas_tol)) ok = false;
        f(i) = xs(q);
      }
      if (ok) best = std::min(best, w.dot(f));
    }
  } while (std::next_permutation(sel.begin(), sel.end()));
  return best;
}

MatrixXd dense(const InfluenceMatrix& B) { return MatrixXd(B); }
VectorXd dense(const ThrustVector& v) { return VectorXd(v); }

void expect_within_bounds(const AllocationResult& r, const AllocationProblem& p) {
  for (Eigen::Index i = 0; i < r.thrust_N.size(); ++i) {
    EXPECT_GE(r.thrust_N(i), 0.0);
    EXPECT_LE(r.thrust_N(i), p.max_thrust_N(i));
  }
}

std::vector<ThrusterGeometry> random_layout(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), thrust(0.5, 2.0);
  std::normal_distribution<double> g;
  std::vector<ThrusterGeometry> set;
  for (int i = 0; i < n; ++i) {
    // one draw per statement: the order of function arguments is unspecified in C++
    Vec3 d, r;
    for (int k = 0; k < 3; ++k) d(k) = g(rng);
    for (int k = 0; k < 3; ++k) r(k) = u(rng);
    d.normalize();
    std::string name = "T";
    name += std::to_string(i);
    set.push_back({name, r, d, thrust(rng)});
  }
  return set;
}

// ---- Fig. 3.1 ---------------------------------------------------------------------------------------------

constexpr double kP = 10.0, kL1 = 2.0, kL2 = 1.5, kL3 = 1.0;

TEST(PureCoupleAllocation, Fig31FastPathIsThePairOfTheRightSignAtMOverL) {
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto table = make_pure_couple_table(L.thrusters, L.pairs);
  // M = (5, -3, 2) N m: A1 at 5/2 = 2.5 N, B2 at 3/1.5 = 2 N, C1 at 2/1 = 2 N (closed form).
  const auto r = allocate_pure_couples(table, Vec3(5, -3, 2));
  VectorXd expected = VectorXd::Zero(12);
  expected(0) = expected(1) = 2.5;  // A1a A1b
  expected(6) = expected(7) = 2.0;  // B2a B2b
  expected(8) = expected(9) = 2.0;  // C1a C1b
  EXPECT_NEAR((dense(r.thrust_N) - expected).norm(), 0.0, 1e-15);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR((r.achieved - Vec3(5, -3, 2)).norm(), 0.0, 1e-15);
  // Outside the box |M_i| <= P L_i: clipped per axis, the closest attainable torque.
  const auto s = allocate_pure_couples(table, Vec3(30, 0, -4));
  EXPECT_FALSE(s.exact);
  EXPECT_EQ(s.thrust_N(0), kP);
  EXPECT_EQ(s.thrust_N(10), 4.0);
  EXPECT_NEAR((s.achieved - Vec3(kP * kL1, 0, -4)).norm(), 0.0, 1e-14);
}

TEST(PureCoupleAllocation, RelayStatesFireThePairsOfTheirSign) {
  // Relay (+1, 0, -1): A1 and C2 fully on: M = (+P L1, 0, -P L3) = (20, 0, -10) N m, no force.
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto table = make_pure_couple_table(L.thrusters, L.pairs);
  const ThrustVector f = relay_pair_thrusts(table, Eigen::Vector3i(1, 0, -1));
  VectorXd expected = VectorXd::Zero(12);
  expected(0) = expected(1) = expected(10) = expected(11) = kP;
  EXPECT_EQ((dense(f) - expected).norm(), 0.0);
  const VectorXd fd = dense(f);
  EXPECT_NEAR((models::actuators::torque_B(L.thrusters, Vec3(0.3, 0.1, -0.2), fd) - Vec3(20, 0, -10)).norm(), 0.0, 1e-13);
  EXPECT_EQ(models::actuators::force_B(L.thrusters, fd).norm(), 0.0);
  try {
    relay_pair_thrusts(table, Eigen::Vector3i(2, 0, 0));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("relay_state must be -1, 0 or +1 per axis, got 2"), std::string::npos) << e.what();
  }
}

TEST(PureCoupleAllocation, Fig31GeneralAllocationWithZeroForceEqualsTheFastPathForAnyCentreOfMass) {
  // With the force rows held at zero the torque is sum f_i (r_i - centre) x d_i whatever the
  // centre of mass (the forces cancel). Only the A thrusters push along z, the B along x, the C
  // along y, so a zero force balances each family by itself: f_A1a + f_A2b = f_A1b + f_A2a, and
  // M_x = (L1/2)(f_A1a + f_A1b - f_A2a - f_A2b). For M_x > 0 the fuel is least with A2 off and then
  // f_A1a = f_A1b = M_x / L1: the unique optimum is the fast path's, fuel 2 sum |M_i| / L_i
  // (closed form, derived here).
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto table = make_pure_couple_table(L.thrusters, L.pairs);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 com = 0.3 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 M(kP * kL1 * u(rng), kP * kL2 * u(rng), kP * kL3 * u(rng));
    const auto p = make_allocation_problem(L.thrusters, com, AllocationAxes::TorqueAndForce);
    const auto r = allocate_thrusts(p, M, Vec3::Zero());
    const auto f = allocate_pure_couples(table, M);
    ASSERT_TRUE(r.exact);
    ASSERT_TRUE(r.fuel_minimised);
    expect_within_bounds(r, p);
    const double bound = 2.0 * (std::abs(M.x()) / kL1 + std::abs(M.y()) / kL2 + std::abs(M.z()) / kL3);
    EXPECT_NEAR(f.thrust_N.sum(), bound, 1e-14 * bound);
    EXPECT_NEAR(r.thrust_N.sum(), bound, 1e-12 * bound) << trial;
    EXPECT_NEAR((dense(r.thrust_N) - dense(f.thrust_N)).norm(), 0.0, 1e-12 * kP) << trial;
    EXPECT_LE((r.achieved.head<3>() - M).norm(), 1e-12 * M.norm());
    EXPECT_LE(r.achieved.tail<3>().norm(), 1e-12 * kP);
  }
}

TEST(ThrusterAllocation, Fig31TorqueOnlyReachesTheFuelLowerBound) {
  // Centre of mass at the layout's centre: every thruster gives L_i/2 per newton about its pair's
  // axis and nothing else, so the fuel of a torque M is at least 2 sum |M_i| / L_i (closed form),
  // which the pairs reach.
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto p = make_allocation_problem(L.thrusters, Vec3::Zero(), AllocationAxes::Torque);
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 M(kP * kL1 * u(rng), kP * kL2 * u(rng), kP * kL3 * u(rng));
    const auto r = allocate_thrusts(p, M);
    ASSERT_TRUE(r.exact);
    expect_within_bounds(r, p);
    EXPECT_LE((r.achieved - M).norm(), 1e-12 * M.norm());
    const double bound = 2.0 * (std::abs(M.x()) / kL1 + std::abs(M.y()) / kL2 + std::abs(M.z()) / kL3);
    EXPECT_NEAR(r.thrust_N.sum(), bound, 1e-12 * bound);
  }
  // Outside: the attainable set is the box |M_i| <= P L_i (two thrusters of P L_i / 2 each per
  // sign and axis), so the closest attainable torque is the command clipped per axis.
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 M(2 * kP * kL1 * u(rng), 2 * kP * kL2 * u(rng), 2 * kP * kL3 * u(rng));
    const Vec3 box(kP * kL1, kP * kL2, kP * kL3);
    const Vec3 clipped = M.cwiseMax(-box).cwiseMin(box);
    const auto r = allocate_thrusts(p, M);
    expect_within_bounds(r, p);
    EXPECT_EQ(r.exact, (clipped - M).norm() == 0.0);
    EXPECT_LE((r.achieved - clipped).norm(), 1e-12 * box.norm()) << trial;
    EXPECT_NEAR(r.error_norm, (clipped - M).norm(), 1e-12 * box.norm());
  }
}

// ---- general layouts against brute force -----------------------------------------------------------------

// A fixed 6-thruster case.
TEST(ThrusterAllocation, SixThrusterCaseMatchesBruteForceInsideAndOutside) {
  std::mt19937_64 rng(6);
  const auto set = random_layout(rng, 6);
  const auto p = make_allocation_problem(set, Vec3(0.1, 0.0, -0.1), AllocationAxes::Torque);
  const MatrixXd B = dense(p.B);
  const VectorXd P = dense(p.max_thrust_N);
  // inside: c = B f0
  VectorXd f0(6);
  f0 << 0.3, 0.9, 0.0, 0.7, 0.2, 1.0;
  f0 = f0.cwiseProduct(P);  // within the bounds
  const Vec3 c = B * f0;
  const auto r = allocate_thrusts(p, c);
  EXPECT_TRUE(r.exact);
  EXPECT_LE((r.achieved - c).norm(), 1e-12 * c.norm());
  const double fuel = brute_min_fuel(B, c, P, VectorXd::Ones(6), 1e-12);
  EXPECT_NEAR(r.thrust_N.sum(), fuel, 1e-12 * fuel);
  EXPECT_LE(r.thrust_N.sum(), f0.sum() + 1e-12);
  // outside: 50 times the largest single-thruster torque
  const Vec3 far = 50.0 * Vec3(0.3, -0.8, 0.5);
  const auto s = allocate_thrusts(p, far);
  const auto bl = brute_least_squares(B, far, P);
  EXPECT_FALSE(s.exact);
  EXPECT_NEAR(s.error_norm, bl.error, 1e-12 * far.norm());
  EXPECT_LE((s.achieved - bl.achieved).norm(), 1e-9 * far.norm());
  const double fuel_far = brute_min_fuel(B, bl.achieved, P, VectorXd::Ones(6), 1e-9);
  EXPECT_NEAR(s.thrust_N.sum(), fuel_far, 1e-8 * fuel_far);
  expect_within_bounds(r, p);
  expect_within_bounds(s, p);
}

struct PropertyStats {
  int cases = 0, exact = 0, projected = 0;
  double worst_exact_rel = 0, worst_fuel_rel = 0, worst_err_rel = 0, worst_point_rel = 0;
  int max_ls_it = 0, max_lp_it = 0;
};

void property_case(std::mt19937_64& rng, int n, AllocationAxes axes, bool outside, PropertyStats& st) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const auto set = random_layout(rng, n);
  auto p = make_allocation_problem(set, 0.2 * Vec3(u(rng), u(rng), u(rng)), axes);
  // unequal fuel weights (as 1/Isp would be) on half the cases
  if (u01(rng) < 0.5) {
    for (int i = 0; i < n; ++i) p.fuel_weight(i) = 0.5 + u01(rng);
  }
  const MatrixXd B = dense(p.B);
  const VectorXd P = dense(p.max_thrust_N), w = dense(p.fuel_weight);
  const int m = static_cast<int>(B.rows());
  VectorXd c(m);
  if (outside) {
    for (int i = 0; i < m; ++i) c(i) = 20.0 * u(rng);
  } else {
    VectorXd f0(n);
    for (int i = 0; i < n; ++i) f0(i) = u01(rng) < 0.3 ? (u01(rng) < 0.5 ? 0.0 : P(i)) : P(i) * u01(rng);
    c = B * f0;
  }
  const Vec3 torque = c.head<3>();
  const Vec3 force = m == 6 ? Vec3(c.tail<3>()) : Vec3::Zero();
  const auto r = allocate_thrusts(p, torque, force);
  ++st.cases;
  st.max_ls_it = std::max(st.max_ls_it, r.ls_iterations);
  st.max_lp_it = std::max(st.max_lp_it, r.lp_iterations);
  expect_within_bounds(r, p);
  ASSERT_TRUE(r.fuel_minimised);
  VectorXd target;
  if (outside) {
    const auto bl = brute_least_squares(B, c, P);
    const double scale = c.norm();
    st.worst_err_rel = std::max(st.worst_err_rel, std::abs(r.error_norm - bl.error) / scale);
    st.worst_point_rel = std::max(st.worst_point_rel, (VectorXd(r.achieved) - bl.achieved).norm() / scale);
    EXPECT_NEAR(r.error_norm, bl.error, 1e-12 * scale);
    EXPECT_LE((VectorXd(r.achieved) - bl.achieved).norm(), 1e-9 * scale);
    target = bl.achieved;
    if (bl.error > 1e-9 * scale) {
      EXPECT_FALSE(r.exact);
      ++st.projected;
    }
  } else {
    EXPECT_TRUE(r.exact);
    const double rel = (VectorXd(r.achieved) - c).norm() / c.norm();
    st.worst_exact_rel = std::max(st.worst_exact_rel, rel);
    EXPECT_LE(rel, 1e-12);
    target = c;
    ++st.exact;
  }
  const double fuel = brute_min_fuel(B, target, P, w, outside ? 1e-9 : 1e-12);
  ASSERT_TRUE(std::isfinite(fuel));
  const double fuel_rel = std::abs(w.dot(dense(r.thrust_N)) - fuel) / w.dot(P);  // of the full-on fuel
  st.worst_fuel_rel = std::max(st.worst_fuel_rel, fuel_rel);
  EXPECT_LE(fuel_rel, outside ? 1e-8 : 1e-11) << "n " << n << " rows " << m;
}

TEST(ThrusterAllocation, RandomLayoutsMatchBruteForceTorqueOnly) {
  std::mt19937_64 rng(20261224);
  PropertyStats st;
  for (int k = 0; k < 150; ++k) property_case(rng, 4 + k % 4, AllocationAxes::Torque, k % 3 == 0, st);
  std::printf("torque-only: %d cases (%d exact, %d projected); worst exact %.2e, error %.2e, point %.2e, fuel %.2e; "
              "max iterations LS %d, LP %d\n",
              st.cases, st.exact, st.projected, st.worst_exact_rel, st.worst_err_rel, st.worst_point_rel,
              st.worst_fuel_rel, st.max_ls_it, st.max_lp_it);
  EXPECT_GT(st.projected, 30);
}

TEST(ThrusterAllocation, RandomLayoutsMatchBruteForceTorqueAndForce) {
  std::mt19937_64 rng(141414);
  PropertyStats st;
  for (int k = 0; k < 40; ++k) property_case(rng, 7 + k % 2, AllocationAxes::TorqueAndForce, k % 2 == 0, st);
  std::printf("torque+force: %d cases (%d exact, %d projected); worst exact %.2e, error %.2e, point %.2e, fuel %.2e; "
              "max iterations LS %d, LP %d\n",
              st.cases, st.exact, st.projected, st.worst_exact_rel, st.worst_err_rel, st.worst_point_rel,
              st.worst_fuel_rel, st.max_ls_it, st.max_lp_it);
  EXPECT_GT(st.projected, 15);
}

TEST(ThrusterAllocation, ProjectionSatisfiesTheOptimalityConditions) {
  // KKT of min 0.5 |B f - c|^2 over the box (sufficient: convex): g = B^T (B f - c) is >= 0 where
  // f = 0, <= 0 where f = P and 0 in between.
  std::mt19937_64 rng(77);
  for (int k = 0; k < 30; ++k) {
    const auto set = random_layout(rng, 8);
    const auto p = make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque);
    const Vec3 c = 30.0 * Vec3(std::sin(k), std::cos(2.0 * k), 0.5);
    const auto r = allocate_thrusts(p, c);
    const VectorXd g = dense(p.B).transpose() * (VectorXd(r.achieved) - VectorXd(c));
    const double tol = 1e-10 * c.norm();
    for (int i = 0; i < 8; ++i) {
      if (r.thrust_N(i) <= 1e-12 * p.max_thrust_N(i)) {
        EXPECT_GE(g(i), -tol);
      } else if (r.thrust_N(i) >= (1 - 1e-12) * p.max_thrust_N(i)) {
        EXPECT_LE(g(i), tol);
      } else {
        EXPECT_NEAR(g(i), 0.0, tol);
      }
    }
  }
}

// Degenerate columns: the Fig. 3.1 set has 12 columns in 3 rows with parallel pairs, and with the
// centre of mass off the layout's centre no two columns are the same; brute-force vertex
// enumeration (220 bases x 512 bound patterns) gives the fuel.
TEST(ThrusterAllocation, Fig31OffCentreTorqueOnlyMatchesBruteForce) {
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  std::mt19937_64 rng(312);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Vec3 com = 0.2 * Vec3(u(rng), u(rng), u(rng));
    const auto p = make_allocation_problem(L.thrusters, com, AllocationAxes::Torque);
    const Vec3 M(kP * kL1 * u(rng), kP * kL2 * u(rng), kP * kL3 * u(rng));
    const auto r = allocate_thrusts(p, M);
    ASSERT_TRUE(r.exact);
    expect_within_bounds(r, p);
    EXPECT_LE((r.achieved - M).norm(), 1e-12 * M.norm());
    const VectorXd P = dense(p.max_thrust_N);
    const double fuel = brute_min_fuel(dense(p.B), M, P, VectorXd::Ones(12), 1e-12);
    EXPECT_NEAR(r.thrust_N.sum(), fuel, 1e-12 * P.sum()) << trial;
  }
}

// Rank-deficient rows: four nozzles on the z axis pushing in the x-y plane, so every torque lies in
// the x-y plane (rank 2 in 3 rows). A command with a z part is projected:
// c = B f0 + (0, 0, h) is closest to B f0 (attainable, and the offset is orthogonal to the plane),
// the error is h exactly (closed form).
TEST(ThrusterAllocation, CoplanarTorquesProjectTheOutOfPlanePart) {
  std::vector<ThrusterGeometry> set = {
      {"a", Vec3(0, 0, 1.0), Vec3(1, 0, 0), 1.0},   // torque (0, 1, 0)
      {"b", Vec3(0, 0, 1.0), Vec3(0, 1, 0), 1.0},   // (-1, 0, 0)
      {"c", Vec3(0, 0, -1.0), Vec3(1, 0, 0), 1.0},  // (0, -1, 0)
      {"d", Vec3(0, 0, -1.0), Vec3(0, 1, 0), 1.0},  // (1, 0, 0)
  };
  const auto p = make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque);
  const Vec3 in_plane(0.4, -0.7, 0.0);
  const auto r = allocate_thrusts(p, in_plane);
  EXPECT_TRUE(r.exact);
  EXPECT_LE((r.achieved - in_plane).norm(), 1e-15);
  EXPECT_NEAR(r.thrust_N.sum(), 1.1, 1e-15);  // d at 0.4, c at 0.7: |M_x| + |M_y| per N m/N
  const auto s = allocate_thrusts(p, in_plane + Vec3(0, 0, 0.25));
  EXPECT_FALSE(s.exact);
  EXPECT_NEAR(s.error_norm, 0.25, 1e-15);
  EXPECT_LE((s.achieved - in_plane).norm(), 1e-15);
  EXPECT_NEAR(s.thrust_N.sum(), 1.1, 1e-15);
  EXPECT_TRUE(s.fuel_minimised);
}

// Larger layouts (12-32 thrusters, no brute force possible): inside commands met exactly, outside
// ones satisfy the KKT conditions, bounds hold, and the iteration counts stay far below the cap.
TEST(ThrusterAllocation, LargeLayoutsConvergeWellWithinTheCap) {
  std::mt19937_64 rng(3232);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int max_ls = 0, max_lp = 0;
  double worst_exact = 0.0, worst_kkt = 0.0;
  for (int k = 0; k < 120; ++k) {
    const int n = 12 + k % 21;
    const auto axes = k % 2 ? AllocationAxes::TorqueAndForce : AllocationAxes::Torque;
    const auto set = random_layout(rng, n);
    const auto p = make_allocation_problem(set, Vec3::Zero(), axes);
    const MatrixXd B = dense(p.B);
    const int m = static_cast<int>(B.rows());
    VectorXd c(m);
    const bool outside = k % 3 == 0;
    if (outside) {
      for (int i = 0; i < m; ++i) c(i) = 40.0 * u(rng);
    } else {
      VectorXd f0(n);
      for (int i = 0; i < n; ++i) f0(i) = p.max_thrust_N(i) * (u01(rng) < 0.4 ? 0.0 : u01(rng));
      c = B * f0;
    }
    const auto r = allocate_thrusts(p, c.head<3>(), m == 6 ? Vec3(c.tail<3>()) : Vec3::Zero());
    expect_within_bounds(r, p);
    ASSERT_TRUE(r.fuel_minimised);
    max_ls = std::max(max_ls, r.ls_iterations);
    max_lp = std::max(max_lp, r.lp_iterations);
    const int cap = 10 * (n + m) + 50;  // the default cap of this case
    EXPECT_LT(r.ls_iterations, cap / 4);
    EXPECT_LT(r.lp_iterations, cap / 2);
    if (!outside) {
      ASSERT_TRUE(r.exact);
      worst_exact = std::max(worst_exact, (VectorXd(r.achieved) - c).norm() / c.norm());
      EXPECT_LE((VectorXd(r.achieved) - c).norm(), 1e-12 * c.norm());
    } else {
      const VectorXd g = B.transpose() * (VectorXd(r.achieved) - c);
      for (int i = 0; i < n; ++i) {
        double v = 0.0;  // the KKT violation
        if (r.thrust_N(i) <= 1e-12 * p.max_thrust_N(i)) v = std::max(0.0, -g(i));
        else if (r.thrust_N(i) >= (1 - 1e-12) * p.max_thrust_N(i)) v = std::max(0.0, g(i));
        else v = std::abs(g(i));
        worst_kkt = std::max(worst_kkt, v / c.norm());
      }
    }
  }
  std::printf("12-32 thrusters: worst exact %.2e, worst KKT violation %.2e; max iterations LS %d, LP %d\n", worst_exact,
              worst_kkt, max_ls, max_lp);
  EXPECT_LE(worst_kkt, 1e-10);
}

// Fuel weights: two thrusters with the same line of action and weights 1 and 3 (as 1/q for
// q = 300 s and 100 s, say): the cheap one is used up to its P = 1 N before the dear one (closed
// form: M = 1.5 N m at 1 m per newton gives f = (1, 0.5) N, fuel 1 + 1.5 = 2.5).
TEST(ThrusterAllocation, FuelWeightsPreferTheCheaperThruster) {
  std::vector<ThrusterGeometry> set = {
      {"cheap", Vec3(0, 1, 0), Vec3(0, 0, 1), 1.0},   // torque (1, 0, 0) per newton
      {"dear", Vec3(0, 1, 0), Vec3(0, 0, 1), 2.0},
      {"back", Vec3(0, 1, 0), Vec3(0, 0, -1), 2.0},  // (-1, 0, 0)
  };
  auto p = make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque);
  p.fuel_weight(1) = 3.0;
  const auto r = allocate_thrusts(p, Vec3(1.5, 0, 0));
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.thrust_N(0), 1.0, 1e-15);
  EXPECT_NEAR(r.thrust_N(1), 0.5, 1e-15);
  EXPECT_EQ(r.thrust_N(2), 0.0);
  EXPECT_NEAR((r.achieved - Vec3(1.5, 0, 0)).norm(), 0.0, 1e-15);
  // equal weights: any split of 1.5 N between the two costs 1.5; the total is what is checked
  p.fuel_weight(1) = 1.0;
  const auto s = allocate_thrusts(p, Vec3(-1.2, 0, 0));
  EXPECT_NEAR(s.thrust_N(2), 1.2, 1e-15);
  EXPECT_NEAR(s.thrust_N.sum(), 1.2, 1e-15);
}

TEST(ThrusterAllocation, ZeroCommandFiresNothing) {
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto p = make_allocation_problem(L.thrusters, Vec3(0.1, 0.2, 0.3), AllocationAxes::TorqueAndForce);
  const auto r = allocate_thrusts(p, Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.thrust_N.sum(), 0.0);
}

TEST(ThrusterAllocation, IterationCapIsAClearError) {
  std::mt19937_64 rng(5);
  const auto set = random_layout(rng, 8);
  const auto p = make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque);
  AllocationOptions opt;
  opt.max_iterations = 1;
  expect_throw_with<std::runtime_error>([&] { allocate_thrusts(p, Vec3(40, -30, 20), Vec3::Zero(), opt); },
                                        "reached its iteration cap of 1 (8 thrusters, 3 rows)");
  opt.on_iteration_limit = IterationLimitPolicy::ReturnBest;
  const auto r = allocate_thrusts(p, Vec3(40, -30, 20), Vec3::Zero(), opt);
  EXPECT_TRUE(r.iteration_limit_hit);
  expect_within_bounds(r, p);
}

TEST(ThrusterAllocation, BadInputsAreRefusedWithAClearMessage) {
  const auto L = models::actuators::fig31_layout(kP, kL1, kL2, kL3);
  const auto p = make_allocation_problem(L.thrusters, Vec3::Zero(), AllocationAxes::Torque);
  expect_throw_with<std::invalid_argument>([&] { allocate_thrusts(p, Vec3(NAN, 0, 0)); },
                                           "control::allocate_thrusts: torque_B_Nm must be finite, got nan");
  expect_throw_with<std::invalid_argument>([&] { allocate_thrusts(p, Vec3(0, 0, INFINITY)); }, "torque_B_Nm must be finite");
  expect_throw_with<std::invalid_argument>([&] { allocate_thrusts(p, Vec3::Zero(), Vec3(1, 0, 0)); },
                                           "force_B_N must be zero for a torque-only problem");
  auto bad = p;
  bad.max_thrust_N(3) = -1.0;
  expect_throw_with<std::invalid_argument>([&] { allocate_thrusts(bad, Vec3::UnitX()); }, "max_thrust_N must be finite and > 0, got -1");
  bad = p;
  bad.fuel_weight(0) = NAN;
  expect_throw_with<std::invalid_argument>([&] { allocate_thrusts(bad, Vec3::UnitX()); }, "fuel_weight must be finite and >= 0");
  auto set = L.thrusters;
  set[4].direction_B = Vec3::Zero();
  expect_throw_with<std::invalid_argument>([&] { make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque); },
                                           "thruster 'B1a': direction_B must be a unit vector");
  set = L.thrusters;
  set[2].thrust_N = -5.0;
  expect_throw_with<std::invalid_argument>([&] { make_allocation_problem(set, Vec3::Zero(), AllocationAxes::Torque); },
                                           "thruster 'A2a': thrust_N must be finite and > 0");
  std::vector<ThrusterGeometry> many(33, L.thrusters[0]);
  expect_throw_with<std::invalid_argument>([&] { make_allocation_problem(many, Vec3::Zero(), AllocationAxes::Torque); },
                                           "at most 32 thrusters");
  // pure-couple table: a pair that is not a couple, a pair with the wrong sign
  auto pairs = L.pairs;
  pairs[0].second = 4;  // A1a with B1a: +z and +x, not antiparallel
  expect_throw_with<std::invalid_argument>([&] { make_pure_couple_table(L.thrusters, pairs); }, "not a pure couple");
  pairs = L.pairs;
  pairs[0].sign = -1;
  expect_throw_with<std::invalid_argument>([&] { make_pure_couple_table(L.thrusters, pairs); }, "is not sign * P * arm");
  const auto table = make_pure_couple_table(L.thrusters, L.pairs);
  expect_throw_with<std::invalid_argument>([&] { allocate_pure_couples(table, Vec3(0, NAN, 0)); }, "torque_B_Nm must be finite");
}

}  // namespace
}  // namespace kosmodyn::control
