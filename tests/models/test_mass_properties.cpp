// Mass properties: book ch. 2 §2.1 formulas and worked examples (digest reference/book_ch2.md §3,
// with its corrections), and independent checks (point-mass sums, symmetry, eigen-decomposition).
#include "kosmodyn/models/mass_properties.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace km = kosmodyn::models;
namespace mth = kosmodyn::math;
using km::Mat3;
using km::Vec3;

namespace {

// The book's definitions (§2.1) evaluated directly over point masses: an independent reference.
struct PointMass {
  double m;
  Vec3 r;
};
Mat3 book_tensor_of_points(const std::vector<PointMass>& pts) {
  double Ix = 0, Iy = 0, Iz = 0, Ixy = 0, Ixz = 0, Iyz = 0;
  for (const auto& p : pts) {
    const double x = p.r.x(), y = p.r.y(), z = p.r.z();
    Ix += p.m * (y * y + z * z);
    Iy += p.m * (x * x + z * z);
    Iz += p.m * (x * x + y * y);
    Ixy += p.m * x * y;
    Ixz += p.m * x * z;
    Iyz += p.m * y * z;
  }
  return km::InertiaTensor::from_moments_and_products(Ix, Iy, Iz, Ixy, Ixz, Iyz).matrix();
}

Mat3 random_rotation(std::mt19937& gen) {
  std::normal_distribution<double> n(0.0, 1.0);
  return mth::dcm_from_quat(mth::quat_normalized(mth::Quat(n(gen), n(gen), n(gen), n(gen))));
}

}  // namespace

TEST(MassProperties, ProductsStoredAsBookDefinesThem) {
  // book §2.1: I_xy = sum m x y (positive as defined), tensor element -I_xy.
  const auto J = km::InertiaTensor::from_moments_and_products(10, 12, 14, 1.5, -0.5, 0.25);
  EXPECT_DOUBLE_EQ(J.matrix()(0, 1), -1.5);
  EXPECT_DOUBLE_EQ(J.matrix()(1, 0), -1.5);
  EXPECT_DOUBLE_EQ(J.matrix()(0, 2), 0.5);
  EXPECT_DOUBLE_EQ(J.matrix()(1, 2), -0.25);
  EXPECT_DOUBLE_EQ(J.I_xy(), 1.5);
  EXPECT_DOUBLE_EQ(J.I_xz(), -0.5);
  EXPECT_DOUBLE_EQ(J.I_yz(), 0.25);
  EXPECT_DOUBLE_EQ(J.polar_moment(), 18.0);  // I_x + I_y + I_z = 2 I_O
}

TEST(MassProperties, ValidityChecks) {
  // Symmetric, PSD, triangle inequality with >= (digest §5 item 2): a flat plate gives equality.
  const auto plate = km::box(3.0, 2.0, 1.0, 0.0);
  EXPECT_NEAR(plate.J_C_B.I_z(), plate.J_C_B.I_x() + plate.J_C_B.I_y(), 1e-15);
  EXPECT_TRUE(km::check_inertia(plate.J_C_B.matrix()).physically_realisable());

  // Violates I1 + I2 >= I3.
  const auto c1 = km::check_inertia(Vec3(1, 1, 3).asDiagonal().toDenseMatrix());
  EXPECT_FALSE(c1.triangle_inequalities);
  EXPECT_NE(c1.message.find("triangle"), std::string::npos) << c1.message;
  EXPECT_THROW(km::InertiaTensor::diagonal(1, 1, 3), std::invalid_argument);
  // Slightly inside the tolerance: accepted (data typed with 12 digits).
  EXPECT_NO_THROW(km::InertiaTensor::diagonal(1, 1, 2 + 1e-12));

  Mat3 asym = Vec3(2, 2, 2).asDiagonal();
  asym(0, 1) = 0.1;
  const auto c2 = km::check_inertia(asym);
  EXPECT_FALSE(c2.symmetric);
  EXPECT_THROW(km::InertiaTensor{asym}, std::invalid_argument);

  const auto c3 = km::check_inertia(Vec3(-1, 2, 2).asDiagonal().toDenseMatrix());
  EXPECT_FALSE(c3.positive_semidefinite);
  Mat3 nan = Mat3::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_FALSE(km::check_inertia(nan).physically_realisable());
  EXPECT_THROW(km::InertiaTensor{nan}, std::invalid_argument);

  // A point mass has the zero tensor: realisable, not positive definite.
  const auto pm = km::check_inertia(km::point_mass(1.0).J_C_B.matrix());
  EXPECT_TRUE(pm.physically_realisable());
  EXPECT_FALSE(pm.positive_definite);
  EXPECT_TRUE(km::check_inertia(Vec3(1, 2, 2.5).asDiagonal().toDenseMatrix()).positive_definite);
}

TEST(MassProperties, BookExample21AnnularFlywheel) {
  // book §2.1 Example 2.1: steel ring rho = 7.8 g/cm^3, H = 0.01 m, R0 = 1.4 m, R = 1.5 m.
  const double rho = 7800.0, H = 0.01, R0 = 1.4, R = 1.5;
  const double M = km::annular_flywheel_mass(rho, R0, R, H);  // eq. (2.2)
  // pi * 7800 * 0.01 * (2.25 - 1.96) = 71.0628 kg; the book rounds to "M ~= 70 kg".
  EXPECT_NEAR(M, 71.06283, 1e-5);
  EXPECT_NEAR(M, 70.0, 0.02 * 70.0);  // the book's rounded value, within 2 %
  const double I_21 = km::annular_flywheel_axial_inertia(rho, R0, R, H);  // eq. (2.1)
  const auto ring = km::annular_cylinder_from_density(rho, R0, R, H);    // eq. (2.3)
  EXPECT_NEAR(I_21, ring.J_C_B.I_x(), 1e-12 * I_21);  // (2.1) and (2.3) agree
  // 0.5 * 71.0628 * (2.25 + 1.96) = 149.587 kg m^2. The book prints "I_x ~= 135 kg m^2", which
  // does not follow from its data (digest §5 item 4): not reproducible, 10 % below.
  EXPECT_NEAR(ring.J_C_B.I_x(), 149.5872, 1e-4);
  EXPECT_GT(std::abs(ring.J_C_B.I_x() - 135.0), 0.09 * 135.0);
  EXPECT_DOUBLE_EQ(ring.mass_kg, M);
  // Transverse moment of the hollow cylinder, m (3 (R^2 + R0^2) + H^2) / 12 (= I_x / 2 + m H^2 / 12).
  EXPECT_NEAR(ring.J_C_B.I_y(), 0.5 * ring.J_C_B.I_x() + M * H * H / 12.0, 1e-12);
  EXPECT_NEAR(ring.J_C_B.I_z(), ring.J_C_B.I_y(), 1e-15);
}

TEST(MassProperties, RingVersusDiscRadiusOfGyration) {
  // book §2.1: at equal mass the ring's radius of gyration exceeds the disc's by sqrt(1 + (R0/R)^2).
  const double m = 10.0, R = 0.3, R0 = 0.2;
  const double r_ring = km::radius_of_gyration(km::annular_cylinder(m, R0, R, 0.05).J_C_B.I_x(), m);
  const double r_disc = km::radius_of_gyration(km::solid_cylinder(m, R, 0.05).J_C_B.I_x(), m);
  EXPECT_NEAR(r_ring / r_disc, std::sqrt(1.0 + (R0 / R) * (R0 / R)), 1e-14);
  // Disc from density: I = pi rho H R^4 / 2 (book §2.1, R0 = 0).
  EXPECT_NEAR(km::annular_flywheel_axial_inertia(7800, 0.0, 0.2, 0.05), 0.5 * mth::kPi * 7800 * 0.05 * std::pow(0.2, 4),
              1e-15);
  // Thin-walled cylinder (book §2.1, I ~= M R^2) is the R0 -> R limit of the hollow cylinder.
  const auto thin = km::thin_walled_cylinder(m, R, 1.2, km::Axis::Z);
  const auto tube = km::annular_cylinder(m, R * (1 - 1e-7), R, 1.2, km::Axis::Z);
  EXPECT_NEAR(thin.J_C_B.I_z(), m * R * R, 1e-15);
  EXPECT_NEAR(tube.J_C_B.I_z(), thin.J_C_B.I_z(), 1e-6 * thin.J_C_B.I_z());
  EXPECT_NEAR(tube.J_C_B.I_x(), thin.J_C_B.I_x(), 1e-6 * thin.J_C_B.I_x());
  // Axis selection: symmetry axis along z.
  EXPECT_NEAR(km::solid_cylinder(m, R, 1.0, km::Axis::Z).J_C_B.I_z(), 0.5 * m * R * R, 1e-15);
  EXPECT_NEAR(km::solid_sphere(m, R).J_C_B.I_y(), 0.4 * m * R * R, 1e-15);
}

TEST(MassProperties, BookExample22PanelAboutInclinedAxis) {
  // book Example 2.2: panel h1 x h2 x h3, axis in Oyz at angle phi from Oz, r = (0, sin phi, cos phi):
  // I_r = M/12 (h1^2 + h2^2 cos^2 phi + h3^2 sin^2 phi), via eq. (2.5).
  const double M = 25.0, h1 = 0.03, h2 = 1.8, h3 = 2.4;
  const auto panel = km::box(M, h1, h2, h3);
  for (double phi : {0.0, 0.3, 0.7854, 1.2, 1.5707963267948966, 2.5}) {
    const double expected =
        M / 12.0 * (h1 * h1 + h2 * h2 * std::cos(phi) * std::cos(phi) + h3 * h3 * std::sin(phi) * std::sin(phi));
    EXPECT_NEAR(km::moment_about_axis(panel.J_C_B, Vec3(0, std::sin(phi), std::cos(phi))), expected, 1e-13) << phi;
  }
  // Axis need not be unit length.
  EXPECT_NEAR(km::moment_about_axis(panel.J_C_B, Vec3(0, 0, 5)), panel.J_C_B.I_z(), 1e-14);
  EXPECT_THROW(km::moment_about_axis(panel.J_C_B, Vec3::Zero()), std::invalid_argument);
}

TEST(MassProperties, BookExample23GyrodyneRotor) {
  // book Example 2.3: cylinder M = 50 kg, r = 0.2 m: I_p = 0.5 * 50 * 0.04 = 1 kg m^2.
  const auto rotor = km::solid_cylinder(50.0, 0.2, 0.1);
  EXPECT_NEAR(rotor.J_C_B.I_x(), 1.0, 1e-15);
  // n = 10000 rev/min: the exact Omega = 2 pi n / 60 = 1047.2 rad/s (the book rounds to n/10 = 1000,
  // digest §5 item 13), so G = I_p Omega = 1047.2 N m s, not the book's 1000.
  const double Omega = 2.0 * mth::kPi * 10000.0 / 60.0;
  EXPECT_NEAR(rotor.J_C_B.I_x() * Omega, 1047.1976, 1e-4);
}

TEST(MassProperties, ParallelAxisWithProductsMatchesPointMassSums) {
  // Two point masses: the book's sums (§2.1) about the origin versus eq. (2.4) from the composite CM.
  const std::vector<PointMass> pts{{2.0, Vec3(0.3, -0.2, 0.5)}, {3.0, Vec3(-0.4, 0.7, 0.1)}};
  const Mat3 J_O_direct = book_tensor_of_points(pts);
  std::vector<km::MassProperties> parts;
  for (const auto& p : pts) {
    auto pm = km::point_mass(p.m);
    pm.r_C_B = p.r;
    parts.push_back(pm);
  }
  const auto whole = km::combine(parts);
  EXPECT_NEAR(whole.mass_kg, 5.0, 1e-15);
  EXPECT_LT((whole.r_C_B - (2.0 * pts[0].r + 3.0 * pts[1].r) / 5.0).norm(), 1e-15);
  const Mat3 J_O = km::inertia_about_point(whole, Vec3::Zero()).matrix();
  EXPECT_LT((J_O - J_O_direct).cwiseAbs().maxCoeff(), 1e-14);
  // Product form of eq. (2.4): I_XY = I_xy + M x0 y0 (positive products).
  const km::InertiaTensor J_O_t(J_O);
  const Vec3 d = whole.r_C_B;
  EXPECT_NEAR(J_O_t.I_xy(), whole.J_C_B.I_xy() + 5.0 * d.x() * d.y(), 1e-14);
  EXPECT_NEAR(J_O_t.I_yz(), whole.J_C_B.I_yz() + 5.0 * d.y() * d.z(), 1e-14);
  EXPECT_NEAR(J_O_t.I_x(), whole.J_C_B.I_x() + 5.0 * (d.y() * d.y() + d.z() * d.z()), 1e-14);
  // Round trip back to the centre.
  const auto J_C = km::central_inertia_from_point(J_O_t, 5.0, whole.r_C_B, Vec3::Zero());
  EXPECT_LT((J_C.matrix() - whole.J_C_B.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  // The central moment is the minimum over parallel axes (book §2.1).
  EXPECT_LT(whole.J_C_B.I_x(), J_O_t.I_x());
}

TEST(MassProperties, CompositeOfBoxesAndRotatedParts) {
  // Two cubes (m, side a) at x = +-a/2 form a 2a x a x a box of mass 2m.
  const double m = 4.0, a = 0.5;
  std::vector<km::PlacedPart> parts{{km::box(m, a, a, a), Vec3(a / 2, 0, 0), Mat3::Identity()},
                                    {km::box(m, a, a, a), Vec3(-a / 2, 0, 0), Mat3::Identity()}};
  const auto two = km::composite(parts);
  const auto ref = km::box(2 * m, 2 * a, a, a);
  EXPECT_LT((two.J_C_B.matrix() - ref.J_C_B.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(two.r_C_B.norm(), 1e-16);

  // A 1 x 2 x 3 box turned 90 deg about z (its x axis along body y) is a 2 x 1 x 3 box.
  Mat3 C_BP;
  C_BP << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // v_B = C_BP v_P: part x -> body y
  const auto turned = km::place_part({km::box(1.0, 1, 2, 3), Vec3(0.1, 0.2, 0.3), C_BP});
  EXPECT_LT((turned.J_C_B.matrix() - km::box(1.0, 2, 1, 3).J_C_B.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((turned.r_C_B - Vec3(0.1, 0.2, 0.3)).norm(), 1e-16);

  // A cluster of random point masses in random rotated/offset sub-frames against the direct sums.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PointMass> all;
  std::vector<km::PlacedPart> groups;
  for (int g = 0; g < 3; ++g) {
    const Mat3 C = random_rotation(gen);
    const Vec3 origin(u(gen), u(gen), u(gen));
    std::vector<km::MassProperties> local;
    for (int k = 0; k < 4; ++k) {
      auto pm = km::point_mass(1.0 + 0.5 * (u(gen) + 1.0));
      pm.r_C_B = Vec3(u(gen), u(gen), u(gen));
      local.push_back(pm);
      all.push_back({pm.mass_kg, origin + C * pm.r_C_B});
    }
    groups.push_back({km::combine(local), origin, C});
  }
  const auto total = km::composite(groups);
  const Mat3 J_O = km::inertia_about_point(total, Vec3::Zero()).matrix();
  EXPECT_LT((J_O - book_tensor_of_points(all)).cwiseAbs().maxCoeff(), 1e-13);

  EXPECT_THROW(km::combine(std::vector<km::MassProperties>{}), std::invalid_argument);
  EXPECT_THROW(km::place_part({km::box(1, 1, 1, 1), Vec3::Zero(), 2.0 * Mat3::Identity()}), std::invalid_argument);
}

TEST(MassProperties, FrameChangeMatchesBookTransformAndAxisMoments) {
  // book §2.2.1: I = A I0 A^T with A the base-to-body matrix. The diagonal entry I_x in body axes is
  // the moment about the body x axis, whose base components are the first row of A (eq. (2.5)).
  const auto J0 = km::InertiaTensor::from_moments_and_products(300, 420, 510, 12, -7, 20);
  const Mat3 A = mth::dcm_from_krylov({0.3, -0.4, 1.1});
  const auto J = km::rotate_inertia(J0, A);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(J.matrix()(i, i), km::moment_about_axis(J0, A.row(i).transpose()), 1e-11);
  }
  // Products: I_xy (book, positive) = -(e_x . J0 e_y).
  EXPECT_NEAR(J.I_xy(), -A.row(0).dot(J0.matrix() * A.row(1).transpose()), 1e-11);
  // Back: I0 = A^T I A.
  EXPECT_LT((km::rotate_inertia(J, A.transpose()).matrix() - J0.matrix()).cwiseAbs().maxCoeff(), 1e-11);
  // Trace (2 I_O) is frame invariant.
  EXPECT_NEAR(J.polar_moment(), J0.polar_moment(), 1e-11);
}

TEST(MassProperties, PrincipalAxesAreARightHandedRotation) {
  std::mt19937 gen(42);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 moments(100.0 + 0.2 * trial, 180.0 + 0.3 * trial, 250.0 + 0.4 * trial);  // ascending, triangle holds
    const Mat3 C_BP = random_rotation(gen);
    const auto J_B = km::InertiaTensor(C_BP * moments.asDiagonal() * C_BP.transpose());
    const auto pa = km::principal_axes(J_B);
    EXPECT_LT((pa.moments - moments).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_NEAR(pa.C_PB.determinant(), 1.0, 1e-13);
    EXPECT_LT(mth::dcm_orthonormality_error(pa.C_PB), 1e-14);
    const Mat3 D = pa.C_PB * J_B.matrix() * pa.C_PB.transpose();
    EXPECT_LT((D - Mat3(pa.moments.asDiagonal())).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(MassProperties, BadPrimitiveInputsAreRejected) {
  EXPECT_THROW(km::point_mass(0.0), std::invalid_argument);
  EXPECT_THROW(km::solid_sphere(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(km::annular_cylinder(1.0, 0.5, 0.4, 0.1), std::invalid_argument);
  EXPECT_THROW(km::annular_flywheel_mass(7800, 1.4, 1.5, 0.0), std::invalid_argument);
  EXPECT_THROW(km::box(1.0, std::nan(""), 1, 1), std::invalid_argument);
  EXPECT_THROW(km::radius_of_gyration(1.0, 0.0), std::invalid_argument);
  try {
    km::solid_cylinder(-2.0, 0.1, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder mass"), std::string::npos) << e.what();
  }
}
