// Magnetorquer interference in the magnetometer (issue 13; models/sensors/magnetometer.hpp, the
// `torquers` key of a magnetometer): each listed coil is a point dipole m = (its moment) x (its axis)
// at its offset, and its field adds to the geomagnetic field the magnetometer measures. Checked
// against the closed-form dipole field computed here, and the wiring errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using Vec3 = Eigen::Vector3d;

// Two single-coil magnetorquers stepped to constant moments at t = 10 s by command profiles; two
// noise-free magnetometers, one that sees the coils and one that does not (the same field
// otherwise; testing::two_coil_magnetometers).
std::string text(const std::string& torquers = "[{magnetorquer: ma, coil: a, position: [0.5, 0.2, -0.1]}, "
                                               "{magnetorquer: mb, coil: b, position: [-0.3, 0.4, 0.25]}]") {
  return testing::two_coil_magnetometers("torquers: " + torquers);
}

// Jackson (5.56): B(r) = mu0/(4 pi) (3 r_hat (r_hat . m) - m) / |r|^3, mu0/(4 pi) = 1e-7 T m/A.
Vec3 dipole(const Vec3& m, const Vec3& r) {
  const double d = r.norm();
  const Vec3 u = r / d;
  return 1e-7 * (3.0 * u * u.dot(m) - m) / (d * d * d);
}

TEST(MagnetometerInterference, TheCoilsFieldIsTheClosedFormDipoleField) {
  // After the step (rows from 12 s: the profiles step at 10 s, the coils latch their moment at the
  // next tick, the magnetometers sample before the modules) the difference of the two magnetometers
  // is the sum of the two dipole fields at the magnetometer, -position from each coil: a = 3 A m^2
  // on x at 0.55 m gives a few uT. Before the step it is zero. Both to 1e-15 T (rounding on a
  // few-uT field).
  auto r = testing::load(text());
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  const Vec3 expected = dipole(3.0 * Vec3(1, 0, 0), -Vec3(0.5, 0.2, -0.1)) + dipole(-2.0 * Vec3(0, 0.6, 0.8), -Vec3(-0.3, 0.4, 0.25));
  auto series = [&](const std::string& name, std::size_t k) {
    return Vec3(rows.series(name + ".x")[k], rows.series(name + ".y")[k], rows.series(name + ".z")[k]);
  };
  int after = 0;
  for (std::size_t k = 0; k < rows.t().size(); ++k) {
    const Vec3 d = series("seen.B_B", k) - series("plain.B_B", k);
    if (rows.t()[k] < 9.5) {
      EXPECT_LT(d.norm(), 1e-15) << rows.t()[k];
    } else if (rows.t()[k] > 11.5) {
      EXPECT_LT((d - expected).norm(), 1e-15) << rows.t()[k];
      ++after;
    }
  }
  EXPECT_GT(after, 5);
  EXPECT_GT(expected.norm(), 1e-6);  // the check is not a trivial zero
  std::printf("[measured] coil field at the magnetometer: [%.6e, %.6e, %.6e] T (closed form)\n", expected.x(), expected.y(), expected.z());
}

TEST(MagnetometerInterference, WiringErrorsNameTheKey) {
  auto fails_with = [](const std::string& t, const std::string& what) { testing::expect_load_fails(t, what); };
  fails_with(text("[{magnetorquer: mx, coil: a, position: [0.5, 0, 0]}]"), "magnetorquer");
  fails_with(text("[{magnetorquer: ma, coil: q, position: [0.5, 0, 0]}]"), "coil");
  fails_with(text("[{magnetorquer: ma, coil: a, position: [0, 0, 0]}]"), "torquer_position");
}

}  // namespace
}  // namespace kosmodyn
