// Book ch. 2 orbital-rate numbers (digest book_ch2.md §3, W0a and E2.7b).
//
// These check the BOOK's printed numbers against its own formulas (2.20) and (2.25) with the
// book's constants, not a library function: the orbital rate belongs to the orbit layer (another
// helper's files), so the formulas are written here once, with their sources. They record which
// printed values are reproducible and to how many digits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace {
constexpr double kMuBook = 398602e9;  // m^3/s^2, book §2.8.1 (mu ~= 398602 km^3/s^2), digest §5 item 29
constexpr double kRBook = 6370e3;     // m, book §2.8.1 / Ex. 2.7 (mean Earth radius)
constexpr double kG0 = 9.81;          // m/s^2, surface gravity (the digest's recomputation uses 9.81)

double omega0_from_mu(double r0) { return std::sqrt(kMuBook / (r0 * r0 * r0)); }  // book eq. (2.20)
double omega0_from_g0(double R, double H) { return std::sqrt(kG0 * R * R / std::pow(R + H, 3)); }  // book eq. (2.25)
}  // namespace

TEST(BookCh2Numbers, OrbitalRateAt800km) {
  // book §2.8.1: R = 6370 km, H = 800 km, eq. (2.25) gives "omega0 ~= 0.00104 1/s".
  const double w_mu = omega0_from_mu(kRBook + 800e3);
  const double w_g0 = omega0_from_g0(kRBook, 800e3);
  std::printf("[measured] omega0(800 km): via mu %.5e 1/s, via g0 %.5e 1/s\n", w_mu, w_g0);
  EXPECT_NEAR(w_mu, 1.0399e-3, 5e-8);  // digest W0a: 1.0399e-3 via mu = 398602 km^3/s^2
  EXPECT_NEAR(w_g0, 1.0392e-3, 5e-8);  // digest W0a: 1.0392e-3 via g0 = 9.81 m/s^2
  EXPECT_NEAR(w_mu, 0.00104, 0.5e-5);  // the book's rounded value
  EXPECT_NEAR(w_g0, 0.00104, 0.5e-5);
  // Consistency of the two: g0 = mu / R^2 would make them equal; the book's constants give
  // g0_implied = 9.8235, hence the 0.07 % difference.
  EXPECT_NEAR(w_mu / w_g0, std::sqrt(kMuBook / (kRBook * kRBook) / kG0), 1e-14);
}

TEST(BookCh2Numbers, MirOrbitalRateAndGravityGradientTorque) {
  // book Example 2.7: H = 350 km, r0 = 6720 km, "omega0^2 = mu / r0^3 = 1.3e-6 s^-2".
  const double w2 = kMuBook / std::pow(6720e3, 3);
  std::printf("[measured] Mir omega0^2 = %.5e s^-2, period %.2f min\n", w2, 2 * std::numbers::pi / std::sqrt(w2) / 60.0);
  EXPECT_NEAR(w2, 1.3135e-6, 5e-11);  // digest E2.7b
  EXPECT_NEAR(2 * std::numbers::pi / std::sqrt(w2) / 60.0, 91.37, 0.01);
  // M_z = 3/2 omega0^2 (I_y - I_x) sin 2theta with I_x = 2e5, I_y = 22e5 kg m^2, theta = 1 deg:
  // the book prints 0.122 N m, but 1.5 * 1.3e-6 * 20e5 * sin 2 deg = 0.136 N m (digest §5 item 22;
  // 0.122 corresponds to Delta I = 18e5). With the exact omega0^2: 0.1375 N m.
  const double dI = 22e5 - 2e5, s2 = std::sin(2.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(1.5 * 1.3e-6 * dI * s2, 0.1361, 1e-4);
  EXPECT_NEAR(1.5 * w2 * dI * s2, 0.1375, 1e-4);
  EXPECT_GT(std::abs(1.5 * 1.3e-6 * dI * s2 - 0.122), 0.01);  // the printed 0.122 is not reproducible
}
