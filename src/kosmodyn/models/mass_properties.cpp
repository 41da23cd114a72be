#include "kosmodyn/models/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace kosmodyn::models {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void require_positive(const char* what, double v, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " must be positive and finite, got " + fmt(v) + " " + unit);
  }
}

void require_non_negative(const char* what, double v, const char* unit) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " must be non-negative and finite, got " + fmt(v) + " " + unit);
  }
}

// Axisymmetric tensor with `axial` about `axis` and `transverse` about the two others.
Mat3 axisymmetric(double axial, double transverse, Axis axis) {
  Vec3 d = Vec3::Constant(transverse);
  d[static_cast<int>(axis)] = axial;
  return d.asDiagonal();
}

void require_rotation(const Mat3& C, const char* what) {
  const double defect = math::dcm_orthonormality_error(C);
  if (!std::isfinite(defect) || defect > 1e-9 || C.determinant() < 0.0) {
    throw std::invalid_argument(std::string(what) + " must be a proper rotation matrix (orthonormal to 1e-9, det +1); "
                                "orthonormality defect " + fmt(defect) + ", det " + fmt(C.determinant()));
  }
}

}  // namespace

InertiaCheck check_inertia(const Mat3& J, double rel_tol) {
  InertiaCheck c;
  c.finite = J.allFinite();
  if (!c.finite) {
    c.message = "inertia tensor has a non-finite entry";
    return c;
  }
  const double scale = std::max(std::abs(J.trace()), 1e-300);
  const double tol = rel_tol * scale;
  const double asym = (J - J.transpose()).cwiseAbs().maxCoeff();
  c.symmetric = asym <= tol;
  const Mat3 S = 0.5 * (J + J.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> es(S, Eigen::EigenvaluesOnly);
  c.principal_moments = es.eigenvalues();  // ascending
  const Vec3& m = c.principal_moments;
  c.positive_semidefinite = m[0] >= -tol;
  c.positive_definite = m[0] > tol;
  // With ascending moments the only inequality that can fail is m0 + m1 >= m2.
  c.triangle_inequalities = m[0] + m[1] >= m[2] - tol;

  std::ostringstream msg;
  msg.precision(10);
  if (!c.symmetric) msg << "inertia tensor is not symmetric (largest |J - J^T| entry " << asym << " kg m^2); ";
  if (!c.positive_semidefinite) {
    msg << "inertia tensor has a negative principal moment " << m[0] << " kg m^2 (principal moments " << m.transpose()
        << "); ";
  }
  if (!c.triangle_inequalities) {
    msg << "principal moments " << m.transpose() << " kg m^2 violate the triangle inequality I1 + I2 >= I3 "
        << "(book §2.1) by " << (m[2] - m[0] - m[1]) << " kg m^2; ";
  }
  c.message = msg.str();
  if (!c.message.empty()) c.message.resize(c.message.size() - 2);  // drop the trailing "; "
  return c;
}

InertiaTensor::InertiaTensor(const Mat3& J, double rel_tol) {
  const InertiaCheck c = check_inertia(J, rel_tol);
  if (!c.physically_realisable()) throw std::invalid_argument("InertiaTensor: " + c.message);
  J_ = 0.5 * (J + J.transpose());
}

InertiaTensor InertiaTensor::from_moments_and_products(double I_x, double I_y, double I_z, double I_xy, double I_xz,
                                                       double I_yz, double rel_tol) {
  Mat3 J;
  // book §2.1: the tensor carries the (positive-as-defined) products with a minus sign
  J << I_x, -I_xy, -I_xz,  //
      -I_xy, I_y, -I_yz,   //
      -I_xz, -I_yz, I_z;
  return InertiaTensor(J, rel_tol);
}

InertiaTensor InertiaTensor::diagonal(double I_x, double I_y, double I_z, double rel_tol) {
  return InertiaTensor(Vec3(I_x, I_y, I_z).asDiagonal().toDenseMatrix(), rel_tol);
}

MassProperties point_mass(double m) {
  require_positive("point mass", m, "kg");
  return MassProperties{m, Vec3::Zero(), InertiaTensor()};
}

MassProperties solid_sphere(double m, double R) {
  require_positive("sphere mass", m, "kg");
  require_positive("sphere radius", R, "m");
  const double I = 0.4 * m * R * R;
  return MassProperties{m, Vec3::Zero(), InertiaTensor::diagonal(I, I, I)};
}

MassProperties solid_cylinder(double m, double R, double H, Axis axis) {
  require_positive("cylinder mass", m, "kg");
  require_positive("cylinder radius", R, "m");
  require_non_negative("cylinder length", H, "m");
  // book §2.1: I_x = M R^2 / 2 (eq. (2.3) with R0 = 0)
  return MassProperties{m, Vec3::Zero(), InertiaTensor(axisymmetric(0.5 * m * R * R, m * (3.0 * R * R + H * H) / 12.0, axis))};
}

MassProperties annular_cylinder(double m, double R0, double R, double H, Axis axis) {
  require_positive("annular cylinder mass", m, "kg");
  require_non_negative("annular cylinder inner radius R0", R0, "m");
  require_positive("annular cylinder outer radius R", R, "m");
  require_non_negative("annular cylinder length", H, "m");
  if (!(R0 < R)) {
    throw std::invalid_argument("annular cylinder: inner radius R0 = " + fmt(R0) + " m must be below the outer radius R = " +
                                fmt(R) + " m");
  }
  const double s = R * R + R0 * R0;
  // book eq. (2.3): I_x = M (R^2 + R0^2) / 2
  return MassProperties{m, Vec3::Zero(), InertiaTensor(axisymmetric(0.5 * m * s, m * (3.0 * s + H * H) / 12.0, axis))};
}

MassProperties annular_cylinder_from_density(double rho, double R0, double R, double H, Axis axis) {
  require_positive("annular cylinder length (axial thickness)", H, "m");
  return annular_cylinder(annular_flywheel_mass(rho, R0, R, H), R0, R, H, axis);
}

MassProperties thin_walled_cylinder(double m, double R, double H, Axis axis) {
  require_positive("thin-walled cylinder mass", m, "kg");
  require_positive("thin-walled cylinder radius", R, "m");
  require_non_negative("thin-walled cylinder length", H, "m");
  // book §2.1: I_x ~= M R^2 for a thin wall; transverse: ring moment m R^2/2 plus m H^2/12 along the length
  return MassProperties{m, Vec3::Zero(), InertiaTensor(axisymmetric(m * R * R, 0.5 * m * R * R + m * H * H / 12.0, axis))};
}

MassProperties box(double m, double h1, double h2, double h3) {
  require_positive("box mass", m, "kg");
  require_non_negative("box size along x", h1, "m");
  require_non_negative("box size along y", h2, "m");
  require_non_negative("box size along z", h3, "m");
  // book Example 2.2
  return MassProperties{m, Vec3::Zero(),
                        InertiaTensor::diagonal(m * (h2 * h2 + h3 * h3) / 12.0, m * (h1 * h1 + h3 * h3) / 12.0,
                                                m * (h1 * h1 + h2 * h2) / 12.0)};
}

double annular_flywheel_mass(double rho, double R0, double R, double H) {
  require_positive("flywheel density", rho, "kg/m^3");
  require_non_negative("flywheel inner radius R0", R0, "m");
  require_positive("flywheel outer radius R", R, "m");
  require_positive("flywheel thickness H", H, "m");
  if (!(R0 < R)) throw std::invalid_argument("flywheel: inner radius R0 must be below the outer radius R");
  return math::kPi * rho * H * (R * R - R0 * R0);  // book eq. (2.2)
}

double annular_flywheel_axial_inertia(double rho, double R0, double R, double H) {
  (void)annular_flywheel_mass(rho, R0, R, H);  // same argument checks
  return 0.5 * math::kPi * rho * H * (std::pow(R, 4) - std::pow(R0, 4));  // book eq. (2.1)
}

double radius_of_gyration(double I, double m) {
  require_non_negative("moment of inertia", I, "kg m^2");
  require_positive("mass", m, "kg");
  return std::sqrt(I / m);  // book §2.1: I = M r^2
}

double moment_about_axis(const InertiaTensor& J, const Vec3& axis) {
  const double n = axis.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument("moment_about_axis: axis must be a non-zero finite vector");
  const Vec3 r = axis / n;
  return r.dot(J.matrix() * r);  // book eq. (2.5), I_r = (I r) . r
}

InertiaTensor rotate_inertia(const InertiaTensor& J_A, const Mat3& C_BA) {
  require_rotation(C_BA, "rotate_inertia: C_BA");
  return InertiaTensor(C_BA * J_A.matrix() * C_BA.transpose());  // book §2.2.1: I = A I0 A^T
}

InertiaTensor inertia_about_point(const MassProperties& b, const Vec3& r_O_B) {
  const Vec3 d = b.r_C_B - r_O_B;
  // book eq. (2.4) with products: I_XY = I_xy + M x0 y0 (the tensor element is minus that)
  return InertiaTensor(b.J_C_B.matrix() + b.mass_kg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
}

InertiaTensor central_inertia_from_point(const InertiaTensor& J_O_B, double m, const Vec3& r_C_B, const Vec3& r_O_B) {
  require_positive("mass", m, "kg");
  const Vec3 d = r_C_B - r_O_B;
  return InertiaTensor(J_O_B.matrix() - m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
}

MassProperties place_part(const PlacedPart& p) {
  require_rotation(p.C_BP, "place_part: C_BP");
  MassProperties out;
  out.mass_kg = p.part_P.mass_kg;
  out.r_C_B = p.r_P_B + p.C_BP * p.part_P.r_C_B;
  out.J_C_B = rotate_inertia(p.part_P.J_C_B, p.C_BP);
  return out;
}

MassProperties combine(std::span<const MassProperties> parts) {
  if (parts.empty()) throw std::invalid_argument("combine: no parts");
  double M = 0.0;
  Vec3 first_moment = Vec3::Zero();
  for (const auto& p : parts) {
    require_positive("part mass", p.mass_kg, "kg");
    M += p.mass_kg;
    first_moment += p.mass_kg * p.r_C_B;
  }
  const Vec3 r_C = first_moment / M;
  Mat3 J = Mat3::Zero();
  for (const auto& p : parts) J += inertia_about_point(p, r_C).matrix();  // additivity, book §2.1
  return MassProperties{M, r_C, InertiaTensor(J)};
}

MassProperties composite(std::span<const PlacedPart> parts) {
  std::vector<MassProperties> placed;
  placed.reserve(parts.size());
  for (const auto& p : parts) placed.push_back(place_part(p));
  return combine(placed);
}

PrincipalAxes principal_axes(const InertiaTensor& J_B) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(J_B.matrix());
  if (es.info() != Eigen::Success) throw std::runtime_error("principal_axes: eigen-decomposition failed");
  Mat3 V = es.eigenvectors();  // columns: principal axes in B components, J = V diag V^T
  if (V.determinant() < 0.0) V.col(2) = -V.col(2);  // make the triad right-handed
  return PrincipalAxes{es.eigenvalues(), V.transpose()};
}

}  // namespace kosmodyn::models
