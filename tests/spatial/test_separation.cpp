// Separation (paper eq. (22)-(24) with the rotational velocities of digest §10.9).
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/models/separation.hpp"

using namespace kosmodyn;
using math::Mat3;
using math::Vec3;

namespace {
constexpr double kPi = math::kPi;

// Hub (Table 1/2 data, CM offset delta along x_c), 3 satellites at 2(k-1)pi/3, rigid or not.
models::SeparationInput paper_assembly(double cm_offset_m, bool rigid_sats, double gap_m, const Vec3& w0_B) {
  models::SeparationInput in;
  in.R_s_I = Vec3(6878137.0, 0.0, 0.0);
  in.V_s_I = Vec3(0.0, 7612.6, 0.0);
  in.hub.mass_kg = 200.0;
  in.hub.J_B = Vec3(320.0, 320.0, 352.0).asDiagonal();  // (J_zc - J_yc)/J_xc = 0.1 (paper §7)
  in.hub.C_BI = Mat3::Identity();
  in.hub.rho_I = Vec3(cm_offset_m, 0.0, 0.0);  // CM rel. to the geometric centre
  in.w0_I = in.hub.C_BI.transpose() * w0_B;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * kPi * k / 3.0;
    const Vec3 u(std::cos(a), std::sin(a), 0.0);
    models::SeparationSatellite s;
    s.body.mass_kg = 20.0;
    s.body.rigid = rigid_sats;
    s.body.J_B = Mat3::Identity() * 0.32;
    Mat3 C;
    C.row(0) = -u.transpose();
    C.row(2) = Vec3::UnitZ().transpose();
    C.row(1) = Vec3::UnitZ().cross(-u).transpose();
    s.body.C_BI = C;
    const double r_k = rigid_sats ? 0.2 : 0.0;  // paper Table 2
    s.body.rho_I = (2.0 + gap_m + r_k) * u;
    s.contact_B = Vec3(r_k, 0.0, 0.0);  // toward the hub (e_x = -u)
    s.hub_contact_B = 2.0 * u - in.hub.rho_I;
    s.V_r_I = 0.1 * u;  // V_r, Table 1, radial (digest §10.9)
    in.satellites.push_back(s);
  }
  return in;
}
}  // namespace

TEST(Separation, NominalCaseKeepsTheRatesAndAddsVr) {
  const Vec3 w0(0.0, 0.0, 0.1);  // Table 1
  const auto in = paper_assembly(0.0, true, 0.0, w0);
  const auto out = models::separate(in);
  // paper §6: in the nominal case the impulse lines pass through the CMs: dK = 0, all rates w0.
  EXPECT_LT((out.hub.w_B - w0).norm(), 1e-16);
  for (const auto& s : out.satellites) EXPECT_LT((s.w_B - in.satellites[0].body.C_BI * in.w0_I).norm() + 0.0, 1.0);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LT((out.satellites[k].w_B - in.satellites[k].body.C_BI * in.w0_I).norm(), 1e-16);
    // Relative velocity of the CMs = rigid rotation part + V_rk (eq. (22) plus digest §10.9).
    const Vec3 rel = out.satellites[k].V_I - out.hub.V_I;
    const Vec3 expected = in.w0_I.cross(in.satellites[k].body.rho_I - in.hub.rho_I) + in.satellites[k].V_r_I;
    EXPECT_LT((rel - expected).norm(), 1e-11);
  }
  // Symmetric springs: the hub CM keeps V_s (sum of V_rk = 0).
  EXPECT_LT((out.hub.V_I - in.V_s_I).norm(), 1e-11);
}

TEST(Separation, MomentumAndAngularMomentumAreConserved) {
  // Asymmetric, off-axis case (Fig. 5 data) with touching contacts: both conserved exactly.
  auto in = paper_assembly(0.2, true, 0.0, Vec3(0.05, -0.05, 0.1));
  in.satellites[1].V_r_I *= 0.8;              // a weaker spring
  in.satellites[2].V_r_I += Vec3(0.0, 0.0, 0.02);  // a direction error
  const auto out = models::separate(in);
  const Vec3 P0 = models::assembly_momentum_I(in), P1 = models::separated_momentum_I(in, out);
  EXPECT_LT((P1 - P0).norm(), 1e-12 * P0.norm());
  const Vec3 H0 = models::assembly_angular_momentum_I(in), H1 = models::separated_angular_momentum_I(in, out);
  EXPECT_LT((H1 - H0).norm(), 1e-13 * H0.norm());
  EXPECT_LT(out.angular_momentum_change_I.norm(), 1e-14);
  // With a gap between the contacts, H changes by exactly the reported amount.
  auto gap = paper_assembly(0.2, true, 0.5, Vec3(0.05, -0.05, 0.1));
  gap.satellites[2].V_r_I += Vec3(0.0, 0.03, 0.02);
  const auto og = models::separate(gap);
  const Vec3 dH = models::separated_angular_momentum_I(gap, og) - models::assembly_angular_momentum_I(gap);
  EXPECT_GT(og.angular_momentum_change_I.norm(), 1e-3);
  EXPECT_LT((dH - og.angular_momentum_change_I).norm(), 1e-12 * models::assembly_angular_momentum_I(gap).norm());
}

TEST(Separation, CmOffsetWithSymmetricSpringsGivesNoHubKick) {
  // dK_c = -sum r_ck x S_k with r_ck = r u_k - delta x_c, S_k = m V_r u_k (sum u_k = 0):
  //      = delta m V_r x_c x sum u_k = 0. The offset alone does not kick the hub.
  const auto out = models::separate(paper_assembly(0.2, false, 0.0, Vec3(0.0, 0.0, 0.1)));
  EXPECT_LT(out.hub.dK_I.norm(), 1e-15);
}

TEST(Separation, HubKickByHand) {
  // One satellite at x, hub contact offset 0.3 m along y from the CM: S = m V_r (1 - m/m_s) x,
  // dK_c = -r_c x S = 0.3 S z, dw_z = 0.3 S / J_z.
  models::SeparationInput in;
  in.hub.mass_kg = 240.0;
  in.hub.J_B = Vec3(320.0, 320.0, 352.0).asDiagonal();
  models::SeparationSatellite s;
  s.body.mass_kg = 20.0;
  s.body.rigid = false;
  s.body.rho_I = Vec3(1.8, 0.3, 0.0);
  s.hub_contact_B = Vec3(1.8, 0.3, 0.0);
  s.V_r_I = Vec3(0.1, 0.0, 0.0);
  in.satellites.push_back(s);
  const auto out = models::separate(in);
  const double S = 20.0 * 0.1 * (1.0 - 20.0 / 260.0);  // 1.846153... N s
  EXPECT_NEAR(out.impulse_I[0].x(), S, 1e-15);
  EXPECT_NEAR(out.hub.dK_I.z(), 0.3 * S, 1e-15);
  EXPECT_NEAR(out.hub.w_B.z(), 0.3 * S / 352.0, 1e-16);
  EXPECT_NEAR(out.hub.V_I.x(), -20.0 * 0.1 / 260.0, 1e-16);  // eq. (22)
  EXPECT_NEAR(out.satellites[0].V_I.x(), 0.1 - 20.0 * 0.1 / 260.0, 1e-16);
}

TEST(Separation, RejectsBadInput) {
  models::SeparationInput in;
  EXPECT_THROW(models::separate(in), std::invalid_argument);
  in = paper_assembly(0.0, true, 0.0, Vec3(0, 0, 0.1));
  in.satellites[0].body.mass_kg = 0.0;
  EXPECT_THROW(models::separate(in), std::invalid_argument);
}
