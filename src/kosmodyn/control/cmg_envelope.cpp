#include "kosmodyn/control/cmg_envelope.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "kosmodyn/control/argument_checks.hpp"
#include "kosmodyn/control/cmg_steering.hpp"

namespace kosmodyn::control {

namespace {
constexpr double kPi = 3.14159265358979323846;

Vec3 unit_direction(const char* f, const Vec3& r) {
  const double n = r.norm();
  if (!r.allFinite() || !(n > 0.0)) detail::fail(f, "|direction_B|", "finite and > 0", n);
  return r / n;
}
Vec3 fibonacci(int i, int n) {
  const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double a = i * kPi * (3.0 - std::sqrt(5.0));
  return Vec3(r * std::cos(a), r * std::sin(a), z);
}
double support_unit(const CmgCluster& c, const Vec3& r) {
  double s = 0.0;
  for (int i = 0; i < c.size(); ++i) {
    const double d = Vec3(c.gimbal_axes_B.col(i)).dot(r);
    s += std::sqrt(std::max(0.0, 1.0 - d * d));
  }
  return c.momentum_Nms * s;
}
// Local pattern search on the sphere (sign +1: maximise, -1: minimise).
Vec3 refine(const CmgCluster& c, Vec3 r, double sign) {
  double step = 0.02, best = sign * support_unit(c, r);
  while (step > 1e-10) {
    bool moved = false;
    const Vec3 a = r.unitOrthogonal(), b = r.cross(a);
    for (int k = 0; k < 8; ++k) {
      const double t = k * kPi / 4;
      const Vec3 q = (r + step * (std::cos(t) * a + std::sin(t) * b)).normalized();
      const double v = sign * support_unit(c, q);
      if (v > best) {
        best = v;
        r = q;
        moved = true;
        break;
      }
    }
    if (!moved) step *= 0.5;
  }
  return r;
}
}  // namespace

double cmg_support_function(const CmgCluster& c, const Vec3& d) {
  return support_unit(c, unit_direction("cmg_support_function", d));
}
double cmg_chi(const CmgCluster& c, const Vec3& d) { return cmg_support_function(c, d) / (c.size() * c.momentum_Nms); }

CapacityRange cmg_capacity_range(const CmgCluster& c, int samples) {
  if (samples < 10) detail::fail("cmg_capacity_range", "samples", ">= 10", samples);
  std::vector<std::pair<double, int>> v(samples);
  for (int i = 0; i < samples; ++i) v[i] = {support_unit(c, fibonacci(i, samples)), i};
  std::sort(v.begin(), v.end());
  CapacityRange out;
  out.min_Nms = 1e300;
  out.max_Nms = -1e300;
  const int K = std::min(20, samples);
  for (int k = 0; k < K; ++k) {
    const Vec3 rmin = refine(c, fibonacci(v[k].second, samples), -1.0);
    const Vec3 rmax = refine(c, fibonacci(v[samples - 1 - k].second, samples), +1.0);
    const double smin = support_unit(c, rmin), smax = support_unit(c, rmax);
    if (smin < out.min_Nms) {
      out.min_Nms = smin;
      out.min_direction_B = rmin;
    }
    if (smax > out.max_Nms) {
      out.max_Nms = smax;
      out.max_direction_B = rmax;
    }
  }
  return out;
}

double two_pair_envelope_x(double y, double z) {
  if (!(std::abs(y) <= 2.0)) detail::fail("two_pair_envelope_x", "|y|", "<= 2", y);
  if (!(std::abs(z) <= 2.0)) detail::fail("two_pair_envelope_x", "|z|", "<= 2", z);
  return std::sqrt(4.0 - y * y) + std::sqrt(4.0 - z * z);
}
double two_pair_envelope_residual(double x, double y, double z) {
  return x * x + y * y + z * z - 2.0 * std::sqrt(std::max(0.0, (4.0 - y * y) * (4.0 - z * z))) - 8.0;
}

SingularityClass classify_singularity(const CmgCluster& c, const CmgVector& beta, double tol) {
  const CmgMatrix A = torque_jacobian(c, beta);
  const CmgMatrix g = spin_directions(c, beta);
  Eigen::SelfAdjointEigenSolver<Mat3> es(A * A.transpose());
  SingularityClass out;
  out.min_singular_value = std::sqrt(std::max(0.0, es.eigenvalues()[0]));
  out.singular_direction_B = es.eigenvectors().col(0);
  if (out.min_singular_value > tol) return out;
  bool pos = false, neg = false;
  for (int i = 0; i < c.size(); ++i) {
    const double d = Vec3(g.col(i)).dot(out.singular_direction_B);
    if (d > 1e-9) pos = true;
    if (d < -1e-9) neg = true;
  }
  out.kind = pos && neg ? CmgSingularity::Internal : CmgSingularity::External;
  return out;
}

double saturation_margin(const CmgCluster& c, const CmgVector& beta) {
  const Vec3 H = cluster_momentum_B(c, beta);
  const double n = H.norm();
  if (!(n > 1e-15 * c.momentum_Nms)) return 1.0;
  return 1.0 - n / support_unit(c, H / n);
}

Vec3 singular_momentum(const CmgCluster& c, const Vec3& u_in, const Eigen::VectorXi& signs) {
  const char* f = "singular_momentum";
  const Vec3 u = unit_direction(f, u_in);
  if (signs.size() != c.size()) detail::fail(f, "signs.size()", "the cluster size", static_cast<double>(signs.size()));
  Vec3 H = Vec3::Zero();
  for (int i = 0; i < c.size(); ++i) {
    if (std::abs(signs[i]) != 1) detail::fail(f, "signs[i]", "+1 or -1", signs[i]);
    const Vec3 h = c.gimbal_axes_B.col(i);
    const Vec3 p = u - h.dot(u) * h;
    if (p.norm() < 1e-6) detail::fail(f, "|h_i x u|", ">= 1e-6 (u not along a gimbal axis)", p.norm());
    H += signs[i] * p.normalized();
  }
  return H;
}

std::vector<SingularSurfacePoint> singular_surface_points(const CmgCluster& c, int directions) {
  const int n = c.size();
  if (n > 10) detail::fail("singular_surface_points", "cluster size", "<= 10", n);
  if (directions < 1) detail::fail("singular_surface_points", "directions", ">= 1", directions);
  std::vector<SingularSurfacePoint> out;
  out.reserve(static_cast<std::size_t>(directions) << (n - 1));
  Eigen::VectorXi e(n);
  for (int k = 0; k < directions; ++k) {
    const Vec3 u = fibonacci(k, directions);
    bool ok = true;
    for (int i = 0; i < n; ++i)
      if ((u - Vec3(c.gimbal_axes_B.col(i)).dot(u) * Vec3(c.gimbal_axes_B.col(i))).norm() < 1e-6) ok = false;
    if (!ok) continue;
    for (int p = 0; p < (1 << (n - 1)); ++p) {
      for (int i = 0; i < n; ++i) e[i] = (i > 0 && ((p >> (i - 1)) & 1)) ? -1 : 1;
      out.push_back({singular_momentum(c, u, e), u, p << 1, p == 0});
    }
  }
  return out;
}

Envelope cmg_torque_envelope(const CmgCluster& c, const CmgVector& beta) {
  const CmgMatrix A = torque_jacobian(c, beta);
  Eigen::Matrix3Xd axes = A;
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(c.size(), c.momentum_Nms * c.gimbal_rate_limit_rad_s);
  return compute_envelope(axes, limits, EnvelopeQuantity::Torque);
}

double cmg_max_torque_along(const CmgCluster& c, const CmgVector& beta, const Vec3& d) {
  const Vec3 r = unit_direction("cmg_max_torque_along", d);
  const CmgMatrix A = torque_jacobian(c, beta);
  double s = 0.0;
  for (int i = 0; i < c.size(); ++i) s += std::abs(r.dot(Vec3(A.col(i))));
  return c.momentum_Nms * c.gimbal_rate_limit_rad_s * s;
}

double pair_moment_characteristic(double x) {
  if (!(std::abs(x) <= 2.0)) detail::fail("pair_moment_characteristic", "|x|", "<= 2", x);
  return std::sqrt(4.0 - x * x);
}
double three_parallel_characteristic_along_gj(double g) {
  if (!(g >= 0.0 && g <= 3.0)) detail::fail("three_parallel_characteristic_along_gj", "g", "in [0, 3]", g);
  return std::sqrt(4.0 - (g - 1.0) * (g - 1.0));
}
double four_cmg_moment_characteristic(double x, double a) {
  detail::require_finite("four_cmg_moment_characteristic", "alpha_rad", a);
  if (!(x >= 0.0 && x <= 4.0)) detail::fail("four_cmg_moment_characteristic", "x", "in [0, 4]", x);
  const double s = std::sin(a), xs = 4.0 * s * s;
  if (x <= xs) return std::sqrt(std::max(0.0, 16.0 * s * s - x * x));
  return std::sqrt(std::max(0.0, 4.0 - (x - 2.0) * (x - 2.0)));
}

}  // namespace kosmodyn::control
