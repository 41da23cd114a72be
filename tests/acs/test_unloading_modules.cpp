// The unloading flight-software modules of issue 16 in the assembly, against closed forms derived
// here (book §6.1-§6.3; digest book_ch6_8 §1.7-§1.9, §2.1-§2.8):
//  * three_magnet (§6.2.4, Fig. 6.9): detumbling decays the part of k = J w across a fixed field as
//    (1 - cT)^n, leaves the part along it alone, and ends when |k| falls below its level; unloading
//    against a constant torque runs the hysteresis cycle of the cross-product law, k' = M_b - c k;
//  * gravity_unloading (§6.3): the hold dumps |M_rz| t_p, the turns what the linear-turn integral
//    says, and the body's and wheels' momentum changes by the integrated gravity torque;
//  * jet_unloading, closed_loop (§6.1, Fig. 6.3): jet time (H_p - H_0)/(M_p - M_b), the brake's
//    share of the hand-over seen in the attitude step, the propellant 2 m_c t_on;
//  * a day of magnetic unloading (each magnetic scheme): the stored momentum inside the set's
//    envelope, the coils' energy per day as reported in summary.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/actuators/thruster.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::replace_once;

/// A body on an equatorial circular orbit at 500 km in the aligned dipole: there the field is
/// B = -P3 m/r^3 (m . r = 0), fixed in direction (along the Earth's axis, inertial z) and in size,
/// so the cross-product law's closed forms hold without the field's motion along the orbit.
std::string equatorial_head(double t_final, double output, const std::string& moments, const std::string& angles, const std::string& rate) {
  return "name: t\nkind: spacecraft\nintegrator: {method: rk4, fixed_step: 0.05 s}\nrun: {t_final: " + std::to_string(t_final) +
         ", output_interval: " + std::to_string(output) +
         "}\nconstants: modern\nepoch: 2000-01-01T12:00:00Z\norbit: {altitude: 500 km, inclination: 0 deg, j2: false}\n"
         "environment: {field: {model: aligned_dipole}}\n"
         "spacecraft: {mass: 100 kg, moments_of_inertia: " +
         moments + "}\nattitude: {reference: inertial, angles: " + angles + ", rate: " + rate +
         "}\ndisturbances: {gravity_gradient: false}\nclock: {base_period: 0.1 s}\nenergy_accounting: false\n";
}

/// The bus after every tick (a Sample observation follows on_sample): what the modules wrote.
class BusSampler final : public sim::Observer {
 public:
  explicit BusSampler(const sim::spacecraft::SpacecraftSystem& sys) : sys_(sys) {}
  void observe(double t, const sim::Vector&, sim::OutputReason reason) override {
    if (reason != sim::OutputReason::Sample) return;
    t_.push_back(t);
    bus_.push_back(sys_.bus());
  }
  /// Slot `name` (component.port), value i, at every tick.
  std::vector<double> series(const std::string& name, std::size_t i = 0) const {
    std::size_t off = 0;
    bool found = false;
    for (const auto& s : sys_.model().slots)
      if (s.name == name) {
        off = s.offset + i;
        found = true;
      }
    EXPECT_TRUE(found) << "no slot " << name;
    std::vector<double> out;
    for (const auto& b : bus_) out.push_back(found ? b[off] : 0.0);
    return out;
  }
  const std::vector<double>& t() const { return t_; }

 private:
  const sim::spacecraft::SpacecraftSystem& sys_;
  std::vector<double> t_;
  std::vector<std::vector<double>> bus_;
};

/// Times at which a 0/1 series rises and falls.
void edges(const std::vector<double>& t, const std::vector<double>& v, std::vector<double>& up, std::vector<double>& down) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i] > 0.5 && v[i - 1] < 0.5) up.push_back(t[i]);
    if (v[i] < 0.5 && v[i - 1] > 0.5) down.push_back(t[i]);
  }
}

// ---- three_magnet ---------------------------------------------------------------------------------

TEST(ThreeMagnetModule, DetumblingDecaysTheMomentumAcrossTheFieldAndCannotTouchItsPartAlongIt) {
  // Book §6.2.4 (Fig. 6.9), detumbling mode: P = c (k x B)/B^2 on k = J w, M = P x B = -c k_perp
  // (6.5). The field is fixed in inertial axes (along b), so in inertial axes
  // dk/dt = -c (k - b (b.k)): b.k stays, and with the dipole latched at each tick T and held, the
  // part across B falls by c T k_perp(nT) over the tick: |k_perp|(nT) = |k_perp|(0) (1 - cT)^n.
  // The body tumbles (J = diag(10, 12, 15), w0 = (0.02, -0.015, 5e-4) rad/s): the dipole held in
  // body axes turns with it within a tick, by |w| T = 2.5e-3 rad, which turns the torque by half of
  // that and changes its size by a cosine (8e-7): tolerance 2e-4 of |k_perp|(0). No wheels: the
  // mode goes to 1 (unloading, the wheels enabled) at the first tick with |J w| below
  // detumbled_momentum = 0.02 N m s.
  const double c = 0.01, T = 0.1;
  const std::string text = equatorial_head(400.0, 0.1, "[10, 12, 15]", "[0, 0, 0]", "[0.02, -0.015, 5e-4]") +
                           "actuators:\n  - {type: magnetorquer, name: mtq, max_dipole: 2000 A m^2, command: tm.dipole_B}\n"
                           "sensors:\n  - {type: truth, name: truth}\n"
                           "flight_software:\n"
                           "  - {type: three_magnet, name: tm, gain: 0.01 1/s, on_level: 1 N m s, off_level: 0.5 N m s,"
                           " detumbled_momentum: 0.02 N m s, field: truth.B_B, rate: truth.w_B, momentum: truth.h_wheels_B}\n";
  auto r = testing::load(text);
  testing::RowKeeper rows(*r.system);
  BusSampler bus(*r.system);
  const sim::RunResult res = testing::run(r, {&rows, &bus});
  ASSERT_TRUE(res.ok);
  // the field's direction in inertial axes, from the first row (the body's B_B turned back)
  const Eigen::Vector3d B_B0(rows.series("B_B.x")[0], rows.series("B_B.y")[0], rows.series("B_B.z")[0]);
  const Eigen::Vector3d b = (r.system->attitude_dcm(rows.x().front()).transpose() * B_B0).normalized();
  // the aligned dipole on the equator: the field keeps its direction along the orbit (measured
  // over the rows: the largest angle from its first direction)
  double wobble = 0.0;
  {
    const std::vector<double> bx = rows.series("B_B.x"), by = rows.series("B_B.y"), bz = rows.series("B_B.z");
    for (std::size_t i = 0; i < bx.size(); ++i) {
      const Eigen::Vector3d bi = (r.system->attitude_dcm(rows.x()[i]).transpose() * Eigen::Vector3d(bx[i], by[i], bz[i])).normalized();
      wobble = std::max(wobble, (bi - b).norm());
    }
  }
  std::printf("[measured] field direction: %.2e rad off inertial z, moves by %.2e rad over the run\n", std::hypot(b.x(), b.y()), wobble);
  EXPECT_LT(std::hypot(b.x(), b.y()), 1e-4);  // along the Earth's axis, to the epoch's pole
  EXPECT_LT(wobble, 1e-4);  // nearly fixed: the premise of the closed form
  const std::vector<double> Hx = rows.series("H_I.x"), Hy = rows.series("H_I.y"), Hz = rows.series("H_I.z");
  auto k_at = [&](std::size_t i) { return Eigen::Vector3d(Hx[i], Hy[i], Hz[i]); };
  const double k_par0 = b.dot(k_at(0)), k_perp0 = (k_at(0) - k_par0 * b).norm();
  ASSERT_GT(k_perp0, 0.2);
  ASSERT_LT(std::abs(k_par0), 0.01);
  // the predicted switch: the first tick n with sqrt(k_par^2 + (k_perp0 (1 - cT)^n)^2) < 0.02
  long n_switch = 0;
  while (std::hypot(k_par0, k_perp0 * std::pow(1.0 - c * T, n_switch)) >= 0.02) ++n_switch;
  double worst = 0.0, worst_par = 0.0;
  for (std::size_t i = 0; i < rows.t().size(); ++i) {
    const double t = rows.t()[i];
    const double n = std::floor(t / T + 1e-9);  // ticks whose dipole has acted in full
    if (n >= static_cast<double>(n_switch)) break;  // the coils stop there
    const double frac = t / T - n;              // within a tick the held dipole decays k_perp linearly
    const double expected = k_perp0 * std::pow(1.0 - c * T, n) * (1.0 - c * T * frac);
    const Eigen::Vector3d k = k_at(i);
    const double par = b.dot(k);
    worst = std::max(worst, std::abs((k - par * b).norm() - expected));
    worst_par = std::max(worst_par, std::abs(par - k_par0));
  }
  std::printf("[measured] detumbling: |k_perp|(0) = %.6f, k_par = %.3e N m s; worst |k_perp| error %.3e, k_par drift %.3e N m s\n", k_perp0,
              k_par0, worst, worst_par);
  EXPECT_LT(worst, 2e-5 * k_perp0);
  // no torque along B: the part of k along the field is untouched, to what the field's own motion
  // allows (the orbit's plane and the dipole's equator differ by the epoch's pole offset, so the
  // field's direction moves by `wobble` along the orbit): k_perp(0) times twice that
  EXPECT_LT(worst_par, 2.0 * wobble * k_perp0 + 1e-12);
  // the mode changes at the predicted tick (to one tick: the sampled k_perp lags the closed form by
  // at most 2e-4 relative, a fiftieth of a tick's decay cT = 1e-3)
  std::vector<double> up, down;
  edges(bus.t(), bus.series("tm.mode"), up, down);
  ASSERT_EQ(up.size(), 1u);
  EXPECT_TRUE(down.empty());
  std::printf("[measured] detumbling ends at %.1f s (predicted tick %ld, %.1f s)\n", up[0], n_switch, n_switch * T);
  EXPECT_NEAR(up[0], n_switch * T, T + 1e-9);
  EXPECT_EQ(r.system->three_magnet_state(0).mode, control::ThreeMagnetMode::Unloading);
  // after it the coils are off (|k| below on_level): k stays where detumbling left it
  const Eigen::Vector3d k_end = k_at(rows.t().size() - 1);
  EXPECT_LT(k_end.norm(), 0.02);
  EXPECT_GT(k_end.norm(), 0.02 * (1.0 - 2.0 * c * T));
}

/// Three wheels on the body axes under an inertial PD, a constant body torque along x, and a
/// three_magnet module (gain c = 0.01 1/s) on the equatorial orbit of the fixed field.
std::string three_magnet_unloading_text(double t_final) {
  return equatorial_head(t_final, 1.0, "[100, 120, 140]", "[0, 0, 0]", "[0, 0, 0]") +
         "actuators:\n"
         "  - {type: reaction_wheel, name: rwx, axis: [1, 0, 0], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[0]\"}\n"
         "  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[1]\"}\n"
         "  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[2]\"}\n"
         "  - {type: constant_torque, name: disturbance, torque_B: [1e-3 N m, 0, 0]}\n"
         "  - {type: magnetorquer, name: mtq, max_dipole: 2000 A m^2, command: tm.dipole_B}\n"
         "sensors:\n  - {type: truth, name: truth}\n"
         "flight_software:\n"
         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1 1/s, damping: 0.7071067811865476,"
         " attitude: truth.q_BI, rate: truth.w_B}\n"
         "  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B}\n"
         "  - {type: three_magnet, name: tm, gain: 0.01 1/s, on_level: 1 N m s, off_level: 0.2 N m s, detumbled_momentum: 0.05 N m s,"
         " field: truth.B_B, rate: truth.w_B, momentum: truth.h_wheels_B}\n";
}

TEST(ThreeMagnetModule, UnloadingRunsTheHysteresisCycleOfTheCrossProductLaw) {
  // Book §6.2.4, unloading mode: k_c = J w + H changes only by the external torques, the constant
  // M_b = 1e-3 N m along body x (held along inertial x, across the field) and the coils'
  // -c k_perp. Idle, k grows at M_b: it passes H_p = 1 N m s at H_p/M_b = 1000 s. Unloading,
  // k' = M_b - c k, k = M_b/c + (H_p - M_b/c) e^(-c tau), down to H_0 = 0.2 N m s after
  // tau = ln((H_p - M_b/c)/(H_0 - M_b/c))/c = 100 ln 9 = 219.72 s (sampled: the dipole held over
  // the tick T gives the factor 1 - cT per tick, the rate -ln(1 - cT)/T, 219.61 s). Then it coasts
  // (H_p - H_0)/M_b = 800 s. Each switching is at the first tick past its crossing: within 2 ticks.
  // The stored momentum stays below H_p + M_b T: the hysteresis levels are respected.
  const double c = 0.01, T = 0.1, Mb = 1e-3, Hp = 1.0, H0 = 0.2;
  auto r = testing::load(three_magnet_unloading_text(2500.0));
  testing::RowKeeper rows(*r.system);
  BusSampler bus(*r.system);
  const sim::RunResult res = testing::run(r, {&rows, &bus});
  ASSERT_TRUE(res.ok);
  std::vector<double> on, off;
  edges(bus.t(), bus.series("tm.active"), on, off);
  ASSERT_EQ(on.size(), 2u);
  ASSERT_EQ(off.size(), 2u);
  const double tau = std::log((Hp - Mb / c) / (H0 - Mb / c)) / (-std::log(1.0 - c * T) / T);
  const double coast = (Hp - H0) / Mb;
  std::printf("[measured] three-magnet cycle: on %.2f, off %.2f, on %.2f, off %.2f s (closed form %.2f, %.2f, %.2f, %.2f)\n", on[0], off[0],
              on[1], off[1], Hp / Mb, Hp / Mb + tau, Hp / Mb + tau + coast, Hp / Mb + 2 * tau + coast);
  EXPECT_NEAR(100.0 * std::log(9.0), 219.72, 0.005);
  EXPECT_NEAR(on[0], Hp / Mb, 2 * T);
  EXPECT_NEAR(off[0] - on[0], tau, 2 * T);
  EXPECT_NEAR(on[1] - off[0], coast, 2 * T + (H0 - (Mb / c + (H0 - Mb / c) * (1 - c * T))) / Mb);
  EXPECT_NEAR(off[1] - on[1], tau, 2 * T);
  // k_c: along x, within the levels; and nothing outside the x axis (the law acts across B only)
  const std::vector<double> Hx = rows.series("H_I.x"), Hy = rows.series("H_I.y"), Hz = rows.series("H_I.z");
  double k_max = 0.0, off_axis = 0.0;
  for (std::size_t i = 0; i < Hx.size(); ++i) {
    k_max = std::max(k_max, std::abs(Hx[i]));
    off_axis = std::max(off_axis, std::hypot(Hy[i], Hz[i]));
  }
  EXPECT_LT(k_max, Hp + Mb * T + 1e-9);
  EXPECT_GT(k_max, Hp);
  EXPECT_LT(off_axis, 1e-3 * Hp);  // the PD's offset M_b/(J wn^2) = 1e-3 rad tilts the body-fixed torque by that
  // the coils' torque is the law's: at the first tick of unloading -c k_perp = -c H_p along x, to the
  // PD's 1e-3 rad tilt of the body
  const std::vector<double> tx = bus.series("tm.torque_B", 0);
  for (std::size_t i = 0; i < bus.t().size(); ++i)
    if (std::abs(bus.t()[i] - on[0]) < 1e-9) {
      EXPECT_NEAR(tx[i], -c * Hp, 2e-3 * c * Hp);
    }
  // the wheels hold what k_c holds (J w is the PD's small rate)
  const std::vector<double> hx = rows.series("h_wheels_B.x");
  EXPECT_LT(*std::max_element(hx.begin(), hx.end()), Hp + 2e-3);
}

TEST(ThreeMagnetModule, BadKeysAreNamed) {
  auto message = [&](const std::string& from, const std::string& to) {
    return testing::load_error(replace_once(three_magnet_unloading_text(10.0), from, to));
  };
  EXPECT_NE(message("off_level: 0.2 N m s", "off_level: 2 N m s").find("expected off_level < on_level"), std::string::npos);
  EXPECT_NE(message("gain: 0.01 1/s, on_level", "on_level").find("one of gain and constant_gain"), std::string::npos);
  EXPECT_NE(message(" rate: truth.w_B, momentum: truth.h_wheels_B}", " momentum: truth.h_wheels_B}").find("an input `rate`"), std::string::npos);
  EXPECT_NE(message("field: truth.B_B", "field: truth.w_B").find("a signal in T"), std::string::npos);
}

// ---- gravity_unloading ------------------------------------------------------------------------------

TEST(GravityUnloadingModule, TheManoeuvreDumpsTheStoredMomentumAsTheClosedFormSays) {
  // scenarios/acs/gg_unloading.yaml: book §6.3 with the digest's body (I_y - I_x = 1000 kg m^2) at
  // 850 km (book constants: w0 = sqrt(mu/r^3) = 1.0291e-3 rad/s), H_z = 5 N m s at the start.
  // Closed forms, computed here: the offset -45 deg (sign M_rz = -sign H_z, I_y > I_x), the rate
  // |M_rz| = 1.5 w0^2 (I_y - I_x) = 1.589e-3 N m, the hold t_p = 5/|M_rz| = 3147 s, the turns at
  // dH/I_z = 2/1200 rad/s over (pi/4)/(1/600) = 471.2 s. Measured in the assembly:
  //  * the hold dumps |M_rz| per second (from 200 s after the turn, when the PD's critically damped
  //    tail nu t e^(-nu t) is 4e-8 of the turn rate, to 10 s before the turn back): 1e-3 relative;
  //  * the whole manoeuvre leaves H_z = 5 - 5 - (turns), a linear turn to theta1 over t_n dumping
  //    1.5 w0^2 dI t_n (1 - cos 2 theta1)/(2 |theta1|) each way: to 5e-3 of 5 N m s (the PD's lag
  //    at the rate steps; the library's planar test has the same tolerance);
  //  * the momentum budget: body + wheels, H_I(end) - H_I(0) = the integral of C_IB M_gg (trapezoid
  //    on the 1 s rows), to 1e-4 N m s.
  const double mu = 398602e9, r0 = 6370e3 + 850e3, w0 = std::sqrt(mu / (r0 * r0 * r0)), dI = 1000.0, Iz = 1200.0;
  auto r = testing::load(testing::scenario_text("gg_unloading.yaml"));
  testing::RowKeeper rows(*r.system);
  BusSampler bus(*r.system);
  const sim::RunResult res = testing::run(r, {&rows, &bus});
  ASSERT_TRUE(res.ok);
  EXPECT_NEAR(w0, 1.0291e-3, 0.00005e-3);  // digest §3.1
  const auto& rec = r.system->gravity_unloading_record(0);
  ASSERT_EQ(rec.manoeuvres, 1);
  EXPECT_NEAR(rec.started_at_s, 0.0, 1e-12);
  EXPECT_NEAR(rec.stored_momentum_Nms, 5.0, 1e-12);
  const double th1 = -kPi / 4.0, rate = 1.5 * w0 * w0 * dI;
  const double tp = 5.0 / rate, tt = std::abs(th1) / (2.0 / Iz);
  EXPECT_NEAR(rec.plan.offset_rad, th1, 1e-12);
  EXPECT_NEAR(rec.plan.hold_time_s, tp, 1e-6 * tp);
  EXPECT_NEAR(tp, 3147.0, 1.0);
  EXPECT_NEAR(rec.plan.turn_time_s, tt, 1e-9);
  // the phases on the bus: turn, hold, turn back, done, at the plan's times (to a tick)
  std::vector<double> t_phase[4];
  const std::vector<double> phase = bus.series("gg.phase");
  for (std::size_t i = 1; i < phase.size(); ++i)
    if (phase[i] != phase[i - 1]) t_phase[static_cast<int>(phase[i])].push_back(bus.t()[i]);
  ASSERT_EQ(t_phase[2].size(), 1u);
  ASSERT_EQ(t_phase[3].size(), 1u);
  ASSERT_EQ(t_phase[0].size(), 1u);
  EXPECT_NEAR(t_phase[2][0], tt, 0.1 + 1e-9);
  EXPECT_NEAR(t_phase[3][0], tt + tp, 0.1 + 1e-9);
  EXPECT_NEAR(t_phase[0][0], 2 * tt + tp, 0.1 + 1e-9);
  // the hold
  const std::vector<double> hz = rows.series("h_wheels_B.z");
  auto at = [&](double t) {
    const auto it = std::lower_bound(rows.t().begin(), rows.t().end(), t - 1e-9);
    return static_cast<std::size_t>(it - rows.t().begin());
  };
  const std::size_t i0 = at(std::ceil(tt + 200.0)), i1 = at(std::floor(tt + tp - 10.0));
  const double dumped = hz[i0] - hz[i1], predicted = rate * (rows.t()[i1] - rows.t()[i0]);
  // the whole manoeuvre
  const double turns = 2.0 * rate * tt * (1.0 - std::cos(2.0 * th1)) / (2.0 * std::abs(th1));
  std::printf("[measured] gg unloading: hold dumped %.6f N m s (closed form %.6f); H_z at the end %.5f N m s (closed form %.5f, the turns "
              "%.5f); peak |H_z| %.4f\n",
              dumped, predicted, hz.back(), -turns, turns, *std::max_element(hz.begin(), hz.end()));
  EXPECT_NEAR(dumped, predicted, 1e-3 * predicted);
  EXPECT_NEAR(hz.back(), -turns, 5e-3 * 5.0);
  // the plan's peak |H_z| + |dH| [6.3-d], and the PD's overshoot: with the reference rate stepped by
  // dH/I_z, the critically damped rate error (1 - nu t) e^(-nu t) overshoots by e^-2 of the step
  EXPECT_LT(*std::max_element(hz.begin(), hz.end()), 5.0 + 2.0 * (1.0 + std::exp(-2.0)) + 1e-3);
  // back at the nominal attitude, at rest in the orbital frame
  const sim::Vector& x_end = rows.x().back();
  const math::KrylovAngles a = r.system->attitude_book_a(x_end);
  EXPECT_LT(std::abs(a.pitch_theta), 1e-3);
  // the momentum budget (inertial axes): body + wheels against the integrated gravity torque
  const std::vector<double> Mx = rows.series("torque.gravity_gradient_B.x"), My = rows.series("torque.gravity_gradient_B.y"),
                            Mz = rows.series("torque.gravity_gradient_B.z");
  Eigen::Vector3d L = Eigen::Vector3d::Zero(), prev = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < rows.t().size(); ++i) {
    const Eigen::Vector3d M_I = r.system->attitude_dcm(rows.x()[i]).transpose() * Eigen::Vector3d(Mx[i], My[i], Mz[i]);
    if (i > 0) L += 0.5 * (rows.t()[i] - rows.t()[i - 1]) * (M_I + prev);
    prev = M_I;
  }
  const Eigen::Vector3d dH = r.system->attitude_momentum_I(rows.x().back()) - r.system->attitude_momentum_I(rows.x().front());
  std::printf("[measured] budget: dH_I = (%.6e, %.6e, %.6e), integral of M_I = (%.6e, %.6e, %.6e) N m s\n", dH.x(), dH.y(), dH.z(), L.x(), L.y(),
              L.z());
  EXPECT_LT((dH - L).norm(), 1e-4);
  EXPECT_GT(L.norm(), 5.0);  // the gravity torque did the work (5 N m s and the turns')
}

TEST(GravityUnloadingModule, AHoldTimeSetsTheOffsetAndBadKeysAreNamed) {
  // With hold_time 4500 s: |sin 2 theta| = 5/(1.5 w0^2 dI 4500), theta = -0.5 asin(0.6993) = -22.19 deg
  const double mu = 398602e9, r0 = 6370e3 + 850e3, w0 = std::sqrt(mu / (r0 * r0 * r0));
  const std::string base = testing::scenario_text("gg_unloading.yaml");
  std::string text = replace_once(base, "turn_momentum: 2 N m s,", "turn_momentum: 2 N m s, hold_time: 4500 s,");
  text = replace_once(text, "t_final: 4400 s", "t_final: 1 s");
  auto r = testing::load(text);
  testing::run(r);
  const auto& rec = r.system->gravity_unloading_record(0);
  ASSERT_EQ(rec.manoeuvres, 1);
  EXPECT_NEAR(rec.plan.offset_rad, -0.5 * std::asin(5.0 / (1.5 * w0 * w0 * 1000.0 * 4500.0)), 1e-12);
  EXPECT_NEAR(rec.plan.hold_time_s, 4500.0, 1e-6);
  auto message = [&](const std::string& from, const std::string& to) { return testing::load_error(replace_once(base, from, to)); };
  // 4 + 7 > 10: the wheel cannot take the turn at the trigger level
  EXPECT_NE(message("turn_momentum: 2 N m s", "turn_momentum: 7 N m s").find("a manoeuvre that can be planned"), std::string::npos);
  // 45 deg cannot dump 4 N m s in 1000 s
  EXPECT_NE(message("turn_momentum: 2 N m s,", "turn_momentum: 2 N m s, hold_time: 1000 s,").find("hold_time_s"), std::string::npos);
  // products of inertia: the closed forms need principal axes
  EXPECT_NE(message("moments_of_inertia: [200, 1200, 1200]", "moments_of_inertia: [200, 1200, 1200]\n  products_of_inertia: [5, 0, 0]")
                .find("principal axes"),
            std::string::npos);
  EXPECT_NE(message("    offset: gg.offset\n", "").find("an `offset` with offset_rate"), std::string::npos);
  EXPECT_NE(message("offset: gg.offset\n", "offset: truth.w_B\n").find("a signal in rad"), std::string::npos);
}

// ---- jet_unloading, closed loop -------------------------------------------------------------------

/// tests/acs/test_jet_unloading.cpp's three-wheel spacecraft with the closed-loop scheme on the total
/// momentum: the wheel distribution takes the brake (wheel_torque_B) as its feed-forward.
std::string closed_loop_text(const std::string& brake) {
  return testing::three_wheel_jet_unloading("jcl",
                                            "scheme: closed_loop, trigger: total_momentum, " + testing::kJetUnloadingLevels + ", brake_torque: " + brake +
                                                ", momentum: truth.h_wheels_B, rate: truth.w_B",
                                            true);
}

TEST(JetUnloadingModule, ClosedLoopHandsTheJetsTorqueToTheWheelBrake) {
  // Book §6.1, Fig. 6.3, as the assembly wires it: when k_c,x = J w + H passes H_p = 2 N m s (at
  // H_p/M_b = 1000 s, M_b = 2 mN m) the level jets give -M_p = -10 mN m about x and the wheel gets
  // the brake +M_brake (the jet_unloading's wheel_torque_B through the distribution's
  // feed_forward); the wheel PD keeps the attitude. k_c falls at M_p - M_b whatever the brake: the
  // jets fire (H_p - H_0)/(M_p - M_b) = 187.5 s and the propellant is 2 m_c 187.5 s (the -x couple;
  // m_c = P/(Isp g0)). The brake sets the hand-over: with M_brake = M_p the wheel's torque cancels
  // the jets' at the same tick and the angle stays at M_b/(J wn^2) = 2e-3 rad (to 1e-6); with
  // M_brake = M_p/2 the loop takes a step of -M_p/2 and the angle overshoots to
  // 2e-3 - 5e-3 (1 + e^-pi) rad (second-order step, zeta = 1/sqrt 2; 1e-3 of the step).
  const double T = 0.1, Mb = 2e-3, Mp = 0.01, t_jets = 1.5 / (Mp - Mb);
  for (const double brake : {0.01, 0.005}) {
    const std::string b = std::to_string(brake) + " N m";
    auto r = testing::load(closed_loop_text("[" + b + ", " + b + ", " + b + "]"));
    testing::RowKeeper rows(*r.system);
    const sim::RunResult res = testing::run(r, {&rows});
    ASSERT_TRUE(res.ok);
    std::vector<double> on, off;
    edges(rows.t(), rows.series("rcs_A2a.valve"), on, off);
    ASSERT_EQ(on.size(), 1u);
    ASSERT_EQ(off.size(), 1u);
    EXPECT_NEAR(on[0], 2.0 / Mb, 2 * T);
    EXPECT_NEAR(off[0] - on[0], t_jets, 2 * T);
    // the propellant of the firing
    const auto& th = r.system->model().thrusters;
    double m_c = 0.0;
    for (const auto& tc : th)
      if (tc.params.name == "rcs_A2a") m_c = tc.params.thrust_N / (tc.params.isp_s * tc.params.isp_gravity_m_s2);
    const double used = 2.0 - r.system->tank_propellant_kg(res.x_end, 0);
    EXPECT_NEAR(used, 2.0 * m_c * t_jets, 2.0 * m_c * 2 * T);
    // the attitude during the hand-over
    const std::vector<double> ex = rows.series("pd.error_B.x");
    double lo = 1e9;
    for (std::size_t i = 0; i < ex.size(); ++i)
      if (rows.t()[i] > 900.0) lo = std::min(lo, ex[i]);
    const double steady = Mb / (100 * 0.01), step = (Mp - brake) / (100 * 0.01);
    std::printf("[measured] closed loop, brake %.3f N m: jets on %.1f s for %.2f s, propellant %.6f kg (closed form %.6f), min angle %.6e rad\n",
                brake, on[0], off[0] - on[0], used, 2.0 * m_c * t_jets, lo);
    if (step == 0.0) {
      EXPECT_NEAR(lo, steady, 1e-6);
    } else {
      EXPECT_NEAR(lo, steady - step * (1 + std::exp(-kPi)), 1e-3 * step);
    }
    // k_c at the end: H_p - (M_p - M_b) t_jets + M_b (1400 - off) = H_0 + M_b (1400 - off), to a tick
    const double kx = r.system->attitude_momentum_I(res.x_end).x();
    EXPECT_NEAR(kx, 0.5 + Mb * (1400.0 - off[0]), (Mp - Mb) * 2 * T);
  }
}

// ---- a day of magnetic unloading: the stored momentum inside the envelope, energy per day -----------

struct DayResult {
  double max_h = 0.0, inscribed = 0.0, energy_per_day = 0.0, energy_quadrature = 0.0;
  nlohmann::json budget;
};
DayResult run_day(const std::string& text) {
  DayResult d;
  auto r = testing::load(text);
  testing::RowKeeper rows(*r.system);
  const sim::RunResult res = testing::run(r, {&rows});
  nlohmann::json results;
  std::vector<std::string> warnings;
  r.loaded.job->add_results(res, results, warnings);
  d.budget = results["unloading_budget"];
  // the pyramid's envelope (momentum_envelope.hpp): 4 wheels of 0.02 kg m^2 at 6000 rpm
  const auto& m = r.system->model();
  Eigen::MatrixXd A(3, static_cast<Eigen::Index>(m.wheels.size()));
  Eigen::VectorXd h_max(A.cols());
  for (std::size_t k = 0; k < m.wheels.size(); ++k) {
    A.col(static_cast<Eigen::Index>(k)) = m.wheels[k].params.axis_B;
    h_max[static_cast<Eigen::Index>(k)] = m.wheels[k].params.inertia_kgm2 * m.wheels[k].params.max_speed_rad_s;
  }
  d.inscribed = control::compute_envelope(A, h_max).inscribed_radius;
  const std::vector<double> hx = rows.series("h_wheels_B.x"), hy = rows.series("h_wheels_B.y"), hz = rows.series("h_wheels_B.z");
  for (std::size_t i = 0; i < hx.size(); ++i) d.max_h = std::max(d.max_h, std::sqrt(hx[i] * hx[i] + hy[i] * hy[i] + hz[i] * hz[i]));
  const std::vector<double> p = rows.series("mtq.power");
  for (std::size_t i = 1; i < p.size(); ++i) d.energy_quadrature += 0.5 * (rows.t()[i] - rows.t()[i - 1]) * (p[i] + p[i - 1]);
  d.energy_per_day = d.budget["magnetorquer_energy_J_per_day"].get<double>();
  return d;
}

TEST(UnloadingDayBudget, EachMagneticSchemeKeepsTheStoredMomentumInsideTheEnvelope) {
  // scenarios/acs/magnetic_unloading_day.yaml (a day, 86400 s: about a second each), with the
  // cross-product law and with the three-magnet system in its place (H alone, on above 0.2, off
  // below 0.1 N m s, c = 2e-3 1/s: |M_b|/c = 0.025 N m s lies below H_0). Without unloading the
  // wheels would take n . M T = 4.96 N m s in the day (test_magnetorquers.cpp). Checked: the largest
  // |H| of the day against the pyramid's inscribed radius (the set's envelope), the summary's
  // largest stored momentum equal to the rows' (1e-3: the summary sees every step, the rows every
  // 30 s), and its coils' energy per day equal to the quadrature of the recorded power
  // (p = p_max (m/m_max)^2, held over each 0.1 s tick; the trapezoid on the 30 s rows: 2 %).
  const std::string base = testing::scenario_text("magnetic_unloading_day.yaml");
  const DayResult cross = run_day(base);
  const std::string three = replace_once(
      base, "{type: magnetic_unloading, name: unload, period: 1 s, gain: 1e-3 1/s, momentum: truth.h_wheels_B, field: mag.B_B}",
      "{type: three_magnet, name: unload, period: 1 s, gain: 2e-3 1/s, trigger: wheel_momentum, on_level: 0.2 N m s, off_level: 0.1 N m s,"
      " detumbled_momentum: 0.5 N m s, momentum: truth.h_wheels_B, field: mag.B_B, rate: truth.w_B}");
  const DayResult tm = run_day(three);
  for (const DayResult* d : {&cross, &tm}) {
    std::printf("[measured] day: max |H| %.4f N m s (envelope's inscribed radius %.3f), coils %.1f J/day (quadrature %.1f J), "
                "propellant %.3g kg/day\n",
                d->max_h, d->inscribed, d->energy_per_day, d->energy_quadrature, d->budget["propellant_kg_per_day"].get<double>());
    EXPECT_LT(d->max_h, d->inscribed);
    EXPECT_NEAR(d->budget["duration_s"].get<double>(), 86400.0, 1e-6);
    // the summary sees every step, the rows every 30 s: at least the rows' largest, inside the envelope too
    std::printf("[measured] summary's max stored momentum %.4f N m s\n", d->budget["max_wheel_momentum_N_m_s"].get<double>());
    EXPECT_GE(d->budget["max_wheel_momentum_N_m_s"].get<double>(), d->max_h - 1e-12);
    EXPECT_LT(d->budget["max_wheel_momentum_N_m_s"].get<double>(), d->inscribed);
    EXPECT_NEAR(d->energy_per_day, d->energy_quadrature, 0.02 * d->energy_quadrature);
    EXPECT_GT(d->energy_per_day, 0.0);
    EXPECT_EQ(d->budget["propellant_kg_per_day"].get<double>(), 0.0);
  }
  // the three-magnet system holds |H| near its levels: at most H_p plus what the disturbance adds
  // while the field is nearly along H (where no torque can be made); far below the 4.96 N m s
  EXPECT_LT(tm.max_h, 0.5);
  EXPECT_LT(cross.max_h, 0.5);
}

TEST(UnloadingDayBudget, OpenLoopJetsOverADayKeepTheWheelInsideItsLevelsAndReportTheFuel) {
  // scenarios/acs/jet_unloading.yaml run for a day (86400 s, rows every 60 s; about 3 s): book
  // §6.1 open loop with the trigger k_c, M_b = 2 mN m, M_p = 10 mN m, H_p = 2, H_0 = 0.5 N m s. The
  // cycle: first onset at H_p/M_b = 1000 s, then one every (H_p - H_0)/M_b + (H_p - H_0)/(M_p - M_b)
  // = 750 + 187.5 = 937.5 s, so floor((86400 - 1000)/937.5) + 1 = 92 firings in the day, 91 of them
  // whole. Each switching comes up to a tick late and lengthens its cycle by at most 2T +
  // (M_p - M_b) T/M_b = 0.6 s (JetUnloadingModule.OpenLoopUnloadingHasTheBooksJetTimeAndPeriod), 55 s
  // over the day, less than the 87.5 s the 92nd onset has in hand. The jets' time is then between
  // 91 t_jets and 92 t_jets (to 2 ticks a firing); the propellant, summary.json's
  // unloading_budget, is 2 m_c times it (m_c = P/(Isp g0), the -x couple), the same per day; the
  // wheel stays inside its levels (H_p plus the PD's rate transient at switch-off, 1e-2) and far
  // inside its envelope (0.02 kg m^2 at 6000 rpm = 12.57 N m s).
  std::string text = testing::scenario_text("jet_unloading.yaml");
  text = replace_once(text, "run: {t_final: 3000 s, output_interval: 1 s}", "run: {t_final: 86400 s, output_interval: 60 s}");
  auto r = testing::load(text);
  const sim::RunResult res = testing::run(r);
  ASSERT_TRUE(res.ok);
  nlohmann::json results;
  std::vector<std::string> warnings;
  r.loaded.job->add_results(res, results, warnings);
  const nlohmann::json& b = results["unloading_budget"];
  const double T = 0.1, Mb = 2e-3, Mp = 0.01, t_jets = 1.5 / (Mp - Mb);
  std::size_t a2a = 0;
  double m_c = 0.0;
  const auto& th = r.system->model().thrusters;
  for (std::size_t k = 0; k < th.size(); ++k)
    if (th[k].params.name == "rcs_A2a") {
      a2a = k;
      m_c = th[k].params.thrust_N / (th[k].params.isp_s * th[k].params.isp_gravity_m_s2);
    }
  const auto rec = r.system->thruster_record(a2a, res.t_end_s);
  EXPECT_EQ(static_cast<long>(std::floor((86400.0 - 1000.0) / 937.5)) + 1, 92);
  EXPECT_EQ(rec.pulses, 92);
  EXPECT_GE(rec.on_time_s, 91 * (t_jets - 2 * T));
  EXPECT_LE(rec.on_time_s, 92 * (t_jets + 2 * T));
  const double fuel = b["propellant_kg"].get<double>();
  std::printf("[measured] jet day: %ld firings, jets on %.1f s (bracket %.1f..%.1f), propellant %.5f kg/day (2 m_c t_on = %.5f), max |H| %.5f N m s\n",
              rec.pulses, rec.on_time_s, 91 * t_jets, 92 * t_jets, b["propellant_kg_per_day"].get<double>(), 2 * m_c * rec.on_time_s,
              b["max_wheel_momentum_N_m_s"].get<double>());
  EXPECT_NEAR(fuel, 2.0 * m_c * rec.on_time_s, 1e-9 * fuel);
  EXPECT_NEAR(b["propellant_kg_per_day"].get<double>(), fuel, 1e-12);
  EXPECT_EQ(b["magnetorquer_energy_J_per_day"].get<double>(), 0.0);
  EXPECT_LT(b["max_wheel_momentum_N_m_s"].get<double>(), 2.0 + 1e-2);
  EXPECT_LT(b["max_wheel_momentum_N_m_s"].get<double>(), 0.02 * 6000.0 * 2.0 * kPi / 60.0);
}

}  // namespace
}  // namespace kosmodyn
