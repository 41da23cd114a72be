#include "kosmodyn/control/attitude_determination.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <string>
#include <stdexcept>

namespace kosmodyn::control {

namespace {

using math::skew;

void check_spans(std::span<const double> w, std::span<const Vec3> b, std::span<const Vec3> r) {
  if (w.size() != b.size() || b.size() != r.size() || w.empty())
    throw std::invalid_argument("attitude determination: weights, b_B and r_I must have the same size >= 1");
  for (double wi : w)
    if (!(wi > 0.0) || !std::isfinite(wi)) throw std::invalid_argument("attitude determination: every weight must be finite and > 0");
}

Vec3 unit(const Vec3& v, const char* who) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw std::domain_error(std::string(who) + ": zero or non-finite vector");
  return v / n;
}

/// B = sum w_i b_i r_i^T with unit vectors.
Mat3 attitude_profile_matrix(std::span<const double> w, std::span<const Vec3> b, std::span<const Vec3> r) {
  check_spans(w, b, r);
  Mat3 B = Mat3::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) B += w[i] * unit(b[i], "attitude determination") * unit(r[i], "attitude determination").transpose();
  return B;
}

double sum_weights(std::span<const double> w) {
  double s = 0.0;
  for (double wi : w) s += wi;
  return s;
}

Vec3 z_from_B(const Mat3& B) { return Vec3(B(1, 2) - B(2, 1), B(2, 0) - B(0, 2), B(0, 1) - B(1, 0)); }

/// Shuster's adjugate form of the optimal quaternion for a known lambda, scalar FIRST:
/// (gamma, X) with X = (alpha I + beta S + S^2) z, gamma = (lambda + sigma) alpha - det S,
/// alpha = lambda^2 - sigma^2 + tr adj S, beta = lambda - sigma. Not normalised: its norm is
/// |p'(lambda) q0| for the characteristic polynomial p of K.
Quat adjugate_quaternion(const Mat3& B, double lambda) {
  const double sigma = B.trace();
  const Mat3 S = B + B.transpose();
  const Vec3 z = z_from_B(B);
  const double kappa = 0.5 * (S.trace() * S.trace() - (S * S).trace());
  const double alpha = lambda * lambda - sigma * sigma + kappa;
  const double beta = lambda - sigma;
  const double gamma = (lambda + sigma) * alpha - S.determinant();
  const Vec3 X = alpha * z + beta * (S * z) + S * (S * z);
  return Quat(gamma, X[0], X[1], X[2]);
}

// the terms of the power series, for small theta (th2 = theta^2)
double sinc(double th, double th2) { return th < 0.1 ? 1.0 - th2 / 6.0 * (1.0 - th2 / 20.0 * (1.0 - th2 / 42.0)) : std::sin(th) / th; }
double c2(double th, double th2) {  // (1 - cos th) / th^2
  return th < 0.1 ? 0.5 - th2 / 24.0 + th2 * th2 / 720.0 - th2 * th2 * th2 / 40320.0 : (1.0 - std::cos(th)) / th2;
}
double s3(double th, double th2) {  // (th - sin th) / th^3
  return th < 0.1 ? 1.0 / 6.0 - th2 / 120.0 + th2 * th2 / 5040.0 - th2 * th2 * th2 / 362880.0 : (th - std::sin(th)) / (th2 * th);
}
double c4(double th, double th2) {  // (th^2/2 - 1 + cos th) / th^4
  return th < 0.1 ? 1.0 / 24.0 - th2 / 720.0 + th2 * th2 / 40320.0 - th2 * th2 * th2 / 3628800.0
                  : (0.5 * th2 - 1.0 + std::cos(th)) / (th2 * th2);
}
double q5(double th, double th2) {  // (th^3/3 - 2 th + 2 sin th) / th^5
  return th < 0.1 ? 1.0 / 60.0 - th2 / 2520.0 + th2 * th2 / 181440.0 - th2 * th2 * th2 / 19958400.0
                  : (th2 * th / 3.0 - 2.0 * th + 2.0 * std::sin(th)) / (th2 * th2 * th);
}

}  // namespace

// ---- static solutions ----------------------------------------------------------------------------

Mat3 triad(const Vec3& b1_B, const Vec3& b2_B, const Vec3& r1_I, const Vec3& r2_I) {
  const Vec3 b1 = unit(b1_B, "triad"), b2 = unit(b2_B, "triad"), r1 = unit(r1_I, "triad"), r2 = unit(r2_I, "triad");
  const Vec3 bx = b1.cross(b2), rx = r1.cross(r2);
  if (bx.norm() < 1e-12 || rx.norm() < 1e-12) throw std::domain_error("triad: the two directions are (nearly) parallel");
  Mat3 Mb, Mr;
  Mb.col(0) = b1;
  Mb.col(1) = bx.normalized();
  Mb.col(2) = b1.cross(Mb.col(1));
  Mr.col(0) = r1;
  Mr.col(1) = rx.normalized();
  Mr.col(2) = r1.cross(Mr.col(1));
  return Mb * Mr.transpose();
}

Eigen::Matrix4d davenport_k_matrix(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I) {
  const Mat3 B = attitude_profile_matrix(weights, b_B, r_I);
  const double sigma = B.trace();
  Eigen::Matrix4d K;
  K(0, 0) = sigma;
  K.block<3, 1>(1, 0) = z_from_B(B);
  K.block<1, 3>(0, 1) = z_from_B(B).transpose();
  K.block<3, 3>(1, 1) = B + B.transpose() - sigma * Mat3::Identity();
  return K;
}

double wahba_loss(const Mat3& C_BI, std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I) {
  check_spans(weights, b_B, r_I);
  double L = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i)
    L += 0.5 * weights[i] * (unit(b_B[i], "wahba_loss") - C_BI * unit(r_I[i], "wahba_loss")).squaredNorm();
  return L;
}

WahbaSolution davenport_q(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I) {
  const Eigen::Matrix4d K = davenport_k_matrix(weights, b_B, r_I);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(K);
  if (es.info() != Eigen::Success) throw std::runtime_error("davenport_q: eigen-decomposition failed");
  WahbaSolution s;
  s.q_BI = math::quat_canonical(math::quat_normalized(es.eigenvectors().col(3)));
  s.lambda_max = es.eigenvalues()[3];
  s.loss = wahba_loss(math::dcm_from_quat(s.q_BI), weights, b_B, r_I);
  return s;
}

WahbaSolution quest(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I, double tol,
                    int max_iterations) {
  const Mat3 B = attitude_profile_matrix(weights, b_B, r_I);
  const double lambda0 = sum_weights(weights);
  // K's characteristic polynomial (Shuster & Oh 1981):
  //   p(l) = l^4 - (a + b) l^2 - c l + (a b + c sigma - d),
  //   a = sigma^2 - kappa, b = sigma^2 + z.z, c = det S + z.S z, d = z.S^2 z, kappa = tr adj S.
  const double sigma = B.trace();
  const Mat3 S = B + B.transpose();
  const Vec3 z = z_from_B(B);
  const double kappa = 0.5 * (S.trace() * S.trace() - (S * S).trace());
  const double a = sigma * sigma - kappa;
  const double b = sigma * sigma + z.squaredNorm();
  const double c = S.determinant() + z.dot(S * z);
  const double d = (S * z).squaredNorm();
  const double e = a * b + c * sigma - d;
  auto p = [&](double l) { return ((l * l - (a + b)) * l - c) * l + e; };
  auto dp = [&](double l) { return (4.0 * l * l - 2.0 * (a + b)) * l - c; };
  WahbaSolution s;
  // Newton from lambda_0 >= lambda_max descends monotonically onto the largest root; it stops at
  // the tolerance or when roundoff stops the steps from shrinking.
  double lambda = lambda0, previous_step = std::numeric_limits<double>::infinity();
  for (int it = 0; it < max_iterations; ++it) {
    const double der = dp(lambda);
    if (der == 0.0) break;
    const double step = p(lambda) / der;
    lambda -= step;
    s.iterations = it + 1;
    if (std::abs(step) <= tol * lambda0 || std::abs(step) >= previous_step) break;
    previous_step = std::abs(step);
  }
  s.lambda_max = lambda;
  // The adjugate form; its norm is |p'(lambda) q0|: when q0 is small (rotation beyond 120 deg) the
  // reference frame is rotated by 180 deg about each inertial axis i (r' = R_i r, B' = B R_i,
  // R_i = 2 e_i e_i^T - I, scalar part of the rotated solution = q_i) and the largest kept.
  Quat q = adjugate_quaternion(B, lambda);
  const double scale = std::abs(dp(lambda));
  if (!(q.norm() >= 0.5 * scale) || !(scale > 0.0)) {
    int best_axis = -1;
    double best = q.norm();
    Quat best_q = q;
    for (int i = 0; i < 3; ++i) {
      Mat3 R = -Mat3::Identity();
      R(i, i) = 1.0;
      const Quat qi = adjugate_quaternion(B * R, lambda);
      if (qi.norm() > best) {
        best = qi.norm();
        best_q = qi;
        best_axis = i;
      }
    }
    if (best_axis >= 0) {
      // C_BI = C_BI' R_i, i.e. q_BI = q_I'I (x) q_BI' with q_I'I = (0, e_i).
      Quat qr = Quat::Zero();
      qr[1 + best_axis] = 1.0;
      q = math::quat_multiply(qr, best_q);
    }
  }
  s.q_BI = math::quat_canonical(math::quat_normalized(q));
  s.loss = wahba_loss(math::dcm_from_quat(s.q_BI), weights, b_B, r_I);
  return s;
}

Mat3 wahba_covariance_B(std::span<const double> weights, std::span<const Vec3> b_B, double sigma_unit_rad) {
  if (weights.size() != b_B.size() || weights.empty())
    throw std::invalid_argument("wahba_covariance_B: weights and b_B must have the same size >= 1");
  Mat3 F = Mat3::Zero();
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const Vec3 bi = unit(b_B[i], "wahba_covariance_B");
    F += weights[i] * (Mat3::Identity() - bi * bi.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(F);
  if (!(es.eigenvalues()[0] > 1e-12 * es.eigenvalues()[2]))
    throw std::domain_error("wahba_covariance_B: the directions do not determine the attitude (all parallel)");
  return sigma_unit_rad * sigma_unit_rad * F.inverse();
}

// ---- propagation ---------------------------------------------------------------------------------

Quat quat_from_rotation_vector(const Vec3& phi) {
  const double th2 = phi.squaredNorm();
  const double th = std::sqrt(th2);
  const double h = 0.5 * th, h2 = 0.25 * th2;
  Quat q;
  q[0] = std::cos(h);
  q.tail<3>() = 0.5 * sinc(h, h2) * phi;  // sin(th/2)/th = sinc(th/2)/2
  return q;
}

Quat propagate_quat_constant_rate(const Quat& q_BI, const Vec3& w_B, double dt_s) {
  return math::quat_normalized(math::quat_multiply(q_BI, quat_from_rotation_vector(w_B * dt_s)));
}

Quat propagate_quat_linear_rate(const Quat& q_BI, const Vec3& w0_B, const Vec3& w1_B, double dt_s) {
  const Vec3 a0 = w0_B * dt_s, a1 = w1_B * dt_s;
  const Vec3 phi = 0.5 * (a0 + a1) + a0.cross(a1) / 12.0;
  return math::quat_normalized(math::quat_multiply(q_BI, quat_from_rotation_vector(phi)));
}

// ---- MEKF ----------------------------------------------------------------------------------------

MekfState mekf_initialize(const Quat& q_BI, const Vec3& bias_B, double sigma_attitude_rad, double sigma_bias_rad_s, double t_s) {
  if (!(sigma_attitude_rad > 0.0) || !(sigma_bias_rad_s > 0.0) || !std::isfinite(sigma_attitude_rad) || !std::isfinite(sigma_bias_rad_s))
    throw std::invalid_argument("mekf_initialize: the initial sigmas must be finite and > 0");
  MekfState s;
  s.t_s = t_s;
  s.q_BI = math::quat_normalized(q_BI);
  s.bias_B = bias_B;
  s.P.setZero();
  s.P.topLeftCorner<3, 3>() = sigma_attitude_rad * sigma_attitude_rad * Mat3::Identity();
  s.P.bottomRightCorner<3, 3>() = sigma_bias_rad_s * sigma_bias_rad_s * Mat3::Identity();
  return s;
}

MekfTransition mekf_transition(const GyroNoiseModel& noise, const Vec3& w_hat_B, double dt) {
  const Vec3 phi = w_hat_B * dt;
  const double th2 = phi.squaredNorm(), th = std::sqrt(th2);
  const Mat3 X = skew(phi), X2 = X * X, I = Mat3::Identity();
  const double sv2 = noise.arw_rad_sqrt_s * noise.arw_rad_sqrt_s, su2 = noise.rrw_rad_s_sqrt_s * noise.rrw_rad_s_sqrt_s;
  MekfTransition t;
  t.Phi.setIdentity();
  t.Phi.topLeftCorner<3, 3>() = I - sinc(th, th2) * X + c2(th, th2) * X2;
  t.Phi.topRightCorner<3, 3>() = -dt * (I - c2(th, th2) * X + s3(th, th2) * X2);
  const Mat3 Q12 = -su2 * dt * dt * (0.5 * I - s3(th, th2) * X + c4(th, th2) * X2);
  t.Q.topLeftCorner<3, 3>() = sv2 * dt * I + su2 * dt * dt * dt * (I / 3.0 + q5(th, th2) * X2);
  t.Q.topRightCorner<3, 3>() = Q12;
  t.Q.bottomLeftCorner<3, 3>() = Q12.transpose();
  t.Q.bottomRightCorner<3, 3>() = su2 * dt * I;
  return t;
}

void mekf_propagate(const GyroNoiseModel& noise, MekfState& s, const Vec3& w_meas_B, double dt_s) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s) || !w_meas_B.allFinite())
    throw std::invalid_argument("mekf_propagate: dt must be finite and >= 0, the rate finite");
  const Vec3 w_hat = w_meas_B - s.bias_B;
  const MekfTransition t = mekf_transition(noise, w_hat, dt_s);
  s.q_BI = propagate_quat_constant_rate(s.q_BI, w_hat, dt_s);
  const Mat6 P = t.Phi * s.P * t.Phi.transpose() + t.Q;
  s.P = 0.5 * (P + P.transpose());
  s.t_s += dt_s;
}

MekfInnovation mekf_update(MekfState& s, const Vec3& y, const Mat36& H, const Mat3& R) {
  MekfInnovation inn;
  inn.residual = y;
  const Eigen::Matrix<double, 6, 3> PHt = s.P * H.transpose();
  inn.S = H * PHt + R;
  const Eigen::LLT<Mat3> llt(inn.S);
  if (llt.info() != Eigen::Success) throw std::domain_error("mekf_update: the innovation covariance is not positive definite");
  const Eigen::Matrix<double, 6, 3> K = llt.solve(PHt.transpose()).transpose();  // P H^T S^-1 (S symmetric)
  inn.nis = y.dot(llt.solve(y));
  const Vec6 dx = K * y;
  const Mat6 IKH = Mat6::Identity() - K * H;
  const Mat6 P = IKH * s.P * IKH.transpose() + K * R * K.transpose();
  s.P = 0.5 * (P + P.transpose());
  s.q_BI = math::quat_normalized(math::quat_multiply(s.q_BI, quat_from_rotation_vector(dx.head<3>())));
  s.bias_B += dx.tail<3>();
  return inn;
}

MekfInnovation mekf_update_vector(MekfState& s, const Vec3& b_meas_B, const Vec3& r_I, double sigma_rad) {
  if (!(sigma_rad > 0.0)) throw std::invalid_argument("mekf_update_vector: sigma must be > 0");
  const Vec3 b_hat = math::dcm_from_quat(s.q_BI) * unit(r_I, "mekf_update_vector");
  Mat36 H = Mat36::Zero();
  H.leftCols<3>() = skew(b_hat);  // b = C(dtheta) C_hat r = b_hat - dtheta x b_hat = b_hat + [b_hat x] dtheta
  return mekf_update(s, unit(b_meas_B, "mekf_update_vector") - b_hat, H, sigma_rad * sigma_rad * Mat3::Identity());
}

MekfInnovation mekf_update_star_tracker(MekfState& s, const Quat& q_meas_BI, const Mat3& C_SB, const Vec3& sigma_S_rad) {
  if (!(sigma_S_rad.minCoeff() > 0.0)) throw std::invalid_argument("mekf_update_star_tracker: sigmas must be > 0");
  const Vec3 y = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(s.q_BI), q_meas_BI));
  Mat36 H = Mat36::Zero();
  H.leftCols<3>() = Mat3::Identity();
  const Mat3 R = C_SB.transpose() * sigma_S_rad.cwiseAbs2().asDiagonal() * C_SB;
  return mekf_update(s, y, H, R);
}

double mekf_attitude_nees(const MekfState& s, const Quat& q_true_BI) {
  const Vec3 e = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(s.q_BI), q_true_BI));
  return e.dot(s.P.topLeftCorner<3, 3>().llt().solve(e));
}

double mekf_bias_nees(const MekfState& s, const Vec3& bias_true_B) {
  const Vec3 e = bias_true_B - s.bias_B;
  return e.dot(s.P.bottomRightCorner<3, 3>().llt().solve(e));
}

}  // namespace kosmodyn::control
