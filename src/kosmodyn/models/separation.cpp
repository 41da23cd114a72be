#include "kosmodyn/models/separation.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

namespace kosmodyn::models {

using math::Mat3;
using math::Vec3;

namespace {

void check_body(const SeparationBody& b, const std::string& who) {
  if (!(b.mass_kg > 0.0)) throw std::invalid_argument("separation: " + who + " mass must be > 0 kg");
  if (b.rigid && !(b.J_B.determinant() > 0.0))
    throw std::invalid_argument("separation: " + who + " inertia must be positive definite");
}

double total_mass(const SeparationInput& in) {
  double m = in.hub.mass_kg;
  for (const auto& s : in.satellites) m += s.body.mass_kg;
  return m;
}

Vec3 centre_of_mass(const SeparationInput& in) {
  Vec3 p = in.hub.mass_kg * in.hub.rho_I;
  for (const auto& s : in.satellites) p += s.body.mass_kg * s.body.rho_I;
  return p / total_mass(in);
}

Vec3 spin_momentum_I(const SeparationBody& b, const Vec3& w_B) {
  return b.rigid ? Vec3(b.C_BI.transpose() * (b.J_B * w_B)) : Vec3::Zero();
}

}  // namespace

SeparationResult separate(const SeparationInput& in) {
  if (in.satellites.empty()) throw std::invalid_argument("separation: expected at least one satellite");
  check_body(in.hub, "hub");
  for (std::size_t k = 0; k < in.satellites.size(); ++k) check_body(in.satellites[k].body, "satellite " + std::to_string(k));

  const double m_s = total_mass(in);  // paper eq. (22): m_s = m_c + sum m
  const Vec3 cm = centre_of_mass(in);
  Vec3 sum_mVr = Vec3::Zero();
  for (const auto& s : in.satellites) sum_mVr += s.body.mass_kg * s.V_r_I;
  const Vec3 dv_c = -sum_mVr / m_s;  // paper eq. (22)

  SeparationResult out;
  // Rigid-assembly motion before separation (digest §10.9): V_s + w0 x rho, spin w0.
  auto place = [&](const SeparationBody& b, SeparatedBody& r) {
    const Vec3 rho = b.rho_I - cm;
    r.R_I = in.R_s_I + rho;
    r.V_I = in.V_s_I + in.w0_I.cross(rho);
    r.w_B = b.rigid ? Vec3(b.C_BI * in.w0_I) : Vec3::Zero();
    r.dK_I.setZero();
  };
  place(in.hub, out.hub);
  out.hub.V_I += dv_c;
  out.satellites.resize(in.satellites.size());
  out.impulse_I.resize(in.satellites.size());
  for (std::size_t k = 0; k < in.satellites.size(); ++k) {
    const auto& s = in.satellites[k];
    auto& r = out.satellites[k];
    place(s.body, r);
    const Vec3 dv_k = dv_c + s.V_r_I;  // paper eq. (22): V_k = V_c + V_rk
    r.V_I += dv_k;
    const Vec3 S = s.body.mass_kg * dv_k;  // paper eq. (23): S_k = m (V_k - V_s)
    out.impulse_I[k] = S;
    const Vec3 contact_I = s.body.C_BI.transpose() * s.contact_B;
    const Vec3 hub_contact_I = in.hub.C_BI.transpose() * s.hub_contact_B;
    if (s.body.rigid) r.dK_I = contact_I.cross(S);  // eq. (23)
    out.hub.dK_I += hub_contact_I.cross(-S);        // eq. (23), S'_k = -S_k
    // Angular-momentum bookkeeping: the impulse pair acts along different lines unless the
    // contacts coincide.
    const Vec3 p_k = s.body.rho_I + contact_I, p_ck = in.hub.rho_I + hub_contact_I;
    out.angular_momentum_change_I += (p_k - p_ck).cross(S);
    if (!s.body.rigid) out.angular_momentum_change_I -= contact_I.cross(S);  // a point mass takes no dK
  }
  // eq. (24): dw = J^-1 dK in body axes.
  out.hub.w_B += in.hub.J_B.ldlt().solve(in.hub.C_BI * out.hub.dK_I);
  for (std::size_t k = 0; k < in.satellites.size(); ++k) {
    const auto& b = in.satellites[k].body;
    if (b.rigid) out.satellites[k].w_B += b.J_B.ldlt().solve(b.C_BI * out.satellites[k].dK_I);
  }
  return out;
}

Vec3 assembly_momentum_I(const SeparationInput& in) { return total_mass(in) * in.V_s_I; }

Vec3 assembly_angular_momentum_I(const SeparationInput& in) {
  const Vec3 cm = centre_of_mass(in);
  auto body = [&](const SeparationBody& b) {
    const Vec3 rho = b.rho_I - cm;
    const Vec3 R = in.R_s_I + rho, V = in.V_s_I + in.w0_I.cross(rho);
    return Vec3(b.mass_kg * R.cross(V) + spin_momentum_I(b, b.C_BI * in.w0_I));
  };
  Vec3 H = body(in.hub);
  for (const auto& s : in.satellites) H += body(s.body);
  return H;
}

Vec3 separated_momentum_I(const SeparationInput& in, const SeparationResult& out) {
  Vec3 p = in.hub.mass_kg * out.hub.V_I;
  for (std::size_t k = 0; k < in.satellites.size(); ++k) p += in.satellites[k].body.mass_kg * out.satellites[k].V_I;
  return p;
}

Vec3 separated_angular_momentum_I(const SeparationInput& in, const SeparationResult& out) {
  Vec3 H = in.hub.mass_kg * out.hub.R_I.cross(out.hub.V_I) + spin_momentum_I(in.hub, out.hub.w_B);
  for (std::size_t k = 0; k < in.satellites.size(); ++k) {
    const auto& b = in.satellites[k].body;
    const auto& r = out.satellites[k];
    H += b.mass_kg * r.R_I.cross(r.V_I) + spin_momentum_I(b, r.w_B);
  }
  return H;
}

}  // namespace kosmodyn::models
