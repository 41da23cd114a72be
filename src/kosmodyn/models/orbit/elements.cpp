#include "kosmodyn/models/orbit/elements.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/kepler.hpp"

namespace kosmodyn::models::orbit {
namespace {

std::invalid_argument bad(const std::string& what, double value) {
  std::ostringstream os;
  os << what << ", got " << value;
  return std::invalid_argument(os.str());
}

void require_mu(double mu) {
  if (!(mu > 0.0) || !std::isfinite(mu)) throw bad("gravitational parameter mu must be finite and > 0 [m^3/s^2]", mu);
}

/// In-plane basis: P along the node line (the inertial x axis when equatorial), Q 90 deg ahead
/// of P in the direction of motion. h_hat = P x Q.
void plane_basis(double raan, double i, Vec3& P, Vec3& Q) {
  const double cO = std::cos(raan), sO = std::sin(raan), ci = std::cos(i), si = std::sin(i);
  P = Vec3(cO, sO, 0.0);
  Q = Vec3(-sO * ci, cO * ci, si);
}

}  // namespace

void validate(const CentralBody& body) {
  require_mu(body.mu_m3_s2);
  if (!(body.radius_m > 0.0) || !std::isfinite(body.radius_m)) throw bad("central body radius must be finite and > 0 [m]", body.radius_m);
  if (!std::isfinite(body.j2)) throw bad("J2 must be finite", body.j2);
  if (!std::isfinite(body.rotation_rate_rad_s)) throw bad("rotation rate must be finite [rad/s]", body.rotation_rate_rad_s);
}

KeplerianElements elements_from_semi_major_axis(double a, double e, double i, double raan, double argp, double nu) {
  if (!(e >= 0.0) || !std::isfinite(e)) throw bad("eccentricity must be finite and >= 0", e);
  if (e == 1.0) throw std::invalid_argument("a parabola has no finite semi-major axis: give the focal parameter p");
  if (e < 1.0 && !(a > 0.0)) throw bad("an ellipse (e < 1) needs a semi-major axis a > 0 [m]", a);
  if (e > 1.0 && !(a < 0.0)) throw bad("a hyperbola (e > 1) needs a semi-major axis a < 0 [m]", a);
  KeplerianElements el{a * (1.0 - e * e), e, i, raan, argp, nu};
  validate(el);
  return el;
}

KeplerianElements circular_elements(double r, double i, double raan, double u) {
  if (!(r > 0.0) || !std::isfinite(r)) throw bad("circular orbit radius must be finite and > 0 [m]", r);
  KeplerianElements el{r, 0.0, i, raan, 0.0, u};
  validate(el);
  return el;
}

void validate(const KeplerianElements& el) {
  if (!(el.p_m > 0.0) || !std::isfinite(el.p_m)) throw bad("focal parameter p must be finite and > 0 [m]", el.p_m);
  if (!(el.e >= 0.0) || !std::isfinite(el.e)) throw bad("eccentricity must be finite and >= 0", el.e);
  if (!(el.i_rad >= 0.0 && el.i_rad <= math::kPi)) throw bad("inclination must be in [0, 180] deg [rad]", el.i_rad);
  if (!std::isfinite(el.raan_rad)) throw bad("RAAN must be finite [rad]", el.raan_rad);
  if (!std::isfinite(el.argp_rad)) throw bad("argument of perigee must be finite [rad]", el.argp_rad);
  if (!std::isfinite(el.nu_rad)) throw bad("true anomaly must be finite [rad]", el.nu_rad);
  if (el.e >= 1.0 && !(1.0 + el.e * std::cos(el.nu_rad) > 0.0))
    throw bad("true anomaly is beyond the asymptote of this open orbit (needs 1 + e cos(nu) > 0) [rad]", el.nu_rad);
}

CartesianState state_from_elements(const KeplerianElements& el, double mu) {
  require_mu(mu);
  validate(el);
  Vec3 P, Q;
  plane_basis(el.raan_rad, el.i_rad, P, Q);
  const double u = el.argp_rad + el.nu_rad;
  const double r = el.p_m / (1.0 + el.e * std::cos(el.nu_rad));
  const double k = std::sqrt(mu / el.p_m);
  CartesianState s;
  s.r_I = r * (std::cos(u) * P + std::sin(u) * Q);
  s.v_I = k * (-(std::sin(u) + el.e * std::sin(el.argp_rad)) * P + (std::cos(u) + el.e * std::cos(el.argp_rad)) * Q);
  return s;
}

KeplerianElements elements_from_state(const CartesianState& s, double mu, const ElementTolerances& tol) {
  require_mu(mu);
  if (!s.r_I.allFinite() || !s.v_I.allFinite()) throw std::invalid_argument("position and velocity must be finite");
  const double r = s.r_I.norm();
  if (!(r > 0.0)) throw std::invalid_argument("position is at the centre of attraction (r = 0)");
  const Vec3 h = s.r_I.cross(s.v_I);
  const double hn = h.norm();
  if (!(hn > 1e-14 * r * s.v_I.norm()) || hn == 0.0)
    throw std::invalid_argument("rectilinear motion (r x v = 0) has no orbit plane: elements are undefined");
  const Vec3 h_hat = h / hn;
  const Vec3 e_vec = s.v_I.cross(h) / mu - s.r_I / r;
  KeplerianElements el;
  el.p_m = hn * hn / mu;
  el.e = e_vec.norm();
  el.i_rad = std::atan2(std::hypot(h_hat.x(), h_hat.y()), h_hat.z());
  const bool equatorial = std::sin(el.i_rad) < tol.equatorial_sin_i;
  el.raan_rad = equatorial ? 0.0 : math::wrap_two_pi(std::atan2(h_hat.x(), -h_hat.y()));
  if (equatorial) el.i_rad = (h_hat.z() > 0.0) ? 0.0 : math::kPi;
  Vec3 P, Q;
  plane_basis(el.raan_rad, el.i_rad, P, Q);
  // Project on the in-plane basis of the (possibly snapped) plane, consistently with
  // state_from_elements.
  const double u = std::atan2(s.r_I.dot(Q), s.r_I.dot(P));
  if (el.e < tol.circular_e) {
    el.e = 0.0;
    el.argp_rad = 0.0;
    el.nu_rad = math::wrap_two_pi(u);
  } else {
    el.argp_rad = math::wrap_two_pi(std::atan2(e_vec.dot(Q), e_vec.dot(P)));
    el.nu_rad = math::wrap_two_pi(u - el.argp_rad);
    if (std::abs(el.e - 1.0) < tol.parabolic_e) el.e = 1.0;
    if (el.e >= 1.0) el.nu_rad = math::wrap_pi(el.nu_rad);
  }
  return el;
}

ConicType conic_type(const KeplerianElements& el, const ElementTolerances& tol) {
  if (el.e < tol.circular_e) return ConicType::Circular;
  if (std::abs(el.e - 1.0) < tol.parabolic_e) return ConicType::Parabolic;
  return el.e < 1.0 ? ConicType::Elliptic : ConicType::Hyperbolic;
}

InclinationClass inclination_class(double i, double tol) {
  if (!(i >= -tol && i <= math::kPi + tol)) throw bad("inclination must be in [0, 180] deg [rad]", i);
  if (i < tol) return InclinationClass::DirectEquatorial;
  if (i > math::kPi - tol) return InclinationClass::RetrogradeEquatorial;
  if (std::abs(i - 0.5 * math::kPi) < tol) return InclinationClass::Polar;
  return i < 0.5 * math::kPi ? InclinationClass::DirectInclined : InclinationClass::RetrogradeInclined;
}

std::string to_string(ConicType t) {
  switch (t) {
    case ConicType::Circular: return "circular";
    case ConicType::Elliptic: return "elliptic";
    case ConicType::Parabolic: return "parabolic";
    case ConicType::Hyperbolic: return "hyperbolic";
  }
  return "?";
}

std::string to_string(InclinationClass c) {
  switch (c) {
    case InclinationClass::DirectEquatorial: return "direct equatorial";
    case InclinationClass::DirectInclined: return "direct inclined";
    case InclinationClass::Polar: return "polar";
    case InclinationClass::RetrogradeInclined: return "retrograde inclined";
    case InclinationClass::RetrogradeEquatorial: return "retrograde equatorial";
  }
  return "?";
}

double semi_major_axis(const KeplerianElements& el) {
  if (el.e == 1.0) return std::numeric_limits<double>::infinity();
  return el.p_m / (1.0 - el.e * el.e);
}
double periapsis_radius(const KeplerianElements& el) { return el.p_m / (1.0 + el.e); }
double apoapsis_radius(const KeplerianElements& el) {
  if (!(el.e < 1.0)) throw bad("an open orbit (e >= 1) has no apoapsis; e", el.e);
  return el.p_m / (1.0 - el.e);
}
double radius_at(const KeplerianElements& el) { return el.p_m / (1.0 + el.e * std::cos(el.nu_rad)); }

double period(const KeplerianElements& el, double mu) {
  require_mu(mu);
  if (!(el.e < 1.0)) throw bad("an open orbit (e >= 1) has no period; e", el.e);
  const double a = semi_major_axis(el);
  return math::kTwoPi * std::sqrt(a * a * a / mu);
}

double mean_motion(const KeplerianElements& el, double mu) {
  require_mu(mu);
  if (el.e == 1.0) return 2.0 * std::sqrt(mu / (el.p_m * el.p_m * el.p_m));
  const double a = std::abs(semi_major_axis(el));
  return std::sqrt(mu / (a * a * a));
}

double specific_energy(const CartesianState& s, double mu) { return 0.5 * s.v_I.squaredNorm() - mu / s.r_I.norm(); }
Vec3 specific_angular_momentum(const CartesianState& s) { return s.r_I.cross(s.v_I); }
double circular_speed(double r, double mu) { return std::sqrt(mu / r); }
double escape_speed(double r, double mu) { return std::sqrt(2.0 * mu / r); }
double circular_orbit_rate(double r, double mu) {
  if (!(r > 0.0)) throw bad("orbit radius must be > 0 [m]", r);
  require_mu(mu);
  return std::sqrt(mu / (r * r * r));  // book eq. (2.20): mu / r0^3 = omega0^2
}

KeplerianElements propagate_two_body(const KeplerianElements& el, double mu, double dt) {
  validate(el);
  KeplerianElements out = el;
  const double M = mean_from_true_anomaly(el.nu_rad, el.e) + mean_motion(el, mu) * dt;
  out.nu_rad = true_from_mean_anomaly(M, el.e);
  return out;
}

J2SecularRates j2_secular_rates(const KeplerianElements& el, const CentralBody& body) {
  validate(body);
  validate(el);
  if (!(el.e < 1.0)) throw bad("J2 secular rates need a closed orbit (e < 1); e", el.e);
  const double n = mean_motion(el, body.mu_m3_s2);
  const double k = n * body.j2 * (body.radius_m / el.p_m) * (body.radius_m / el.p_m);
  const double s2 = std::sin(el.i_rad) * std::sin(el.i_rad);
  J2SecularRates r;
  r.raan_dot_rad_s = -1.5 * k * std::cos(el.i_rad);
  r.argp_dot_rad_s = 0.75 * k * (4.0 - 5.0 * s2);
  r.mean_anomaly_dot_rad_s = n + 0.75 * k * std::sqrt(1.0 - el.e * el.e) * (2.0 - 3.0 * s2);
  return r;
}

double sun_synchronous_nodal_rate_rad_s() { return math::kTwoPi / (365.2421897 * 86400.0); }

double sun_synchronous_inclination(double a, double e, const CentralBody& body) {
  validate(body);
  if (!(a > 0.0) || !(e >= 0.0 && e < 1.0)) throw std::invalid_argument("sun-synchronous inclination needs a > 0 and 0 <= e < 1");
  const double p = a * (1.0 - e * e);
  const double n = std::sqrt(body.mu_m3_s2 / (a * a * a));
  const double c = -sun_synchronous_nodal_rate_rad_s() / (1.5 * n * body.j2 * (body.radius_m / p) * (body.radius_m / p));
  if (!(std::abs(c) <= 1.0)) {
    std::ostringstream os;
    os << "no sun-synchronous inclination exists for a = " << a << " m (needs |cos i| <= 1, got " << c << ")";
    throw std::domain_error(os.str());
  }
  return std::acos(c);
}

}  // namespace kosmodyn::models::orbit
