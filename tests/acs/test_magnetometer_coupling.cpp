// Magnetorquer interference in the magnetometer as a coupling matrix (issue 13; S2E's form,
// models/sensors/magnetometer_coupling.hpp, the `torquer_coupling` key of a magnetometer): the
// measured field is B_true + sum_k C_k m_k with m_k the coils' latched dipole of magnetorquer k
// (body axes). Checked against C m computed here, against the point-dipole form on the same
// geometry (C from Jackson 5.56 written out here), and the refusals (both forms at once, names,
// repeats, shapes, units).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The two stepped single-coil magnetorquers and magnetometers of testing::two_coil_magnetometers, the
// magnetometer `seen` with the given interference keys.
std::string text(const std::string& seen_keys) { return testing::two_coil_magnetometers(seen_keys); }

std::string yaml_matrix(const Mat3& C) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "[[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g]]", C(0, 0), C(0, 1), C(0, 2), C(1, 0),
                C(1, 1), C(1, 2), C(2, 0), C(2, 1), C(2, 2));
  return buf;
}

// The difference seen - plain at every row after the coils latched (from 12 s) and before (to 9.5 s).
void expect_difference(const std::string& seen_keys, const Vec3& expected, double tol_T) {
  auto r = testing::load(text(seen_keys));
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  auto series = [&](const std::string& name, std::size_t k) {
    return Vec3(rows.series(name + ".x")[k], rows.series(name + ".y")[k], rows.series(name + ".z")[k]);
  };
  int before = 0, after = 0;
  for (std::size_t k = 0; k < rows.t().size(); ++k) {
    const Vec3 d = series("seen.B_B", k) - series("plain.B_B", k);
    if (rows.t()[k] < 9.5) {
      EXPECT_LT(d.norm(), tol_T) << rows.t()[k];
      ++before;
    } else if (rows.t()[k] > 11.5) {
      EXPECT_LT((d - expected).norm(), tol_T) << rows.t()[k] << " got " << d.transpose() << " expected " << expected.transpose();
      ++after;
    }
  }
  EXPECT_GT(before, 5);
  EXPECT_GT(after, 5);
}

TEST(MagnetometerCoupling, TheMeasuredFieldIsTheTrueFieldPlusCTimesTheDipoles) {
  // C_a, C_b in nT/(A m^2) (hundreds: a torquer tens of cm away), full 3x3 with off-diagonal terms so
  // that a transposed or diagonal-only use would fail. Expected C_a m_a + C_b m_b with m_a = 3 x_B,
  // m_b = -2 (0, 0.6, 0.8): a few uT; to 1e-15 T (rounding on a few-uT field).
  Mat3 Ca, Cb;
  Ca << 800, -120, 45, 30, -400, 210, -75, 60, -390;
  Cb << -150, 90, 20, 110, 600, -330, 40, -250, 500;
  const std::string keys = "torquer_coupling: [{magnetorquer: ma, matrix: {value: " + yaml_matrix(Ca) +
                           ", unit: nT/(A m^2)}}, {magnetorquer: mb, matrix: {value: " + yaml_matrix(Cb) + ", unit: nT/(A m^2)}}]";
  const Vec3 expected = 1e-9 * (Ca * (3.0 * Vec3(1, 0, 0)) + Cb * (-2.0 * Vec3(0, 0.6, 0.8)));
  EXPECT_GT(expected.norm(), 1e-6);  // not a trivial zero
  expect_difference(keys, expected, 1e-15);
  std::printf("[measured] C m at the magnetometer: [%.6e, %.6e, %.6e] T\n", expected.x(), expected.y(), expected.z());
}

TEST(MagnetometerCoupling, TheMatrixOfAPointDipoleGivesTheDipoleForm) {
  // One geometry two ways: coil a at r_a = (0.5, 0.2, -0.1) m from the magnetometer as a point dipole
  // (`torquers`), and as C = mu0/4pi (3 r_hat r_hat^T - I)/|r|^3 (Jackson 5.56, linear in m, written
  // out here; SI, T/(A m^2)). Both against B = mu0/4pi (3 r_hat (r_hat.m) - m)/|r|^3 at -r, to 1e-15 T.
  const Vec3 r(0.5, 0.2, -0.1);
  const Vec3 e = r.normalized();
  const Mat3 C = 1e-7 * (3.0 * e * e.transpose() - Mat3::Identity()) / std::pow(r.norm(), 3);
  const Vec3 m(3, 0, 0);
  const Vec3 expected = 1e-7 * (3.0 * e * e.dot(m) - m) / std::pow(r.norm(), 3);  // (-e)(-e)^T = e e^T
  expect_difference("torquers: [{magnetorquer: ma, coil: a, position: [0.5, 0.2, -0.1]}]", expected, 1e-15);
  expect_difference("torquer_coupling: [{magnetorquer: ma, matrix: " + yaml_matrix(C) + "}]", expected, 1e-15);
}

TEST(MagnetometerCoupling, BadKeysAreRefusedNamingTheKey) {
  auto fails_with = [](const std::string& keys, const std::string& what1, const std::string& what2) {
    testing::expect_load_fails_with_all(text(keys), {what1, what2});
  };
  const std::string I = "[[1e-7, 0, 0], [0, 1e-7, 0], [0, 0, 1e-7]]";
  // both forms at once
  fails_with("torquers: [{magnetorquer: ma, coil: a, position: [0.5, 0, 0]}], torquer_coupling: [{magnetorquer: mb, matrix: " + I + "}]",
             "torquer_coupling", "not both");
  fails_with("torquer_coupling: [{magnetorquer: mx, matrix: " + I + "}]", "magnetorquer", "'mx'");
  fails_with("torquer_coupling: [{magnetorquer: ma, matrix: " + I + "}, {magnetorquer: ma, matrix: " + I + "}]", "magnetorquer", "again");
  fails_with("torquer_coupling: [{magnetorquer: ma}]", "matrix", "3x3");
  fails_with("torquer_coupling: [{magnetorquer: ma, matrix: [[1e-7, 0], [0, 1e-7]]}]", "matrix", "3x3");
  fails_with("torquer_coupling: [{magnetorquer: ma, matrix: {value: " + I + ", unit: T}}]", "unit", "matrix");
  fails_with("torquer_coupling: [{magnetorquer: ma, matrix: " + I + ", gain: 2}]", "gain", "torquer_coupling");
}

}  // namespace
}  // namespace kosmodyn
