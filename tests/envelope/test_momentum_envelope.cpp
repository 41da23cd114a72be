// Momentum and torque envelopes of wheel sets (control/momentum_envelope.hpp) against the book's
// §4.6.2 figures as corrected by the digest (reference/book_ch3_4.md §2.9, V6, V7, §7 items
// 14-18), against closed forms derived by hand (marked [derived], the derivation in the comment),
// and the volume against an independent Monte Carlo estimate.
//
// Tolerances: 1e-12 (relative to the figure's scale) where a closed form is compared, the digest's
// printed digits (half a unit of the last printed digit) where a printed number is compared, and
// 4 standard deviations for the Monte Carlo estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "kosmodyn/control/momentum_envelope.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::math::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTight = 1e-12;

double deg(double d) { return d * kPi / 180.0; }
double alpha_star() { return std::atan(std::sqrt(2.0)); }  // digest §2.9

Eigen::VectorXd equal_limits(Eigen::Index n, double h) { return Eigen::VectorXd::Constant(n, h); }

// The interior angles of a face polygon, in degrees.
std::vector<double> face_angles_deg(const Envelope& e, const EnvelopeFace& f) {
  std::vector<double> a;
  const std::size_t n = f.vertices.size();
  for (std::size_t t = 0; t < n; ++t) {
    const Vec3 p = e.vertices_B[f.vertices[(t + n - 1) % n]], q = e.vertices_B[f.vertices[t]],
               r = e.vertices_B[f.vertices[(t + 1) % n]];
    a.push_back(std::acos((p - q).normalized().dot((r - q).normalized())) * 180.0 / kPi);
  }
  return a;
}

// Expects that `f` throws std::invalid_argument whose message contains every one of `parts`.
template <class F>
void expect_refused(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "message [" << msg << "] lacks [" << p << "]";
  }
}

// ---- the 4-wheel pyramid (book §4.6.2, digest §2.9, V6) ------------------------------------------

TEST(PyramidEnvelope, BookLayoutIsTheMatrixOfEq49) {
  // digest §2.9 (4.9): A = (1/sqrt3) [[1,1,1,1],[1,-1,-1,1],[1,1,-1,-1]] for alpha*, beta1 = pi/4.
  Eigen::Matrix<double, 3, 4> book;
  book << 1, 1, 1, 1, 1, -1, -1, 1, 1, 1, -1, -1;
  book /= std::sqrt(3.0);
  EXPECT_LT((named_axis_set("pyramid4") - book).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((pyramid4_axes(alpha_star(), kPi / 4) - book).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(book_cone_half_angle_rad() * 180.0 / kPi, 54.7356, 5e-5);  // digest: 54.7356 deg
}

TEST(PyramidEnvelope, IsTheRhombicDodecahedronWithRhombusFacesOfSide2H) {
  const double H = 0.7;  // any H*: every length scales with it
  const Envelope e = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, H));
  // digest §2.9 [book]: 12 faces, 14 vertices, 24 edges, equal rhombi of side 2H*.
  EXPECT_EQ(e.faces.size(), 12u);
  EXPECT_EQ(e.vertices_B.size(), 14u);
  EXPECT_EQ(e.edges.size(), 24u);
  // Face angles arccos(1/3) = 70.53 deg and 109.47 deg (digest §7 item 15: the book's "alpha and
  // pi - alpha" = 54.74/125.26 deg is wrong).
  const double acute = std::acos(1.0 / 3.0) * 180.0 / kPi;
  double worst_side = 0.0, worst_angle = 0.0;
  for (const auto& f : e.faces) {
    ASSERT_EQ(f.vertices.size(), 4u);
    for (std::size_t t = 0; t < 4; ++t) {
      const double side = (e.vertices_B[f.vertices[t]] - e.vertices_B[f.vertices[(t + 1) % 4]]).norm();
      worst_side = std::max(worst_side, std::abs(side - 2 * H));
    }
    for (double a : face_angles_deg(e, f)) {
      worst_angle = std::max(worst_angle, std::min(std::abs(a - acute), std::abs(a - (180.0 - acute))));
      EXPECT_GT(std::abs(a - 54.7356), 10.0) << "the book's printed rhombus angle";
    }
  }
  EXPECT_LT(worst_side, kTight);
  EXPECT_LT(worst_angle, 1e-9);  // degrees; acos near 70 deg loses ~1e-14 relative
  EXPECT_NEAR(acute, 70.53, 0.005);
  // [derived] the vertices: 6 four-valent ones at 4/sqrt3 H* (two on each axis: all wheels at the
  // same sign, or two pairs), 8 three-valent ones at 2H* (one wheel against the other three).
  std::map<std::size_t, int> degree;
  for (const auto& ed : e.edges) {
    ++degree[ed.vertices[0]];
    ++degree[ed.vertices[1]];
  }
  int n3 = 0, n4 = 0;
  for (std::size_t v = 0; v < e.vertices_B.size(); ++v) {
    if (degree[v] == 3) {
      ++n3;
      EXPECT_NEAR(e.vertices_B[v].norm(), 2 * H, kTight);
    } else if (degree[v] == 4) {
      ++n4;
      EXPECT_NEAR(e.vertices_B[v].norm(), 4 / std::sqrt(3.0) * H, kTight);
    }
  }
  EXPECT_EQ(n3, 8);
  EXPECT_EQ(n4, 6);
  std::printf("[measured] pyramid: %zu faces, %zu vertices, %zu edges; side error %.1e, angle error %.1e deg\n",
              e.faces.size(), e.vertices_B.size(), e.edges.size(), worst_side, worst_angle);
}

TEST(PyramidEnvelope, FiguresAgreeWithTheDigestsCorrectedValues) {
  const double H = 1.3;
  const Envelope e = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, H));
  const double H3 = H * H * H;
  // Closed forms (digest §2.9, §7 item 16): V = 128 sqrt3 / 9 H*^3, r = 2 sqrt(2/3) H*,
  // R = 4 sqrt3 / 3 H*, chi_min = r / 4H*, chi_max = R / 4H*, (R - r)/r = sqrt2 - 1 [derived from r, R].
  EXPECT_NEAR(e.volume / H3, 128.0 * std::sqrt(3.0) / 9.0, kTight * 25);
  EXPECT_NEAR(e.inscribed_radius / H, 2.0 * std::sqrt(2.0 / 3.0), kTight);
  EXPECT_NEAR(e.circumscribed_radius / H, 4.0 * std::sqrt(3.0) / 3.0, kTight);
  EXPECT_NEAR(e.chi_min, 2.0 * std::sqrt(2.0 / 3.0) / 4.0, kTight);
  EXPECT_NEAR(e.chi_max, std::sqrt(3.0) / 3.0, kTight);
  const double nonsph = (e.circumscribed_radius - e.inscribed_radius) / e.inscribed_radius;
  EXPECT_NEAR(nonsph, std::sqrt(2.0) - 1.0, kTight);
  // The same against the digest's printed digits (V6).
  EXPECT_NEAR(e.volume / H3, 24.63, 0.005);
  EXPECT_NEAR(e.inscribed_radius / H, 1.63, 0.005);
  EXPECT_NEAR(e.circumscribed_radius / H, 2.31, 0.005);
  EXPECT_NEAR(e.chi_min, 0.41, 0.005);
  EXPECT_NEAR(e.chi_max, 0.58, 0.005);
  EXPECT_NEAR(nonsph, 0.41, 0.005);
  // Equal capacity on the three axes: H_x* = H_y* = H_z* = 4 sqrt3/3 H* = 2.309 H* (digest §2.9).
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 d = Vec3::Unit(axis);
    EXPECT_NEAR(capacity(e, d) / H, 4.0 * std::sqrt(3.0) / 3.0, kTight);
    EXPECT_NEAR(capacity(e, -d) / H, 2.309, 0.0005);
  }
  // The book's volume 64/3 H*^3 = 21.33 H*^3 is wrong (digest §7 item 16): it is 13 % too small.
  EXPECT_GT(e.volume / H3 - 64.0 / 3.0, 3.0);
  // Against the 3-wheel cube (8 H*^3, digest §2.9 [derived]): 3.08 times, not the book's 2.67.
  const Envelope cube = compute_envelope(orthogonal3_axes(), equal_limits(3, H));
  EXPECT_NEAR(e.volume / cube.volume, 3.08, 0.005);
  EXPECT_NEAR(e.volume / cube.volume, 16.0 * std::sqrt(3.0) / 9.0, kTight);
  EXPECT_GT(std::abs(e.volume / cube.volume - 2.67), 0.4);
  // digest §2.9: "the 4-wheel inscribed size is 1.63 times that of the 3-wheel system".
  EXPECT_NEAR(e.inscribed_radius / cube.inscribed_radius, 1.63, 0.005);
  std::printf("[measured] pyramid: V = %.15f H^3 (128 sqrt3/9 = %.15f, diff %.1e), r - 2 sqrt(2/3) = %.1e H, "
              "R - 4 sqrt3/3 = %.1e H, chi %.6f/%.6f, V4/V3 = %.6f\n",
              e.volume / H3, 128.0 * std::sqrt(3.0) / 9.0, e.volume / H3 - 128.0 * std::sqrt(3.0) / 9.0,
              e.inscribed_radius / H - 2.0 * std::sqrt(2.0 / 3.0), e.circumscribed_radius / H - 4.0 * std::sqrt(3.0) / 3.0,
              e.chi_min, e.chi_max, e.volume / cube.volume);
}

TEST(PyramidEnvelope, CoordinatePlaneSectionsAreSquaresOfSide4Sqrt23) {
  // digest §2.9: the sections by the coordinate planes are squares with side 4 sqrt(2/3) H* and
  // their vertices on the axes, i.e. at d = 4 sqrt3/3 H* (the side is d sqrt 2). A square with
  // vertices (+-d, 0), (0, +-d) has the radial function d / (|cos t| + |sin t|).
  const double H = 2.0, d = 4.0 * std::sqrt(3.0) / 3.0 * H;
  EXPECT_NEAR(d * std::sqrt(2.0), 4.0 * std::sqrt(2.0 / 3.0) * H, kTight);
  EXPECT_NEAR(d * std::sqrt(2.0) / H, 3.266, 0.0005);  // printed
  const Envelope e = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, H));
  double worst = 0.0;
  for (int plane = 0; plane < 3; ++plane) {
    for (int k = 0; k < 48; ++k) {
      const double t = deg(7.5 * k + 0.3);
      Vec3 dir = Vec3::Zero();
      dir[(plane + 1) % 3] = std::cos(t);
      dir[(plane + 2) % 3] = std::sin(t);
      worst = std::max(worst, std::abs(capacity(e, dir) - d / (std::abs(std::cos(t)) + std::abs(std::sin(t)))));
    }
  }
  EXPECT_LT(worst, kTight * d);
  std::printf("[measured] pyramid sections: largest deviation from the square %.1e N m s\n", worst);
}

TEST(PyramidEnvelope, AxisWidthsFollowTheCorrectedFormulaForAnyAlphaAndBeta1) {
  // digest §2.9 (§7 item 14, the book prints 4 instead of 2):
  //   H_x* = 4 H* cos alpha,  H_y* = H_z* = 2 H* sin alpha (sin b1 + cos b1)   (0 < b1 < pi/2).
  // These are the envelope's widths (support values). [derived] Along x the width is also the
  // capacity for every b1 (the all-"+" vertex sum_k a_k = (4 cos alpha, 0, 0) lies on the axis);
  // along y it is the capacity only at b1 = pi/4, where the farthest vertex lies on the y axis.
  const double H = 1.0;
  for (double a_deg : {35.0, 54.7356103172453, 70.0}) {
    for (double b_deg : {15.0, 30.0, 45.0, 60.0}) {
      const double a = deg(a_deg), b = deg(b_deg);
      const Envelope e = compute_envelope(pyramid4_axes(a, b), equal_limits(4, H));
      EXPECT_NEAR(support(e, Vec3::UnitX()), 4 * H * std::cos(a), kTight);
      EXPECT_NEAR(capacity(e, Vec3::UnitX()), 4 * H * std::cos(a), kTight);
      const double wy = 2 * H * std::sin(a) * (std::sin(b) + std::cos(b));
      EXPECT_NEAR(support(e, Vec3::UnitY()), wy, kTight);
      EXPECT_NEAR(support(e, Vec3::UnitZ()), wy, kTight);
      if (b_deg == 45.0) {
        EXPECT_NEAR(capacity(e, Vec3::UnitY()), wy, kTight);
      } else {
        EXPECT_LT(capacity(e, Vec3::UnitY()), wy - 1e-3);
      }
    }
  }
  // The book's printed 4 H* sin alpha (sin b1 + cos b1) would give 2 x 2.309 H* on y at alpha*,
  // contradicting its own H_x* = H_y*.
  const Envelope e = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, H));
  EXPECT_GT(4 * std::sin(alpha_star()) * std::sqrt(2.0) - capacity(e, Vec3::UnitY()), 2.0);
}

TEST(PyramidEnvelope, BookLayoutHasTheLargestVolumeOverAlpha) {
  // digest §2.9: the book's claim that alpha* maximises the volume "agrees with a numeric sweep".
  // [derived] V(alpha) = 64 H*^3 sin^2(alpha) cos(alpha), stationary at tan^2 alpha = 2.
  const double v_star = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, 1.0)).volume;
  for (double da : {-0.2, -0.05, -0.01, 0.01, 0.05, 0.2}) {
    const double a = alpha_star() + da;
    const double v = compute_envelope(pyramid4_axes(a, kPi / 4), equal_limits(4, 1.0)).volume;
    EXPECT_LT(v, v_star);
    EXPECT_NEAR(v, 64 * std::sin(a) * std::sin(a) * std::cos(a), kTight * 64);
  }
}

// ---- 5 and 6 wheels (digest §2.9 table, V7, §7 items 17, 18) ---------------------------------------

TEST(ConeEnvelope, FiveWheelsGiveThe20FaceZonohedronWithTheCorrectedVolume) {
  const double H = 1.0, a = alpha_star();
  const Envelope e = compute_envelope(named_axis_set("cone5"), equal_limits(5, H));
  // [book] a convex 20-face zonohedron; [derived] n(n-1)+2 = 22 vertices, 2n(n-1) = 40 edges
  // (no three axes of a cone are coplanar).
  EXPECT_EQ(e.faces.size(), 20u);
  EXPECT_EQ(e.vertices_B.size(), 22u);
  EXPECT_EQ(e.edges.size(), 40u);
  // Volume, digest §7 item 17: (40/3) H*^3 (9 sin72 + 3 sin36) sin^2(alpha) cos(alpha) = 52.98 H*^3;
  // the book prints 10 sin72 (57.86 H*^3).
  const double s72 = std::sin(deg(72)), s36 = std::sin(deg(36));
  const double v_closed = 40.0 / 3.0 * (9 * s72 + 3 * s36) * std::sin(a) * std::sin(a) * std::cos(a);
  EXPECT_NEAR(e.volume, v_closed, kTight * 60);
  EXPECT_NEAR(e.volume, 52.98, 0.005);
  EXPECT_GT(57.86 - e.volume, 4.0);  // the book's value is wrong
  // The corrected formula holds for every alpha (the sum over 3-subsets of a cone's |det|).
  for (double a2 : {deg(30), deg(65)}) {
    const Envelope e2 = compute_envelope(cone_axes(5, a2, 0.3), equal_limits(5, H));
    EXPECT_NEAR(e2.volume, 40.0 / 3.0 * (9 * s72 + 3 * s36) * std::sin(a2) * std::sin(a2) * std::cos(a2), kTight * 60);
  }
  // R = 5 H* cos(alpha*) = 5/sqrt3 H* [derived: the all-"+" vertex] = 2.89 H* (printed).
  EXPECT_NEAR(e.circumscribed_radius, 5 * std::cos(a) * H, kTight);
  EXPECT_NEAR(e.circumscribed_radius, 2.89, 0.005);
  // r = 2.17 H* (printed). [derived] The nearest faces are those of adjacent wheels (72 deg apart):
  // n = a_i x a_j / |.|, sum_k |n . a_k| = s c (5 sin72) / sqrt(s^2 sin^2 72 + 4 c^2 sin^2 36)
  // (s, c = sin, cos alpha*), i.e. r = 5 sin72 / (sqrt3 sqrt(sin^2 72 + 2 sin^2 36)) H*.
  EXPECT_NEAR(e.inscribed_radius, 5 * s72 / (std::sqrt(3.0) * std::sqrt(s72 * s72 + 2 * s36 * s36)) * H, kTight);
  EXPECT_NEAR(e.inscribed_radius, 2.17, 0.005);
  // Face angles: the rhombi of axes 72 and 144 deg apart in azimuth, gamma = arccos(cos^2 a +
  // sin^2 a cos(dbeta)) = 57.36 deg and 101.9 deg (printed), 10 faces of each (digest §2.9).
  std::map<long, int> by_angle;  // the acute-or-right angle between a face's two axes, 0.01 deg bins
  for (const auto& f : e.faces) {
    ASSERT_EQ(f.generators.size(), 2u);
    const double g = std::acos(e.generators[f.generators[0]].direction_B.dot(e.generators[f.generators[1]].direction_B)) * 180 / kPi;
    by_angle[std::lround(g * 100)]++;
  }
  ASSERT_EQ(by_angle.size(), 2u);
  EXPECT_NEAR(by_angle.begin()->first / 100.0, 57.36, 0.01);  // printed digit 0.005 + the 0.01-deg bin 0.005
  EXPECT_NEAR(by_angle.rbegin()->first / 100.0, 101.9, 0.05);
  EXPECT_EQ(by_angle.begin()->second, 10);
  EXPECT_EQ(by_angle.rbegin()->second, 10);
  std::printf("[measured] 5 wheels: V = %.12f H^3 (closed form diff %.1e), r = %.12f H (diff %.1e), R = %.12f H (diff %.1e)\n",
              e.volume, e.volume - v_closed, e.inscribed_radius,
              e.inscribed_radius - 5 * s72 / (std::sqrt(3.0) * std::sqrt(s72 * s72 + 2 * s36 * s36)), e.circumscribed_radius,
              e.circumscribed_radius - 5 * std::cos(a));
}

TEST(ConeEnvelope, SixWheelsGiveThe30FaceZonohedronWithInscribedRadius8Over3) {
  const double H = 0.5, a = alpha_star();
  const Envelope e = compute_envelope(named_axis_set("cone6"), equal_limits(6, H));
  EXPECT_EQ(e.faces.size(), 30u);       // [book]
  EXPECT_EQ(e.vertices_B.size(), 32u);  // [derived] n(n-1)+2
  EXPECT_EQ(e.edges.size(), 60u);       // [derived] 2n(n-1)
  // V = 144 sqrt3 H*^3 sin^2(alpha) cos(alpha) = 96 H*^3 at alpha* (digest §2.9).
  const double H3 = H * H * H;
  EXPECT_NEAR(e.volume / H3, 96.0, kTight * 96);
  EXPECT_NEAR(e.volume / H3, 144 * std::sqrt(3.0) * std::sin(a) * std::sin(a) * std::cos(a), kTight * 96);
  // R = 6 H* cos(alpha*) = 3.46 H*; r = 8/3 H* = 2.67 H* (digest §7 item 18: the book's "cbrt 3 H*"
  // is an OCR error, cbrt 3 = 1.44).
  EXPECT_NEAR(e.circumscribed_radius / H, 6 * std::cos(a), kTight);
  EXPECT_NEAR(e.circumscribed_radius / H, 3.46, 0.005);
  EXPECT_NEAR(e.inscribed_radius / H, 8.0 / 3.0, kTight);
  EXPECT_NEAR(e.inscribed_radius / H, 2.67, 0.005);
  EXPECT_GT(e.inscribed_radius / H - std::cbrt(3.0), 1.0);
  // gamma = 48.2, 90, 109.5 deg (printed), "12 + 12 + 6 pyramids" (digest §2.9).
  std::map<long, int> by_angle;
  for (const auto& f : e.faces) {
    const double g = std::acos(e.generators[f.generators[0]].direction_B.dot(e.generators[f.generators[1]].direction_B)) * 180 / kPi;
    by_angle[std::lround(g * 10)]++;
  }
  ASSERT_EQ(by_angle.size(), 3u);
  auto it = by_angle.begin();
  EXPECT_EQ(it->first, 482);
  EXPECT_EQ(it->second, 12);
  ++it;
  EXPECT_EQ(it->first, 900);
  EXPECT_EQ(it->second, 12);
  ++it;
  EXPECT_EQ(it->first, 1095);
  EXPECT_EQ(it->second, 6);
  std::printf("[measured] 6 wheels: V - 96 = %.1e H^3, r - 8/3 = %.1e H, R - 6 cos(alpha*) = %.1e H\n", e.volume / H3 - 96.0,
              e.inscribed_radius / H - 8.0 / 3.0, e.circumscribed_radius / H - 6 * std::cos(a));
}

TEST(ConeEnvelope, SixWheelsAfterOneTwoAndThreeFailuresGive20And12FacesAndAParallelepiped) {
  // digest §2.9: "After 1, 2 or 3 failures, the 6-wheel S becomes a 20-face solid, a 12-face solid
  // and a parallelepiped respectively." A failed wheel has limit 0.
  const Eigen::Matrix3Xd a = named_axis_set("cone6");
  Eigen::VectorXd h = equal_limits(6, 1.0);
  const std::array<std::size_t, 3> expected{20, 12, 6};
  const std::array<int, 3> failed{2, 5, 0};
  for (int f = 0; f < 3; ++f) {
    h[failed[f]] = 0.0;
    const Envelope e = compute_envelope(a, h);
    EXPECT_EQ(e.faces.size(), expected[f]) << f + 1 << " failures";
    EXPECT_EQ(e.working_wheels, 5u - f);
  }
  // The parallelepiped of wheels 2, 4, 5 (1-based): V = 8 |det(a_2, a_4, a_5)|.
  const Envelope e = compute_envelope(a, h);
  Eigen::Matrix3d m;
  m << a.col(1), a.col(3), a.col(4);
  EXPECT_NEAR(e.volume, 8 * std::abs(m.determinant()), kTight * 8);
}

TEST(ConeEnvelope, ConeAxisIsAParameter) {
  // digest §7 item 20: the 6-wheel cone of §4.1 lies along Oy, the pyramid of §4.6.2 along Ox.
  const double a = alpha_star();
  for (int axis = 0; axis < 3; ++axis) {
    const Envelope e = compute_envelope(cone_axes(6, a, 0.0, axis), equal_limits(6, 1.0));
    Vec3 c = Vec3::Zero();
    c[axis] = 1.0;
    EXPECT_NEAR(capacity(e, c), 6 * std::cos(a), kTight);  // the all-"+" vertex on the cone axis
    EXPECT_NEAR(e.volume, 96.0, kTight * 96);
  }
}

// ---- 3 wheels and the 3 + 1 standby scheme -----------------------------------------------------------

TEST(SmallSets, OrthogonalThreeIsTheCubeOfSide2H) {
  const double H = 3.0;
  const Envelope e = compute_envelope(orthogonal3_axes(), equal_limits(3, H));
  EXPECT_EQ(e.faces.size(), 6u);
  EXPECT_EQ(e.vertices_B.size(), 8u);
  EXPECT_EQ(e.edges.size(), 12u);
  // digest §2.9: cube of side 2H*, V = 8 H*^3, R = sqrt3 H* = 1.73 H*, r = H*; chi 0.33 / 0.58;
  // (R - r)/r = 0.73.
  EXPECT_NEAR(e.volume, 8 * H * H * H, kTight * 8 * H * H * H);
  EXPECT_NEAR(e.circumscribed_radius, std::sqrt(3.0) * H, kTight * H);
  EXPECT_NEAR(e.inscribed_radius, H, kTight * H);
  EXPECT_NEAR(e.chi_min, 0.33, 0.005);
  EXPECT_NEAR(e.chi_max, 0.58, 0.005);
  EXPECT_NEAR((e.circumscribed_radius - e.inscribed_radius) / e.inscribed_radius, 0.73, 0.005);
}

TEST(SmallSets, StandbyThreePlusOne) {
  // [derived] axes e1, e2, e3, s = (1,1,1)/sqrt3, limit H each:
  //  * V = 8 H^3 (|det(e1,e2,e3)| + 3 |det(e_i,e_j,s)|) = 8 (1 + sqrt3) H^3;
  //  * faces: normals e_k (from e_i x e_j; support 1 + 1/sqrt3) and e_i x s ~ (0,-1,1)/sqrt2 and its
  //    permutations (support sqrt2): 2 x 6 = 12 faces, none with three coplanar axes;
  //  * r = sqrt2 H; R = |(1 + 1/sqrt3)(1,1,1)| H = (sqrt3 + 1) H (all wheels "+").
  //  * one main wheel failed (book §4.1): the parallelepiped of e2, e3, s, V = 8 H^3 / sqrt3.
  const double H = 1.0;
  const Envelope e = compute_envelope(named_axis_set("standby3+1"), equal_limits(4, H));
  EXPECT_EQ(e.faces.size(), 12u);
  EXPECT_EQ(e.vertices_B.size(), 14u);
  EXPECT_NEAR(e.volume, 8 * (1 + std::sqrt(3.0)), kTight * 30);
  EXPECT_NEAR(e.inscribed_radius, std::sqrt(2.0), kTight);
  EXPECT_NEAR(e.circumscribed_radius, std::sqrt(3.0) + 1.0, kTight);
  EXPECT_NEAR(capacity(e, Vec3::UnitZ()), 1 + 1 / std::sqrt(3.0), kTight);  // the face of normal e3
  Eigen::VectorXd h = equal_limits(4, H);
  h[0] = 0.0;
  const Envelope f = compute_envelope(named_axis_set("standby3+1"), h);
  EXPECT_EQ(f.faces.size(), 6u);
  EXPECT_NEAR(f.volume, 8 / std::sqrt(3.0), kTight * 8);
}

// ---- general geometry ---------------------------------------------------------------------------------

Eigen::Matrix3Xd random_axes(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3Xd a(3, n);
  for (int k = 0; k < n; ++k) {
    const Vec3 v(g(rng), g(rng), g(rng));
    a.col(k) = v.normalized();
  }
  return a;
}

TEST(EnvelopeGeometry, VolumeAgreesWithAMonteCarloEstimate) {
  // Independent of the determinant sum: the fraction of uniform points in a box that satisfy every
  // face inequality. Box: |x_i| <= the envelope's width along axis i, computed here from the
  // definition sum_k h_k |a_k,i|. Binomial standard deviation of the estimate:
  // B sqrt(p (1 - p) / N); the test asserts 4 of them (a false alarm 6e-5 of the time; the seed
  // is fixed, so the outcome is reproducible).
  std::mt19937_64 rng(20240612);
  struct Case {
    std::string name;
    Eigen::Matrix3Xd axes;
    Eigen::VectorXd h;
  };
  std::vector<Case> cases{{"pyramid4", named_axis_set("pyramid4"), equal_limits(4, 1.0)},
                          {"cone5", named_axis_set("cone5"), equal_limits(5, 0.8)},
                          {"standby3+1", named_axis_set("standby3+1"), equal_limits(4, 2.0)}};
  Eigen::VectorXd h7(7);
  h7 << 0.5, 1.0, 1.5, 2.0, 0.7, 1.2, 0.9;  // unequal limits
  cases.push_back({"random 7", random_axes(7, rng), h7});
  const int N = 1000000;
  for (const auto& c : cases) {
    const Envelope e = compute_envelope(c.axes, c.h);
    Vec3 half = Vec3::Zero();
    for (Eigen::Index k = 0; k < c.axes.cols(); ++k) half += c.h[k] * c.axes.col(k).cwiseAbs();
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    long hits = 0;
    for (int i = 0; i < N; ++i) {
      const Vec3 x(half.x() * u(rng), half.y() * u(rng), half.z() * u(rng));
      hits += contains(e, x, 0.0) ? 1 : 0;
    }
    const double box = 8 * half.prod(), p = static_cast<double>(hits) / N;
    const double estimate = box * p, sigma = box * std::sqrt(p * (1 - p) / N);
    EXPECT_LT(std::abs(estimate - e.volume), 4 * sigma) << c.name;
    std::printf("[measured] %-10s V = %.6f, Monte Carlo %.6f +- %.6f (1 sigma, N = %d): %.2f sigma\n", c.name.c_str(), e.volume,
                estimate, sigma, N, std::abs(estimate - e.volume) / sigma);
  }
}

TEST(EnvelopeGeometry, FacesVerticesAndSupportAgreeOnRandomSets) {
  // The faces (an H-description) and the vertices (sign vectors, a V-description) are built apart;
  // they must describe the same polytope: every vertex inside every face, each face's vertices on
  // its plane, the support from the definition sum_k h_k |d . a_k| equal to the largest d . v.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lim(0.3, 2.0);
  for (int n : {3, 4, 6, 9}) {
    const Eigen::Matrix3Xd a = random_axes(n, rng);
    Eigen::VectorXd h(n);
    for (int k = 0; k < n; ++k) h[k] = lim(rng);
    const Envelope e = compute_envelope(a, h);
    const std::size_t F = static_cast<std::size_t>(n * (n - 1)), V = F + 2, E = 2 * F;
    EXPECT_EQ(e.faces.size(), F);  // generic axes: n(n-1) faces
    EXPECT_EQ(e.vertices_B.size(), V);
    EXPECT_EQ(e.edges.size(), E);
    const double scale = h.sum();
    for (const auto& f : e.faces) {
      for (const auto& v : e.vertices_B) EXPECT_LE(f.normal_B.dot(v), f.support + kTight * scale);
      for (std::size_t vi : f.vertices) EXPECT_NEAR(f.normal_B.dot(e.vertices_B[vi]), f.support, kTight * scale);
    }
    for (int t = 0; t < 50; ++t) {
      const Vec3 d = random_axes(1, rng).col(0);
      double best = -1e300;
      for (const auto& v : e.vertices_B) best = std::max(best, d.dot(v));
      double def = 0.0;
      for (int k = 0; k < n; ++k) def += h[k] * std::abs(d.dot(a.col(k)));
      EXPECT_NEAR(support(e, d), def, kTight * scale);
      EXPECT_NEAR(best, def, kTight * scale);
      // The capacity point lies on the boundary, and a little beyond it is outside.
      const double c = capacity(e, d);
      EXPECT_NE(classify_point(e, c * d).kind, PointClass::Interior);
      EXPECT_FALSE(contains(e, (c * (1 + 1e-9)) * d));
      EXPECT_TRUE(contains(e, (c * (1 - 1e-9)) * d));
      EXPECT_NEAR(chi(e, d), c / scale, kTight);
    }
  }
}

TEST(EnvelopeGeometry, CoplanarAxesMakeOnePolygonFace) {
  // Axes e1, e2, (e1+e2)/sqrt2 (coplanar) and e3, limit 1: [derived] a hexagonal prism, the
  // hexagon being the zonogon of the three coplanar axes: 8 faces, 12 vertices, 18 edges;
  // V = 8 (1 + 1/sqrt2 + 1/sqrt2) = 8 (1 + sqrt2); r = 1 (the caps); capacity along x =
  // min(support 1 + 1/sqrt2 of the face normal to x, sqrt2 / cos45 = 2) = 1 + 1/sqrt2.
  Eigen::Matrix3Xd a(3, 4);
  a << 1, 0, 1 / std::sqrt(2.0), 0, 0, 1, 1 / std::sqrt(2.0), 0, 0, 0, 0, 1;
  const Envelope e = compute_envelope(a, equal_limits(4, 1.0));
  EXPECT_EQ(e.faces.size(), 8u);
  EXPECT_EQ(e.vertices_B.size(), 12u);
  EXPECT_EQ(e.edges.size(), 18u);
  int hexagons = 0;
  for (const auto& f : e.faces) {
    if (f.vertices.size() == 6) {
      ++hexagons;
      EXPECT_NEAR(std::abs(f.normal_B.z()), 1.0, kTight);
      // [derived] edges along 0, 45, 90, 180, 225, 270 deg turn by 45, 45, 90, 45, 45, 90 deg:
      // interior angles 135, 135, 90, 135, 135, 90.
      int right = 0, obtuse = 0;
      for (double ang : face_angles_deg(e, f)) {
        right += std::abs(ang - 90.0) < 1e-9 ? 1 : 0;
        obtuse += std::abs(ang - 135.0) < 1e-9 ? 1 : 0;
      }
      EXPECT_EQ(right, 2);
      EXPECT_EQ(obtuse, 4);
    } else {
      EXPECT_EQ(f.vertices.size(), 4u);
    }
  }
  EXPECT_EQ(hexagons, 2);
  EXPECT_NEAR(e.volume, 8 * (1 + std::sqrt(2.0)), kTight * 20);
  EXPECT_NEAR(e.inscribed_radius, 1.0, kTight);
  EXPECT_NEAR(capacity(e, Vec3::UnitX()), 1 + 1 / std::sqrt(2.0), kTight);
}

TEST(EnvelopeGeometry, ParallelAndOppositeAxesAddTheirLimits) {
  // Wheels along e1 (1 N m s), -e1 (0.5), e2, e3 (1): the box [-1.5, 1.5] x [-1, 1] x [-1, 1].
  Eigen::Matrix3Xd a(3, 4);
  a << 1, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  Eigen::VectorXd h(4);
  h << 1.0, 0.5, 1.0, 1.0;
  const Envelope e = compute_envelope(a, h);
  EXPECT_EQ(e.faces.size(), 6u);
  EXPECT_EQ(e.vertices_B.size(), 8u);
  EXPECT_EQ(e.generators.size(), 3u);
  EXPECT_NEAR(e.volume, 12.0, kTight * 12);
  EXPECT_NEAR(capacity(e, Vec3::UnitX()), 1.5, kTight);
  // At +x both x wheels are saturated: wheel 1 at +h along its axis, wheel 2 at -h along its own
  // (its axis is -e1); the y and z wheels are free.
  const PointClassification pc = classify_point(e, Vec3(1.5, 0.0, 0.0));
  EXPECT_EQ(pc.kind, PointClass::Face);
  EXPECT_EQ(pc.wheel_saturation, (std::vector<int>{1, -1, 0, 0}));
}

// ---- saturation classification (digest A4 item 7) ------------------------------------------------------

TEST(Classification, PyramidFaceCentreEdgeMidpointAndVertex) {
  // [derived] With a_1..a_4 the columns of (4.9), H* = 2:
  //  * face centre H*(a3 + a4) = H*(2, 0, -2)/sqrt3: the face of normal ~ a1 x a2 = (2, 0, -2),
  //    wheels 3, 4 saturated "+", 1, 2 free; its distance is r = 2 sqrt(2/3) H*;
  //  * edge midpoint H*(a1 + a2 + a3): d = (1, -1/2, 1/2) has d.a4 = 0 and d.a1,2,3 > 0, so the edge
  //    with wheel 4 free, 1, 2, 3 at "+";
  //  * three-valent vertex H*(a1 + a2 + a3 - a4) (d = (1, -1, 1)), four-valent H*(a1 + a2 + a3 + a4).
  // The digest: a face has 2 wheels saturated, an edge 3, a vertex all 4.
  const double H = 2.0;
  const Eigen::Matrix3Xd a = named_axis_set("pyramid4");
  const Envelope e = compute_envelope(a, equal_limits(4, H));
  const Vec3 face = H * (a.col(2) + a.col(3));
  const Vec3 edge = H * (a.col(0) + a.col(1) + a.col(2));
  const Vec3 vert3 = H * (a.col(0) + a.col(1) + a.col(2) - a.col(3));
  const Vec3 vert4 = H * (a.col(0) + a.col(1) + a.col(2) + a.col(3));
  EXPECT_NEAR(face.norm(), e.inscribed_radius, kTight);

  PointClassification pc = classify_point(e, face);
  EXPECT_EQ(pc.kind, PointClass::Face);
  EXPECT_EQ(pc.saturated_wheels, 2u);
  EXPECT_EQ(pc.wheel_saturation, (std::vector<int>{0, 0, 1, 1}));

  pc = classify_point(e, edge);
  EXPECT_EQ(pc.kind, PointClass::Edge);
  EXPECT_EQ(pc.saturated_wheels, 3u);
  EXPECT_EQ(pc.wheel_saturation, (std::vector<int>{1, 1, 1, 0}));

  pc = classify_point(e, vert3);
  EXPECT_EQ(pc.kind, PointClass::Vertex);
  EXPECT_EQ(pc.active_faces.size(), 3u);
  EXPECT_EQ(pc.wheel_saturation, (std::vector<int>{1, 1, 1, -1}));

  pc = classify_point(e, vert4);
  EXPECT_EQ(pc.kind, PointClass::Vertex);
  EXPECT_EQ(pc.active_faces.size(), 4u);
  EXPECT_EQ(pc.saturated_wheels, 4u);

  EXPECT_EQ(classify_point(e, 0.5 * face).kind, PointClass::Interior);
  EXPECT_EQ(classify_point(e, 0.5 * face).saturated_wheels, 0u);
  EXPECT_EQ(classify_point(e, 1.001 * vert3).kind, PointClass::Outside);
  EXPECT_EQ(classify_point(e, 1.001 * face).kind, PointClass::Outside);
  EXPECT_EQ(point_class_name(classify_point(e, edge).kind), "edge");
}

TEST(Classification, PointsBuiltFromTheDefinitionOnRandomSets) {
  // From the definition of the zonotope, for generic axes: a generic direction t picks the vertex
  // sum_k sign(t.a_k) h_k a_k (all wheels saturated); a direction n perpendicular to a_i and a_j
  // picks the face centre sum_{k != i,j} sign(n.a_k) h_k a_k (n - 2 saturated); a generic
  // direction perpendicular to a_i picks the midpoint of an edge parallel to a_i (n - 1 saturated).
  std::mt19937_64 rng(99);
  for (int n : {4, 5, 7}) {
    const Eigen::Matrix3Xd a = random_axes(n, rng);
    Eigen::VectorXd h(n);
    for (int k = 0; k < n; ++k) h[k] = 0.5 + 0.25 * k;
    const Envelope e = compute_envelope(a, h);
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 t = random_axes(1, rng).col(0);
      const int i = trial % n, j = (trial + 1) % n;
      const Vec3 nf = a.col(i).cross(a.col(j)).normalized();
      const Vec3 te = (t - t.dot(a.col(i)) * a.col(i)).normalized();
      Vec3 vert = Vec3::Zero(), face = Vec3::Zero(), edge = Vec3::Zero();
      for (int k = 0; k < n; ++k) {
        vert += (t.dot(a.col(k)) > 0 ? 1 : -1) * h[k] * a.col(k);
        if (k != i && k != j) face += (nf.dot(a.col(k)) > 0 ? 1 : -1) * h[k] * a.col(k);
        if (k != i) edge += (te.dot(a.col(k)) > 0 ? 1 : -1) * h[k] * a.col(k);
      }
      const PointClassification pv = classify_point(e, vert), pf = classify_point(e, face), pe = classify_point(e, edge);
      EXPECT_EQ(pv.kind, PointClass::Vertex);
      EXPECT_EQ(pv.saturated_wheels, static_cast<std::size_t>(n));
      EXPECT_EQ(pf.kind, PointClass::Face);
      EXPECT_EQ(pf.saturated_wheels, static_cast<std::size_t>(n - 2));
      EXPECT_EQ(pf.wheel_saturation[i], 0);
      EXPECT_EQ(pf.wheel_saturation[j], 0);
      EXPECT_EQ(pe.kind, PointClass::Edge);
      EXPECT_EQ(pe.saturated_wheels, static_cast<std::size_t>(n - 1));
      EXPECT_EQ(pe.wheel_saturation[i], 0);
    }
  }
}

// ---- the torque envelope -------------------------------------------------------------------------------

TEST(TorqueEnvelope, IsTheSameZonotopeInNewtonMetres) {
  // Same set, torque limits M_max: the torque capacity along each axis of the pyramid is
  // 4 sqrt3/3 M_max (digest §2.9 with H* -> M_max; book (4.4) m = A^-1 M with |m_i| <= M_max).
  const double M = 0.1;
  const Envelope t = compute_envelope(named_axis_set("pyramid4"), equal_limits(4, M), EnvelopeQuantity::Torque);
  EXPECT_EQ(t.quantity, EnvelopeQuantity::Torque);
  EXPECT_EQ(quantity_unit(t.quantity), "N m");
  EXPECT_EQ(quantity_name(t.quantity), "torque");
  EXPECT_EQ(quantity_unit(EnvelopeQuantity::Momentum), "N m s");
  EXPECT_NEAR(capacity(t, Vec3::UnitY()), 4 * std::sqrt(3.0) / 3 * M, kTight);
  EXPECT_NEAR(t.inscribed_radius, 2 * std::sqrt(2.0 / 3.0) * M, kTight);
  EXPECT_EQ(t.faces.size(), 12u);
}

// ---- bad input ---------------------------------------------------------------------------------------------

TEST(EnvelopeInput, BadInputIsRefusedWithAClearMessage) {
  Eigen::Matrix3Xd planar(3, 3);
  planar << 1, 0, 1 / std::sqrt(2.0), 0, 1, 1 / std::sqrt(2.0), 0, 0, 0;
  expect_refused([&] { compute_envelope(planar, equal_limits(3, 1.0)); }, {"rank 2", "plane"});
  Eigen::Matrix3Xd line(3, 3);
  line << 1, -1, 1, 0, 0, 0, 0, 0, 0;
  expect_refused([&] { compute_envelope(line, equal_limits(3, 1.0)); }, {"rank 1", "line"});
  Eigen::VectorXd neg = equal_limits(4, 1.0);
  neg[1] = -0.5;
  expect_refused([&] { compute_envelope(named_axis_set("pyramid4"), neg); }, {"wheel 2", "-0.5", "N m s", ">= 0"});
  expect_refused([&] { compute_envelope(named_axis_set("pyramid4"), neg, EnvelopeQuantity::Torque); }, {"torque", "N m"});
  Eigen::VectorXd nan = equal_limits(4, 1.0);
  nan[3] = std::nan("");
  expect_refused([&] { compute_envelope(named_axis_set("pyramid4"), nan); }, {"wheel 4"});
  Eigen::Matrix3Xd not_unit = orthogonal3_axes();
  not_unit.col(2) = Vec3(1, 1, 1);
  expect_refused([&] { compute_envelope(not_unit, equal_limits(3, 1.0)); }, {"wheel 3", "unit vector"});
  expect_refused([&] { compute_envelope(orthogonal3_axes().leftCols(2), equal_limits(2, 1.0)); }, {"at least 3", "got 2"});
  expect_refused([&] { compute_envelope(orthogonal3_axes(), equal_limits(4, 1.0)); }, {"one momentum limit per wheel"});
  Eigen::VectorXd two_failed = equal_limits(4, 1.0);
  two_failed[0] = two_failed[2] = 0.0;
  expect_refused([&] { compute_envelope(named_axis_set("pyramid4"), two_failed); }, {"at least 3 wheels with a limit > 0", "got 2"});
  const Envelope e = compute_envelope(orthogonal3_axes(), equal_limits(3, 1.0));
  expect_refused([&] { capacity(e, Vec3::Zero()); }, {"non-zero"});
  expect_refused([&] { named_axis_set("tetra"); }, {"tetra", "pyramid4", "cone6", "standby3+1"});
  expect_refused([&] { cone_axes(5, 0.0); }, {"alpha"});
  expect_refused([&] { cone_axes(2, 0.5); }, {"at least 3"});
}

}  // namespace
