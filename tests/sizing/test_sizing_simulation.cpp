// The closed forms of slews and sizing against simulations of the `spacecraft` assembly:
//  * a rest-to-rest slew with each of the book's profiles (attitude_pd with slew.profile),
//    through ideal wheels: peak torque, momentum, wheel energy, motor work and power against the
//    book's formulas (4.12) and V8, written out here;
//  * A7: the orbital-frame wheel momentum of a body held in F_orb-A with products of inertia,
//    under the gravity gradient, over four orbits;
//  * §4.8.2: the threshold step M_min gives the static error M_min/(k1 k_m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../acs/spacecraft_fixture.hpp"
#include "kosmodyn/control/wheel_sizing.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::RowKeeper;
constexpr double kPi = 3.14159265358979323846;

using testing::run;

std::string ideal_wheels(double inertia) {
  std::string s = "actuators:\n";
  const char* axes[3] = {"[1, 0, 0]", "[0, 1, 0]", "[0, 0, 1]"};
  const char* names[3] = {"rwx", "rwy", "rwz"};
  for (int i = 0; i < 3; ++i)
    s += std::string("  - {type: reaction_wheel, name: ") + names[i] + ", axis: " + axes[i] + ", inertia: " + std::to_string(inertia) +
         ", max_torque: 2 N m, command: \"dist.wheel_torque[" + std::to_string(i) + "]\"}\n";
  return s;
}

// ---- slews ---------------------------------------------------------------------------------------

struct SlewCaseSpec {
  std::string profile_keys;  // the slew section's profile keys
  double t1;                 // the spin-up time the book gives that profile [s]
};

TEST(SizingSimulation, SlewWithEachProfileMatchesTheClosedForms) {
  // 60 deg about z in t_n = 300 s, J = diag(400, 500, 600) with the three rotors locked, ideal
  // wheels of I_M = 0.05 kg m^2 (no friction, lag or speed limit). The book's I is the body
  // without the rotor's spin inertia: I = J_zz - I_M (book (4.11) with absolute rates; the
  // assembly's Omega is relative to the body, so Omega_abs = Omega + w_z).
  const double J_zz = 600.0, I_M = 0.05, I = J_zz - I_M, phi = 60.0 * kPi / 180.0, T = 300.0, start = 10.0, dt = 0.05;
  const std::vector<SlewCaseSpec> cases = {{"profile: bang_bang", T / 2}, {"profile: minimum_peak_power", T / 3},
                                           {"profile: trapezoid, accel_time: 30 s", 30.0}};
  for (const SlewCaseSpec& c : cases) {
    const std::string text = testing::spacecraft_head("{method: rk4, fixed_step: 0.05 s}", start + T + 20.0, dt, "[400, 500, 600]", "[0, 0, 0]",
                                                      "[0, 0, 0]", dt) +
                             ideal_wheels(I_M) +
                             "sensors: [{type: truth, name: truth}]\n"
                             "flight_software:\n"
                             "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.5, damping: 0.9,"
                             " gyroscopic_compensation: true, attitude: truth.q_BI, rate: truth.w_B, wheel_momentum: truth.h_wheels_B,"
                             " slew: {axis: [0, 0, 1], angle: 60 deg, start: 10 s, duration: 300 s, " +
                             c.profile_keys +
                             "}}\n"
                             "  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B}\n";
    auto r = load(text);
    RowKeeper rows(*r.system);
    run(r, {&rows});
    const auto torque = rows.series("rwz.torque"), Om = rows.series("rwz.Omega"), motor = rows.series("rwz.motor_torque"),
               work = rows.series("rwz.motor_work"), wz = rows.series("w_B.z");
    double peak_M = 0, peak_H = 0, peak_Tm = 0, peak_N = 0, peak_P = 0, peak_W = 0;
    for (std::size_t k = 0; k < torque.size(); ++k) {
      const double Om_abs = Om[k] + wz[k];
      peak_M = std::max(peak_M, std::abs(torque[k]));
      peak_H = std::max(peak_H, std::abs(I_M * Om_abs));
      peak_Tm = std::max(peak_Tm, 0.5 * I_M * Om_abs * Om_abs);
      peak_N = std::max(peak_N, std::abs(motor[k] * Om_abs));  // dT_m/dt: the book's N = M Omega_m
      peak_P = std::max(peak_P, std::abs(motor[k] * Om[k]));   // the motor's mechanical power
      peak_W = std::max(peak_W, work[k]);
    }
    // The book's formulas, from t1 (4.12): w_n = phi/(t_n - t1), M = I w_n/t1, H = I w_n,
    // T_m = I^2 w_n^2/(2 I_M), N = I^2 w_n^2/(I_M t1); the motor also pays T = I w_n^2/2.
    const double w_n = phi / (T - c.t1);
    const double M = I * w_n / c.t1, H = I * w_n, Tm = I * I * w_n * w_n / (2 * I_M), N = I * I * w_n * w_n / (I_M * c.t1);
    const double W = Tm + 0.5 * I * w_n * w_n, P = N * (1 + I_M / I);
    // Tolerances. The PD feeds forward the free-wheel inertia times the profile's acceleration
    // (I eps about z), so the wheel's torque is the book's M from the first tick of each segment
    // (measured 3e-12; asserted to 1e-9). The momentum, energy and power peaks come at the end of
    // spin-up and are read at the tick before the coast or the braking (the output grid is the
    // 0.05 s clock, values are left limits); RK4 integrates the held torque exactly (the state is
    // polynomial in t between ticks) and the corners fall on ticks. What remains is the loop's
    // residual tracking error: 1e-6 on the momentum, 2e-6 on the squared quantities.
    const double tol_H = 1e-6, tol_2 = 2e-6;
    EXPECT_NEAR(peak_M, M, 1e-9 * M) << c.profile_keys;
    EXPECT_NEAR(peak_H, H, tol_H * H) << c.profile_keys;
    EXPECT_NEAR(peak_Tm, Tm, tol_2 * Tm) << c.profile_keys;
    EXPECT_NEAR(peak_N, N, tol_2 * N) << c.profile_keys;
    EXPECT_NEAR(peak_P, P, tol_2 * P) << c.profile_keys;
    EXPECT_NEAR(peak_W, W, tol_2 * W) << c.profile_keys;
    // the slew ends at rest at 60 deg (the body at q = (cos 30 deg, 0, 0, sin 30 deg))
    const auto q0 = rows.series("q_BI.q0"), q3 = rows.series("q_BI.q3");
    const double angle = 2.0 * std::atan2(q3.back(), q0.back());
    EXPECT_NEAR(angle, phi, 1e-5) << c.profile_keys;
    EXPECT_NEAR(wz.back(), 0.0, 1e-8) << c.profile_keys;
    std::printf("[measured] slew %-38s M %.3e N m (%+.4e), H %.4f N m s (%+.1e), T_m %.3f J (%+.1e), N %.4e W (%+.1e), P %+.1e, W %+.1e, "
                "end angle %+.1e rad\n",
                c.profile_keys.c_str(), peak_M, peak_M / M - 1, peak_H, peak_H / H - 1, peak_Tm, peak_Tm / Tm - 1, peak_N, peak_N / N - 1,
                peak_P / P - 1, peak_W / W - 1, angle - phi);
  }
}

TEST(SizingSimulation, ShippedSlewScenarioNeedsWhatTheSizingSays) {
  // scenarios/acs/slew_sizing.yaml: 60 deg in 300 s, minimum peak power, DM20-250 wheels, whose
  // rotor inertia is 20 N m s at 1100 rpm (book §4.2, V9). Its run's peaks against the sizing of
  // the same slew (control::size_for_slew, as `kosmodyn size wheels` prints it), with the
  // tolerances of the test above (1e-6 on the momentum, the torque's excess k I_M/I). Here the
  // torque's excess is 2 I_M/I = 5.8e-4 although the profile has a coast: the DM20-250's 0.002 N m threshold (book §4.2) drops the loop's
  // small correction during the coast, so the correction left from spin-up (-I_M eps) is still
  // there when braking begins and adds to it.
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/slew_sizing.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  auto r = load(ss.str());
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const double I_M = 20.0 / (1100.0 * 2.0 * kPi / 60.0), I = 600.0 - I_M;
  control::SlewSizingRequest q;
  q.inertia_kgm2 = I;
  q.angle_rad = 60.0 * kPi / 180.0;
  q.duration_s = 300.0;
  q.wheel_inertia_kgm2 = I_M;
  const control::SlewSizing s = control::size_for_slew(q);
  const auto torque = rows.series("rwz.torque"), Om = rows.series("rwz.Omega"), wz = rows.series("w_B.z");
  double peak_M = 0, peak_H = 0;
  for (std::size_t k = 0; k < torque.size(); ++k) {
    peak_M = std::max(peak_M, std::abs(torque[k]));
    peak_H = std::max(peak_H, std::abs(I_M * (Om[k] + wz[k])));
  }
  EXPECT_NEAR(peak_H, s.required_momentum_Nms, 1e-6 * s.required_momentum_Nms);
  EXPECT_NEAR(peak_M, s.required_torque_Nm, 1e-9 * s.required_torque_Nm);  // the feed-forward is the free-wheel inertia's
  std::printf("[measured] slew_sizing.yaml: H %.6f N m s (sizing %.6f, %+.1e), M %.6f N m (sizing %.6f, %+.4e)\n", peak_H,
              s.required_momentum_Nms, peak_H / s.required_momentum_Nms - 1, peak_M, s.required_torque_Nm, peak_M / s.required_torque_Nm - 1);
}

// ---- A7: orbital-frame momentum under the gravity gradient ------------------------------------------

TEST(SizingSimulation, OrbitalFrameMomentumMatchesA7OverFourOrbits) {
  // A body with products of inertia (I_xy, I_xz, I_yz) = (20, 15, 10) kg m^2 held in F_orb-A by
  // the quaternion PD (nu = 0.5 rad/s, gyroscopic compensation) through three ideal wheels, on a
  // circular 500 km orbit without J2, only the gravity-gradient torque; wheels at rest at t = 0.
  const std::string text =
      "name: a7\nkind: spacecraft\nintegrator: {method: rk4, fixed_step: 0.1 s}\n"
      "run: {t_final: 22800 s, output_interval: 10 s}\nconstants: modern\n"
      "orbit: {altitude: 500 km, inclination: 51.6 deg, j2: false}\n"
      "spacecraft: {mass: 500 kg, moments_of_inertia: [300, 400, 350], products_of_inertia: [20, 15, 10]}\n"
      "attitude: {reference: orbital_book_a}\n"
      "disturbances: {gravity_gradient: true}\nclock: {base_period: 0.1 s}\n" +
      ideal_wheels(0.1) +
      "sensors: [{type: truth, name: truth}]\n"
      "flight_software:\n"
      "  - {type: attitude_pd, name: pd, reference: orbital_book_a, natural_frequency: 0.5, damping: 0.9, gyroscopic_compensation: true,"
      " attitude: truth.q_BI, rate: truth.w_B, position: truth.r_I, velocity: truth.v_I, wheel_momentum: truth.h_wheels_B}\n"
      "  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B}\n";
  auto r = load(text);
  // omega0 from the run's own initial orbit: sqrt(mu/r^3) (book eq. (2.20))
  const sim::Vector x0 = r.loaded.job->initial_state();
  const double radius = x0.head<3>().norm();
  control::OrbitalMomentumRequest q;
  q.orbital_rate_rad_s = std::sqrt(models::orbit::earth_modern().mu_m3_s2 / (radius * radius * radius));
  q.Ixy_kgm2 = 20.0;
  q.Ixz_kgm2 = 15.0;
  q.Iyz_kgm2 = 10.0;
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const auto hx = rows.series("h_wheels_B.x"), hy = rows.series("h_wheels_B.y"), hz = rows.series("h_wheels_B.z");
  const control::OrbitalMomentumSizing s = control::size_for_orbital_hold(q);
  double worst_xy = 0, worst_z = 0, px = 0, py = 0;
  for (std::size_t k = 0; k < hx.size(); ++k) {
    const Eigen::Vector3d H = control::orbital_wheel_momentum_book_a(q, rows.t()[k]);
    worst_xy = std::max(worst_xy, std::hypot(hx[k] - H.x(), hy[k] - H.y()));
    worst_z = std::max(worst_z, std::abs(hz[k] - H.z()));
    px = std::max(px, std::abs(hx[k]));
    py = std::max(py, std::abs(hy[k]));
  }
  const double t_end = rows.t().back(), Hz_end = control::orbital_wheel_momentum_book_a(q, t_end).z();
  // Tolerance. The book's prediction holds the body exactly in F_orb-A; the PD holds it to a
  // static error e ~ |M_g|/(J nu^2) ~ 1e-6 rad, which tilts the gravity-gradient torque by
  // ~3 w0^2 (I_y - I_z) e ~ 1e-10 N m and the body momentum by ~J w0 e ~ 1e-7 N m s. Over four
  // orbits (2.3e4 s) that is below 1e-5 N m s, i.e. 1e-3 of the circle's radius (4.7e-2 N m s)
  // and 1e-5 of the H_z growth (1.7 N m s). The x-y circle: 1e-3 of the radius; H_z: 1e-4 of its end value.
  EXPECT_LT(worst_xy, 1e-3 * s.radius_Nms);
  EXPECT_LT(worst_z, 1e-4 * std::abs(Hz_end));
  // the sizing figures: the x and y peaks from rest, |B| + r and |A| + r (digest §7 item 24)
  EXPECT_NEAR(px, s.peak_x_Nms, 1e-3 * s.radius_Nms);
  EXPECT_NEAR(py, s.peak_y_Nms, 1e-3 * s.radius_Nms);
  std::printf("[measured] A7 vs spacecraft run, 4 orbits: x-y %.2e N m s (%.1e of the radius %.4f), z %.2e N m s (%.1e of H_z %.4f); "
              "peaks x %.5f (pred. %.5f), y %.5f (pred. %.5f)\n",
              worst_xy, worst_xy / s.radius_Nms, s.radius_Nms, worst_z, worst_z / std::abs(Hz_end), Hz_end, px, s.peak_x_Nms, py,
              s.peak_y_Nms);
}

// ---- §4.8.2: the threshold step -------------------------------------------------------------------

TEST(SizingSimulation, ThresholdStepGivesTheStaticErrorOfTheSizing) {
  // A z channel with the book's PD (k1 k_m = I nu^2) and a wheel that gives no torque below
  // M_min = M_max/n; a constant disturbance M_b < M_min pushes the body until the command reaches
  // M_min, where the loop holds it: the error settles at Delta phi = M_min/(k1 k_m) (book §4.8.2),
  // the sizing's threshold_error_rad. Tolerance: the relay-like hold chatters by the rate the
  // disturbance builds between two ticks (measured band 0.18 %); 0.5 % of Delta phi.
  control::StabilisationRequest q;
  q.inertia_kgm2 = 600.0;
  q.natural_frequency_rad_s = 0.2;
  q.linear_zone_rad = 5.0 * kPi / 180.0;
  q.torque_ratio = 100.0;
  const control::StabilisationSizing s = control::size_for_stabilisation(q);
  const double M_min = *s.threshold_torque_Nm, M_b = 0.5 * M_min;
  char wheel[512];
  std::snprintf(wheel, sizeof wheel,
                "actuators:\n  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.05, max_torque: %.17g N m, threshold: %.17g N m,"
                " command: \"pd.torque\"}\n  - {type: constant_torque, name: mb, torque_B: [0, 0, %.17g]}\n",
                s.max_torque_Nm, M_min, M_b);
  const std::string text = testing::spacecraft_head("{method: rk4, fixed_step: 0.05 s}", 400.0, 1.0, "[400, 500, 600]", "[0, 0, 0]",
                                                    "[0, 0, 0]", 0.05) +
                           wheel +
                           "sensors: [{type: truth, name: truth}]\n"
                           "flight_software:\n"
                           "  - {type: axis_pd, name: pd, axis: z, reference: inertial, natural_frequency: 0.2, damping: 0.7071,"
                           " attitude: truth.q_BI, rate: truth.w_B}\n";
  auto r = load(text);
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const auto angle = rows.series("pd.angle");
  double lo = 1e9, hi = -1e9;
  for (std::size_t k = 0; k < angle.size(); ++k)
    if (rows.t()[k] >= 300.0) {
      lo = std::min(lo, angle[k]);
      hi = std::max(hi, angle[k]);
    }
  // the disturbance is +z, the error settles on the positive side at M_min/(k1 k_m)
  EXPECT_NEAR(0.5 * (lo + hi), *s.threshold_error_rad, 0.005 * *s.threshold_error_rad);
  EXPECT_LT(hi - lo, 0.005 * *s.threshold_error_rad);
  std::printf("[measured] threshold step: error %.4e .. %.4e rad, Delta phi = M_min/(k1 k_m) = %.4e rad\n", lo, hi, *s.threshold_error_rad);
}

}  // namespace
}  // namespace kosmodyn
