// Keplerian elements <-> state for every conic and every singular case, the closed-form orbit
// quantities of book §8.1 and the book-derived numbers of digest book_ch6_8 §3.3.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/elements.hpp"

using namespace kosmodyn::models::orbit;
using kosmodyn::math::kPi;

namespace {
constexpr double deg = kPi / 180.0;
const double kMu = earth_modern().mu_m3_s2;

double angle_diff(double a, double b) { return std::abs(kosmodyn::math::wrap_pi(a - b)); }

void expect_state_near(const CartesianState& a, const CartesianState& b, double rel) {
  EXPECT_LT((a.r_I - b.r_I).norm(), rel * b.r_I.norm());
  EXPECT_LT((a.v_I - b.v_I).norm(), rel * b.v_I.norm());
}
}  // namespace

TEST(Elements, RoundTripRandomEllipsesAndHyperbolas) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    const double e = (k % 2 == 0) ? 0.95 * U(rng) + 1e-4 : 1.0 + 3.0 * U(rng) + 1e-4;
    const double p = 6.6e6 + 4e7 * U(rng);
    const double i = (0.01 + 0.98 * U(rng)) * kPi;
    double nu = (2.0 * U(rng) - 1.0) * kPi;
    if (e > 1.0) nu *= 0.9 * std::acos(-1.0 / e) / kPi;  // stay on the real branch
    KeplerianElements el{p, e, i, 2 * kPi * U(rng), 2 * kPi * U(rng), nu};
    const CartesianState s = state_from_elements(el, kMu);
    const KeplerianElements back = elements_from_state(s, kMu);
    EXPECT_NEAR(back.p_m, el.p_m, 1e-10 * el.p_m);
    EXPECT_NEAR(back.e, el.e, 1e-10);
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-10);
    EXPECT_LT(angle_diff(back.raan_rad, el.raan_rad), 1e-9);
    EXPECT_LT(angle_diff(back.argp_rad, el.argp_rad), 1e-8);
    EXPECT_LT(angle_diff(back.nu_rad, el.nu_rad), 1e-8);
    expect_state_near(state_from_elements(back, kMu), s, 1e-12);
  }
}

TEST(Elements, SingularCasesRoundTripThroughState) {
  // circular inclined, equatorial elliptic (direct and retrograde), circular equatorial (direct
  // and retrograde), parabola: the state is reproduced exactly even where angles are undefined.
  struct Case { const char* name; KeplerianElements el; ConicType type; };
  const Case cases[] = {
      {"circular inclined", {7.0e6, 0.0, 51.6 * deg, 1.0, 0.0, 2.0}, ConicType::Circular},
      {"circular polar", {7.2e6, 0.0, 90.0 * deg, 0.3, 0.0, -1.0}, ConicType::Circular},
      {"equatorial elliptic", {8.0e6, 0.2, 0.0, 0.0, 1.2, 0.7}, ConicType::Elliptic},
      {"retrograde equatorial elliptic", {8.0e6, 0.2, kPi, 0.0, 1.2, 0.7}, ConicType::Elliptic},
      {"circular equatorial", {4.2164e7, 0.0, 0.0, 0.0, 0.0, 3.0}, ConicType::Circular},
      {"retrograde circular equatorial", {7.0e6, 0.0, kPi, 0.0, 0.0, 3.0}, ConicType::Circular},
      {"parabola", {1.0e7, 1.0, 30.0 * deg, 0.5, 0.4, 1.0}, ConicType::Parabolic},
      {"hyperbola", {1.0e7, 2.5, 120.0 * deg, 0.5, 0.4, -1.0}, ConicType::Hyperbolic},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const CartesianState s = state_from_elements(c.el, kMu);
    const KeplerianElements back = elements_from_state(s, kMu);
    EXPECT_EQ(conic_type(back), c.type);
    EXPECT_NEAR(back.e, c.el.e, 1e-12);
    EXPECT_NEAR(back.i_rad, c.el.i_rad, 1e-12);
    EXPECT_LT(angle_diff(back.raan_rad + back.argp_rad + back.nu_rad, c.el.raan_rad + c.el.argp_rad + c.el.nu_rad), 1e-11);
    expect_state_near(state_from_elements(back, kMu), s, 1e-13);
  }
  // The conventions of the singular cases: circular -> argp = 0, equatorial -> raan = 0.
  const KeplerianElements ce = elements_from_state(state_from_elements({7e6, 0.0, 0.0, 0.0, 0.0, 2.5}, kMu), kMu);
  EXPECT_EQ(ce.raan_rad, 0.0);
  EXPECT_EQ(ce.argp_rad, 0.0);
  EXPECT_NEAR(ce.nu_rad, 2.5, 1e-14);
}

TEST(Elements, ApsidesIdentitiesBookSection8_1) {
  // digest book_ch6_8 §3.3: r_P = 7000 km, r_a = 8000 km -> a = 7500 km, e = 1/15,
  // p = 7466.67 km, b = 7483.3 km (book [8.1-g], [8.1-h]).
  const double rp = 7000e3, ra = 8000e3;
  const double a = 0.5 * (rp + ra), e = (ra - rp) / (ra + rp);
  const KeplerianElements el = elements_from_semi_major_axis(a, e, 0.1, 0, 0, 0);
  EXPECT_NEAR(e, 1.0 / 15.0, 1e-15);
  EXPECT_NEAR(el.p_m, 7466.6667e3, 1.0);
  EXPECT_NEAR(periapsis_radius(el), rp, 1e-6);
  EXPECT_NEAR(apoapsis_radius(el), ra, 1e-6);
  EXPECT_NEAR(semi_major_axis(el), a, 1e-6);
  EXPECT_NEAR(a * std::sqrt(1.0 - e * e), 7483.3e3, 0.05e3);  // b
  EXPECT_NEAR(std::sqrt(a * a - std::pow(a * std::sqrt(1 - e * e), 2)) / a, e, 1e-12);  // [8.1-g]
}

TEST(Elements, BookPeriodsAndSpeeds) {
  // digest book_ch6_8 §3.3 (book constants mu = 398602 km^3/s^2, R = 6370 km):
  // T(600 km) = 5791 s, T(850 km) = 6105 s, T(900 km) = 6169 s; V(800 km) = 7.456 km/s;
  // book_ch2 §3: T(850 km) = 6105.4 s, omega0 = 1.02912e-3 rad/s; Mir (350 km): r0 = 6720 km,
  // omega0^2 = 1.3135e-6 s^-2, period 91.37 min.
  const CentralBody b = earth_book();
  auto T = [&](double h_km) { return period(circular_elements(b.radius_m + h_km * 1e3, 1.0, 0, 0), b.mu_m3_s2); };
  EXPECT_NEAR(T(600), 5791.0, 1.0);
  EXPECT_NEAR(T(850), 6105.4, 0.1);
  EXPECT_NEAR(T(900), 6169.0, 1.0);
  EXPECT_NEAR(circular_speed(b.radius_m + 800e3, b.mu_m3_s2), 7456.0, 1.0);
  EXPECT_NEAR(circular_orbit_rate(b.radius_m + 850e3, b.mu_m3_s2), 1.02912e-3, 1e-8);
  const double w0 = circular_orbit_rate(b.radius_m + 350e3, b.mu_m3_s2);
  EXPECT_NEAR(w0 * w0, 1.3135e-6, 0.0001e-6);
  EXPECT_NEAR(T(350) / 60.0, 91.37, 0.01);
  // book §8.1 [8.1-f]: V1 ~ 7.9 km/s, V2 = sqrt(2) V1 ~ 11.2 km/s at r = 6371 km (digest: 7.910, 11.186).
  EXPECT_NEAR(circular_speed(6371e3, b.mu_m3_s2), 7910.0, 1.0);
  EXPECT_NEAR(escape_speed(6371e3, b.mu_m3_s2), 11186.0, 1.0);
}

TEST(Elements, BookInclinationClasses) {
  EXPECT_EQ(inclination_class(0.0), InclinationClass::DirectEquatorial);
  EXPECT_EQ(inclination_class(51.6 * deg), InclinationClass::DirectInclined);
  EXPECT_EQ(inclination_class(90.0 * deg), InclinationClass::Polar);
  EXPECT_EQ(inclination_class(98.0 * deg), InclinationClass::RetrogradeInclined);
  EXPECT_EQ(inclination_class(kPi), InclinationClass::RetrogradeEquatorial);
}

TEST(Elements, TwoBodyPropagationAgreesWithStateEnergyAndMomentum) {
  // Kepler propagation keeps energy and angular momentum (analytic truth) to round-off.
  const KeplerianElements el0 = elements_from_semi_major_axis(2.4e7, 0.7, 0.9, 0.3, 1.1, 0.2);
  const CartesianState s0 = state_from_elements(el0, kMu);
  const double E0 = specific_energy(s0, kMu);
  const Vec3 h0 = specific_angular_momentum(s0);
  for (double dt = 0.0; dt < 4 * period(el0, kMu); dt += 997.0) {
    const CartesianState s = state_from_elements(propagate_two_body(el0, kMu, dt), kMu);
    EXPECT_NEAR(specific_energy(s, kMu), E0, 1e-11 * std::abs(E0));
    EXPECT_LT((specific_angular_momentum(s) - h0).norm(), 1e-11 * h0.norm());
  }
  // After exactly one period the state returns.
  expect_state_near(state_from_elements(propagate_two_body(el0, kMu, period(el0, kMu)), kMu), s0, 1e-10);
}

TEST(Elements, SunSynchronousInclinationResurs) {
  // Book §8.2: Resurs flies sun-synchronous orbits at 600-800 km with i "close to 98 deg".
  // Digest book_ch6_8 §3.3 (J2 = 1.08263e-3, R_eq = 6378.137 km): 97.79, 98.19, 98.60 deg.
  const CentralBody b = earth_modern();
  EXPECT_NEAR(sun_synchronous_inclination(b.radius_m + 600e3, 0.0, b) / deg, 97.79, 0.01);
  EXPECT_NEAR(sun_synchronous_inclination(b.radius_m + 700e3, 0.0, b) / deg, 98.19, 0.01);
  EXPECT_NEAR(sun_synchronous_inclination(b.radius_m + 800e3, 0.0, b) / deg, 98.60, 0.01);
  EXPECT_THROW(sun_synchronous_inclination(b.radius_m + 8000e3, 0.0, b), std::domain_error);
}

TEST(Elements, RejectsInvalidInput) {
  EXPECT_THROW(state_from_elements({-1.0, 0.1, 0.1, 0, 0, 0}, kMu), std::invalid_argument);
  EXPECT_THROW(state_from_elements({7e6, 0.1, 4.0, 0, 0, 0}, kMu), std::invalid_argument);
  EXPECT_THROW(state_from_elements({7e6, 2.0, 0.1, 0, 0, 3.0}, kMu), std::invalid_argument);  // beyond the asymptote
  EXPECT_THROW(elements_from_state({Vec3(7e6, 0, 0), Vec3(1e3, 0, 0)}, kMu), std::invalid_argument);  // rectilinear
  EXPECT_THROW(elements_from_state({Vec3::Zero(), Vec3(0, 1, 0)}, kMu), std::invalid_argument);
  EXPECT_THROW(elements_from_semi_major_axis(7e6, 1.5, 0.1, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(period({7e6, 1.2, 0.1, 0, 0, 0}, kMu), std::invalid_argument);
}
