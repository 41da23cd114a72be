#include "kosmodyn/control/cmg_cluster.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {
constexpr double kPi = 3.14159265358979323846;

Vec3 perpendicular_ref(const Vec3& h) {
  // The coordinate axis least aligned with h, crossed with h: a deterministic reference.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(h[i]) < std::abs(h[k])) k = i;
  return Vec3::Unit(k).cross(h).normalized();
}
CmgCluster from_axes(const Eigen::Matrix3Xd& H, double G, double lm) {
  Eigen::Matrix3Xd R(3, H.cols());
  for (Eigen::Index i = 0; i < H.cols(); ++i) R.col(i) = perpendicular_ref(H.col(i).normalized());
  return make_cmg_cluster(H.colwise().normalized(), R, G, lm);
}
}  // namespace

CmgCluster make_cmg_cluster(const Eigen::Matrix3Xd& axes, const Eigen::Matrix3Xd& refs, double G, double lm) {
  const char* f = "make_cmg_cluster";
  detail::require_positive(f, "momentum_Nms", G);
  detail::require_positive(f, "gimbal_rate_limit_rad_s", lm);
  if (axes.cols() < 1 || axes.cols() > kMaxCmgs)
    detail::fail(f, "gimbal_axes_B.cols()", "in [1, 12]", static_cast<double>(axes.cols()));
  if (refs.cols() != axes.cols())
    detail::fail(f, "spin_refs_B.cols()", "equal to gimbal_axes_B.cols()", static_cast<double>(refs.cols()));
  CmgCluster c;
  c.momentum_Nms = G;
  c.gimbal_rate_limit_rad_s = lm;
  c.gimbal_axes_B.resize(3, axes.cols());
  c.spin_refs_B.resize(3, axes.cols());
  for (Eigen::Index i = 0; i < axes.cols(); ++i) {
    const Vec3 h = axes.col(i), r = refs.col(i);
    if (!h.allFinite() || std::abs(h.norm() - 1.0) > 1e-6) detail::fail(f, "|gimbal_axes_B column|", "1", h.norm());
    if (!r.allFinite() || std::abs(r.norm() - 1.0) > 1e-6) detail::fail(f, "|spin_refs_B column|", "1", r.norm());
    const Vec3 hn = h.normalized(), rn = r.normalized();
    if (std::abs(hn.dot(rn)) > 1e-9) detail::fail(f, "h_i . g_ref,i", "0 (perpendicular)", hn.dot(rn));
    c.gimbal_axes_B.col(i) = hn;
    c.spin_refs_B.col(i) = rn;
  }
  return c;
}

void check_gimbal_angles(const CmgCluster& c, const CmgVector& beta, const char* function) {
  if (beta.size() != c.size()) detail::fail(function, "beta_rad.size()", "the cluster size", static_cast<double>(beta.size()));
  if (!beta.allFinite()) detail::fail(function, "beta_rad", "finite", beta.sum());
}

CmgMatrix spin_directions(const CmgCluster& c, const CmgVector& beta) {
  check_gimbal_angles(c, beta, "spin_directions");
  CmgMatrix g(3, c.size());
  for (int i = 0; i < c.size(); ++i) {
    const Vec3 h = c.gimbal_axes_B.col(i), r = c.spin_refs_B.col(i);
    g.col(i) = std::cos(beta[i]) * r + std::sin(beta[i]) * h.cross(r);
  }
  return g;
}

Vec3 normalised_momentum(const CmgCluster& c, const CmgVector& beta) { return spin_directions(c, beta).rowwise().sum(); }
Vec3 cluster_momentum_B(const CmgCluster& c, const CmgVector& beta) { return c.momentum_Nms * normalised_momentum(c, beta); }

CmgMatrix torque_jacobian(const CmgCluster& c, const CmgVector& beta) {
  const CmgMatrix g = spin_directions(c, beta);
  CmgMatrix A(3, c.size());
  for (int i = 0; i < c.size(); ++i) A.col(i) = -Vec3(c.gimbal_axes_B.col(i)).cross(Vec3(g.col(i)));
  return A;
}

Vec3 cluster_momentum_rate_B(const CmgCluster& c, const CmgVector& beta, const CmgVector& rates) {
  if (rates.size() != c.size()) detail::fail("cluster_momentum_rate_B", "rates.size()", "the cluster size", static_cast<double>(rates.size()));
  return -c.momentum_Nms * (torque_jacobian(c, beta) * rates);
}

Vec3 cluster_body_torque_B(const CmgCluster& c, const CmgVector& beta, const CmgVector& rates, const Vec3& w_B) {
  return -cluster_momentum_rate_B(c, beta, rates) - w_B.cross(cluster_momentum_B(c, beta));
}

Vec3 required_fixed_base_torque(const CmgCluster& c, const CmgVector& beta, const Vec3& u_B, const Vec3& w_B) {
  if (!u_B.allFinite() || !w_B.allFinite()) detail::fail("required_fixed_base_torque", "u_B, w_B", "finite", u_B.sum() + w_B.sum());
  return u_B / c.momentum_Nms + w_B.cross(normalised_momentum(c, beta));
}

double scale_to_rate_limit(const CmgCluster& c, CmgVector& rates) {
  const double m = rates.cwiseAbs().maxCoeff();
  if (!(m > c.gimbal_rate_limit_rad_s)) return 1.0;
  const double k = c.gimbal_rate_limit_rad_s / m;
  rates *= k;
  return k;
}

Vec3 vscmg_body_torque_B(const CmgCluster& c, const CmgVector& beta, const CmgVector& Om, double Js, const CmgVector& rates,
                         const CmgVector& acc, const Vec3& w_B) {
  const char* f = "vscmg_body_torque_B";
  detail::require_positive(f, "spin_inertia_kgm2", Js);
  if (Om.size() != c.size() || rates.size() != c.size() || acc.size() != c.size())
    detail::fail(f, "wheel_speed/gimbal_rates/wheel_accel size", "the cluster size", static_cast<double>(Om.size()));
  const CmgMatrix g = spin_directions(c, beta);
  const CmgMatrix A = torque_jacobian(c, beta);
  Vec3 M = Vec3::Zero(), H = Vec3::Zero();
  for (int i = 0; i < c.size(); ++i) {
    M += -Js * acc[i] * Vec3(g.col(i)) + Js * Om[i] * rates[i] * Vec3(A.col(i));
    H += Js * Om[i] * Vec3(g.col(i));
  }
  return M - w_B.cross(H);
}

CmgCluster pair_cluster(double G, double lm) { return parallel_cluster(2, G, lm); }

CmgCluster parallel_cluster(int n, double G, double lm) {
  if (n < 1 || n > kMaxCmgs) detail::fail("parallel_cluster", "n", "in [1, 12]", n);
  Eigen::Matrix3Xd H(3, n), R(3, n);
  H.colwise() = Vec3::UnitZ();
  R.colwise() = Vec3::UnitX();
  return make_cmg_cluster(H, R, G, lm);
}

CmgCluster two_pair_cluster(double G, double lm) {
  Eigen::Matrix3Xd H(3, 4), R(3, 4);
  // Group 2's gimbal axis is -y: g_3,4 then rotate from Ox toward +Oz (digest §0, §6 item 38).
  H << 0, 0, 0, 0,  //
      0, 0, -1, -1,  //
      1, 1, 0, 0;
  R.colwise() = Vec3::UnitX();
  return make_cmg_cluster(H, R, G, lm);
}

CmgCluster pyramid_cluster(double G, double lm, double skew, double az0) {
  detail::require_finite("pyramid_cluster", "skew_rad", skew);
  detail::require_finite("pyramid_cluster", "azimuth0_rad", az0);
  if (!(std::sin(skew) > 1e-9)) detail::fail("pyramid_cluster", "skew_rad", "in (0, pi)", skew);
  Eigen::Matrix3Xd H(3, 4), R(3, 4);
  for (int k = 0; k < 4; ++k) {
    const double a = az0 + k * kPi / 2;
    const Vec3 h(std::sin(skew) * std::cos(a), std::sin(skew) * std::sin(a), std::cos(skew));
    H.col(k) = h;
    R.col(k) = Vec3::UnitZ().cross(h).normalized();
  }
  return make_cmg_cluster(H, R, G, lm);
}

CmgCluster polyhedral_cluster(int n, double G, double lm) {
  if (n == 4) {
    Eigen::Matrix3Xd H(3, 4);
    H << 1, -1, -1, 1,  //
        1, 1, -1, -1,  //
        1, 1, 1, 1;
    return from_axes(H / std::sqrt(3.0), G, lm);
  }
  if (n == 6) {
    // Icosahedron vertex directions (dodecahedron face normals), one along Ox (digest §1.1).
    Eigen::Matrix3Xd H(3, 6);
    H.col(0) = Vec3::UnitX();
    const double ct = 1.0 / std::sqrt(5.0), st = 2.0 / std::sqrt(5.0);  // theta = arctan 2
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * kPi * k / 5;
      H.col(k + 1) = Vec3(ct, st * std::cos(a), st * std::sin(a));
    }
    return from_axes(H, G, lm);
  }
  if (n == 10) {
    // Dodecahedron vertex directions (icosahedron face normals): (+-1,+-1,+-1)/sqrt3 (4 of them up to
    // sign) and the cyclic permutations of (0, +-1/phi, phi)/sqrt3 (6 up to sign).
    const double phi = 0.5 * (1.0 + std::sqrt(5.0)), ip = 1.0 / phi;
    Eigen::Matrix3Xd H(3, 10);
    H.col(0) = Vec3(1, 1, 1);
    H.col(1) = Vec3(1, 1, -1);
    H.col(2) = Vec3(1, -1, 1);
    H.col(3) = Vec3(-1, 1, 1);
    H.col(4) = Vec3(0, ip, phi);
    H.col(5) = Vec3(0, -ip, phi);
    H.col(6) = Vec3(ip, phi, 0);
    H.col(7) = Vec3(-ip, phi, 0);
    H.col(8) = Vec3(phi, 0, ip);
    H.col(9) = Vec3(phi, 0, -ip);
    return from_axes(H / std::sqrt(3.0), G, lm);
  }
  detail::fail("polyhedral_cluster", "faces_n", "4, 6 or 10", n);
}

CmgCluster named_cmg_cluster(const std::string& name, double G, double lm) {
  if (name == "pair") return pair_cluster(G, lm);
  if (name == "parallel3") return parallel_cluster(3, G, lm);
  if (name == "two_pair") return two_pair_cluster(G, lm);
  if (name == "pyramid") return pyramid_cluster(G, lm);
  if (name == "octahedron") return polyhedral_cluster(4, G, lm);
  if (name == "dodecahedron") return polyhedral_cluster(6, G, lm);
  if (name == "icosahedron") return polyhedral_cluster(10, G, lm);
  std::ostringstream os;
  os << "control::named_cmg_cluster: name must be one of";
  for (const auto& n : named_cmg_cluster_names()) os << " " << n;
  os << ", got \"" << name << "\"";
  throw std::invalid_argument(os.str());
}

std::vector<std::string> named_cmg_cluster_names() {
  return {"pair", "parallel3", "two_pair", "pyramid", "octahedron", "dodecahedron", "icosahedron"};
}

}  // namespace kosmodyn::control
