// Magnetorquers and the magnetic flight software in the spacecraft assembly (issue 16): the torque
// M = P x B against the environment's field and the residual-dipole disturbance, the coils'
// saturation against the model's allocate_dipole, B-dot detumbling from tip-off rates to twice the
// orbital rate (the bound argued in tests/unloading/test_magnetic_unloading.cpp), the day of
// magnetic unloading against the closed-form growth of the wheels' momentum without it, and the
// loader's messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/models/actuators/magnetorquer.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;
using testing::scenario_text;

using testing::load;
using testing::RowKeeper;
namespace act = models::actuators;
using math::Mat3;
using math::Vec3;
constexpr double kPi = 3.14159265358979323846;

/// A small spacecraft in a 700 km polar orbit, no disturbance torque unless `disturbances` says so.
std::string leo_head(double t_final, double output, const std::string& rate, const std::string& disturbances = "{gravity_gradient: false}",
                     const std::string& spacecraft_extra = "", double base_period = 1.0) {
  return "name: t\nkind: spacecraft\nintegrator: {method: rk4, fixed_step: " + std::to_string(base_period) + "}\nrun: {t_final: " +
         std::to_string(t_final) + ", output_interval: " + std::to_string(output) +
         "}\nepoch: 2026-03-20T00:00:00Z\nconstants: modern\norbit: {altitude: 700 km, inclination: 80 deg, j2: false}\n"
         "spacecraft: {mass: 30 kg, moments_of_inertia: [10, 12, 15]" + spacecraft_extra + "}\nattitude: {reference: inertial, angles: [10 deg, 20 deg, 30 deg], rate: " +
         rate + "}\ndisturbances: " + disturbances + "\nclock: {base_period: " + std::to_string(base_period) + "}\nenergy_accounting: false\n";
}

Vec3 series3(const RowKeeper& rows, const std::string& name, std::size_t i) {
  return {rows.series(name + ".x")[i], rows.series(name + ".y")[i], rows.series(name + ".z")[i]};
}

using testing::replace_once;

// ---- the torque ------------------------------------------------------------------------------------

// A residual dipole P on the magnetorquer and the same P as the spacecraft's residual dipole (the
// disturbance of book §2.8.3, models/disturbances/magnetic.hpp) give the same torque P x B, and
// it is the one the body turns with: w_dot = J^-1 (M - w x J w) to rounding (1e-12 relative).
// Without the disturbance, the magnetorquer evaluates the field itself (the tilted dipole with its
// axis computed once): it must equal P x B_B with the environment's B_B signal (a full sample at
// the output) to 1e-12 relative, and have no part along B.
TEST(Magnetorquers, TheTorqueIsTheDipoleCrossTheEnvironmentsFieldAndTurnsTheBody) {
  const Vec3 P(0.3, -0.2, 0.5);
  const std::string mtq = "actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 1 A m^2, residual_dipole: [0.3, -0.2, 0.5]}\n";
  for (const bool with_disturbance : {true, false}) {
    auto r = load(leo_head(3000, 100, "[0.5 deg/s, -0.3 deg/s, 0.2 deg/s]",
                           with_disturbance ? "{gravity_gradient: false, magnetic: true}" : "{gravity_gradient: false}",
                           with_disturbance ? ", residual_dipole: [0.3, -0.2, 0.5]" : "") +
                  mtq);
    EXPECT_FALSE(r.system->has_invariants());  // an external torque
    RowKeeper rows(*r.system);
    run(r, {&rows});
    const Mat3 J = r.system->model().base.rigid.J_B;
    double worst_cross = 0.0, worst_parallel = 0.0, worst_same = 0.0, worst_wdot = 0.0;
    for (std::size_t i = 0; i < rows.t().size(); ++i) {
      const Vec3 B = series3(rows, "B_B", i), M = series3(rows, "torque.magnetorquers_B", i);
      const double scale = P.norm() * B.norm();
      ASSERT_GT(B.norm(), 1e-6);
      worst_cross = std::max(worst_cross, (M - P.cross(B)).norm() / scale);
      worst_parallel = std::max(worst_parallel, std::abs(M.dot(B)) / (scale * B.norm()));
      EXPECT_EQ(series3(rows, "dipole.magnetorquers_B", i), P);
      // the body's angular acceleration with this torque (and the disturbance's when it is on)
      sim::spacecraft::SpacecraftEvaluation e;
      std::vector<sim::spacecraft::WheelEvaluation> we;
      r.system->evaluate(rows.t()[i], rows.x()[i], e, we);
      const Vec3 M_total = e.magnetorquer_torque_B + e.disturbance.total_B;
      worst_wdot = std::max(worst_wdot, (J * e.w_dot_B - (M_total - e.w_B.cross(J * e.w_B))).norm() / scale);
      if (with_disturbance) worst_same = std::max(worst_same, (M - series3(rows, "torque.magnetic_B", i)).norm() / scale);
    }
    EXPECT_LT(worst_cross, 1e-12);
    EXPECT_LT(worst_parallel, 1e-12);
    EXPECT_LT(worst_wdot, 1e-12);
    EXPECT_LT(worst_same, 1e-12);
    std::printf("residual dipole (%s): |M - P x B|/(|P||B|) %.2e, |M.B|/(|P||B|^2) %.2e, w_dot %.2e%s\n",
                with_disturbance ? "with the disturbance" : "field evaluated by the magnetorquer", worst_cross, worst_parallel, worst_wdot,
                with_disturbance ? (", vs the disturbance " + std::to_string(worst_same)).c_str() : "");
  }
}

// A commanded dipole (B-dot on the rates, changing at every tick): the torque is the acting
// dipole cross the field at every output, and perpendicular to it.
TEST(Magnetorquers, ACommandedDipoleGivesPCrossBAtEveryOutput) {
  auto r = load(leo_head(2000, 10, "[2 deg/s, -1 deg/s, 1.5 deg/s]") +
                "actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 0.5 A m^2, command: bdot.dipole_B}\n"
                "sensors: [{type: truth, name: truth}]\n"
                "flight_software:\n  - {type: bdot, name: bdot, derivative: rate, field: truth.B_B, rate: truth.w_B}\n");
  RowKeeper rows(*r.system);
  run(r, {&rows});
  double worst = 0.0, worst_parallel = 0.0, largest = 0.0;
  for (std::size_t i = 1; i < rows.t().size(); ++i) {
    const Vec3 B = series3(rows, "B_B", i), P = series3(rows, "dipole.magnetorquers_B", i), M = series3(rows, "torque.magnetorquers_B", i);
    EXPECT_EQ(P, series3(rows, "mtq.dipole_B", i));  // no residual: the coils' dipole is all of it
    const double scale = P.norm() * B.norm();
    largest = std::max(largest, P.norm());
    if (scale == 0.0) continue;
    worst = std::max(worst, (M - P.cross(B)).norm() / scale);
    worst_parallel = std::max(worst_parallel, std::abs(M.dot(B)) / (scale * B.norm()));
  }
  EXPECT_GT(largest, 0.1);  // the coils did work
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_parallel, 1e-12);
}

// ---- saturation --------------------------------------------------------------------------------------

// Four skewed coils with unequal limits, B-dot asking for far more than they have: at every output
// the coils' moments are those of models::actuators::allocate_dipole for the commanded dipole (the
// minimum-norm split scaled as a whole, 1e-12 relative), within their limits, the worst coil at
// its limit, the dipole along the command. One coil with a per-coil command is clipped alone.
TEST(Magnetorquers, ACommandBeyondTheLimitsIsScaledAsTheModelDoesAndAPerCoilCommandIsClipped) {
  auto r = load(leo_head(1500, 10, "[3 deg/s, -2 deg/s, 2 deg/s]") +
                "actuators:\n  - type: magnetorquer\n    name: mtq\n    command: bdot.dipole_B\n    coils:\n"
                "      - {axis: [1, 0, 0], max_dipole: 0.2 A m^2}\n      - {axis: [0, 1, 0], max_dipole: 0.3 A m^2}\n"
                "      - {axis: [0, 0, 1], max_dipole: 0.25 A m^2}\n      - {name: skew, axis: [1, 1, 1], max_dipole: 0.1 A m^2}\n"
                "  - {type: magnetorquer, name: one, max_dipole: 0.05 A m^2, coils: [{axis: [0, 1, 0]}], command_kind: per_coil, command: \"bdot.dipole_B[1]\"}\n"
                "sensors: [{type: truth, name: truth}]\n"
                "flight_software:\n  - {type: bdot, name: bdot, gain: 1 N m s, derivative: rate, field: truth.B_B, rate: truth.w_B}\n");
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const act::MagnetorquerSet& set = r.system->model().magnetorquers[0].coils;
  ASSERT_EQ(set.coils.size(), 4u);
  EXPECT_EQ(set.coils[3].name, "skew");
  EXPECT_NEAR(set.coils[3].axis_B.norm(), 1.0, 1e-15);
  int saturated = 0, clipped = 0;
  for (std::size_t i = 1; i < rows.t().size(); ++i) {
    const Vec3 cmd = series3(rows, "mtq.commanded_dipole_B", i);
    Eigen::VectorXd m(4);
    for (int k = 0; k < 4; ++k) m[k] = rows.series("mtq.moment[" + std::to_string(k) + "]")[i];
    const act::DipoleAllocation want = act::allocate_dipole(set, cmd);
    const double lim = 0.3;
    EXPECT_LT((m - want.moments_Am2).norm(), 1e-12 * lim) << "t = " << rows.t()[i];
    double worst_ratio = 0.0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LE(std::abs(m[k]), set.coils[static_cast<std::size_t>(k)].max_dipole_Am2 * (1 + 1e-14));
      worst_ratio = std::max(worst_ratio, std::abs(m[k]) / set.coils[static_cast<std::size_t>(k)].max_dipole_Am2);
    }
    const bool sat = rows.series("mtq.saturated")[i] != 0.0;
    EXPECT_EQ(sat, want.saturated);
    if (sat) {
      ++saturated;
      EXPECT_NEAR(worst_ratio, 1.0, 1e-12);
      const Vec3 P = series3(rows, "mtq.dipole_B", i);
      EXPECT_LT(P.cross(cmd).norm(), 1e-12 * P.norm() * cmd.norm());  // the direction is kept
      EXPECT_GT(P.dot(cmd), 0.0);
    }
    // the single coil: its own command clipped to +-0.05
    const double c1 = rows.series("one.commanded_dipole_B.y")[i], m1 = rows.series("one.moment[0]")[i];
    EXPECT_EQ(m1, std::clamp(c1, -0.05, 0.05));
    if (std::abs(c1) > 0.05) {
      ++clipped;
      EXPECT_EQ(rows.series("one.saturated")[i], 1.0);
    }
  }
  EXPECT_GT(saturated, 50);  // the test covers the scaled case
  EXPECT_GT(clipped, 50);
}

// ---- B-dot detumbling -------------------------------------------------------------------------------

struct Orbit {
  double w0 = 0, T = 0;
  Vec3 normal_I = Vec3::UnitZ();
};
Orbit orbit_of(const RowKeeper& rows, double mu) {
  const Vec3 r = series3(rows, "r_I", 0), v = series3(rows, "v_I", 0);
  const double a = 1.0 / (2.0 / r.norm() - v.squaredNorm() / mu);
  Orbit o;
  o.w0 = std::sqrt(mu / (a * a * a));
  o.T = 2.0 * kPi / o.w0;
  o.normal_I = r.cross(v).normalized();
  return o;
}

struct Detumbling {
  std::vector<double> orbit_energy;  ///< the rotational energy at each whole orbit
  int falling_checked = 0;
  double mean_rate_w0 = 0, mean_axis_cosine = 0;
};
Detumbling detumbling_of(testing::LoadedRun& r) {
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const Orbit o = orbit_of(rows, r.system->model().base.environment.body.mu_m3_s2);
  Detumbling d;
  const std::vector<double> E = rows.series("kinetic_energy"), t = rows.t();
  const int orbits = static_cast<int>(t.back() / o.T);
  for (int n = 0; n <= orbits; ++n) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::abs(t[i] - n * o.T) < std::abs(t[best] - n * o.T)) best = i;
    d.orbit_energy.push_back(E[best]);
  }
  // the energy of a spin at 2 omega0 about the major axis (15 kg m^2)
  const double final_energy = 0.5 * 15.0 * std::pow(2.0 * o.w0, 2);
  for (std::size_t k = 1; k < d.orbit_energy.size(); ++k) {
    if (d.orbit_energy[k - 1] > 10.0 * final_energy) {
      EXPECT_LT(d.orbit_energy[k], d.orbit_energy[k - 1]) << "orbit " << k;
      ++d.falling_checked;
    }
  }
  // the last whole orbit
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < (orbits - 1) * o.T || t[i] > orbits * o.T) continue;
    const Vec3 w = series3(rows, "w_B", i);
    const math::Quat q{rows.series("q_BI.q0")[i], rows.series("q_BI.q1")[i], rows.series("q_BI.q2")[i], rows.series("q_BI.q3")[i]};
    const Mat3 C_BI = math::dcm_from_quat(q);
    d.mean_rate_w0 += w.norm() / o.w0;
    d.mean_axis_cosine += std::abs((C_BI.transpose() * w).normalized().dot(o.normal_I));
    ++count;
  }
  d.mean_rate_w0 /= count;
  d.mean_axis_cosine /= count;
  return d;
}

// The shipped scenario (a magnetometer with 5 nT noise, the tilted dipole turning with the Earth,
// 3 A m^2 coils saturated for the first orbits): the energy falls orbit by orbit while the body
// tumbles, and over the last orbit the body turns at 2 omega0 about the orbit normal. Tolerance
// 0.08 omega0: the 0.05 of the aligned dipole (the bounded lag, tests/unloading) plus the tilted
// axis's own motion, the dipole turning with the Earth on its 11.5 deg cone: up to
// 2 sin(11.5 deg) Omega_E/omega0 = 0.028 omega0 on this orbit. With the aligned dipole (and the
// truth's field) the tolerance is the aligned dipole's 0.05.
TEST(BdotInTheAssembly, TheShippedScenarioDetumblesOrbitByOrbitToTwiceTheOrbitalRate) {
  const std::string text = scenario_text("bdot_detumble.yaml");
  {
    auto r = load(text);
    const Detumbling d = detumbling_of(r);
    EXPECT_GE(d.falling_checked, 2);  // the tumbling phase spans two orbits
    EXPECT_LT(d.orbit_energy.back(), 0.002 * d.orbit_energy.front());
    EXPECT_NEAR(d.mean_rate_w0, 2.0, 0.08);
    EXPECT_GT(d.mean_axis_cosine, std::cos(15.0 * kPi / 180.0));
    EXPECT_GT(r.system->magnetorquer_record(0).saturated_latches, 1000);
    std::printf("B-dot (shipped, tilted dipole, magnetometer): energy %.4g -> %.4g J (falling over %d orbits), mean rate over the last orbit %.4f omega0,"
                " axis cosine %.4f\n",
                d.orbit_energy.front(), d.orbit_energy.back(), d.falling_checked, d.mean_rate_w0, d.mean_axis_cosine);
  }
  {
    auto r = load(replace_once(replace_once(text, "  j2: false\n", "  j2: false\nenvironment: {field: {model: aligned_dipole}}\n"), "field: mag.B_B",
                               "field: truth.B_B"));
    const Detumbling d = detumbling_of(r);
    EXPECT_GE(d.falling_checked, 2);
    EXPECT_NEAR(d.mean_rate_w0, 2.0, 0.05);
    EXPECT_GT(d.mean_axis_cosine, std::cos(15.0 * kPi / 180.0));
    std::printf("B-dot (aligned dipole, truth): energy %.4g -> %.4g J, mean rate over the last orbit %.4f omega0, axis cosine %.4f\n",
                d.orbit_energy.front(), d.orbit_energy.back(), d.mean_rate_w0, d.mean_axis_cosine);
  }
}

// ---- magnetic unloading over a day --------------------------------------------------------------------

// The shipped day: a constant body torque M_c (5e-5 N m about z) and the gravity gradient of the
// held attitude, M_gg = 3 mu/r^3 r_B x J r_B (book §2.8.1), both constant in the body held in
// F_orb-A. Without unloading the wheels' momentum along the orbit normal n grows as
// n . (M_c + M_gg) T (n . k_c changes only by the torque's n component; the in-plane parts turn
// with the body and stay bounded by |M|/omega0 ~ 0.05 N m s; the capture from the initial offset
// exchanges J dw ~ 0.04 N m s): tolerance 0.1 N m s of 4.3. With the cross-product law the
// momentum stays bounded: its steady state along n is |M|/c = 0.057 N m s (B nearly in the orbit
// plane of this near-polar orbit; less of B across n makes it larger): below 0.1 N m s from the
// second orbit on, and 0 < energy of the coils.
TEST(MagneticUnloadingInTheAssembly, TheDayKeepsTheWheelMomentumBoundedAndWithoutItItGrowsAsTheTorqueSays) {
  const std::string text = scenario_text("magnetic_unloading_day.yaml");
  auto h_series = [](testing::LoadedRun& r, RowKeeper& rows) {
    run(r, {&rows});
    std::vector<Vec3> h;
    for (std::size_t i = 0; i < rows.t().size(); ++i) h.push_back(series3(rows, "h_wheels_B", i));
    return h;
  };
  auto with = load(text);
  RowKeeper rows_with(*with.system);
  const std::vector<Vec3> h_with = h_series(with, rows_with);
  auto without = load(replace_once(text, ", command: unload.dipole_B", ""));
  RowKeeper rows_without(*without.system);
  const std::vector<Vec3> h_without = h_series(without, rows_without);

  // the closed form of the growth without unloading
  const auto& model = without.system->model();
  const double mu = model.base.environment.body.mu_m3_s2;
  const Vec3 r0 = series3(rows_without, "r_I", 0), v0 = series3(rows_without, "v_I", 0);
  const Mat3 C_AI = models::orbit::book_a_from_inertial(r0, v0);  // the held attitude: target angles 0
  const Vec3 r_B = C_AI * r0.normalized(), n_B = C_AI * r0.cross(v0).normalized();
  const Mat3& J = model.base.rigid.J_B;
  const Vec3 M_gg = 3.0 * mu / std::pow(r0.norm(), 3) * r_B.cross(J * r_B);
  const Vec3 M_c = model.constant_torques.at(0).torque_B;
  const double T = rows_without.t().back();
  const double expected = n_B.dot(M_c + M_gg) * T;
  EXPECT_NEAR(n_B.dot(h_without.back()), expected, 0.1);
  EXPECT_GT(std::abs(expected), 4.0);

  const double orbit = 2.0 * kPi / std::sqrt(mu / std::pow(r0.norm(), 3));
  double worst_with = 0.0;
  for (std::size_t i = 0; i < h_with.size(); ++i)
    if (rows_with.t()[i] > orbit) worst_with = std::max(worst_with, h_with[i].norm());
  EXPECT_LT(worst_with, 0.1);
  EXPECT_LT(h_with.back().norm(), 0.02 * h_without.back().norm());
  const double steady = (M_c + M_gg).dot(n_B) / model.magnetic_unloadings.at(0).law.gain;
  EXPECT_GT(std::abs(n_B.dot(h_with.back())), 0.9 * std::abs(steady));  // not below |M|/c: B has a part along n
  EXPECT_GT(with.system->magnetorquer_record(0).energy_J, 0.0);
  EXPECT_EQ(without.system->magnetorquer_record(0).latches, 0);
  std::printf("unloading day: without, n.h(T) = %.4f N m s (closed form %.4f); with, max |h| after the first orbit %.4f N m s,"
              " n.h(T) %.4f (|M|/c = %.4f), coil energy %.1f J\n",
              n_B.dot(h_without.back()), expected, worst_with, n_B.dot(h_with.back()), steady, with.system->magnetorquer_record(0).energy_J);
}

// The same day with the Meteor two-magnet relay instead (§6.2.4, Fig. 6.8; H_p = 0.3, H_0 = 0.1 N m s,
// P0 = 100 A m^2, gate |B_y| > 5e-6 T, body y radial as the book has it): with the digest's
// corrected sign |H_x| and |H_z| stay below H_p plus what the disturbance adds while the gate is
// shut (|M| = 5.7e-5 N m for the ~300 s a pass of B_y through zero lasts: 0.02 N m s); with the
// book's printed sign M_z adds to H_z and the wheels reach their limits (29 N m s along z).
TEST(MeteorRelayInTheAssembly, TheCorrectedSignHoldsHxAndHzBelowHpAllDayAndThePrintedSignDoesNot) {
  const std::string text = replace_once(scenario_text("magnetic_unloading_day.yaml"),
                                        "  - {type: magnetic_unloading, name: unload, period: 1 s, gain: 1e-3 1/s, momentum: truth.h_wheels_B, field: mag.B_B}",
                                    "  - {type: meteor_relay, name: unload, period: 1 s, dipole: 100 A m^2, field_gate: 5e-6 T, on_level: 0.3 N m s,"
                                    " off_level: 0.1 N m s, momentum: truth.h_wheels_B, field: mag.B_B}");
  for (const bool printed : {false, true}) {
    auto r = load(printed ? replace_once(text, "off_level: 0.1 N m s,", "off_level: 0.1 N m s, sign: as_printed,") : text);
    RowKeeper rows(*r.system);
    run(r, {&rows});
    double max_x = 0.0, max_z = 0.0;
    int switched = 0;
    const std::vector<double> U_x = rows.series("unload.relays[1]"), U_z = rows.series("unload.relays[2]");
    for (std::size_t i = 0; i < rows.t().size(); ++i) {
      const Vec3 h = series3(rows, "h_wheels_B", i);
      max_x = std::max(max_x, std::abs(h.x()));
      max_z = std::max(max_z, std::abs(h.z()));
      switched += U_x[i] != 0.0 || U_z[i] != 0.0;
      // the dipole is the relay's (P_x, 0, P_z), made exactly by the x and z coils
      EXPECT_EQ(rows.series("mtq.dipole_B.y")[i], 0.0);
    }
    if (!printed) {
      EXPECT_LT(max_x, 0.3 + 0.02);
      EXPECT_LT(max_z, 0.3 + 0.02);
      EXPECT_GT(max_z, 0.3 - 0.01);  // it did reach H_p: the relay worked
      EXPECT_GT(switched, 0);
    } else {
      EXPECT_GT(max_z, 10.0);
    }
    std::printf("Meteor relay over the day (%s sign): max |H_x| %.4f, max |H_z| %.4f N m s\n", printed ? "printed" : "corrected", max_x, max_z);
  }
}

// ---- the loader ------------------------------------------------------------------------------------------

std::string error_of(const std::string& text) { return testing::load_error<scenario::ScenarioError>(text); }

TEST(MagnetorquerLoading, BadKeysAreNamedWithFileLineAndKey) {
  const std::string h = leo_head(10, 1, "[0, 0, 0]");  // 12 lines: the list starts at line 13
  const std::string truth = "sensors: [{type: truth, name: truth}]\n";
  auto expect = [&](const std::string& body, const std::string& where, const std::string& what) {
    const std::string e = error_of(h + body);
    EXPECT_NE(e.find(where), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  ASSERT_EQ(std::count(h.begin(), h.end(), '\n'), 12);
  expect("actuators:\n  - {type: magnetorquer, name: mtq}\n", "test.yaml:14", "a `max_dipole` [A m^2] or a `preset`");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, preset: meteor_600}\n", "test.yaml:14: actuators[0].preset",
         "meteor_560, meteor_400, small_100");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, preset: small_100, max_dipole: 3 A m^2}\n", "test.yaml:14: actuators[0].max_dipole",
         "one of preset and max_dipole");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, coils: [{axis: [0, 0, 0], max_dipole: 1}]}\n", "actuators[0].coils[0].axis",
         "non-zero");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: -1 A m^2}\n", "actuators[0].max_dipole", "");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 1 N m}\n", "actuators[0].max_dipole", "magnetic dipole");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 1, command: truth.w_B}\n" + truth, "actuators[0].command",
         "a signal in A m^2");
  expect("actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 1, command_kind: per_coil, command: bdot.dipole_B}\n" + truth +
             "flight_software:\n  - {type: bdot, name: bdot, field: truth.B_B}\n",
         "test.yaml:14: actuators[0].command", "a signal in frame '' for `command`");
  expect(truth + "flight_software:\n  - {type: bdot, name: bdot, field: truth.w_B}\n", "flight_software[0].field", "a signal in T");
  expect(truth + "flight_software:\n  - {type: bdot, name: bdot, derivative: rate, field: truth.B_B}\n", "flight_software[0]",
         "an input `rate`");
  expect(truth + "flight_software:\n  - {type: bdot, name: bdot, field: truth.B_B, rate: truth.w_B}\n", "flight_software[0].rate",
         "derivative: rate");
  expect(truth + "flight_software:\n  - {type: magnetic_unloading, name: u, momentum: truth.h_wheels_B, field: truth.B_B}\n",
         "flight_software[0]", "one of gain and constant_gain");
  expect(truth + "flight_software:\n  - {type: magnetic_unloading, name: u, gain: 1e-3, constant_gain: 1, momentum: truth.h_wheels_B, field: truth.B_B}\n",
         "flight_software[0]", "both");
  expect(truth + "flight_software:\n  - {type: magnetic_unloading, name: u, gain: 1e-3, on_level: 1, off_level: 2, momentum: truth.h_wheels_B,"
                 " field: truth.B_B}\n",
         "flight_software[0].off_level", "off_level < on_level");
  expect(truth + "flight_software:\n  - {type: magnetic_unloading, name: u, gain: 1e-3, momentum: truth.w_B, field: truth.B_B}\n",
         "flight_software[0].momentum", "a signal in N m s");
  expect(truth + "flight_software:\n  - {type: meteor_relay, name: m, on_level: 1, off_level: 1, momentum: truth.h_wheels_B, field: truth.B_B}\n",
         "flight_software[0].off_level", "off_level < on_level");
  expect(truth + "flight_software:\n  - {type: bdot, name: bdot, period: 1.5 s, field: truth.B_B}\n", "flight_software[0].period",
         "a whole multiple");
}

}  // namespace
}  // namespace kosmodyn
