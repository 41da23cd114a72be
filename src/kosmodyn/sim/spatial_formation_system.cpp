#include "kosmodyn/sim/spatial_formation_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "kosmodyn/sim/tether_stage.hpp"

namespace kosmodyn::sim {

using math::Mat3;
using math::Vec3;
using models::load3;
using models::ReelMode;
using models::store3;

namespace {
constexpr std::size_t kTimeEvents = 3;  // t1, t2, t_end

/// "initial conditions: <who> overlap at separation (gap -0.12 m)".
std::string format_gap(const std::string& who, double gap_m) {
  // A NaN gap comes from non-finite positions (sizes or lengths too large to add up).
  if (std::isnan(gap_m))
    return "initial conditions: the gap between the bodies of " + who +
           " at separation is not computable (a size, radius or length is too large)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g m", gap_m);
  return "initial conditions: the bodies of " + who + " overlap at separation (gap " + buf +
         "; the bodies are spheres of radius r_k about the satellites' CMs and r about the hub's centre)";
}

/// The tension as recorded. The right-hand side keeps the taut branch C (d - L)/L until the
/// slack event is located (event location needs the continuous branch), so at the located
/// event d - L is a rounding-level negative number (-8e-13 N was seen in Fig. 5). A one-sided
/// tether has no negative tension: such values are recorded as 0. Anything below -1 uN would
/// mean a missed slack event and is recorded as it is, so that it shows.
double recorded_tension(double T_taut_branch_N) { return T_taut_branch_N < 0.0 && T_taut_branch_N > -1e-6 ? 0.0 : T_taut_branch_N; }
// Event index layout: [0, N) tethers, [N, 2N) reels, 2N..2N+2 time events, then one
// wrap event per tether, one body-contact event per satellite, then one body-contact event per
// pair of rigid satellites (no orthonormalisation events: the attitudes are quaternions).
}

SpatialFormationSystem::SpatialFormationSystem(models::SpatialFormationModel model,
                                               std::shared_ptr<const control::NominalProgram> program,
                                               std::vector<control::DeployerLawParams> deployers,
                                               SpatialSystemOptions options)
    : model_(std::move(model)), program_(std::move(program)), deployers_(std::move(deployers)), options_(options) {
  models::validate(model_);
  if (program_ == nullptr || program_->empty()) throw std::invalid_argument("spatial formation: the nominal program is empty");
  const std::size_t n = n_sat();
  if (deployers_.size() == 1 && n > 1) deployers_.assign(n, deployers_.front());
  if (deployers_.size() != n)
    throw std::invalid_argument("spatial formation: expected one deployer law per satellite (" + std::to_string(n) +
                                "), got " + std::to_string(deployers_.size()));
  for (const auto& d : deployers_)
    if (!(d.K_l_Npm >= 0.0) || !(d.K_v_Nspm >= 0.0) || !(d.min_brake_N >= 0.0) || !(d.release_margin_N > 0.0))
      throw std::invalid_argument("spatial formation: deployer gains K_l, K_v and min brake must be >= 0, release margin > 0");
  layout_ = models::make_spatial_layout(model_);
  ws_.resize(n);
  brake_.assign(n, 0.0);
  stage_.assign(n, TetherStageSolution{});
  ramp_.assign(n, LockRamp{});
  for (const auto& d : deployers_) {
    if (!(d.lock_time_s >= 0.0) || !(d.lock_gain_Nspm > 0.0))
      throw std::invalid_argument("spatial formation: deployer lock time must be >= 0 and lock gain > 0");
    control::DeployerLawParams l = d;  // U = T(t2) + gain (L' - v_ramp(t)), fed through the feed-forward form
    l.form = control::BrakeLawForm::NominalTensionFeedForward;
    l.K_l_Npm = 0.0;
    l.K_v_Nspm = d.lock_gain_Nspm;
    lock_law_.push_back(l);
  }
  modes_.taut.assign(n, 1);
  modes_.reel.assign(n, ReelMode::Paying);
  modes_.thrust_on = program_->schedule().on(0.0);
  rigid_q_offsets_.push_back(layout_.hub.q);
  rigid_w_offsets_.push_back(layout_.hub.w);
  rigid_index_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    if (model_.satellites[k].rigid) {
      rigid_index_[k] = rigid_q_offsets_.size();
      rigid_q_offsets_.push_back(layout_.sat[k].q);
      rigid_w_offsets_.push_back(layout_.sat[k].w);
    }
  quat_stage_.assign(rigid_q_offsets_.size(), math::quat_identity());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (std::isfinite(models::satellite_body_gap_m(model_.satellites[i], Vec3::Zero(), model_.satellites[j], Vec3::Zero())))
        body_pairs_.emplace_back(i, j);
}

Vector SpatialFormationSystem::initial_state(const SpatialInitialConditions& ic, models::SeparationResult* sep_out) {
  const std::size_t n = n_sat();
  if (ic.tether_dir_B.size() != n || ic.l0_m.size() != n || ic.V_r_B.size() != n)
    throw std::invalid_argument("initial conditions: expected tether_dir, l0 and V_r for each of the " +
                                std::to_string(n) + " satellites");
  // Orbit of the system CM (circular; digest §10.13).
  Vec3 R_s = Vec3::Zero(), V_s = Vec3::Zero(), p_hat = Vec3::UnitX(), q_hat = Vec3::UnitY(), h_hat = Vec3::UnitZ();
  if (ic.orbit) {
    if (!model_.gravity.enabled) throw std::invalid_argument("initial conditions: an orbit needs gravity enabled");
    const double r = ic.earth_radius_m + ic.altitude_m;
    if (!(r > 0.0)) throw std::invalid_argument("initial conditions: orbit radius must be > 0");
    const double cO = std::cos(ic.raan_rad), sO = std::sin(ic.raan_rad);
    const double ci = std::cos(ic.inclination_rad), si = std::sin(ic.inclination_rad);
    const double cu = std::cos(ic.arg_latitude_rad), su = std::sin(ic.arg_latitude_rad);
    p_hat = Vec3(cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si);
    q_hat = Vec3(-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si);
    h_hat = Vec3(sO * si, -cO * si, ci);
    R_s = r * p_hat;
    V_s = std::sqrt(model_.gravity.mu_m3ps2 / r) * q_hat;
  }
  plane_x_I_ = p_hat;
  plane_y_I_ = q_hat;
  model_.spin_axis_I = h_hat;  // nominal spin in the orbital plane, same sense as the orbit (paper §1)

  Mat3 C_nom;
  C_nom.row(0) = p_hat.transpose();
  C_nom.row(1) = q_hat.transpose();
  C_nom.row(2) = h_hat.transpose();
  const Mat3 C_hub = ic.hub_attitude_offset * C_nom;
  if (math::dcm_orthonormality_error(C_hub) > 1e-9)
    throw std::invalid_argument("initial conditions: hub attitude offset is not a rotation");
  const Vec3 e_zc = C_hub.row(2).transpose();

  models::SeparationInput in;
  in.R_s_I = R_s;
  in.V_s_I = V_s;
  in.w0_I = C_hub.transpose() * ic.w0_B;
  in.hub.mass_kg = model_.hub.mass_kg;
  in.hub.J_B = model_.hub.J_B;
  in.hub.C_BI = C_hub;
  in.hub.rho_I = Vec3::Zero();
  std::vector<Mat3> C_sat(n, Mat3::Identity());
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = model_.satellites[k];
    const Vec3 dir_B = ic.tether_dir_B[k];
    if (!(std::abs(dir_B.norm() - 1.0) < 1e-9))
      throw std::invalid_argument("initial conditions: tether_dir of satellite " + std::to_string(k + 1) + " must be a unit vector");
    if (!(ic.l0_m[k] > 0.0))
      throw std::invalid_argument("initial conditions: l0 of satellite " + std::to_string(k + 1) + " must be > 0 (digest §10.1)");
    const Vec3 dir_I = C_hub.transpose() * dir_B;
    // Satellite attitude: e_x toward the hub (alpha_k = 0, digest §10.8), e_z in the hub's z.
    Vec3 ex = -dir_I, ez = e_zc - e_zc.dot(ex) * ex;
    if (ez.norm() < 1e-9) throw std::invalid_argument("initial conditions: tether along the hub z axis");
    ez.normalize();
    C_sat[k].row(0) = ex.transpose();
    C_sat[k].row(1) = ez.cross(ex).transpose();
    C_sat[k].row(2) = ez.transpose();
    const Vec3 attach_I = s.rigid ? Vec3(C_sat[k].transpose() * s.attach_B) : s.attach_B;
    models::SeparationSatellite ss;
    ss.body.mass_kg = s.mass_kg;
    ss.body.rigid = s.rigid;
    ss.body.J_B = s.J_B;
    ss.body.C_BI = C_sat[k];
    ss.body.rho_I = C_hub.transpose() * s.hub_attach_B + ic.l0_m[k] * dir_I - attach_I;
    ss.contact_B = s.rigid ? s.attach_B : Vec3::Zero();
    ss.hub_contact_B = s.hub_attach_B;
    ss.V_r_I = C_hub.transpose() * ic.V_r_B[k];
    in.satellites.push_back(ss);
  }
  const models::SeparationResult sep = models::separate(in);
  if (sep_out) *sep_out = sep;

  Vector x = Vector::Zero(static_cast<Eigen::Index>(layout_.size));
  double* p = x.data();
  store3(sep.hub.R_I, p + layout_.hub.r);
  store3(sep.hub.V_I, p + layout_.hub.v);
  models::store_attitude(C_hub, p + layout_.hub.q);
  store3(sep.hub.w_B, p + layout_.hub.w);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& o = layout_.sat[k];
    // Relative position from the assembly geometry, not from the difference of two 7e6 m
    // absolute positions (that would cost ~1e-9 m, a visible part of a 1 cm tether's stretch).
    store3(in.satellites[k].body.rho_I - in.hub.rho_I, p + o.r);
    store3(sep.satellites[k].V_I - sep.hub.V_I, p + o.v);
    if (model_.satellites[k].rigid) {
      models::store_attitude(C_sat[k], p + o.q);
      store3(sep.satellites[k].w_B, p + o.w);
    }
    p[o.L] = 1.0;  // provisional; the unstretched lengths are set from the geometry below
  }
  // Unstretched lengths from the geometry: a pre-tension T0 (the nominal one by default) so the
  // tethers start taut; the reel starts at the tether's own opening rate.
  modes_.taut.assign(n, 1);
  modes_.reel.assign(n, ReelMode::Paying);
  modes_.thrust_on = program_->schedule().on(0.0);
  ramp_.assign(n, LockRamp{});
  models::spatial_kinematics(model_, layout_, modes_, p, ws_);
  using Start = SpatialInitialConditions::TetherStart;
  double T0 = 0.0;  // Paper: unstretched, L(0) = d(0)
  if (ic.tether_start == Start::Preloaded)
    T0 = std::isnan(ic.initial_tension_N) ? program_->at(0.0).tension_N : ic.initial_tension_N;
  if (!(T0 >= 0.0)) throw std::invalid_argument("initial conditions: initial tension must be >= 0");
  std::vector<double> d0(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& o = layout_.sat[k];
    const double d = ws_.d_m[k];
    d0[k] = d;
    p[o.L] = d / (1.0 + T0 / model_.satellites[k].stiffness_N);
    const double d_dot = ws_.dr_I[k].dot(ws_.dr_dot_I[k]) / d;
    p[o.L_dot] = std::max(d_dot, 0.0);
    if (!(d_dot > 0.0)) modes_.reel[k] = ReelMode::Stopped;
  }
  initial_tension_.assign(n, T0);
  if (ic.tether_start == Start::ReelEquilibrium) {
    // Stretch steady at t = 0+: f_k(T) = L''_k - d''_k = 0 with L'' = (T - U(T)) / m_in (15) and
    // d''(T) falling with T (the tension decelerates the satellite, accelerates the hub). Both are
    // linear in T (U is the brake law at L = d / (1 + T / C), linear to O(T / C)), so secant steps
    // from T = 0 and T = the nominal tension converge in one step; three bound the O(T / C) part.
    // The tethers are coupled through the hub: all are stepped together, each on its own residual.
    auto set_tension = [&](const std::vector<double>& T) {
      for (std::size_t k = 0; k < n; ++k)
        p[layout_.sat[k].L] = d0[k] / (1.0 + T[k] / model_.satellites[k].stiffness_N);
    };
    auto residuals = [&](const std::vector<double>& T) {
      set_tension(T);
      std::vector<double> f(n);
      for (std::size_t k = 0; k < n; ++k) {
        const auto [dd, LL] = stretch_accelerations(0.0, x, k);
        f[k] = modes_.reel[k] == ReelMode::Paying ? LL - dd : 0.0;
      }
      return f;
    };
    std::vector<double> Ta(n, 0.0), Tb(n, std::max(program_->at(0.0).tension_N, 0.1));
    std::vector<double> fa = residuals(Ta), fb = residuals(Tb);
    for (int it = 0; it < 3; ++it) {
      std::vector<double> Tc(n);
      for (std::size_t k = 0; k < n; ++k) {
        const double df = fb[k] - fa[k];
        Tc[k] = df != 0.0 ? Tb[k] - fb[k] * (Tb[k] - Ta[k]) / df : Tb[k];
        if (!std::isfinite(Tc[k]))
          throw std::invalid_argument("initial conditions: no reel equilibrium for satellite " + std::to_string(k + 1));
        // A negative root: even unbraked the reel would not keep up with the satellite's
        // deceleration; the tether then starts unstretched (T0 = 0, the paper's start).
        Tc[k] = std::max(Tc[k], 0.0);
      }
      Ta = Tb;
      fa = fb;
      Tb = Tc;
      fb = residuals(Tb);
    }
    set_tension(Tb);
    initial_tension_ = Tb;
  }
  // The assembly must be physical: no two bodies overlapping at separation (many satellites or
  // large ones on a small hub, or attachment angles too close).
  for (std::size_t k = 0; k < n; ++k) {
    const double gap = models::hub_body_gap_m(model_.hub, model_.satellites[k], C_hub, load3(p + layout_.sat[k].r));
    if (!(gap > 0.0))
      throw std::invalid_argument(format_gap("satellite " + std::to_string(k + 1) + " and the hub", gap));
  }
  for (const auto& [i, j] : body_pairs_) {
    const double gap = models::satellite_body_gap_m(model_.satellites[i], load3(p + layout_.sat[i].r),
                                                    model_.satellites[j], load3(p + layout_.sat[j].r));
    if (!(gap > 0.0))
      throw std::invalid_argument(
          format_gap("satellites " + std::to_string(i + 1) + " and " + std::to_string(j + 1), gap));
  }
  return x;
}

std::pair<double, double> SpatialFormationSystem::stretch_accelerations(double t, const Vector& x, std::size_t k) const {
  Vector xdot(x.size());
  if (derivatives(t, x, xdot) != RhsStatus::Ok) throw std::invalid_argument("initial conditions: right-hand side failed");
  const auto& o = layout_.sat[k];
  const double L_ddot = xdot[static_cast<Eigen::Index>(o.L_dot)];
  // d' along the flow at t +- h (d' = dr . dr' / d, models::spatial_kinematics).
  const double h = 1e-5;
  auto d_dot_at = [&](double s) {
    const Vector xs = x + s * xdot;
    models::spatial_kinematics(model_, layout_, modes_, xs.data(), ws_);
    return ws_.dr_I[k].dot(ws_.dr_dot_I[k]) / ws_.d_m[k];
  };
  const double d_ddot = (d_dot_at(h) - d_dot_at(-h)) / (2.0 * h);
  return {d_ddot, L_ddot};
}

std::string SpatialFormationSystem::state_name(std::size_t i) const {
  auto in = [&](std::size_t off, std::size_t size) { return off != models::SpatialLayout::npos && i >= off && i < off + size; };
  auto idx = [](std::size_t j) {
    std::string s = "[";  // built by append: GCC 12 warns (-Wrestrict, a false positive) on "[" + str
    s += std::to_string(j);
    s += ']';
    return s;
  };
  const auto& h = layout_.hub;
  if (in(h.r, 3)) return "hub.r_I" + idx(i - h.r);
  if (in(h.v, 3)) return "hub.v_I" + idx(i - h.v);
  if (in(h.q, 4)) return "hub.q_BI" + idx(i - h.q);
  if (in(h.w, 3)) return "hub.w_B" + idx(i - h.w);
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    const std::string s = "sat" + std::to_string(k + 1);
    if (in(o.r, 3)) return s + ".r_SH_I" + idx(i - o.r);
    if (in(o.v, 3)) return s + ".v_SH_I" + idx(i - o.v);
    if (in(o.q, 4)) return s + ".q_BI" + idx(i - o.q);
    if (in(o.w, 3)) return s + ".w_B" + idx(i - o.w);
    if (i == o.L) return "tether" + std::to_string(k + 1) + ".L";
    if (i == o.L_dot) return "tether" + std::to_string(k + 1) + ".L_dot";
  }
  return "x[" + std::to_string(i) + "]";
}

void SpatialFormationSystem::absolute_tolerance_scale(Vector& scale) const {
  scale.setOnes(static_cast<Eigen::Index>(layout_.size));
  // The hub's absolute position and velocity only enter through the tidal terms; the relative
  // coordinates carry the tether geometry. Metre-level atol on 7e6 m would cost steps for
  // nothing, so scale them (rtol governs them anyway).
  for (int j = 0; j < 3; ++j) {
    scale[static_cast<Eigen::Index>(layout_.hub.r) + j] = 1e3;
    scale[static_cast<Eigen::Index>(layout_.hub.v) + j] = 1e3;
  }
  // ---- quaternion attitude state (issue 18 §5)
  // The attitudes are quaternions (models::load_attitude). How their error weight compares with
  // the DCM's of before: an attitude error dtheta is |dC|_F = sqrt(2) |dtheta| spread over the
  // nine DCM entries (the hub's tilt entries ~0.1, weight ~atol) but |dq| = |dtheta| / 2 over
  // four components of size 0.05-1, so at the common atol the quaternion is asked the attitude
  // ~3 to 6 times less strictly; the hub's attachments (2 m from its CM) and through them the
  // stiff tethers feel that: Fig. 5's final length moved 5.6e-7 m from the dop853 rtol 1e-11
  // reference (the DCM: 6.6e-8 m), its limit being 1e-7 m (TetherStage.ImexFig5AgreesWith-
  // TheExplicitReference). The rtol part of a component's weight is scale-free (|q| is
  // arbitrary), so only the atol part can be tightened: atol(q) = atol / 10 asks a component
  // near zero (the spin turns q0 and q3 through it, the tilt keeps q1 and q2 near it) for
  // dtheta ~ 2e-10 rad, i.e. the attachments to ~4e-10 m, and gives the DCM's accuracy back
  // (final length 1.2e-8 m from the reference, |dr_SH| 5.2e-4 m against 7.4e-4 m;
  // docs/benchmarks.md, "Issue 18 §5, quaternion attitudes").
  for (const std::size_t off : rigid_q_offsets_)
    for (std::size_t j = 0; j < 4; ++j) scale[static_cast<Eigen::Index>(off + j)] = 0.1;
  // ---- reel speed tolerance (issue 18 §5)
  // A reel speed error dV is not a length error of its own size per second: the brake's
  // viscous term K_v (paper eq. (16)) takes it out within m_in / K_v (26 ms for Table 2), and
  // the spring of the tether makes that an oscillation of amplitude dV / omega at most as fast,
  // so it moves the length by at most dV m_in / K_v. The L_dot rows are therefore asked for the
  // length accuracy of the L rows: atol(L_dot) [m/s] = atol [m] K_v / m_in (39 1/s for Table 2),
  // never less than the common atol. With the common atol the reel speed was asked to ~3e-9 m/s
  // (the tension to ~2e-8 N through K_v) and was the error norm's largest component in every
  // step of Fig. 5's first 50 s (docs/benchmarks.md, "Issue 18 §5, the deployment part").
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const double m_in = model_.satellites[k].reel_inertia_kg, K_v = deployers_[k].K_v_Nspm;
    if (m_in > 0.0 && K_v > m_in) scale[static_cast<Eigen::Index>(layout_.sat[k].L_dot)] = K_v / m_in;  // x 1 s
  }
}

const control::DeployerLawParams& SpatialFormationSystem::law_at(std::size_t k, double t, const control::NominalSample& nom,
                                                                 control::NominalSample& out) const {
  out = nom;
  if (!ramp_[k].active) return deployers_[k];
  // The ramp v(t) = v2 (1 - (t - t2) / tau), continued below zero so that L' crosses zero (the
  // stop event, which then holds the reel) near t2 + tau.
  const double t2 = program_->schedule().t2_s;
  out.l_dot_mps = ramp_[k].v2 * (1.0 - (t - t2) / deployers_[k].lock_time_s);
  out.tension_N = ramp_[k].T2;
  return lock_law_[k];
}

void SpatialFormationSystem::brake_forces(double t, const Vector& x, std::vector<double>& U) const {
  const control::NominalSample nom = program_->at(t, &program_hint_);
  control::NominalSample nk;
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    const auto& law = law_at(k, t, nom, nk);
    U[k] = control::deployer_brake_force(law, x[static_cast<Eigen::Index>(o.L)], x[static_cast<Eigen::Index>(o.L_dot)], nk);
  }
}

RhsStatus SpatialFormationSystem::derivatives(double t, const Vector& x, Vector& xdot) const {
  // The brake forces are read only while a reel pays out (and a stopped one may release);
  // once every reel is held (t2) the program lookup is skipped.
  if (implicit_part_active()) brake_forces(t, x, brake_);
  const models::SpatialInputs in{brake_.data()};
  if (!models::spatial_derivatives(model_, layout_, modes_, in, x.data(), xdot.data(), ws_)) return RhsStatus::Retry;
  return RhsStatus::Ok;
}

std::vector<std::size_t> SpatialFormationSystem::implicit_components() const {
  std::vector<std::size_t> rows;
  for (const auto& o : layout_.sat) {
    for (std::size_t j = 0; j < 3; ++j) rows.push_back(o.r + j);
    for (std::size_t j = 0; j < 3; ++j) rows.push_back(o.v + j);
    rows.push_back(o.L);
    rows.push_back(o.L_dot);
  }
  // The attitude kinematics dq/dt = q (x) (0, w) / 2 of every rigid body (w explicit): not
  // stiff, but the tethers' attachment points move with q, and the stiff tether must see them at
  // the implicit method's stage accuracy, not the explicit table's.
  for (const std::size_t off : rigid_q_offsets_)
    for (std::size_t j = 0; j < 4; ++j) rows.push_back(off + j);
  return rows;
}

bool SpatialFormationSystem::implicit_part_active() const {
  // The stiffness is the short tethers and the paying reels: until the reels are held at t2.
  for (const ReelMode m : modes_.reel)
    if (m != ReelMode::Held) return true;
  return false;
}

RhsStatus SpatialFormationSystem::split_derivatives(double t, const Vector& x, Vector& f, Vector& f_I) const {
  if (derivatives(t, x, f) == RhsStatus::Retry) return RhsStatus::Retry;
  f_I.setZero(static_cast<Eigen::Index>(layout_.size));
  const double inv_m_hub = 1.0 / model_.hub.mass_kg;
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    // derivatives() left this tether's tension and geometry in the workspace. Implicit: the
    // relative kinematics r' = v and this tether's pull on the reduced mass of satellite and
    // hub, -(1/m_k + 1/m_hub) T_k u_k; explicit: gravity, thrust, the other tethers' pull on
    // the hub (making those implicit too was measured and did not help, docs/benchmarks.md).
    const Vec3 pull = -(ws_.tension_N[k] / ws_.d_m[k]) * (1.0 / model_.satellites[k].mass_kg + inv_m_hub) * ws_.dr_I[k];
    for (int j = 0; j < 3; ++j) {
      f_I[static_cast<Eigen::Index>(o.r) + j] = x[static_cast<Eigen::Index>(o.v) + j];
      f_I[static_cast<Eigen::Index>(o.v) + j] = pull[j];
    }
    const auto iL = static_cast<Eigen::Index>(o.L), iV = static_cast<Eigen::Index>(o.L_dot);
    f_I[iL] = f[iL];  // L_dot while paying, 0 otherwise (eq. (15))
    f_I[iV] = f[iV];
  }
  for (const std::size_t off : rigid_q_offsets_)
    for (std::size_t j = 0; j < 4; ++j) f_I[static_cast<Eigen::Index>(off + j)] = f[static_cast<Eigen::Index>(off + j)];
  return RhsStatus::Ok;
}

namespace {
/// (I - gamma W)^-1 a for the quaternion kinematics dq/dt = W q, W = Omega(w) / 2 the 4 x 4
/// matrix of q -> q (x) (0, w) / 2 with w known: the implicit stage of the attitude, and the same
/// matrix filters that row block's error. Omega is skew-symmetric with Omega^2 = -|w|^2 I, so
/// (I - gamma W)^-1 = (I + gamma W) / (1 + gamma^2 |w|^2 / 4): no solve.
math::Quat attitude_stage_solve(double gamma, const Vec3& w_B, const math::Quat& a) {
  return (a + gamma * math::quat_derivative(a, w_B)) / (1.0 + 0.25 * gamma * gamma * w_B.squaredNorm());
}
}  // namespace

TetherStageProblem SpatialFormationSystem::tether_stage_problem(std::size_t k, const double* x, const Mat3& C_hub_BI,
                                                                const Mat3& C_sat_BI, double gamma) const {
  const auto& s = model_.satellites[k];
  const auto& o = layout_.sat[k];
  TetherStageProblem p;
  p.a_r = load3(x + o.r);
  p.a_v = load3(x + o.v);
  p.a_L = x[o.L];
  p.a_V = x[o.L_dot];
  p.gamma_s = gamma;
  p.hub_attach_I = C_hub_BI.transpose() * s.hub_attach_B;
  p.sat_attach_I = s.rigid ? Vec3(C_sat_BI.transpose() * s.attach_B) : s.attach_B;
  p.stiffness_N = s.stiffness_N;
  p.reel_inertia_kg = s.reel_inertia_kg;
  p.inv_reduced_mass_1pkg = 1.0 / s.mass_kg + 1.0 / model_.hub.mass_kg;
  p.taut = modes_.taut[k] != 0;
  p.paying = modes_.reel[k] == ReelMode::Paying;
  return p;
}

RhsStatus SpatialFormationSystem::solve_implicit(double t, double gamma, const Vector& a, Vector& z) const {
  if (!(gamma > 0.0)) {
    z = a;
    return RhsStatus::Ok;
  }
  const double* pa = a.data();
  const double* pg = z.data();  // the integrator's predictor
  // Attitudes first: q = a_q + gamma W(w) q with w explicit (known), in closed form.
  for (std::size_t j = 0; j < rigid_q_offsets_.size(); ++j)
    quat_stage_[j] = attitude_stage_solve(gamma, load3(pa + rigid_w_offsets_[j]), models::load_quat(pa + rigid_q_offsets_[j]));
  const Mat3 C_hub = models::attitude_dcm(quat_stage_[0]);  // as the RHS sees it
  const control::NominalSample nom = program_->at(t, &program_hint_);
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    const Mat3 C_sat =
        model_.satellites[k].rigid ? models::attitude_dcm(quat_stage_[rigid_index_[k]]) : Mat3::Identity();
    TetherStageProblem p = tether_stage_problem(k, pa, C_hub, C_sat, gamma);
    p.guess_r = load3(pg + o.r);
    p.guess_V = pg[o.L_dot];
    control::NominalSample nk;
    const auto& law = law_at(k, t, nom, nk);
    stage_[k] = solve_tether_stage(p, law, nk);
    if (!stage_[k].ok) return RhsStatus::Retry;
    if (residual_check_.enabled)  // ---- tether stage residual contract (issue 18 §5)
      residual_check_.max_relative_residual =
          std::max(residual_check_.max_relative_residual, tether_stage_residual(p, law, nk, stage_[k]));
  }
  z = a;  // f_I vanishes outside the tethers' rows (the guesses in z are read above)
  double* pz = z.data();
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    store3(stage_[k].r, pz + o.r);
    store3(stage_[k].v, pz + o.v);
    pz[o.L] = stage_[k].L;
    pz[o.L_dot] = stage_[k].V;
  }
  for (std::size_t j = 0; j < rigid_q_offsets_.size(); ++j) models::store_quat(quat_stage_[j], pz + rigid_q_offsets_[j]);
  if (residual_check_.enabled) check_stage_residual(t, gamma, a, z);
  return RhsStatus::Ok;
}

// ---- tether stage residual contract (issue 18 §5)
void SpatialFormationSystem::check_stage_residual(double t, double gamma, const Vector& a, const Vector& z) const {
  Vector f(z.size()), f_I(z.size());
  if (split_derivatives(t, z, f, f_I) == RhsStatus::Retry) {
    residual_check_.max_rhs_relative_residual = std::numeric_limits<double>::infinity();
    return;
  }
  ++residual_check_.solves;
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    auto block = [&](std::size_t off, int n) {
      double scale = 0.0, res = 0.0;
      for (int j = 0; j < n; ++j) {
        const auto i = static_cast<Eigen::Index>(off) + j;
        scale = std::max(scale, std::abs(z[i]));
        res = std::max(res, std::abs(z[i] - a[i] - gamma * f_I[i]));
      }
      residual_check_.max_rhs_relative_residual = std::max(residual_check_.max_rhs_relative_residual, res / (1.0 + scale));
    };
    block(o.r, 3);
    block(o.v, 3);
    block(o.L, 1);
    block(o.L_dot, 1);
  }
}

bool SpatialFormationSystem::filter_implicit_error(double t, double gamma, const Vector& x, Vector& err) const {
  if (!(gamma > 0.0)) return true;
  const double* px = x.data();
  double* pe = err.data();
  // Attitude rows: f_I = W(w) q is linear in q, so (I - gamma J) e = err is the stage's solve.
  for (std::size_t j = 0; j < rigid_q_offsets_.size(); ++j)
    models::store_quat(
        attitude_stage_solve(gamma, load3(px + rigid_w_offsets_[j]), models::load_quat(pe + rigid_q_offsets_[j])),
        pe + rigid_q_offsets_[j]);
  const Mat3 C_hub = models::load_attitude(px + layout_.hub.q);
  const control::NominalSample nom = program_->at(t, &program_hint_);
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    const Mat3 C_sat =
        model_.satellites[k].rigid ? models::load_attitude(px + layout_.sat[k].q) : Mat3::Identity();
    const TetherStageProblem p = tether_stage_problem(k, px, C_hub, C_sat, gamma);
    TetherRowsError e{load3(pe + o.r), load3(pe + o.v), pe[o.L], pe[o.L_dot]};
    control::NominalSample nk;
    const auto& law = law_at(k, t, nom, nk);
    e = filter_tether_error(p, law, nk, e);
    store3(e.r, pe + o.r);
    store3(e.v, pe + o.v);
    pe[o.L] = e.L;
    pe[o.L_dot] = e.V;
  }
  return true;
}

std::size_t SpatialFormationSystem::event_count() const {
  return 4 * n_sat() + kTimeEvents + body_pairs_.size();
}

EventDecl SpatialFormationSystem::event_decl(std::size_t i) const {
  const std::size_t n = n_sat();
  if (i < n) return {"tether" + std::to_string(i + 1) + ".slack_taut", Crossing::Falling};
  if (i < 2 * n) return {"reel" + std::to_string(i - n + 1) + ".stop_release", Crossing::Falling};
  if (i == 2 * n) return {"thrust.t1_off", Crossing::Falling};
  if (i == 2 * n + 1) return {"thrust.t2_on_reels_held", Crossing::Falling};
  if (i == 2 * n + 2) return {"thrust.t_end_off", Crossing::Falling};
  if (i < 3 * n + kTimeEvents) return {"tether" + std::to_string(i - 2 * n - kTimeEvents + 1) + ".wraps_hub", Crossing::Falling};
  if (i < 4 * n + kTimeEvents) return {"sat" + std::to_string(i - 3 * n - kTimeEvents + 1) + ".touches_hub", Crossing::Falling};
  const std::size_t pair0 = 4 * n + kTimeEvents;
  const auto& [a, b] = body_pairs_.at(i - pair0);
  return {"sat" + std::to_string(a + 1) + ".touches_sat" + std::to_string(b + 1), Crossing::Falling};
}

void SpatialFormationSystem::event_functions(double t, const Vector& x, Vector& g) const {
  const std::size_t n = n_sat();
  if (implicit_part_active()) brake_forces(t, x, brake_);
  models::spatial_kinematics(model_, layout_, modes_, x.data(), ws_);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& o = layout_.sat[k];
    const double L = x[static_cast<Eigen::Index>(o.L)];
    const auto ei = static_cast<Eigen::Index>(k);
    // eq. (13): the one-sided tether switches where d = L.
    g[ei] = modes_.taut[k] ? ws_.d_m[k] - L : L - ws_.d_m[k];
    // Brake-only reel (paper §4): paying stops when L_dot reaches 0; a stopped reel releases
    // when the tension exceeds the commanded brake force; a held reel never moves.
    const auto er = static_cast<Eigen::Index>(n + k);
    switch (modes_.reel[k]) {
      case ReelMode::Paying: g[er] = x[static_cast<Eigen::Index>(o.L_dot)]; break;
      case ReelMode::Stopped: g[er] = brake_[k] + deployers_[k].release_margin_N - ws_.tension_N[k]; break;
      case ReelMode::Held: g[er] = 1.0; break;
    }
  }
  const auto& sch = program_->schedule();
  const auto b = static_cast<Eigen::Index>(2 * n);
  g[b] = sch.t1_s - t;
  g[b + 1] = sch.t2_s - t;
  g[b + 2] = sch.t_end_s - t;
  const auto w = b + static_cast<Eigen::Index>(kTimeEvents);
  for (std::size_t k = 0; k < n; ++k) {
    // Contact with the hub surface: the tether leaves its attachment on the sphere of radius r
    // at angle a to the outward normal n; at a = 90 deg it lies on the surface, beyond it the
    // straight tether would pass through the hub. This holds at every length: a chord of length
    // d past 90 deg ends inside the sphere when d < 2 r |cos a| (the satellite's attachment point
    // is inside the hub), so the short tethers right after separation are checked too. The cosine
    // (not the angle) is the event function: smooth, and the root is the same.
    const Vec3 n_I = ws_.C_hub_BI.transpose() * (model_.satellites[k].hub_attach_B - model_.hub.centre_B);
    const double nn = n_I.norm() * ws_.d_m[k];
    g[w + static_cast<Eigen::Index>(k)] = options_.stop_alpha_c_rad > 0.0 && nn > 0.0
                                              ? ws_.dr_I[k].dot(n_I) / nn - std::cos(options_.stop_alpha_c_rad)
                                              : 1.0;
  }
  // Body contact: a rigid satellite's sphere against the hub's (models::hub_body_gap_m). Its
  // attachment can stay outside the hub, and its tether within 90 deg of the surface normal,
  // while the body swings into the hub (a short tether and a tumbling satellite).
  const auto bc = w + static_cast<Eigen::Index>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double gap = model_.satellites[k].rigid
                           ? models::hub_body_gap_m(model_.hub, model_.satellites[k], ws_.C_hub_BI,
                                                    load3(x.data() + layout_.sat[k].r))
                           : 1.0;
    g[bc + static_cast<Eigen::Index>(k)] = gap;
  }
  const auto pb = bc + static_cast<Eigen::Index>(n);
  for (std::size_t q = 0; q < body_pairs_.size(); ++q) {
    const auto& [a, b2] = body_pairs_[q];
    g[pb + static_cast<Eigen::Index>(q)] = models::satellite_body_gap_m(
        model_.satellites[a], load3(x.data() + layout_.sat[a].r), model_.satellites[b2], load3(x.data() + layout_.sat[b2].r));
  }
}

EventOutcome SpatialFormationSystem::handle_event(std::size_t i, double t, Vector& x) {
  const std::size_t n = n_sat();
  if (i < n) {
    const auto& o = layout_.sat[i];
    if (modes_.taut[i]) {
      // d fell to L: the tension reached zero. Paper §4: T <= 0 stops a paying reel.
      if (modes_.reel[i] == ReelMode::Paying) {
        // During the lock ramp the brake holds what it stopped (the lock at t2 is for good).
        modes_.reel[i] = ramp_[i].active ? ReelMode::Held : ReelMode::Stopped;
        ramp_[i].active = false;
        x[static_cast<Eigen::Index>(o.L_dot)] = 0.0;
      }
      // Slack only if the gap L - d then opens. When the zero tension came from a reel paying
      // out faster than a satellite that still moves out (L' > d' > 0), stopping the reel
      // removes the cause: d' > L' = 0, the tether is stretched again at once and stays taut
      // (at zero tension, with the reel stopped; it releases when T exceeds the brake).
      // Marking it slack would leave a stretched tether without force, and its slack function
      // L - d, negative from then on, would never cross zero (fig6_no_damping: tether 2
      // "slack" from 567 s with d - L growing to 16 km).
      // "At d = L" means within the stretch the release margin would cause (margin L / C), below
      // the tension the model resolves; the located root is far closer than that.
      models::spatial_kinematics(model_, layout_, modes_, x.data(), ws_);
      const double L = x[static_cast<Eigen::Index>(o.L)];
      const double d_dot = ws_.dr_I[i].dot(ws_.dr_dot_I[i]) / ws_.d_m[i];
      const double at_length = deployers_[i].release_margin_N * L / model_.satellites[i].stiffness_N;
      const bool restretched = ws_.d_m[i] - L > -at_length && d_dot > x[static_cast<Eigen::Index>(o.L_dot)];
      if (!restretched) modes_.taut[i] = 0;
    } else {
      modes_.taut[i] = 1;
    }
  } else if (i < 2 * n) {
    const std::size_t k = i - n;
    const auto& o = layout_.sat[k];
    if (modes_.reel[k] == ReelMode::Paying) {
      modes_.reel[k] = ramp_[k].active ? ReelMode::Held : ReelMode::Stopped;  // L_dot <= 0: L_dot = L_ddot = 0 (paper §4)
      ramp_[k].active = false;
      x[static_cast<Eigen::Index>(o.L_dot)] = 0.0;
    } else if (modes_.reel[k] == ReelMode::Stopped) {
      modes_.reel[k] = ReelMode::Paying;
      x[static_cast<Eigen::Index>(o.L_dot)] = 0.0;
    }
  } else if (i == 2 * n) {
    modes_.thrust_on = false;
  } else if (i == 2 * n + 1) {
    modes_.thrust_on = t < program_->schedule().t_end_s;
    for (std::size_t k = 0; k < n; ++k)
      if (deployers_[k].hold_after_t2) {
        const double V = x[static_cast<Eigen::Index>(layout_.sat[k].L_dot)];
        if (deployers_[k].lock_time_s > 0.0 && modes_.reel[k] == ReelMode::Paying && V > 0.0) {
          // A finite brake: the reel keeps paying while its speed is ramped to zero.
          models::spatial_kinematics(model_, layout_, modes_, x.data(), ws_);
          ramp_[k] = LockRamp{true, V, ws_.tension_N[k]};
          continue;
        }
        modes_.reel[k] = ReelMode::Held;  // digest §10.2: the reel is locked at t2 (impulsive arrest)
        x[static_cast<Eigen::Index>(layout_.sat[k].L_dot)] = 0.0;
      }
  } else if (i == 2 * n + 2) {
    modes_.thrust_on = false;
  } else if (i < 3 * n + kTimeEvents) {
    return EventOutcome::Stop;  // a tether reaches the hub surface: outside the model
  } else if (i < 4 * n + kTimeEvents) {
    return EventOutcome::Stop;  // a satellite's body reaches the hub: a collision, outside the model
  } else {
    return EventOutcome::Stop;  // two satellites' bodies meet: a collision, outside the model
  }
  return EventOutcome::Continue;
}

std::vector<Vec3> SpatialFormationSystem::satellites_about_cm(const Vector& x) const {
  std::vector<Vec3> rho;
  satellites_about_cm_into(x, rho);
  return rho;
}

// ---- the per-row workspace of outputs and symmetry_error_rad (issue 18 §5)
void SpatialFormationSystem::satellites_about_cm_into(const Vector& x, std::vector<Vec3>& rho) const {
  const std::size_t n = n_sat();
  double M = model_.hub.mass_kg;
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    M += model_.satellites[k].mass_kg;
    p += model_.satellites[k].mass_kg * load3(x.data() + layout_.sat[k].r);
  }
  const Vec3 cm = p / M;  // system CM rel. to the hub CM
  rho.resize(n);
  for (std::size_t k = 0; k < n; ++k) rho[k] = load3(x.data() + layout_.sat[k].r) - cm;
}

double SpatialFormationSystem::symmetry_error_rad(const Vector& x) const {
  const std::size_t n = n_sat();
  if (n < 2) return 0.0;
  Vec3 axis = models::formation_spin_rate_I(model_, layout_, x.data());
  axis = axis.norm() > 0.0 ? Vec3(axis.normalized()) : model_.spin_axis_I;
  std::vector<Vec3>& rho = symmetry_rho_;
  satellites_about_cm_into(x, rho);
  // Angles of the projections in a plane basis (e1, e2) normal to the axis.
  Vec3 e1 = rho[0] - rho[0].dot(axis) * axis;
  if (e1.norm() < 1e-12) return math::kPi;
  e1.normalize();
  const Vec3 e2 = axis.cross(e1);
  std::vector<double>& ang = symmetry_angle_;
  ang.resize(n);
  for (std::size_t k = 0; k < n; ++k) ang[k] = math::wrap_two_pi(std::atan2(rho[k].dot(e2), rho[k].dot(e1)));
  // Nominal: satellite k at 2 pi k / N after satellite 0, in the spin sense.
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    worst = std::max(worst, std::abs(math::wrap_pi(ang[k] - math::kTwoPi * static_cast<double>(k) / static_cast<double>(n))));
  return worst;
}

SpatialFormationSystem::TetherState SpatialFormationSystem::tether_state(const Vector& x, std::size_t k) const {
  models::spatial_kinematics(model_, layout_, modes_, x.data(), ws_);
  return tether_state_from_kinematics(x, k);
}

// ---- every tether at once (issue 18 §5)
void SpatialFormationSystem::tether_states(const Vector& x, std::vector<TetherState>& out) const {
  models::spatial_kinematics(model_, layout_, modes_, x.data(), ws_);
  out.resize(n_sat());
  for (std::size_t k = 0; k < n_sat(); ++k) out[k] = tether_state_from_kinematics(x, k);
}

SpatialFormationSystem::TetherState SpatialFormationSystem::tether_state_from_kinematics(const Vector& x, std::size_t k) const {
  TetherState s{};
  const auto& o = layout_.sat[k];
  s.L = x[static_cast<Eigen::Index>(o.L)];
  s.L_dot = x[static_cast<Eigen::Index>(o.L_dot)];
  s.d = ws_.d_m[k];
  s.d_dot = ws_.dr_I[k].dot(ws_.dr_dot_I[k]) / ws_.d_m[k];
  s.tension = recorded_tension(ws_.tension_N[k]);
  s.alpha_sat = model_.satellites[k].rigid ? models::alpha_satellite(ws_.dr_I[k], ws_.C_sat_BI[k].row(0).transpose()) : 0.0;
  s.alpha_hub = models::alpha_hub(ws_.dr_I[k], ws_.hub_attach_I[k]);
  s.alpha_surface = models::hub_surface_angle(model_.hub, model_.satellites[k], ws_.C_hub_BI, ws_.dr_I[k]);
  return s;
}

std::vector<SignalDecl> SpatialFormationSystem::signals() const {
  std::vector<SignalDecl> s = {{"hub.w_x", "rad/s"},        {"hub.w_y", "rad/s"},
                               {"hub.w_z", "rad/s"},        {"hub.spin_rate", "rad/s"},
                               {"tethers.spin_rate", "rad/s"}, {"hub.M_theta", "N m"},
                               {"formation.spin_rate", "rad/s"}, {"formation.symmetry_error", "rad"},
                               {"nominal.l", "m"},          {"nominal.l_dot", "m/s"},
                               {"nominal.tension", "N"},    {"nominal.spin_rate", "rad/s"},
                               {"thrust_on", "1"}};
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const std::string t = "tether" + std::to_string(k + 1), sa = "sat" + std::to_string(k + 1);
    for (const char* q : {".L", ".d"}) s.push_back({t + q, "m"});
    for (const char* q : {".L_dot", ".d_dot"}) s.push_back({t + q, "m/s"});
    s.push_back({t + ".tension", "N"});
    s.push_back({t + ".length_error", "m"});
    s.push_back({t + ".alpha_c", "rad"});
    s.push_back({t + ".taut", "1"});
    s.push_back({t + ".reel_mode", "1"});
    s.push_back({sa + ".alpha", "rad"});
    s.push_back({sa + ".x_cm", "m"});
    s.push_back({sa + ".y_cm", "m"});
    for (const char* q : {".w_x", ".w_y", ".w_z"}) s.push_back({sa + q, "rad/s"});
    s.push_back({sa + ".M_z", "N m"});
  }
  return s;
}

void SpatialFormationSystem::outputs(double t, const Vector& x, Vector& y) const {
  brake_forces(t, x, brake_);
  Vector& xd = outputs_xdot_;
  if (xd.size() != x.size()) xd.resize(x.size());
  const models::SpatialInputs in{brake_.data()};
  const bool ok = models::spatial_derivatives(model_, layout_, modes_, in, x.data(), xd.data(), ws_);
  const Vec3 w_hub = load3(x.data() + layout_.hub.w);
  const Vec3 Om = models::formation_spin_rate_I(model_, layout_, x.data());
  const control::NominalSample nom = program_->at(t, &program_hint_);
  Eigen::Index i = 0;
  y[i++] = w_hub.x();
  y[i++] = w_hub.y();
  y[i++] = w_hub.z();
  y[i++] = ws_.hub_spin_rate;
  y[i++] = ws_.tether_spin_rate;
  y[i++] = ws_.M_theta_Nm;
  y[i++] = Om.dot(model_.spin_axis_I);
  y[i++] = symmetry_error_rad(x);
  y[i++] = nom.l_m;
  y[i++] = nom.l_dot_mps;
  y[i++] = nom.tension_N;
  y[i++] = program_->spin_rate(t);
  y[i++] = modes_.thrust_on ? 1.0 : 0.0;
  std::vector<Vec3>& rho = outputs_rho_;
  satellites_about_cm_into(x, rho);
  for (std::size_t k = 0; k < n_sat(); ++k) {
    const auto& o = layout_.sat[k];
    const double L = x[static_cast<Eigen::Index>(o.L)];
    const double d = ws_.d_m[k];
    y[i++] = L;
    y[i++] = d;
    y[i++] = x[static_cast<Eigen::Index>(o.L_dot)];
    y[i++] = ws_.dr_I[k].dot(ws_.dr_dot_I[k]) / d;
    y[i++] = recorded_tension(ws_.tension_N[k]);
    y[i++] = L - nom.l_m;
    y[i++] = models::alpha_hub(ws_.dr_I[k], ws_.hub_attach_I[k]);
    y[i++] = modes_.taut[k];
    y[i++] = static_cast<double>(modes_.reel[k]);
    const bool rigid = model_.satellites[k].rigid;
    y[i++] = rigid ? models::alpha_satellite(ws_.dr_I[k], ws_.C_sat_BI[k].row(0).transpose()) : 0.0;
    y[i++] = rho[k].dot(plane_x_I_);
    y[i++] = rho[k].dot(plane_y_I_);
    const Vec3 w = rigid ? load3(x.data() + o.w) : Vec3::Zero();
    y[i++] = w.x();
    y[i++] = w.y();
    y[i++] = w.z();
    y[i++] = rigid ? ws_.M_sat_B[k].z() : 0.0;
  }
  if (!ok) y.setConstant(std::numeric_limits<double>::quiet_NaN());
}

double SpatialFormationSystem::energy(double, const Vector& x) const {
  return models::total_energy(model_, layout_, modes_, x.data());
}

Eigen::Vector3d SpatialFormationSystem::angular_momentum_I(double, const Vector& x) const {
  return models::angular_momentum_origin_I(model_, layout_, x.data());
}

SpatialRunMonitor::SpatialRunMonitor(const SpatialFormationSystem& system, SuccessCriteria criteria)
    : sys_(&system), criteria_(criteria) {
  reset();
}

void SpatialRunMonitor::reset() {
  s_ = SpatialRunSummary{};
  s_.min_tension_N = std::numeric_limits<double>::infinity();
  s_.min_tension_after_lock_N = std::numeric_limits<double>::infinity();
  taut_last_.clear();
  lock_samples_.clear();
  lock_count_.clear();
  any_ = false;
}

void SpatialRunMonitor::observe(double t, const Vector& x, OutputReason /*reason*/) {
  const auto& modes = sys_->modes();
  const double t2 = sys_->program().schedule().t2_s;
  // the nominal length is only compared up to t2 (the tracking error)
  const double l_nom = t <= t2 ? sys_->program().at(t).l_m : 0.0;
  sys_->tether_states(x, tethers_);
  for (std::size_t k = 0; k < sys_->model().satellites.size(); ++k) {
    const auto& ts = tethers_[k];
    s_.max_alpha_sat_rad = std::max(s_.max_alpha_sat_rad, ts.alpha_sat);
    s_.max_alpha_hub_rad = std::max(s_.max_alpha_hub_rad, ts.alpha_hub);
    s_.max_alpha_surface_rad = std::max(s_.max_alpha_surface_rad, ts.alpha_surface);
    if (t >= 1.0) s_.min_tension_N = std::min(s_.min_tension_N, ts.tension);
    if (t <= t2) s_.max_tracking_error_m = std::max(s_.max_tracking_error_m, std::abs(ts.L - l_nom));
    if (t >= t2) track_lock_minimum(k, t, ts.tension, modes.taut[k] != 0);
  }
  const double sym = sys_->symmetry_error_rad(x);
  if (t >= 1.0) s_.max_symmetry_error_rad = std::max(s_.max_symmetry_error_rad, sym);
  // A slack event is a taut -> slack transition. (Counting every event while a tether is slack
  // counted each re-orthonormalisation of a tumbling satellite: 253579 "slack events" in
  // fig6_no_damping for 27 real ones.)
  if (taut_last_.size() == modes.taut.size())
    for (std::size_t k = 0; k < modes.taut.size(); ++k)
      if (taut_last_[k] && !modes.taut[k]) ++s_.slack_events;
  taut_last_ = modes.taut;
  x_last_ = x;
  t_last_ = t;
  any_ = true;
}

void SpatialRunMonitor::track_lock_minimum(std::size_t k, double t, double T, bool taut) {
  const double t2 = sys_->program().schedule().t2_s;
  if (lock_samples_.size() <= k) {
    lock_samples_.resize(sys_->model().satellites.size());
    lock_count_.assign(sys_->model().satellites.size(), 0);
  }
  auto& q = lock_samples_[k];
  double best = T, t_best = t;
  if (lock_count_[k] >= 2 && q[1].t > q[0].t && t > q[1].t && q[0].taut && q[1].taut && taut &&
      q[1].T <= q[0].T && q[1].T <= T) {
    // The previous sample is a local minimum: the vertex of the parabola through the three
    // (general spacing). With a 1 s grid it locates the post-lock minimum to ~2 mN (against
    // 20 mN for the samples alone; measured on a 0.02 s grid, docs/tether_spatial.md).
    const double t0 = q[0].t, t1 = q[1].t, y0 = q[0].T, y1 = q[1].T;
    const double s01 = (y1 - y0) / (t1 - t0), s12 = (T - y1) / (t - t1);
    const double a = (s12 - s01) / (t - t0);  // half the second derivative
    if (a > 0.0) {
      const double tv = 0.5 * (t0 + t1) - s01 / (2.0 * a);
      if (tv > t0 && tv < t) {
        // y(tv) from the Newton form of the parabola, y1 + (tv - t1) (s01 + a (tv - t0)).
        const double yv = y1 + (tv - t1) * (s01 + a * (tv - t0));
        // ---- quaternion attitude state (issue 18 §5): a negative vertex is not a tension. The
        // three samples are taut and no slack event came between them, so the tension stayed
        // >= 0; a vertex below 0 is the parabola overshooting a minimum that is not quadratic on
        // the grid (fig6_no_damping, tether 3 at 829 s: samples 0.529, 0.025, 0.083 N, vertex
        // -0.019 N). The samples themselves still report any negative tension (a missed crossing).
        if (yv < best && yv <= y1 && yv >= 0.0) {
          best = yv;
          t_best = tv;
        }
      }
    }
    if (y1 < best) {
      best = y1;
      t_best = t1;
    }
  }
  if (best < s_.min_tension_after_lock_N) {
    s_.min_tension_after_lock_N = best;
    s_.min_tension_after_lock_dt_s = t_best - t2;
  }
  q[0] = q[1];
  q[1] = TensionSample{t, T, taut};
  ++lock_count_[k];
}

SpatialRunSummary SpatialRunMonitor::summary(const RunResult& result) const {
  SpatialRunSummary s = s_;
  s.t_end_s = result.t_end_s;
  if (!std::isfinite(s.min_tension_N)) s.min_tension_N = 0.0;
  if (!std::isfinite(s.min_tension_after_lock_N)) s.min_tension_after_lock_N = 0.0;
  const Vector& x = result.x_end.size() == static_cast<Eigen::Index>(sys_->state_size()) ? result.x_end : x_last_;
  if (x.size() == static_cast<Eigen::Index>(sys_->state_size()) && x.allFinite()) {
    const auto& prog = sys_->program();
    const double l_end = prog.at(prog.t_last_s()).l_m;
    const double w_end = prog.spin_rate(prog.t_last_s());
    bool all_taut = true;
    for (std::size_t k = 0; k < sys_->model().satellites.size(); ++k) {
      const auto ts = sys_->tether_state(x, k);
      s.final_length_error_m = std::max(s.final_length_error_m, std::abs(ts.L - l_end));
      s.final_speed_error_mps = std::max(s.final_speed_error_mps, std::abs(ts.d_dot));
      s.final_alpha_sat_rad = std::max(s.final_alpha_sat_rad, ts.alpha_sat);
      all_taut = all_taut && sys_->modes().taut[k];
    }
    // The formation "rotates at omega_end" about its angular momentum: with rigid satellites and
    // the tilted omega_0 the whole formation ends tilted (fig6: 13 deg), and the orbit-normal
    // component understates that rotation by 1 - cos(tilt) (issue 18 §3; docs/tether_spatial.md).
    const math::Vec3 Om = models::formation_spin_rate_I(sys_->model(), sys_->layout(), x.data());
    const math::Vec3 H = models::angular_momentum_cm_I(sys_->model(), sys_->layout(), x.data());
    const math::Vec3 n = sys_->model().spin_axis_I;
    const math::Vec3 h = H.norm() > 0.0 ? math::Vec3(H.normalized()) : n;
    s.final_spin_rate_radps = Om.dot(h);
    s.final_spin_rate_normal_radps = Om.dot(n);
    s.final_spin_axis_tilt_rad = std::atan2(h.cross(n).norm(), h.dot(n));
    s.final_spin_error_rel = std::abs(s.final_spin_rate_radps - w_end) / w_end;
    s.final_symmetry_error_rad = sys_->symmetry_error_rad(x);
    // The verdict, first failed criterion named.
    std::string wrapped, collided, collision_class;  // the stop event, if it ended the run
    for (const auto& e : result.events) {
      if (e.name.find(".wraps_hub") != std::string::npos) wrapped = e.name.substr(0, e.name.find('.'));
      if (e.name.find(".touches_hub") != std::string::npos) {
        collided = e.name.substr(0, e.name.find('.')) + " collides with the hub";
        collision_class = "satellite collides with the hub";
      }
      if (e.name.find(".touches_sat") != std::string::npos) {
        collided = e.name.substr(0, e.name.find('.')) + " collides with " + e.name.substr(e.name.find(".touches_") + 9);
        collision_class = "satellites collide";
      }
    }
    auto verdict = [&s](std::string cls, std::string reason) {
      s.reason_class = std::move(cls);
      s.reason = std::move(reason);
    };
    if (!result.ok) verdict("integration failed", "integration failed: " + result.failure);
    else if (!collided.empty())
      verdict(collision_class, collided + " (the bodies as spheres of radius r and r_k) at t = " +
                                   std::to_string(result.t_end_s) + " s");
    else if (!wrapped.empty() || s.max_alpha_surface_rad >= criteria_.alpha_c_max_rad)
      verdict("tether touches the hub", (wrapped.empty() ? std::string("a tether") : wrapped) +
                                            " touches the hub (angle to the surface normal " +
                                            std::to_string(criteria_.alpha_c_max_rad) + " rad) at t = " +
                                            std::to_string(result.t_end_s) + " s");
    else if (!all_taut) verdict("a tether is slack at the end", "a tether is slack at the end");
    else if (s.final_length_error_m > criteria_.length_tol_rel * l_end) verdict("final length error", "final length error");
    else if (s.final_speed_error_mps > criteria_.speed_tol_mps) verdict("final tether speed", "final tether speed");
    else if (s.final_spin_error_rel > criteria_.spin_tol_rel) verdict("final spin rate", "final spin rate");
    else if (s.final_symmetry_error_rad > criteria_.symmetry_tol_rad)
      verdict("triangle not symmetric at the end", "triangle not symmetric at the end");
    else verdict("ok", "ok");
  } else {
    s.reason_class = result.ok ? "no final state" : "integration failed";
    s.reason = result.ok ? "no final state" : "integration failed: " + result.failure;
  }
  s.success = s.reason == "ok";
  return s;
}

}  // namespace kosmodyn::sim
