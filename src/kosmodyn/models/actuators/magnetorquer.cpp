// Magnetorquers: magnetorquer.hpp says what and why.
#include "kosmodyn/models/actuators/magnetorquer.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/models/disturbances/magnetic.hpp"

namespace kosmodyn::models::actuators {

namespace {

[[noreturn]] void fail(const std::string& who, const std::string& what) {
  throw std::invalid_argument("magnetorquer " + who + ": " + what);
}
std::string coil_label(const MagnetorquerCoil& c) { return c.name.empty() ? std::string("(unnamed)") : "'" + c.name + "'"; }
bool finite(const Vec3& v) { return v.allFinite(); }

// |B| below this is taken as no field: the realisable-torque split and the least-norm dipole
// divide by |B|^2. The Earth's field in orbit is 1e-5..6e-5 T; 1e-15 T is nine decades lower.
constexpr double kMinField_T = 1e-15;

Vec3 unit_field(const Vec3& B, const char* function) {
  if (!finite(B)) fail(function, "B must be finite");
  const double n = B.norm();
  if (!(n > kMinField_T)) fail(function, "B must be non-zero (|B| > 1e-15 T)");
  return B / n;
}

}  // namespace

void validate(MagnetorquerCoil& c) {
  const std::string who = coil_label(c);
  if (!finite(c.axis_B) || !(c.axis_B.norm() > 1e-12)) fail(who, "axis_B must be a finite non-zero vector");
  if (!std::isfinite(c.max_dipole_Am2) || !(c.max_dipole_Am2 > 0.0)) fail(who, "max_dipole_Am2 must be finite and > 0");
  if (!std::isfinite(c.max_power_W) || c.max_power_W < 0.0) fail(who, "max_power_W must be finite and >= 0");
  if (!std::isfinite(c.core_length_m) || c.core_length_m < 0.0) fail(who, "core_length_m must be finite and >= 0");
  if (!std::isfinite(c.mass_kg) || c.mass_kg < 0.0) fail(who, "mass_kg must be finite and >= 0");
  c.axis_B.normalize();
}

void validate(MagnetorquerSet& s) {
  if (s.coils.empty()) fail("set", "at least one coil is needed");
  for (auto& c : s.coils) validate(c);
  if (!finite(s.residual_dipole_B_Am2)) fail("set", "residual_dipole_B_Am2 must be finite");
}

MagnetorquerCoil magnetorquer_preset(const std::string& name, const Vec3& axis_B) {
  MagnetorquerCoil c;
  c.name = name;
  c.axis_B = axis_B;
  if (name == "meteor_560") {
    c.max_dipole_Am2 = 560.0;  // book §6.2.1: first Meteor torquer, 560 A m^2 (digest §3.1 item 6-9)
    c.core_length_m = 0.8;     // book §6.2.1: core 0.8 m
    c.core_material = "electrical steel 10850";  // book §6.2.1 (digest §3.1 item 6-12)
  } else if (name == "meteor_400") {
    c.max_dipole_Am2 = 400.0;  // book §6.2.1: "later reduced to 400 A m^2"
    c.core_length_m = 0.8;
    c.core_material = "electrical steel 10850";
  } else if (name == "small_100") {
    c.max_dipole_Am2 = 100.0;  // book §6.2.1: small-spacecraft torquer (digest §3.1 item 6-11)
    c.core_length_m = 0.7;     // core 0.7 m
    c.mass_kg = 1.3;           // mass 1.3 kg
    c.core_material = "electrical steel 10850";
  } else {
    std::ostringstream os;
    os << "unknown preset '" << name << "', expected one of:";
    for (const auto& n : magnetorquer_preset_names()) os << ' ' << n;
    throw std::invalid_argument("magnetorquer: " + os.str());
  }
  validate(c);
  return c;
}

std::vector<std::string> magnetorquer_preset_names() { return {"meteor_560", "meteor_400", "small_100"}; }

MagnetorquerSet orthogonal_magnetorquers(const Vec3& max_dipole, const Vec3& residual) {
  MagnetorquerSet s;
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    MagnetorquerCoil c;
    c.name = names[k];
    c.axis_B = Vec3::Unit(k);
    c.max_dipole_Am2 = max_dipole[k];
    s.coils.push_back(c);
  }
  s.residual_dipole_B_Am2 = residual;
  validate(s);
  return s;
}

Vec3 coil_dipole_B(const MagnetorquerSet& s, const Eigen::VectorXd& m) {
  if (static_cast<std::size_t>(m.size()) != s.coils.size()) fail("set", "one moment per coil is needed");
  if (!m.allFinite()) fail("set", "coil moments must be finite");
  Vec3 P = Vec3::Zero();
  for (std::size_t k = 0; k < s.coils.size(); ++k) P += m[static_cast<Eigen::Index>(k)] * s.coils[k].axis_B;  // [E9.1]: moments add as vectors
  return P;
}

Vec3 spacecraft_dipole_B(const MagnetorquerSet& s, const Eigen::VectorXd& m) { return coil_dipole_B(s, m) + s.residual_dipole_B_Am2; }

Vec3 magnetic_torque_B(const Vec3& P_B, const Vec3& B_B) { return disturbances::magnetic_torque_B(P_B, B_B); }

Vec3 unrealisable_torque_B(const Vec3& M, const Vec3& B) {
  if (!finite(M)) fail("unrealisable_torque_B", "M_cmd must be finite");
  const Vec3 b = unit_field(B, "unrealisable_torque_B");
  return b * b.dot(M);
}

Vec3 realisable_torque_B(const Vec3& M, const Vec3& B) { return M - unrealisable_torque_B(M, B); }

Vec3 dipole_for_torque_B(const Vec3& M, const Vec3& B) {
  if (!finite(M)) fail("dipole_for_torque_B", "M_cmd must be finite");
  unit_field(B, "dipole_for_torque_B");
  // (B x M) x B = M |B|^2 - B (B . M): the realisable part times |B|^2.
  return B.cross(M) / B.squaredNorm();
}

DipoleAllocation allocate_dipole(const MagnetorquerSet& s, const Vec3& P) {
  if (s.coils.empty()) fail("set", "at least one coil is needed");
  if (!finite(P)) fail("allocate_dipole", "wanted dipole must be finite");
  const Eigen::Index n = static_cast<Eigen::Index>(s.coils.size());
  Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, n);
  for (Eigen::Index k = 0; k < n; ++k) A.col(k) = s.coils[static_cast<std::size_t>(k)].axis_B;
  DipoleAllocation out;
  // Minimum-norm least squares: the pseudo-inverse of the 3 x n axes matrix.
  out.moments_Am2 = A.completeOrthogonalDecomposition().solve(P);
  double scale = 1.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lim = s.coils[static_cast<std::size_t>(k)].max_dipole_Am2;
    const double mk = std::abs(out.moments_Am2[k]);
    if (mk > lim) scale = std::min(scale, lim / mk);
  }
  out.scale = scale;
  out.saturated = scale < 1.0;
  out.moments_Am2 *= scale;  // one factor for all coils: the dipole keeps its direction
  out.dipole_B_Am2 = A * out.moments_Am2;
  return out;
}

double coil_power_W(const MagnetorquerSet& s, const Eigen::VectorXd& m) {
  if (static_cast<std::size_t>(m.size()) != s.coils.size()) fail("set", "one moment per coil is needed");
  double p = 0.0;
  for (std::size_t k = 0; k < s.coils.size(); ++k) {
    const double r = m[static_cast<Eigen::Index>(k)] / s.coils[k].max_dipole_Am2;
    p += s.coils[k].max_power_W * r * r;
  }
  return p;
}

}  // namespace kosmodyn::models::actuators
