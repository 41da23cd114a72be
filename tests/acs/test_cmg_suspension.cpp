// The CMG rotor on a compliant suspension in the spacecraft assembly (issue 15, G17: the elastic suspension
// of book §5.4.2, Fig. 5.18; G18: the electromagnetic bearings (5.2) with the PD/PID regulator and the
// G lambda feedforward; sim/spacecraft/spacecraft_cmg_suspension.{hpp,cpp}). Expected values: digest
// reference/book_ch5.md V3 and (5.1) (models/actuators/cmg.hpp rotor_suspension_frequencies), closed forms
// of (5.2) derived here, and the conservation of body + CMG angular momentum.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sstream>

#include "kosmodyn/models/actuators/cmg.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "kosmodyn/report/timeseries.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Vec3;
using testing::load;
using testing::RowKeeper;
using testing::spacecraft_head;

constexpr double kPi = 3.14159265358979323846;
const std::string kTight = "{method: dop853, rtol: 1e-12, atol: 1e-15}";
// A body so heavy (1e12 kg m^2) that the rotor's reaction leaves it at rest: the gimbal is a fixed base.
const std::string kHeavy = "[1e12, 1e12, 1e12]";

// One cmg about z with g_ref = x (so s = g x h = -y at beta = 0), no gimbal command, and `suspension`.
std::string one_cmg(double G, const std::string& suspension, const std::string& extra = "") {
  return "actuators:\n  - {type: cmg, name: c, momentum: " + std::to_string(G) +
         " N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]" + extra + ", suspension: " + suspension + "}\n";
}

// The mean period of the upward zero crossings of f(t) (linear interpolation between rows), and how many.
struct Crossings {
  double period = 0;
  int count = 0;
};
Crossings upward_crossings(const std::vector<double>& t, const std::vector<double>& f) {
  std::vector<double> tc;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (f[i - 1] < 0.0 && f[i] >= 0.0) tc.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-f[i - 1]) / (f[i] - f[i - 1]));
  Crossings c;
  c.count = static_cast<int>(tc.size());
  if (tc.size() >= 2) c.period = (tc.back() - tc.front()) / static_cast<double>(tc.size() - 1);
  return c;
}

// G17, V3: the elastic suspension's free response on a fixed base. rho1 = (C1/I3)^(1/2) = 10 1/s and
// nu = G/I3; the two modes of Fig. 5.18 are circular (alpha1 + j alpha2 = a exp(j w t), w = nutation, or
// exp(-j w t), precession), started here from alpha = (a, 0), alpha' = (0, w a) with the (5.1) frequency.
// The frequency measured from the simulated alpha1 (upward zero crossings over 20-50 cycles) is (5.1)'s,
// w1 = rho1 w*1, w2 = rho1 w*2 (n = 10: w*1 = 0.0990195, w*2 = 10.0990195, digest V3; n = 2: 0.414214,
// 2.414214 = sqrt(2) -+ 1), to 1e-6 relative; the mode stays circular (|alpha| constant to 1e-6): a wrong
// sign of the gyroscopic coupling would make this start a mix of both modes.
TEST(CmgSuspension, ElasticFreeResponseHasThePrecessionAndNutationFrequencies) {
  const double I3 = 0.01, C1 = 1.0, rho1 = 10.0, a = 1e-3;
  for (const double n : {10.0, 2.0}) {
    const double G = n * rho1 * I3;  // nu = G/I3 = n rho1
    const auto f = models::actuators::rotor_suspension_frequencies(n);
    if (n == 10.0) {
      EXPECT_NEAR(f.precession, 0.0990195, 1e-7);  // digest V3
      EXPECT_NEAR(f.nutation, 10.0990195, 1e-7);
    }
    for (const int mode : {0, 1}) {
      const double w = rho1 * (mode == 0 ? f.precession : f.nutation), sign = mode == 0 ? -1.0 : 1.0;
      const double period = 2 * kPi / w, t_final = (mode == 0 ? 20 : 50) * period, out = period / 200;
      char susp[256];
      std::snprintf(susp, sizeof susp, "{model: elastic, transverse_inertia: %.17g, stiffness: %.17g, initial_tilt: [%.17g, 0], initial_tilt_rate: [0, %.17g]}",
                    I3, C1, a, sign * w * a);
      auto r = load(spacecraft_head(kTight, t_final, out, kHeavy) + one_cmg(G, susp));
      RowKeeper keep(*r.system);
      testing::run(r, {&keep});
      const auto a1 = keep.series("c.tilt_gimbal"), a2 = keep.series("c.tilt_sensitivity");
      const Crossings c = upward_crossings(keep.t(), a1);
      EXPECT_GE(c.count, 19);
      EXPECT_NEAR(c.period / period, 1.0, 1e-6) << "n " << n << " mode " << mode;
      double radius_dev = 0;
      for (std::size_t i = 0; i < a1.size(); ++i) radius_dev = std::max(radius_dev, std::abs(std::hypot(a1[i], a2[i]) - a) / a);
      EXPECT_LT(radius_dev, 1e-6);
      std::printf("elastic n %.0f %s: w expected %.7f, measured %.7f rad/s (%d crossings), |alpha| dev %.1e\n", n,
                  mode == 0 ? "precession" : "nutation", w, 2 * kPi / c.period, c.count, radius_dev);
    }
  }
}

// G18, V3: the EM bearings with W = 1 (T = T0 = 0) on a fixed base oscillate at g = C/G = 10 1/s (book
// §5.5.2: G = 1000 N m s, C = 1e4 N m/rad); with the PD W = 1 + T s (T = 0.08 s, book §5.5.2's T1) the
// response alpha1 + j alpha2 = a exp(s t) has s = (-g^2 T - j g)/(1 + g^2 T^2) = -4.87805 - j 6.09756 1/s
// (from s + j g (1 + T s) = 0, the complex form of (5.2) as corrected in digest §6 item 6). Measured
// from the simulated series: the zero-crossing frequency (W = 1) and the decay rate d ln|alpha|/dt and
// the phase rate (PD) over 2 s, to 1e-6 relative.
TEST(CmgSuspension, EmBearingFreeResponseHasThePrecessionFrequencyAndThePdPole) {
  const double G = 1000.0, C = 1e4, g = C / G, a = 1e-3;
  {
    auto r = load(spacecraft_head(kTight, 20, 0.001, kHeavy) + one_cmg(G, "{model: em_bearing, stiffness: 1e4 N m/rad, initial_tilt: [1e-3, 0]}"));
    RowKeeper keep(*r.system);
    testing::run(r, {&keep});
    const Crossings c = upward_crossings(keep.t(), keep.series("c.tilt_gimbal"));
    EXPECT_GE(c.count, 30);
    EXPECT_NEAR(2 * kPi / c.period / g, 1.0, 1e-6);
    std::printf("em W = 1: g expected %.7f, measured %.7f 1/s\n", g, 2 * kPi / c.period);
  }
  const double T = 0.08, den = 1 + g * g * T * T, sigma = -g * g * T / den, omega = g / den;
  auto r = load(spacecraft_head(kTight, 2, 0.01, kHeavy) +
                one_cmg(G, "{model: em_bearing, stiffness: 1e4 N m/rad, derivative_time: 0.08 s, initial_tilt: [1e-3, 0]}"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto a1 = keep.series("c.tilt_gimbal"), a2 = keep.series("c.tilt_sensitivity");
  const std::size_t end = a1.size() - 1;
  const double t_end = keep.t()[end];
  const double sigma_meas = std::log(std::hypot(a1[end], a2[end]) / a) / t_end;
  // the phase of alpha1 + j alpha2 turns at -omega: unwrap it row by row
  double phase = 0, prev = 0;
  for (std::size_t i = 1; i <= end; ++i) {
    const double p = std::atan2(a2[i], a1[i]);
    double d = p - prev;
    while (d > kPi) d -= 2 * kPi;
    while (d < -kPi) d += 2 * kPi;
    phase += d;
    prev = p;
  }
  EXPECT_NEAR(sigma_meas / sigma, 1.0, 1e-6);
  EXPECT_NEAR(-phase / t_end / omega, 1.0, 1e-6);
  std::printf("em PD: s expected %.6f %+.6f j, measured %.6f %+.6f j\n", sigma, -omega, sigma_meas, phase / t_end);
}

// G18: the closed-loop poles of the assembly's bearing model (the Jacobian of its tilt-state derivative,
// by central differences of the system's right-hand side on a fixed base) against the closed form of (5.2):
// with z = alpha1 + j alpha2, s z = -j g W(s) z and its conjugate, so PD: s = (-g^2 T -+ j g)/(1 + g^2 T^2);
// PID (W = 1 + 1/(T0 s) + T s): the roots of (1 + j g T) s^2 + j g s + j g/T0 = 0 and their conjugates. Book
// §5.5.2's values g = 10 1/s, T = 0.08 s, T0 = 0.6 s; to 1e-7 relative.
TEST(CmgSuspension, EmBearingClosedLoopPolesMatchTheClosedFormOfEquation52) {
  const double G = 1000.0, g = 10.0, T = 0.08, T0 = 0.6;
  using C = std::complex<double>;
  const C j(0, 1);
  for (const bool pid : {false, true}) {
    const std::string susp = std::string("{model: em_bearing, stiffness: 1e4 N m/rad, derivative_time: 0.08 s") + (pid ? ", integral_time: 0.6 s}" : "}");
    auto r = load(spacecraft_head(kTight, 1, 0.5, kHeavy) + one_cmg(G, susp));
    sim::Vector x = r.loaded.job->initial_state();
    const auto off = static_cast<Eigen::Index>(r.system->layout().find("c.tilt")->offset);
    const int m = pid ? 4 : 2;  // PD: (alpha1, alpha2); the integrals are then not fed back
    Eigen::MatrixXd A(m, m);
    sim::Vector xp(x.size()), xm(x.size());
    const double h = 1e-7;
    for (int k = 0; k < m; ++k) {
      sim::Vector x1 = x, x2 = x;
      x1[off + k] += h;
      x2[off + k] -= h;
      r.system->derivatives(0.0, x1, xp);
      r.system->derivatives(0.0, x2, xm);
      A.col(k) = (xp.segment(off, m) - xm.segment(off, m)) / (2 * h);
    }
    std::vector<C> expected;
    if (!pid) {
      const double den = 1 + g * g * T * T;
      expected = {C(-g * g * T, g) / den, C(-g * g * T, -g) / den};
    } else {
      const C qa = 1.0 + j * g * T, qb = j * g, qc = j * g / T0;
      const C d = std::sqrt(qb * qb - 4.0 * qa * qc);
      for (const C s : {(-qb + d) / (2.0 * qa), (-qb - d) / (2.0 * qa)}) {
        expected.push_back(s);
        expected.push_back(std::conj(s));
      }
    }
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    ASSERT_EQ(static_cast<std::size_t>(ev.size()), expected.size());
    for (const C s : expected) {
      double best = 1e300;
      for (int k = 0; k < ev.size(); ++k) best = std::min(best, std::abs(ev[k] - s));
      EXPECT_LT(best / std::abs(s), 1e-7) << (pid ? "PID " : "PD ") << s;
      std::printf("em %s pole %.6f %+.6f j: nearest assembly eigenvalue off by %.1e\n", pid ? "PID" : "PD", s.real(), s.imag(), best);
    }
  }
}

// G17/G18 on a fixed base with a constant gimbal rate lambda (ideal drive): the suspension carries the
// precession torque. Elastic with a damper D = G (its precession mode then decays at (C1/G)(D/G)/(1 + D^2/G^2)
// = 0.5 1/s) settles where C1 alpha2 = G lambda, alpha1 = 0 (the steady state
// of Fig. 5.18's equations with the nu beta' term), and then the torque on the body is the rigid CMG's
// -lambda h x G g (to 1e-6 relative); the EM bearings with the feedforward G lambda and beta' = lambda keep
// alpha1 = alpha2 = 0 (book §5.4.3: the feedforward "prevents excessive rotor deflection").
TEST(CmgSuspension, TheSuspensionCarriesThePrecessionTorqueAndTheFeedforwardCancelsIt) {
  const double G = 1.0, C1 = 1.0, lam = 0.1;
  const std::string profile = "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n";
  auto r = load(spacecraft_head(kTight, 60, 0.5, kHeavy) +
                one_cmg(G, "{model: elastic, transverse_inertia: 0.01, stiffness: 1, damping: 1}", ", command: p.value") + profile);
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const double a1 = keep.series("c.tilt_gimbal").back(), a2 = keep.series("c.tilt_sensitivity").back();
  EXPECT_NEAR(a2, G * lam / C1, 1e-6 * G * lam / C1);
  EXPECT_NEAR(a1, 0.0, 1e-6 * G * lam / C1);
  const double beta = r.system->cmg_angle_rad(keep.x().back(), 0);
  const Vec3 gdir(std::cos(beta), std::sin(beta), 0.0);
  const Vec3 rigid = -lam * G * Vec3::UnitZ().cross(gdir);
  const Vec3 tq(keep.series("torque.cmgs_B.x").back(), keep.series("torque.cmgs_B.y").back(), keep.series("torque.cmgs_B.z").back());
  EXPECT_LT((tq - rigid).norm() / rigid.norm(), 1e-6);
  std::printf("elastic steady state: alpha2 %.9f (G lambda/C1 %.9f), alpha1 %.1e\n", a2, G * lam / C1, a1);

  auto e = load(spacecraft_head(kTight, 20, 0.5, kHeavy) +
                one_cmg(1000.0, "{model: em_bearing, stiffness: 1e4, derivative_time: 0.08 s, integral_time: 0.6 s}", ", command: p.value") + profile);
  RowKeeper ke(*e.system);
  testing::run(e, {&ke});
  double peak = 0;
  for (const auto& s : {ke.series("c.tilt_gimbal"), ke.series("c.tilt_sensitivity")})
    for (const double v : s) peak = std::max(peak, std::abs(v));
  // zero but for the heavy body's own rate: it turns at |w| <= G lambda t/J = 2e-9 rad/s, which the rotor
  // follows with alpha ~ |w|/g = 2e-10 rad (without the feedforward alpha2 would be lambda/g = 1e-2 rad)
  EXPECT_LT(peak, 1e-9);
  std::printf("em bearing with feedforward: peak tilt %.1e rad\n", peak);
}

// Body + CMG angular momentum C_IB (J w + sum h_r + sum I_g beta' h) is conserved to 1e-12 relative with no
// external torque, during gimbal slews (staircase rate commands) on a turning body, with three suspended
// rotors: elastic (damped) on the ideal drive, em_bearing PID on the rate loop (I_g = 0.5; beta' != lambda
// in the transients excites the bearings), elastic on the book's drive (its load the suspension's reaction;
// friction off as in CmgDrive.GimbalInertiaConservesBodyAndCmgMomentum). The tilts are not negligible and
// the rotors' momenta leave their nominal G g.
TEST(CmgSuspension, BodyAndTiltedRotorMomentumIsConservedDuringAGimbalSlew) {
  std::string text = spacecraft_head("{method: dop853, rtol: 1e-13, atol: 1e-15}", 30, 0.05, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]",
                                     "[0.02, -0.01, 0.03]") +
                     "actuators:\n"
                     "  - {type: cmg, name: c1, momentum: 5 N m s, gimbal_axis: [1, 1, 1], spin_ref: [-1, 1, 0], command: p0.value, "
                     "suspension: {model: elastic, transverse_inertia: 0.05, stiffness: 200, damping: 0.05, initial_tilt: [1e-3, -2e-3]}}\n"
                     "  - {type: cmg, name: c2, momentum: 5 N m s, gimbal_axis: [-1, 1, 1], spin_ref: [-1, -1, 0], command: p1.value, "
                     "gimbal_inertia: 0.5, drive: {model: rate_loop, time_constant: 0.2 s}, "
                     "suspension: {model: em_bearing, stiffness: 500, derivative_time: 0.08 s, integral_time: 0.6 s}}\n"
                     "  - {type: cmg, name: c3, momentum: 5 N m s, gimbal_axis: [-1, -1, 1], spin_ref: [1, -1, 0], command: p2.value, "
                     "gimbal_inertia: 0.5, drive: {model: book, motor_friction: 0, gimbal_friction: 0}, "
                     "suspension: {model: elastic, transverse_inertia: 0.05, stiffness: 200}}\n"
                     "flight_software:\n"
                     "  - {type: command_profile, name: p0, unit: rad/s, initial: 0.1, step_time: 0, step_times: [10, 20], step_values: [0.15, -0.05]}\n"
                     "  - {type: command_profile, name: p1, unit: rad/s, initial: -0.05, step_time: 0, step_times: [12, 22], step_values: [0.18, -0.1]}\n"
                     "  - {type: command_profile, name: p2, unit: rad/s, initial: 0.2, step_time: 0, step_times: [8, 18], step_values: [0.0, -0.2]}\n";
  auto r = load(text);
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0, tilt = 0, off_nominal = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    dH = std::max(dH, (r.system->attitude_momentum_I(xs[i]) - H0).norm());
    for (const char* n : {"c1", "c2", "c3"})
      for (const char* a : {".tilt_gimbal", ".tilt_sensitivity"}) tilt = std::max(tilt, std::abs(keep.series(std::string(n) + a)[i]));
  }
  // each rotor's momentum <name>.momentum_B against the rigid rotor's G g(beta): the tilt moves it
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string n = "c" + std::to_string(k + 1);
    const auto hx = keep.series(n + ".momentum_B.x"), hy = keep.series(n + ".momentum_B.y"), hz = keep.series(n + ".momentum_B.z");
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const Vec3 rigid = models::actuators::cmg_momentum_B(r.system->model().cmgs[k].params, r.system->cmg_angle_rad(xs[i], k));
      off_nominal = std::max(off_nominal, (Vec3(hx[i], hy[i], hz[i]) - rigid).norm() / 5.0);
    }
  }
  EXPECT_GT(off_nominal, 1e-3);
  for (const char* n : {"c1", "c2", "c3"}) {
    double m = 0;
    for (const char* a : {".tilt_gimbal", ".tilt_sensitivity"})
      for (const double v : keep.series(std::string(n) + a)) m = std::max(m, std::abs(v));
    std::printf("  %s: max tilt %.2e rad\n", n, m);
  }
  EXPECT_GT(tilt, 1e-3);
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  std::printf("suspended slew: max tilt %.2e rad, max |h_r - G g|/G %.2e, dH/H %.2e\n", tilt, off_nominal, dH / H0.norm());
}

// Option off: a cmg without `suspension` (or with model: rigid) has no tilt states or signals, and the
// run is the same to the bit; no shipped CMG scenario has a tilt state unless it asks for a suspension.
TEST(CmgSuspension, RigidRotorAddsNoStatesAndChangesNothing) {
  const std::string head = spacecraft_head(kTight, 10, 0.5, "[30, 40, 50]", "[0, 0, 0]", "[0.02, -0.01, 0.03]");
  const std::string fs = "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n";
  const std::string cmg = "actuators:\n  - {type: cmg, name: c, momentum: 5 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: p.value";
  auto plain = load(head + cmg + "}\n" + fs);
  auto rigid = load(head + cmg + ", suspension: {model: rigid}}\n" + fs);
  auto elastic = load(head + cmg + ", suspension: {model: elastic, transverse_inertia: 0.05, stiffness: 200}}\n" + fs);
  EXPECT_EQ(plain.system->layout().size(), rigid.system->layout().size());
  EXPECT_EQ(elastic.system->layout().size(), plain.system->layout().size() + 4);
  EXPECT_FALSE(plain.system->layout().find("c.tilt").has_value());
  EXPECT_EQ(plain.system->signals().size(), rigid.system->signals().size());
  EXPECT_EQ(elastic.system->signals().size(), plain.system->signals().size() + 2);
  RowKeeper kp(*plain.system), kr(*rigid.system);
  testing::run(plain, {&kp});
  testing::run(rigid, {&kr});
  ASSERT_EQ(kp.x().size(), kr.x().size());
  for (std::size_t i = 0; i < kp.x().size(); ++i) EXPECT_EQ(kp.x()[i], kr.x()[i]);
  for (const char* name : {"cmg_pair_slew.yaml", "cmg_pyramid_slew.yaml", "cmg_three_parallel.yaml", "cmg_two_pair_slew.yaml"}) {
    auto r = load(testing::scenario_text(name));
    for (std::size_t k = 0; k < r.system->model().cmgs.size(); ++k) {
      EXPECT_FALSE(r.system->layout().find(r.system->model().cmgs[k].name + ".tilt").has_value()) << name;
      EXPECT_EQ(r.system->model().cmgs[k].suspension.model, sim::spacecraft::CmgComponent::SuspensionModel::Rigid) << name;
    }
  }
}

// The loader names the file, the key and what it expected for a bad suspension.
TEST(CmgSuspension, BadSuspensionKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.01}", 1, 0.5, "[300, 400, 500]");
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what, true); };
  const std::string a = "actuators:\n  - {type: cmg, name: a, momentum: 10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]";
  fails_with(a + ", suspension: {model: elastic, transverse_inertia: 0.01}}\n", "suspension: expected a `stiffness`");
  fails_with(a + ", suspension: {model: elastic, stiffness: 1}}\n", "a `transverse_inertia`");
  fails_with(a + ", suspension: {model: magnetic, stiffness: 1}}\n", "suspension.model");
  fails_with(a + ", suspension: {model: elastic, transverse_inertia: 0.01, stiffness: -1}}\n", "suspension.stiffness");
  fails_with(a + ", suspension: {model: elastic, transverse_inertia: 0.01, stiffness: 1 N m}}\n", "suspension.stiffness");
  fails_with(a + ", suspension: {model: elastic, transverse_inertia: 0.01, stiffness: 1, initial_tilt: [1e-3]}}\n", "two angles");
  fails_with(a + ", suspension: {model: elastic, transverse_inertia: 0.01, stiffness: 1, derivative_time: 0.1 s}}\n", "suspension.derivative_time");
  fails_with(a + ", suspension: {model: em_bearing, stiffness: 1e3, transverse_inertia: 0.01}}\n", "suspension.transverse_inertia");
  fails_with(a + ", suspension: {model: em_bearing, stiffness: 1e3, damping: 0.01}}\n", "suspension.damping");
  fails_with(a + ", suspension: {model: em_bearing, stiffness: 1e3, initial_tilt_rate: [0, 0]}}\n", "suspension.initial_tilt_rate");
  fails_with(a + ", suspension: {model: em_bearing, stiffness: 1e3, integral_time: -1 s}}\n", "suspension.integral_time");
  fails_with(a + ", suspension: {stiffness: 1e3}}\n", "model: elastic or em_bearing");
  fails_with(a + ", inner_gimbal: {axis: [0, 1, 0]}, suspension: {model: em_bearing, stiffness: 1e3}}\n", "a single-gimbal CMG");
  fails_with("actuators:\n  - {type: cmg, name: a, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], rotor: {inertia: 0.1, speed_reference: 100 rad/s, "
             "max_torque: 0.1}, suspension: {model: em_bearing, stiffness: 1e3}}\n",
             "a constant-speed rotor");
}

// The body's own rotation (the base-motion terms of the rotor equations): a heavy body turning at a constant
// w = (0.01, 0.02, 0.03) rad/s carries a gimbal held at beta = 0.4 rad; once the damped elastic rotor has
// settled, its momentum h_r is constant in body axes, so Euler's law for the rotor alone says the
// suspension's torque on it is d h_r/dt|inertial = w x h_r: -C1 (alpha1 h + alpha2 s) = the (h, s) part of
// w x h_r (h_r from the recorded <name>.momentum_B), to 1e-9 relative. The EM bearings with the PID regulator
// take the same load with no steady tilt (the integral action: alpha -> 0, to 1e-9 of w G/C).
TEST(CmgSuspension, OnATurningBodyTheSuspensionSuppliesWCrossHr) {
  const Vec3 w(0.01, 0.02, 0.03);
  const std::string head = spacecraft_head(kTight, 80, 0.5, kHeavy, "[0, 0, 0]", "[0.01, 0.02, 0.03]");
  auto r = load(head + one_cmg(1.0, "{model: elastic, transverse_inertia: 0.01, stiffness: 1, damping: 1}", ", initial_angle: 0.4 rad"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const double beta = 0.4, C1 = 1.0;
  const Vec3 h = Vec3::UnitZ(), g(std::cos(beta), std::sin(beta), 0.0), s = g.cross(h);
  const double a1 = keep.series("c.tilt_gimbal").back(), a2 = keep.series("c.tilt_sensitivity").back();
  const Vec3 hr(keep.series("c.momentum_B.x").back(), keep.series("c.momentum_B.y").back(), keep.series("c.momentum_B.z").back());
  const Vec3 rate = w.cross(hr);
  EXPECT_NEAR(-C1 * a1, rate.dot(h), 1e-9 * rate.norm());
  EXPECT_NEAR(-C1 * a2, rate.dot(s), 1e-9 * rate.norm());
  EXPECT_GT(std::abs(a1), 1e-3);  // G |w.s|/C1 = 0.022: a real deflection
  std::printf("turning body: -C1 alpha = (%.9f, %.9f), (w x h_r).(h, s) = (%.9f, %.9f)\n", -C1 * a1, -C1 * a2, rate.dot(h), rate.dot(s));

  auto e = load(head + one_cmg(1000.0, "{model: em_bearing, stiffness: 1e4, derivative_time: 0.08 s, integral_time: 0.6 s}", ", initial_angle: 0.4 rad"));
  RowKeeper ke(*e.system);
  testing::run(e, {&ke});
  const double scale = w.norm() * 1000.0 / 1e4;
  EXPECT_LT(std::abs(ke.series("c.tilt_gimbal").back()), 1e-9 * scale);
  EXPECT_LT(std::abs(ke.series("c.tilt_sensitivity").back()), 1e-9 * scale);
  double peak = 0;
  for (const double v : ke.series("c.tilt_gimbal")) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 0.1 * scale);  // it did deflect before the integrators took the load
}

// The shipped scenario (scenarios/acs/cmg_rotor_suspension.yaml): the pair's 20 deg slew with one rotor on the
// stiff elastic suspension and one on the EM bearings runs, keeps body + CMG momentum to 1e-12 relative, the
// tilts stay below 1e-3 rad (the book's "<= 5e-4 rad" scale for the EM suspension, §5.5.2) and settle with the
// slew, and the elastic rotor's tilt about the sensitivity axis carries the precession torque: C1 alpha2 =
// G (beta' + w_z), the least-squares ratio over the run 1 to 1 %.
TEST(CmgSuspension, TheShippedScenarioSlewsWithTheSuspendedRotors) {
  auto r = load(testing::scenario_text("cmg_rotor_suspension.yaml"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0;
  for (const auto& x : xs) dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
  EXPECT_LT(dH / H0.norm(), 1e-12);
  const auto rate = keep.series("g1.rate"), a2 = keep.series("g1.tilt_sensitivity");
  std::size_t k = 0;
  for (std::size_t i = 0; i < rate.size(); ++i)
    if (std::abs(rate[i]) > std::abs(rate[k])) k = i;
  // the least-squares ratio of C1 alpha2 to G (beta' + w_z) over the run (the held rate steps at every 0.1 s
  // tick and rings the precession mode for ~1 s, which the fit averages out; the body's w_z adds to beta')
  const auto wz = keep.series("w_B.z");
  double spring = 0, precession = 0;
  for (std::size_t i = 0; i < rate.size(); ++i) {
    const double p = 100.0 * (rate[i] + wz[i]);
    spring += 5000.0 * a2[i] * p;
    precession += p * p;
  }
  EXPECT_NEAR(spring / precession, 1.0, 0.01);
  double peak = 0;
  for (const char* n : {"g1.tilt_gimbal", "g1.tilt_sensitivity", "g2.tilt_gimbal", "g2.tilt_sensitivity"}) {
    const auto v = keep.series(n);
    for (const double x : v) peak = std::max(peak, std::abs(x));
    EXPECT_LT(std::abs(v.back()), 1e-8) << n;
  }
  EXPECT_LT(peak, 1e-3);
  EXPECT_LT(std::abs(keep.series("pd.error_B.x").back()), 1e-6);
  std::printf("shipped scenario: dH/H %.1e, peak tilt %.2e rad, C1 alpha2 / G (beta' + w_z) fitted %.4f, max beta' %.4f rad/s\n",
              dH / H0.norm(), peak, spring / precession, rate[k]);
}


// The report's attitude section plots each suspended rotor's tilt (report/attitude.cpp, `cmg_rotor_tilt`, in
// mrad): a CMG is a `<name>.angle` with a `<name>.momentum_B.x`; a rigid CMG adds nothing to the plot.
TEST(CmgSuspension, TheReportPlotsTheRotorTilt) {
  std::istringstream in(
      "t [s],q_BI.q0 [1],c1.angle [rad],c1.rate [rad/s],c1.momentum_B.x [N m s],c1.tilt_gimbal [rad],c1.tilt_sensitivity [rad],"
      "c2.angle [rad],c2.rate [rad/s],c2.momentum_B.x [N m s]\n0,1,0,0,1,1e-4,2e-4,0,0,1\n1,1,0,0,1,1e-4,2e-4,0,0,1\n");
  const report::TimeSeries ts = report::parse_timeseries_csv(in, "run/timeseries.csv");
  const nlohmann::ordered_json summary = nlohmann::ordered_json::parse(R"({"scenario": {"kind": "spacecraft", "name": "t"}, "results": {}})");
  const auto sec = report::extract_attitude(ts, &summary, 100);
  ASSERT_TRUE(sec.has_value());
  const report::AttitudePlot* tilt = nullptr;
  for (const auto& p : sec->plots)
    if (p.id == "cmg_rotor_tilt") tilt = &p;
  ASSERT_NE(tilt, nullptr);
  ASSERT_EQ(tilt->columns.size(), 2u);
  EXPECT_EQ(ts.columns[tilt->columns[0]].name, "c1.tilt_gimbal");
  EXPECT_EQ(ts.columns[tilt->columns[1]].name, "c1.tilt_sensitivity");
  EXPECT_EQ(tilt->display_unit, "mrad");
  EXPECT_DOUBLE_EQ(tilt->display_factor, 1e3);
}

}  // namespace
}  // namespace kosmodyn
