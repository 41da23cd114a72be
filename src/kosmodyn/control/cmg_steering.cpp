#include "kosmodyn/control/cmg_steering.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

void require_finite3(const char* f, const char* name, const Vec3& v) {
  if (!v.allFinite()) detail::fail(f, name, "finite", v.sum());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
SteeringResult pair_steering_cramer(double b1, double b2, double ux, double uy, double wz, double G, double det_min) {
  const char* f = "pair_steering_cramer";
  detail::require_finite(f, "beta1_rad", b1);
  detail::require_finite(f, "beta2_rad", b2);
  detail::require_finite(f, "u_x_Nm", ux);
  detail::require_finite(f, "u_y_Nm", uy);
  detail::require_finite(f, "w_z_rad_s", wz);
  detail::require_positive(f, "G_Nms", G);
  const double x1 = std::cos(b1), y1 = std::sin(b1), x2 = std::cos(b2), y2 = std::sin(b2);
  // (5.5)-(5.6): the gyroscopic terms -omega x H with omega = w_z z.
  const double m1 = ux / G - (y1 + y2) * wz;
  const double m2 = -uy / G - (x1 + x2) * wz;
  SteeringResult r;
  r.rates_rad_s = CmgVector::Zero(2);
  r.determinant = y1 * x2 - x1 * y2;
  if (std::abs(r.determinant) < det_min) {
    r.singular = true;
    return r;
  }
  r.rates_rad_s[0] = (m1 * x2 - m2 * y2) / r.determinant;
  r.rates_rad_s[1] = -(m1 * x1 - m2 * y1) / r.determinant;
  return r;
}

SteeringResult parallel_group_steering(const CmgVector& beta, double u1, double u2, double det_min) {
  const char* f = "parallel_group_steering";
  if (beta.size() < 2) detail::fail(f, "beta_rad.size()", ">= 2", static_cast<double>(beta.size()));
  if (!beta.allFinite()) detail::fail(f, "beta_rad", "finite", beta.sum());
  detail::require_finite(f, "u1", u1);
  detail::require_finite(f, "u2", u2);
  const int n = static_cast<int>(beta.size());
  Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxCmgs> B(2, n);
  for (int j = 0; j < n; ++j) {
    B(0, j) = std::sin(beta[j]);
    B(1, j) = std::cos(beta[j]);
  }
  const Eigen::Vector2d rhs(u1, -u2);
  SteeringResult r;
  r.rates_rad_s = CmgVector::Zero(n);
  if (n == 2) {
    // Corrected §5.7.2 form (digest §6 item 11): denominator y1 x2 - x1 y2.
    const double D = B(0, 0) * B(1, 1) - B(1, 0) * B(0, 1);
    r.determinant = D * D;
    if (std::abs(D) * std::abs(D) < det_min) {
      r.singular = true;
      return r;
    }
    r.rates_rad_s[0] = (B(1, 1) * u1 + B(0, 1) * u2) / D;
    r.rates_rad_s[1] = -(B(1, 0) * u1 + B(0, 0) * u2) / D;
    return r;
  }
  const Eigen::Matrix2d BBt = B * B.transpose();
  r.determinant = BBt.determinant();
  if (r.determinant < det_min) {
    r.singular = true;
    return r;
  }
  r.rates_rad_s = B.transpose() * BBt.inverse() * rhs;
  return r;
}

// ---------------------------------------------------------------------------------------------
SymmetricSteeringResult three_parallel_symmetric_steering(const std::array<double, 3>& beta, double u1, double u2,
                                                         double tau, GroupNumbering numbering, double det_min) {
  const char* fn = "three_parallel_symmetric_steering";
  for (double b : beta) detail::require_finite(fn, "beta_rad", b);
  detail::require_finite(fn, "u1", u1);
  detail::require_finite(fn, "u2", u2);
  detail::require_positive(fn, "tau_s", tau);
  std::array<double, 3> x{}, y{};
  for (int j = 0; j < 3; ++j) {
    x[j] = std::cos(beta[j]);
    y[j] = std::sin(beta[j]);
  }
  auto dot = [&](int a, int b) { return x[a] * x[b] + y[a] * y[b]; };
  auto mixed = [&](int a, int b) { return cross2(x[a], y[a], x[b], y[b]); };  // [g_a g_b h], h = +z
  auto gu = [&](int a) { return x[a] * u1 + y[a] * u2; };                    // (g_a u)
  SymmetricSteeringResult out;
  // f_k = g_k.g_{k+1} - g_k.g_{k-1} (cyclic).
  for (int k = 0; k < 3; ++k) out.f[k] = dot(k, (k + 1) % 3) - dot(k, (k + 2) % 3);
  // Middle vector: g_k with f_{k+1} < 0 and f_{k-1} > 0 (digest A5 step 3).
  out.chi = {1, 1, 1};
  for (int k = 0; k < 3; ++k) {
    if (out.f[(k + 1) % 3] < 0.0 && out.f[(k + 2) % 3] > 0.0) {
      out.chi[k] = 0;
      out.middle = k;
      break;
    }
  }
  const double sign = numbering == GroupNumbering::CounterClockwise ? 1.0 : -1.0;
  double f = 0.0;
  for (int k = 0; k < 3; ++k) f += (1 - out.chi[k]) * out.f[k];
  f *= sign / tau;
  const double c1 = out.chi[0], c2 = out.chi[1], c3 = out.chi[2];
  // (5.12), with [a b h] the mixed product.
  const double D = c1 * mixed(2, 1) + c2 * mixed(0, 2) + c3 * mixed(1, 0);
  out.steering.rates_rad_s = CmgVector::Zero(3);
  out.steering.determinant = D;
  if (std::abs(D) < det_min) {
    out.steering.singular = true;
    return out;
  }
  out.steering.rates_rad_s[0] = (f * mixed(2, 1) - c2 * gu(2) + c3 * gu(1)) / D;
  out.steering.rates_rad_s[1] = (f * mixed(0, 2) - c3 * gu(0) + c1 * gu(2)) / D;
  out.steering.rates_rad_s[2] = (f * mixed(1, 0) - c1 * gu(1) + c2 * gu(0)) / D;
  return out;
}

SteeringResult parallel_group_equal_angle_steering(const CmgVector& beta, double u1, double u2, double tau, double det_min) {
  const char* fn = "parallel_group_equal_angle_steering";
  const int n = static_cast<int>(beta.size());
  if (n < 3 || n > kMaxCmgs) detail::fail(fn, "beta_rad.size()", "in [3, 12]", n);
  if (!beta.allFinite()) detail::fail(fn, "beta_rad", "finite", beta.sum());
  detail::require_finite(fn, "u1", u1);
  detail::require_finite(fn, "u2", u2);
  detail::require_positive(fn, "tau_s", tau);
  constexpr double two_pi = 2.0 * 3.14159265358979323846;
  // Counterclockwise order of the angles in [0, 2 pi).
  std::array<int, kMaxCmgs> order{};
  std::array<double, kMaxCmgs> ang{};
  for (int i = 0; i < n; ++i) {
    order[i] = i;
    ang[i] = std::fmod(std::fmod(beta[i], two_pi) + two_pi, two_pi);
  }
  std::sort(order.begin(), order.begin() + n, [&](int a, int b) { return ang[a] < ang[b]; });
  // The largest cyclic gap is between order[j] and order[j+1]: the fan starts at order[j+1].
  int start = 0;
  double gap = -1;
  for (int j = 0; j < n; ++j) {
    const double a = ang[order[j]], b = j + 1 < n ? ang[order[j + 1]] : ang[order[0]] + two_pi;
    if (b - a > gap) {
      gap = b - a;
      start = (j + 1) % n;
    }
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCmgs, kMaxCmgs> M(n, n);
  CmgVector rhs(n);
  M.setZero();
  for (int j = 0; j < n; ++j) {
    M(0, j) = std::sin(beta[j]);
    M(1, j) = std::cos(beta[j]);
  }
  rhs[0] = u1;
  rhs[1] = -u2;
  for (int j = 1; j + 1 < n; ++j) {
    const int p = order[(start + j - 1) % n], k = order[(start + j) % n], q = order[(start + j + 1) % n];
    const double s1 = std::sin(beta[k] - beta[p]), s2 = std::sin(beta[q] - beta[k]);
    const double f = std::cos(beta[q] - beta[k]) - std::cos(beta[k] - beta[p]);
    // f' = s1 (l_k - l_p) - s2 (l_q - l_k) = -f/tau
    M(j + 1, k) += s1 + s2;
    M(j + 1, p) += -s1;
    M(j + 1, q) += -s2;
    rhs[j + 1] = -f / tau;
  }
  SteeringResult r;
  r.rates_rad_s = CmgVector::Zero(n);
  const Eigen::PartialPivLU<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCmgs, kMaxCmgs>> lu(M);
  r.determinant = lu.determinant();
  if (std::abs(r.determinant) < det_min) {
    r.singular = true;
    return r;
  }
  r.rates_rad_s = lu.solve(rhs);
  return r;
}

// ---------------------------------------------------------------------------------------------
TwoPairState two_pair_state(const std::array<double, 4>& beta) {
  for (double b : beta) detail::require_finite("two_pair_state", "beta_rad", b);
  TwoPairState s;
  const double x1 = std::cos(beta[0]), y1 = std::sin(beta[0]), x2 = std::cos(beta[1]), y2 = std::sin(beta[1]);
  const double x3 = std::cos(beta[2]), z3 = std::sin(beta[2]), x4 = std::cos(beta[3]), z4 = std::sin(beta[3]);
  s.x12 = x1 + x2;
  s.x34 = x3 + x4;
  s.x = s.x12 + s.x34;
  s.y = y1 + y2;
  s.z = z3 + z4;
  s.delta = s.x12 - s.x34;
  s.f1 = std::abs(cross2(x1, y1, x2, y2));
  s.f2 = std::abs(cross2(x3, z3, x4, z4));
  return s;
}

TwoPairSteeringResult two_pair_tuning_steering(const std::array<double, 4>& beta, const Vec3& m, double delta_star,
                                               double tau, double det_min) {
  const char* fn = "two_pair_tuning_steering";
  require_finite3(fn, "m", m);
  detail::require_finite(fn, "delta_star", delta_star);
  detail::require_positive(fn, "tau_s", tau);
  const TwoPairState s = two_pair_state(beta);
  const double x1 = std::cos(beta[0]), y1 = std::sin(beta[0]), x2 = std::cos(beta[1]), y2 = std::sin(beta[1]);
  const double x3 = std::cos(beta[2]), z3 = std::sin(beta[2]), x4 = std::cos(beta[3]), z4 = std::sin(beta[3]);
  // Tuning equation (digest A6 step 3): tau (x12 - x34)' + (x12 - x34) = delta*.
  const double m4 = -(delta_star - s.x12 + s.x34) / tau;
  const double m12 = 0.5 * (m.x() + m4), m34 = 0.5 * (m.x() - m4);
  TwoPairSteeringResult r;
  r.D1 = y1 * x2 - x1 * y2;
  r.D2 = z3 * x4 - x3 * z4;
  if (std::abs(r.D1) >= det_min) {
    r.rates_rad_s[0] = (m12 * x2 + m.y() * y2) / r.D1;
    r.rates_rad_s[1] = -(m12 * x1 + m.y() * y1) / r.D1;
  } else {
    r.singular = true;
  }
  if (std::abs(r.D2) >= det_min) {
    r.rates_rad_s[2] = (m34 * x4 + m.z() * z4) / r.D2;
    r.rates_rad_s[3] = -(m34 * x3 + m.z() * z3) / r.D2;
  } else {
    r.singular = true;
  }
  return r;
}

std::array<double, 2> two_pair_delta_interval(double x, double y, double z) {
  const char* fn = "two_pair_delta_interval";
  detail::require_finite(fn, "x", x);
  detail::require_finite(fn, "y", y);
  detail::require_finite(fn, "z", z);
  if (std::abs(y) > 2.0) detail::fail(fn, "|y|", "<= 2 (inside S)", y);
  if (std::abs(z) > 2.0) detail::fail(fn, "|z|", "<= 2 (inside S)", z);
  // x12^2 + y^2 <= 4 and x34^2 + z^2 <= 4 with x12 = (x + d)/2, x34 = (x - d)/2.
  const double a = 2.0 * std::sqrt(4.0 - y * y), b = 2.0 * std::sqrt(4.0 - z * z);
  const double lo = std::max(-a - x, x - b), hi = std::min(a - x, x + b);
  if (lo > hi + 1e-12) detail::fail(fn, "x", "inside the envelope S (|x| <= (4-y^2)^1/2 + (4-z^2)^1/2)", x);
  return {lo, std::max(lo, hi)};
}

std::array<double, 4> two_pair_angles(double x, double y, double z, double delta) {
  const char* fn = "two_pair_angles";
  detail::require_finite(fn, "delta", delta);
  two_pair_delta_interval(x, y, z);  // checks x, y, z
  const double x12 = 0.5 * (x + delta), x34 = 0.5 * (x - delta);
  const double g12s = x12 * x12 + y * y, g34s = x34 * x34 + z * z;
  if (g12s > 4.0 * (1.0 + 1e-12)) detail::fail(fn, "g12 = |(x12, y)|", "<= 2 (delta feasible)", std::sqrt(g12s));
  if (g34s > 4.0 * (1.0 + 1e-12)) detail::fail(fn, "g34 = |(x34, z)|", "<= 2 (delta feasible)", std::sqrt(g34s));
  std::array<double, 4> beta{};
  auto group = [](double p, double q, double gs, double& b_plus, double& b_minus) {
    // (5.31) corrected: g_{upper} = (p, q)/2 + a (q, -p), g_{lower} = (p, q)/2 - a (q, -p).
    if (gs < 1e-300) {
      // g12 = 0: the limit of (q, -p)/|.| for p -> 0+, q = 0 is (0, -1).
      b_plus = -0.5 * 3.14159265358979323846;
      b_minus = 0.5 * 3.14159265358979323846;
      return;
    }
    const double a = 0.5 * std::sqrt(std::max(0.0, 4.0 - gs) / gs);
    b_plus = std::atan2(0.5 * q - a * p, 0.5 * p + a * q);
    b_minus = std::atan2(0.5 * q + a * p, 0.5 * p - a * q);
  };
  group(x12, y, g12s, beta[0], beta[1]);
  group(x34, z, g34s, beta[2], beta[3]);
  return beta;
}

std::array<double, 2> two_pair_rhombus_areas(double x, double y, double z, double delta) {
  const double x12 = 0.5 * (x + delta), x34 = 0.5 * (x - delta);
  const double g12s = x12 * x12 + y * y, g34s = x34 * x34 + z * z;
  return {0.5 * std::sqrt(g12s * std::max(0.0, 4.0 - g12s)), 0.5 * std::sqrt(g34s * std::max(0.0, 4.0 - g34s))};
}

double two_pair_gram(double x, double y, double z, double delta) {
  const double x12 = 0.5 * (x + delta), x34 = 0.5 * (x - delta);  // (5.34): x12 = (x + delta)/2 (corrected)
  const double g12s = x12 * x12 + y * y, g34s = x34 * x34 + z * z;
  const double F11 = 0.125 * g12s * (4.0 - g12s), F21 = 0.125 * g34s * (4.0 - g34s);
  const double F12 = g12s > 0 ? x12 * x12 + y * y * (4.0 - g12s) / g12s : 0.0;  // = 2 (x1^2 + x2^2)
  const double F22 = g34s > 0 ? x34 * x34 + z * z * (4.0 - g34s) / g34s : 0.0;
  return F11 * F22 + F21 * F12;
}

double two_pair_w_volume(double x, double y, double z, double delta) {
  // 8 sum |det(m_i, m_j, m_k)| = 8 [f1 (|x3| + |x4|) + f2 (|x1| + |x2|)] (digest §1.13), with the
  // x_i of the configuration (5.31): x1,2 = x12/2 +- a1 y, x3,4 = x34/2 +- a2 z.
  const auto iv = two_pair_delta_interval(x, y, z);
  if (delta < iv[0] - 1e-12 || delta > iv[1] + 1e-12) detail::fail("two_pair_w_volume", "delta", "in the feasible interval", delta);
  const double x12 = 0.5 * (x + delta), x34 = 0.5 * (x - delta);
  const double g12s = x12 * x12 + y * y, g34s = x34 * x34 + z * z;
  const double a1 = g12s > 0 ? 0.5 * std::sqrt(std::max(0.0, 4.0 - g12s) / g12s) : 0.0;
  const double a2 = g34s > 0 ? 0.5 * std::sqrt(std::max(0.0, 4.0 - g34s) / g34s) : 0.0;
  const double s12 = std::abs(0.5 * x12 + a1 * y) + std::abs(0.5 * x12 - a1 * y);
  const double s34 = std::abs(0.5 * x34 + a2 * z) + std::abs(0.5 * x34 - a2 * z);
  const auto f = two_pair_rhombus_areas(x, y, z, delta);
  return 8.0 * (f[0] * s34 + f[1] * s12);
}

double two_pair_w_volume_axial(double x, double delta) {
  const double x12 = 0.5 * (x + delta), x34 = 0.5 * (x - delta);
  return 4.0 * std::abs(x12 * x34) * (std::sqrt(std::max(0.0, 4.0 - x12 * x12)) + std::sqrt(std::max(0.0, 4.0 - x34 * x34)));
}

std::optional<double> delta_equal_modulus(double x, double y, double z) {
  if (!(std::abs(x) > 1e-15)) return std::nullopt;  // (5.21) needs x != 0
  const double d = (z * z - y * y) / x;
  const double x12 = 0.5 * (x + d), x34 = 0.5 * (x - d);
  if (x12 * x12 + y * y > 4.0 + 1e-12 || x34 * x34 + z * z > 4.0 + 1e-12) return std::nullopt;
  return d;
}

double rhombus_switch_x(double y, double z) {
  const double a = 4.0 + z * z - 3.0 * y * y, d = y * y - z * z;
  const double disc = a * a - 5.0 * d * d;
  if (disc < 0.0) detail::fail("rhombus_switch_x", "(4 + z^2 - 3y^2)^2 - 5(y^2 - z^2)^2", ">= 0", disc);
  return std::sqrt(0.2 * (a + std::sqrt(disc)));
}

namespace {
// The book's rule for x >= 0, |z| >= |y| (digest A7 summary).
double delta_rhombus_base(double x, double y, double z) {
  const double s = x * x + y * y + z * z;
  const double d1 = std::sqrt(std::max(0.0, 8.0 - x * x - 2 * y * y - 2 * z * z));  // (5.22)
  auto d2 = [&]() { return x > 1e-15 ? std::abs(z * z - y * y) / x : 0.0; };        // (5.21)
  if (std::abs(z) < std::sqrt(2.0)) {
    const double a = 4.0 + z * z - 3.0 * y * y, dd = y * y - z * z, disc = a * a - 5.0 * dd * dd;
    const double xn = disc >= 0.0 ? std::sqrt(0.2 * (a + std::sqrt(disc))) : 0.0;
    return x < xn ? d1 : d2();
  }
  if (s < 4.0) return d1;
  if (x * x + y * y - z * z >= 0.0) return d2();
  return x;  // Delta3: group 2 frozen at its maximal rhombus
}
}  // namespace

double delta_rhombus_area(double x, double y, double z) {
  const char* fn = "delta_rhombus_area";
  detail::require_finite(fn, "x", x);
  detail::require_finite(fn, "y", y);
  detail::require_finite(fn, "z", z);
  if (x < 0.0) return -delta_rhombus_area(-x, y, z);                     // reflection through Oyz
  if (std::abs(y) > std::abs(z)) return -delta_rhombus_base(x, z, y);    // group swap
  return delta_rhombus_base(x, y, z);
}

double w_volume_delta2_axial(double x) {
  const char* fn = "w_volume_delta2_axial";
  detail::require_finite(fn, "x", x);
  x = std::abs(x);
  if (!(x < 2.0)) detail::fail(fn, "|x|", "< 2 (Delta2 = x at x = 2)", x);
  const double x2 = x * x;
  // (5.45) in D = Delta^2.
  auto p = [&](double D) {
    return 3 * D * D * D - (7 * x2 + 104) * D * D + (5 * x2 * x2 - 48 * x2 + 768) * D - x2 * x2 * x2 + 24 * x2 * x2 -
           256 * x2;
  };
  // The feasible root lies in (x^2, (4 - x)^2); bracket it on a grid, then bisect.
  const double lo0 = x2, hi0 = (4 - x) * (4 - x);
  const int N = 400;
  double a = lo0 + 1e-12, pa = p(a);
  for (int i = 1; i <= N; ++i) {
    double b = lo0 + (hi0 - lo0) * i / N - (i == N ? 1e-12 : 0.0);
    const double pb = p(b);
    if ((pa <= 0) != (pb <= 0)) {
      for (int k = 0; k < 200; ++k) {
        const double c = 0.5 * (a + b), pc = p(c);
        if ((pa <= 0) != (pc <= 0)) {
          b = c;
        } else {
          a = c;
          pa = pc;
        }
      }
      return std::sqrt(0.5 * (a + b));
    }
    a = b;
    pa = pb;
  }
  detail::fail(fn, "x", "a point where (5.45) has a root in (x, 4 - x)", x);
}

double delta_numeric(int criterion, double x, double y, double z, int samples) {
  const char* fn = "delta_numeric";
  if (criterion < 1 || criterion > 3) detail::fail(fn, "criterion", "1, 2 or 3", criterion);
  if (samples < 3) detail::fail(fn, "samples", ">= 3", samples);
  const auto iv = two_pair_delta_interval(x, y, z);
  auto J = [&](double d) {
    switch (criterion) {
      case 1: {
        const auto f = two_pair_rhombus_areas(x, y, z, d);
        return std::min(f[0], f[1]);
      }
      case 2:
        return two_pair_gram(x, y, z, d);
      default:
        return two_pair_w_volume(x, y, z, d);
    }
  };
  const double pref = x >= 0.0 ? 1.0 : -1.0;
  double best = iv[0], jb = -std::numeric_limits<double>::infinity();
  const double step = (iv[1] - iv[0]) / (samples - 1);
  for (int i = 0; i < samples; ++i) {
    const double d = iv[0] + step * i, j = J(d);
    if (j > jb + 1e-13 || (std::abs(j - jb) <= 1e-13 && d * pref > best * pref)) {
      jb = j;
      best = d;
    }
  }
  if (step <= 0.0) return best;
  // Golden-section refinement on [best - step, best + step].
  double a = std::max(iv[0], best - step), b = std::min(iv[1], best + step);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a), jc = J(c), jd = J(d);
  for (int k = 0; k < 100 && b - a > 1e-13; ++k) {
    if (jc >= jd) {
      b = d;
      d = c;
      jd = jc;
      c = b - r * (b - a);
      jc = J(c);
    } else {
      a = c;
      c = d;
      jc = jd;
      d = a + r * (b - a);
      jd = J(d);
    }
  }
  const double m = 0.5 * (a + b);
  return J(m) >= jb ? m : best;
}

double gram_delta2_axial(double x) {
  detail::require_finite("gram_delta2_axial", "x", x);
  if (x * x > 32.0) detail::fail("gram_delta2_axial", "x^2", "<= 32", x * x);
  return std::sqrt((32.0 - x * x) / 3.0);
}

double delta_gram(double x, double y, double z) {
  if (y == 0.0 && z == 0.0) {
    detail::require_finite("delta_gram", "x", x);
    // F(x, Delta) (5.36) is even in Delta with stationary points 0, Delta2 = [(32 - x^2)/3]^(1/2) and
    // x (a zero). The book's rule (5.37)/(5.38) switches between 0 and Delta2 at x^2 = 16/5, but
    // Delta2 is feasible (x12 = (|x| + Delta2)/2 <= 2) only for |x| <= 3 - sqrt5 = 0.764: beyond, the
    // constrained maximum over [0, 4 - |x|] is the end point 4 - |x| (group 1 saturated, g1 = g2)
    // or 0. So: the best of the feasible candidates {0, Delta2, 4 - |x|}.
    const double ax = std::abs(x);
    if (!(ax < 4.0)) return 0.0;
    double best = 0.0, fb = two_pair_gram(ax, 0, 0, 0.0);
    const double cands[2] = {gram_delta2_axial(ax), 4.0 - ax};
    for (double d : cands) {
      if (d > 4.0 - ax + 1e-15) continue;
      const double f = two_pair_gram(ax, 0, 0, d);
      if (f > fb + 1e-15) {
        fb = f;
        best = d;
      }
    }
    return best;
  }
  return delta_numeric(2, x, y, z);
}

double delta_w_volume(double x, double y, double z) {
  if (y == 0.0 && z == 0.0) {
    detail::require_finite("delta_w_volume", "x", x);
    const double ax = std::abs(x);
    if (!(ax < 2.0)) return 0.0;
    const double d2 = w_volume_delta2_axial(ax);
    const double v2 = two_pair_w_volume_axial(ax, d2), v1 = ax * ax * std::sqrt(16.0 - ax * ax);
    return v2 >= v1 ? d2 : 0.0;
  }
  return delta_numeric(3, x, y, z);
}

double select_delta(DeltaSelector s, double x, double y, double z) {
  switch (s) {
    case DeltaSelector::RhombusArea:
      return delta_rhombus_area(x, y, z);
    case DeltaSelector::Gram:
      return delta_gram(x, y, z);
    case DeltaSelector::WVolume:
      return delta_w_volume(x, y, z);
    case DeltaSelector::EqualModulus: {
      const auto d = delta_equal_modulus(x, y, z);
      return d ? *d : delta_rhombus_area(x, y, z);
    }
  }
  return delta_rhombus_area(x, y, z);
}

// ---------------------------------------------------------------------------------------------
SteeringResult pseudo_inverse_steering(const CmgMatrix& A, const Vec3& m, double det_min) {
  require_finite3("pseudo_inverse_steering", "m", m);
  const Mat3 AAt = A * A.transpose();
  SteeringResult r;
  r.rates_rad_s = CmgVector::Zero(A.cols());
  r.determinant = AAt.determinant();
  if (r.determinant < det_min) {
    r.singular = true;
    return r;
  }
  r.rates_rad_s = A.transpose() * AAt.ldlt().solve(m);
  return r;
}

SteeringResult sr_inverse_steering(const CmgMatrix& A, const Vec3& m, const SrInverseParams& p, double t) {
  const char* fn = "sr_inverse_steering";
  require_finite3(fn, "m", m);
  detail::require_finite(fn, "t_s", t);
  detail::require_positive(fn, "k0", p.k0);
  if (!std::isfinite(p.mu) || p.mu < 0) detail::fail(fn, "mu", "finite and >= 0", p.mu);
  if (!std::isfinite(p.dither_amplitude) || p.dither_amplitude < 0 || p.dither_amplitude >= 0.5)
    detail::fail(fn, "dither_amplitude", "in [0, 0.5) (E positive definite)", p.dither_amplitude);
  const Mat3 AAt = A * A.transpose();
  SteeringResult r;
  r.determinant = AAt.determinant();
  const double k = p.k0 * std::exp(-p.mu * r.determinant);
  double e[3];
  for (int i = 0; i < 3; ++i) e[i] = p.dither_amplitude * std::sin(p.dither_frequency_rad_s * t + p.dither_phase_rad[i]);
  Mat3 E;
  E << 1, e[2], e[1], e[2], 1, e[0], e[1], e[0], 1;
  r.rates_rad_s = A.transpose() * (AAt + k * E).ldlt().solve(m);
  return r;
}

SteeringResult weighted_pseudo_inverse_steering(const CmgMatrix& A, const Vec3& m, const CmgVector& w, double det_min) {
  const char* fn = "weighted_pseudo_inverse_steering";
  require_finite3(fn, "m", m);
  if (w.size() != A.cols()) detail::fail(fn, "weights.size()", "the cluster size", static_cast<double>(w.size()));
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (!std::isfinite(w[i]) || w[i] < 0) detail::fail(fn, "weights[i]", "finite and >= 0", w[i]);
  const CmgMatrix AW = A * w.asDiagonal();
  const Mat3 AWAt = AW * A.transpose();
  SteeringResult r;
  r.rates_rad_s = CmgVector::Zero(A.cols());
  r.determinant = AWAt.determinant();
  if (r.determinant < det_min) {
    r.singular = true;
    return r;
  }
  r.rates_rad_s = AW.transpose() * AWAt.ldlt().solve(m);
  return r;
}

VscmgSteeringResult vscmg_velocity_steering(const CmgCluster& c, const CmgVector& beta, const CmgVector& Om, const Vec3& u_B,
                                            const Vec3& w_B, const VscmgSteeringParams& p) {
  return vscmg_velocity_steering(c, beta, Om, u_B, w_B, p, VscmgSteeringOptions{});  // (null motion and failures: below)
}

SingularityMeasures singularity_measures(const CmgMatrix& A) {
  SingularityMeasures s;
  const Mat3 AAt = A * A.transpose();
  s.gram_determinant = AAt.determinant();
  s.manipulability = std::sqrt(std::max(0.0, s.gram_determinant));
  Eigen::SelfAdjointEigenSolver<Mat3> es(AAt, Eigen::EigenvaluesOnly);
  const Vec3 ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  s.min_singular_value = std::sqrt(ev[0]);
  s.condition_number = ev[0] > 0 ? std::sqrt(ev[2] / ev[0]) : std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(A.cols());
  double v = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) v += std::abs(Vec3(A.col(i)).dot(Vec3(A.col(j)).cross(Vec3(A.col(k)))));
  s.w_volume = 8.0 * v;
  return s;
}

std::vector<double> parallel_group_singular_radii(int n) {
  if (n < 2 || n > kMaxCmgs) detail::fail("parallel_group_singular_radii", "n", "in [2, 12]", n);
  std::vector<double> r;
  for (int k = n % 2; k <= n - 2; k += 2) r.push_back(k);
  return r;
}

double parallel_group_w_area(const CmgVector& beta) {
  if (!beta.allFinite()) detail::fail("parallel_group_w_area", "beta_rad", "finite", beta.sum());
  double a = 0.0;
  for (Eigen::Index i = 0; i < beta.size(); ++i)
    for (Eigen::Index j = i + 1; j < beta.size(); ++j) a += std::abs(std::sin(beta[i] - beta[j]));
  return 4.0 * a;
}

// ---- VSCMG null motion and failures (review after issue 15) -------------------------------------
VscmgSteeringResult vscmg_velocity_steering(const CmgCluster& c, const CmgVector& beta, const CmgVector& Om, const Vec3& u_B,
                                            const Vec3& w_B, const VscmgSteeringParams& p, const VscmgSteeringOptions& o) {
  const char* fn = "vscmg_velocity_steering";
  require_finite3(fn, "u_B", u_B);
  require_finite3(fn, "w_B", w_B);
  detail::require_positive(fn, "spin_inertia_kgm2", p.spin_inertia_kgm2);
  detail::require_positive(fn, "h_bar_Nms", p.h_bar_Nms);
  if (!(p.wheel_weight0 >= 0) || !(p.gimbal_weight >= 0) || !(p.mu >= 0)) detail::fail(fn, "weights, mu", ">= 0", p.mu);
  if (Om.size() != c.size() || !Om.allFinite()) detail::fail(fn, "wheel_speed_rad_s.size()", "the cluster size", static_cast<double>(Om.size()));
  if (!std::isfinite(o.null_gain_1_s) || o.null_gain_1_s < 0) detail::fail(fn, "options.null_gain_1_s", "finite and >= 0", o.null_gain_1_s);
  const bool null_motion = o.null_gain_1_s > 0;
  if (null_motion && (o.speed_reference_rad_s.size() != c.size() || !o.speed_reference_rad_s.allFinite()))
    detail::fail(fn, "options.speed_reference_rad_s", "one finite speed per unit", static_cast<double>(o.speed_reference_rad_s.size()));
  const int n = c.size();
  using Eta = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * kMaxCmgs, 1>;
  const CmgMatrix g = spin_directions(c, beta), A = torque_jacobian(c, beta);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 2 * kMaxCmgs> Q(3, 2 * n);
  CmgMatrix D(3, n);  // the gimbal columns of the units in the law (zero for a unit out)
  Vec3 H = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Q.col(i) = -p.spin_inertia_kgm2 * Vec3(g.col(i));
    Q.col(n + i) = p.spin_inertia_kgm2 * Om[i] * Vec3(A.col(i));
    D.col(i) = o.gimbal_out[k] ? Vec3::Zero() : Vec3(Q.col(n + i));
    H += p.spin_inertia_kgm2 * Om[i] * Vec3(g.col(i));  // every rotor, failed or not
  }
  VscmgSteeringResult r;
  r.delta = (D * D.transpose()).determinant() / std::pow(p.h_bar_Nms, 6);
  r.wheel_weight = p.wheel_weight0 * std::exp(-p.mu * r.delta);
  Eta w(2 * n);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    w[i] = o.wheel_out[k] ? 0.0 : r.wheel_weight;
    w[n + i] = o.gimbal_out[k] ? 0.0 : p.gimbal_weight;
  }
  const auto QW = Q * w.asDiagonal();
  const Mat3 QWQt = QW * Q.transpose();
  r.gimbal_rates_rad_s = CmgVector::Zero(n);
  r.wheel_accel_rad_s2 = CmgVector::Zero(n);
  r.null_gimbal_rates_rad_s = CmgVector::Zero(n);
  r.null_wheel_accel_rad_s2 = CmgVector::Zero(n);
  // rank 3 of the (reduced) Q W Q^T: the determinant against the cube of its mean eigenvalue (scale-free)
  const double det = QWQt.determinant(), mean_ev = QWQt.trace() / 3.0;
  if (!(std::abs(det) > 1e-300) || !(det > 1e-15 * mean_ev * mean_ev * mean_ev)) {
    r.singular = true;
    return r;
  }
  const Eigen::LDLT<Mat3> ldlt(QWQt);
  const Eta eta = QW.transpose() * ldlt.solve(u_B + w_B.cross(H));
  r.wheel_accel_rad_s2 = eta.head(n);
  r.gimbal_rates_rad_s = eta.tail(n);
  if (null_motion) {
    // P eta_p = eta_p - W Q^T (Q W Q^T)^-1 Q eta_p, eta_p = [-k (Omega - Omega_ref) on the wheels in the law; 0]
    Eta eta_p = Eta::Zero(2 * n);
    for (int i = 0; i < n; ++i)
      if (!o.wheel_out[static_cast<std::size_t>(i)]) eta_p[i] = -o.null_gain_1_s * (Om[i] - o.speed_reference_rad_s[i]);
    const Eta eta_n = eta_p - QW.transpose() * ldlt.solve(Q * eta_p);
    r.null_wheel_accel_rad_s2 = eta_n.head(n);
    r.null_gimbal_rates_rad_s = eta_n.tail(n);
    r.wheel_accel_rad_s2 += r.null_wheel_accel_rad_s2;
    r.gimbal_rates_rad_s += r.null_gimbal_rates_rad_s;
  }
  return r;
}

}  // namespace kosmodyn::control
