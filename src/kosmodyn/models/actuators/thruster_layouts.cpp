#include "kosmodyn/models/actuators/thruster_layouts.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace kosmodyn::models::actuators {

namespace {

[[noreturn]] void fail(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string("models::actuators::") + function + ": " + what);
}

std::string describe(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

std::string label(const ThrusterGeometry& t) { return "thruster '" + t.name + "'"; }

void require_thrust_level(const char* function, double thrust_N) {
  if (!std::isfinite(thrust_N) || thrust_N < 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << "thrust_N must be finite and >= 0, got " << thrust_N;
    fail(function, os.str());
  }
}

void require_finite_vec(const char* function, const char* name, const Vec3& v) {
  if (!v.allFinite()) fail(function, std::string(name) + " must be finite, got " + describe(v));
}

void require_levels(const char* function, const std::vector<ThrusterGeometry>& set, const Eigen::VectorXd& f) {
  if (f.size() != static_cast<Eigen::Index>(set.size())) {
    fail(function, "thrust_N must have one entry per thruster (" + std::to_string(set.size()) + "), got " +
                       std::to_string(f.size()));
  }
  for (Eigen::Index i = 0; i < f.size(); ++i) require_thrust_level(function, f(i));
}

}  // namespace

ThrusterGeometry thruster_geometry(const ThrusterParams& p) {
  return ThrusterGeometry{p.name, p.position_B, p.direction_B, p.thrust_N};
}

void validate_thruster(const ThrusterGeometry& t) {
  if (!t.position_B.allFinite()) fail("validate_thruster", label(t) + ": position_B must be finite, got " + describe(t.position_B));
  if (!t.direction_B.allFinite() || std::abs(t.direction_B.norm() - 1.0) > 1e-9) {
    fail("validate_thruster", label(t) + ": direction_B must be a unit vector (|d| = 1 within 1e-9), got " +
                                  describe(t.direction_B));
  }
  if (!std::isfinite(t.thrust_N) || !(t.thrust_N > 0.0)) {
    std::ostringstream os;
    os.precision(17);
    os << label(t) << ": thrust_N must be finite and > 0, got " << t.thrust_N;
    fail("validate_thruster", os.str());
  }
}

void validate_thruster_set(const std::vector<ThrusterGeometry>& set) {
  if (set.empty()) fail("validate_thruster_set", "the thruster set must not be empty");
  std::set<std::string> names;
  for (const auto& t : set) {
    validate_thruster(t);
    if (!names.insert(t.name).second) fail("validate_thruster_set", "duplicate thruster name '" + t.name + "'");
  }
}

Vec3 force_B(const ThrusterGeometry& t, double thrust_N) {
  require_thrust_level("force_B", thrust_N);
  return thrust_N * t.direction_B;
}
Vec3 force_B(const ThrusterGeometry& t) { return force_B(t, t.thrust_N); }

Vec3 torque_B(const ThrusterGeometry& t, const Vec3& com_B, double thrust_N) {
  require_thrust_level("torque_B", thrust_N);
  require_finite_vec("torque_B", "com_B", com_B);
  // book [E9.3]: the moment of the thrust about the centre of mass, lever = r - c.
  return (t.position_B - com_B).cross(thrust_N * t.direction_B);
}
Vec3 torque_B(const ThrusterGeometry& t, const Vec3& com_B) { return torque_B(t, com_B, t.thrust_N); }

Vec3 force_B(const std::vector<ThrusterGeometry>& set, const Eigen::VectorXd& thrust_N) {
  require_levels("force_B", set, thrust_N);
  Vec3 F = Vec3::Zero();
  for (std::size_t i = 0; i < set.size(); ++i) F += thrust_N(static_cast<Eigen::Index>(i)) * set[i].direction_B;
  return F;
}

Vec3 torque_B(const std::vector<ThrusterGeometry>& set, const Vec3& com_B, const Eigen::VectorXd& thrust_N) {
  require_levels("torque_B", set, thrust_N);
  require_finite_vec("torque_B", "com_B", com_B);
  Vec3 tau = Vec3::Zero();
  for (std::size_t i = 0; i < set.size(); ++i) {
    tau += (set[i].position_B - com_B).cross(thrust_N(static_cast<Eigen::Index>(i)) * set[i].direction_B);
  }
  return tau;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> torque_influence(const std::vector<ThrusterGeometry>& set,
                                                          const Vec3& com_B) {
  validate_thruster_set(set);
  require_finite_vec("torque_influence", "com_B", com_B);
  Eigen::Matrix<double, 3, Eigen::Dynamic> T(3, static_cast<Eigen::Index>(set.size()));
  for (std::size_t i = 0; i < set.size(); ++i) {
    T.col(static_cast<Eigen::Index>(i)) = (set[i].position_B - com_B).cross(set[i].direction_B);
  }
  return T;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_influence(const std::vector<ThrusterGeometry>& set,
                                                          const Vec3& com_B) {
  const auto T = torque_influence(set, com_B);
  Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, T.cols());
  W.topRows<3>() = T;
  for (std::size_t i = 0; i < set.size(); ++i) W.block<3, 1>(3, static_cast<Eigen::Index>(i)) = set[i].direction_B;
  return W;
}

CoupleCheck check_pure_couple(const ThrusterGeometry& a, const ThrusterGeometry& b, double tol_rel) {
  validate_thruster(a);
  validate_thruster(b);
  if (!std::isfinite(tol_rel) || !(tol_rel >= 0.0)) fail("check_pure_couple", "tol_rel must be finite and >= 0");
  const double P = std::min(a.thrust_N, b.thrust_N);
  CoupleCheck c;
  const Vec3 F = P * (a.direction_B + b.direction_B);
  c.net_force_N = F.norm();
  c.torque_B = a.position_B.cross(P * a.direction_B) + b.position_B.cross(P * b.direction_B);
  c.is_pure_couple = c.net_force_N <= tol_rel * P;
  return c;
}

Fig31Layout fig31_layout(double thrust_N, double L1_m, double L2_m, double L3_m, const Vec3& centre_B) {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      std::ostringstream os;
      os.precision(17);
      os << name << " must be finite and > 0, got " << v;
      fail("fig31_layout", os.str());
    }
  };
  positive("thrust_N", thrust_N);
  positive("L1_m", L1_m);
  positive("L2_m", L2_m);
  positive("L3_m", L3_m);
  require_finite_vec("fig31_layout", "centre_B", centre_B);

  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
  const double h1 = 0.5 * L1_m, h2 = 0.5 * L2_m, h3 = 0.5 * L3_m;
  Fig31Layout L;
  auto add = [&](const char* name, const Vec3& offset, const Vec3& dir) {
    L.thrusters.push_back(ThrusterGeometry{name, centre_B + offset, dir, thrust_N});
  };
  // Each pair: two antiparallel nozzle axes in the plane through the centre perpendicular to its
  // axis, their lines of action L_i apart (digest book_ch3_4 §1.1). (r x d) per thruster is
  // +-(L_i/2) along the axis, so the pair gives +-P L_i; the directions cancel, so no net force.
  add("A1a", h1 * ey, ez);    // (0, +L1/2, 0) x (0, 0, +1) = (+L1/2, 0, 0)
  add("A1b", -h1 * ey, -ez);  // (0, -L1/2, 0) x (0, 0, -1) = (+L1/2, 0, 0)
  add("A2a", h1 * ey, -ez);   // (0, +L1/2, 0) x (0, 0, -1) = (-L1/2, 0, 0)
  add("A2b", -h1 * ey, ez);   // (0, -L1/2, 0) x (0, 0, +1) = (-L1/2, 0, 0)
  add("B1a", h2 * ez, ex);    // (0, 0, +L2/2) x (+1, 0, 0) = (0, +L2/2, 0)
  add("B1b", -h2 * ez, -ex);  // (0, 0, -L2/2) x (-1, 0, 0) = (0, +L2/2, 0)
  add("B2a", h2 * ez, -ex);   // (0, 0, +L2/2) x (-1, 0, 0) = (0, -L2/2, 0)
  add("B2b", -h2 * ez, ex);   // (0, 0, -L2/2) x (+1, 0, 0) = (0, -L2/2, 0)
  add("C1a", h3 * ex, ey);    // (+L3/2, 0, 0) x (0, +1, 0) = (0, 0, +L3/2)
  add("C1b", -h3 * ex, -ey);  // (-L3/2, 0, 0) x (0, -1, 0) = (0, 0, +L3/2)
  add("C2a", h3 * ex, -ey);   // (+L3/2, 0, 0) x (0, -1, 0) = (0, 0, -L3/2)
  add("C2b", -h3 * ex, ey);   // (-L3/2, 0, 0) x (0, +1, 0) = (0, 0, -L3/2)
  L.pairs = {CouplePair{0, 1, 0, +1, L1_m}, CouplePair{2, 3, 0, -1, L1_m}, CouplePair{4, 5, 1, +1, L2_m},
             CouplePair{6, 7, 1, -1, L2_m}, CouplePair{8, 9, 2, +1, L3_m}, CouplePair{10, 11, 2, -1, L3_m}};
  return L;
}

double exhaust_velocity_m_s(double isp_s, double g_m_s2) {
  if (!std::isfinite(isp_s) || !(isp_s > 0.0)) fail("exhaust_velocity_m_s", "isp_s must be finite and > 0, got " + std::to_string(isp_s));
  if (!std::isfinite(g_m_s2) || !(g_m_s2 > 0.0)) fail("exhaust_velocity_m_s", "g_m_s2 must be finite and > 0, got " + std::to_string(g_m_s2));
  return g_m_s2 * isp_s;  // book [E10.2]: q = w / g
}

double mass_flow_kg_s(double thrust_N, double isp_s, double g_m_s2) {
  require_thrust_level("mass_flow_kg_s", thrust_N);
  return thrust_N / exhaust_velocity_m_s(isp_s, g_m_s2);  // book [E10.1]: P = m_c w
}

double propellant_used_kg(double thrust_N, double on_time_s, double isp_s, double g_m_s2) {
  if (!std::isfinite(on_time_s) || on_time_s < 0.0) fail("propellant_used_kg", "on_time_s must be finite and >= 0, got " + std::to_string(on_time_s));
  return mass_flow_kg_s(thrust_N, isp_s, g_m_s2) * on_time_s;
}

namespace {
// Book §1.10 (seed lines as the digest book_ch1 §4.2 gives them). The nominal value is the
// midpoint of the printed range: the book gives no single value for a range.
const PropellantPreset kPresets[] = {
    {"h2o2", 150.0, 150.0, 150.0, "book §1.10 L1054: 150 s for hydrogen peroxide [7] (digest book_ch1 §4.2 row 39)"},
    {"hydrazine", 180.0, 230.0, 205.0, "book §1.10 L1054: 180-230 s for hydrazine [74] (digest book_ch1 §4.2 row 39)"},
    {"bipropellant", 300.0, 400.0, 350.0, "book §1.10 L1061: bipropellant Isp reaches 300-400 s (digest book_ch1 §4.2 row 40)"},
    {"electrothermal", 200.0, 250.0, 225.0, "book §1.10 L1093: electrothermal (ammonia) 200-250 s (digest book_ch1 §4.2 row 42)"},
    {"spt", 1000.0, 1500.0, 1250.0, "book §1.10 L1093: stationary plasma thrusters (xenon) 1000-1500 s (digest book_ch1 §4.2 row 43)"},
};
}  // namespace

PropellantPreset propellant_preset(const std::string& name) {
  for (const auto& p : kPresets) {
    if (p.name == name) return p;
  }
  if (name == "cold_gas") {
    fail("propellant_preset",
         "the book (§1.10) describes cold-gas (nitrogen) jets but gives no specific impulse for them, so "
         "there is no preset 'cold_gas'; give the thruster's isp_s explicitly");
  }
  std::string known;
  for (const auto& p : kPresets) known += (known.empty() ? "" : ", ") + p.name;
  fail("propellant_preset", "unknown propellant '" + name + "' (known: " + known + ")");
}

std::vector<std::string> propellant_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : kPresets) names.push_back(p.name);
  return names;
}

}  // namespace kosmodyn::models::actuators
