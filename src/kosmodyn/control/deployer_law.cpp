#include "kosmodyn/control/deployer_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace kosmodyn::control {

namespace {

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("aligned_nominal_program: " + what);
}

}  // namespace

NominalProgram::NominalProgram(double t0_s, double dt_s, std::vector<double> l_m, std::vector<double> l_dot_mps,
                               std::vector<double> tension_N, std::vector<double> spin_rate_radps,
                               ThrustSchedule schedule, std::string source)
    : t0_(t0_s),
      dt_(dt_s),
      l_(std::move(l_m)),
      l_dot_(std::move(l_dot_mps)),
      tension_(std::move(tension_N)),
      spin_(std::move(spin_rate_radps)),
      schedule_(schedule),
      source_(std::move(source)) {
  if (!(dt_ > 0.0) || !std::isfinite(dt_) || !std::isfinite(t0_))
    throw std::invalid_argument("NominalProgram: expected a finite t0 and a time step dt > 0");
  const std::size_t n = l_.size();
  if (n < 2 || l_dot_.size() != n || tension_.size() != n || spin_.size() != n)
    throw std::invalid_argument("NominalProgram: expected columns l, l_dot, tension, spin of equal size >= 2, got " +
                                std::to_string(l_.size()) + ", " + std::to_string(l_dot_.size()) + ", " +
                                std::to_string(tension_.size()) + ", " + std::to_string(spin_.size()));
  if (!all_finite(l_) || !all_finite(l_dot_) || !all_finite(tension_) || !all_finite(spin_))
    throw std::invalid_argument("NominalProgram: table contains a non-finite value");
  if (!(schedule_.t1_s <= schedule_.t2_s && schedule_.t2_s <= schedule_.t_end_s))
    throw std::invalid_argument("NominalProgram: expected thrust schedule t1 <= t2 <= t_end");
}

NominalProgram::NominalProgram(NominalTrajectory trajectory, ThrustSchedule schedule, std::string source)
    : trajectory_(std::move(trajectory)), schedule_(schedule), source_(std::move(source)) {
  if (trajectory_.empty()) throw std::invalid_argument("NominalProgram: expected a non-empty nominal trajectory");
  if (!(schedule_.t1_s <= schedule_.t2_s && schedule_.t2_s <= schedule_.t_end_s))
    throw std::invalid_argument("NominalProgram: expected thrust schedule t1 <= t2 <= t_end");
}

NominalSample NominalProgram::at(double t, std::size_t* segment_hint) const {
  NominalSample s;
  if (!trajectory_.empty()) {
    const NominalTrajectoryPoint p = trajectory_.at(t, segment_hint);
    return {p.l_m, p.l_dot_mps, p.tension_N};
  }
  if (l_.empty()) return s;
  const double u = (t - t0_) / dt_;
  const std::size_t last = l_.size() - 1;
  if (!(u > 0.0)) return {l_[0], l_dot_[0], tension_[0]};
  if (u >= static_cast<double>(last)) return {l_[last], l_dot_[last], tension_[last]};
  const auto k = static_cast<std::size_t>(u);
  const double s1 = u - static_cast<double>(k), s0 = 1.0 - s1;
  // Cubic Hermite basis on [0, 1] for the length, slopes scaled by dt.
  const double h00 = (1.0 + 2.0 * s1) * s0 * s0, h10 = s1 * s0 * s0;
  const double h01 = s1 * s1 * (3.0 - 2.0 * s1), h11 = -s1 * s1 * s0;
  s.l_m = h00 * l_[k] + h10 * dt_ * l_dot_[k] + h01 * l_[k + 1] + h11 * dt_ * l_dot_[k + 1];
  s.l_dot_mps = s0 * l_dot_[k] + s1 * l_dot_[k + 1];
  s.tension_N = s0 * tension_[k] + s1 * tension_[k + 1];
  return s;
}

double NominalProgram::spin_rate(double t) const {
  if (!trajectory_.empty()) return trajectory_.at(t).theta_t_dot_radps;
  if (spin_.empty()) return 0.0;
  const double u = (t - t0_) / dt_;
  const std::size_t last = spin_.size() - 1;
  if (!(u > 0.0)) return spin_[0];
  if (u >= static_cast<double>(last)) return spin_[last];
  const auto k = static_cast<std::size_t>(u);
  const double s1 = u - static_cast<double>(k);
  return (1.0 - s1) * spin_[k] + s1 * spin_[k + 1];
}

NominalProgram aligned_nominal_program(const AlignedProgramParams& p) {
  require(p.satellites >= 1, "expected satellites >= 1");
  require(p.hub_inertia_kgm2 > 0 && p.satellite_mass_kg > 0 && p.hub_radius_m >= 0,
          "expected J > 0, m > 0, r >= 0");
  require(p.brake_gain_kgps > 0, "expected k_v > 0");
  require(p.l0_m > 0, "expected l0 > 0 (the planar model is singular at l = 0, digest §10.1)");
  require(0 <= p.t1_s && p.t1_s <= p.t2_s, "expected 0 <= t1 <= t2");
  require(p.dt_s > 0 && (p.t_final_s <= 0 || p.t_final_s > p.t2_s), "expected dt > 0 and t_final > t2 (or <= 0: automatic)");
  require(p.spin_rate0_radps > 0 && p.spin_rate_end_radps > 0, "expected omega_0 > 0 and omega_end > 0");

  const double N = p.satellites, J = p.hub_inertia_kgm2, m = p.satellite_mass_kg, r = p.hub_radius_m;
  const double Fr = p.thrust_N * std::cos(p.thrust_angle_rad);  // radial thrust per satellite
  const double Ft = p.thrust_N * std::sin(p.thrust_angle_rad);  // tangential thrust
  const double b = p.brake_gain_kgps / m;                       // 1/s
  const double vinf = Fr / p.brake_gain_kgps;                   // arc-1 terminal rate F cos(phi)/k_v
  const double v0 = p.separation_speed_mps;
  auto inertia = [&](double l) { return J + N * m * (l + r) * (l + r); };
  const double H0 = inertia(p.l0_m) * p.spin_rate0_radps;

  // Arc 1 closed form (t in [0, t1]).
  auto arc1 = [&](double t, double& l, double& ld, double& H) {
    const double e = std::exp(-b * t);
    ld = vinf + (v0 - vinf) * e;
    l = p.l0_m + vinf * t + (v0 - vinf) * (1.0 - e) / b;
    const double int_l = p.l0_m * t + 0.5 * vinf * t * t + (v0 - vinf) / b * (t - (1.0 - e) / b);
    H = H0 + N * Ft * (int_l + r * t);
  };
  double l1, v1, H1;
  arc1(p.t1_s, l1, v1, H1);
  // Arc 2 closed form (thrust off, angular momentum constant).
  auto arc2 = [&](double t, double& l, double& ld, double& H) {
    const double s = t - p.t1_s, e = std::exp(-b * s);
    ld = v1 * e;
    l = l1 + v1 * (1.0 - e) / b;
    H = H1;
  };
  double l2, v2, H2;
  arc2(p.t2_s, l2, v2, H2);
  // Arc 3: reel held at l2, H grows linearly until w = omega_end.
  const double I2 = inertia(l2);
  const double Hdot3 = N * Ft * (l2 + r);
  const double H_end = I2 * p.spin_rate_end_radps;
  require(Hdot3 > 0 || H_end <= H2, "omega_end not reachable: no tangential thrust");
  const double t_end = H_end <= H2 ? p.t2_s : p.t2_s + (H_end - H2) / Hdot3;
  const double t_final = p.t_final_s > 0 ? p.t_final_s : t_end + 10.0 * p.dt_s;
  require(t_end < t_final, "omega_end is reached after t_final; extend the table");

  const auto n = static_cast<std::size_t>(std::ceil(t_final / p.dt_s)) + 1;
  std::vector<double> L(n), Ld(n), T(n), W(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = p.dt_s * static_cast<double>(k);
    double l, ld, H, tension;
    if (t <= p.t1_s) {
      arc1(t, l, ld, H);
      tension = m * (l + r) * (H / inertia(l)) * (H / inertia(l)) + p.brake_gain_kgps * ld;
    } else if (t <= p.t2_s) {
      arc2(t, l, ld, H);
      tension = m * (l + r) * (H / inertia(l)) * (H / inertia(l)) + p.brake_gain_kgps * ld;
    } else {
      l = l2;
      ld = 0.0;
      const bool thrust = t < t_end;
      H = thrust ? H2 + Hdot3 * (t - p.t2_s) : H_end;
      const double w = H / I2;
      tension = m * (l + r) * w * w + (thrust ? Fr : 0.0);
    }
    L[k] = l;
    Ld[k] = ld;
    T[k] = tension;
    W[k] = H / inertia(l);
  }
  ThrustSchedule sched{p.t1_s, p.t2_s, t_end};
  return NominalProgram(0.0, p.dt_s, std::move(L), std::move(Ld), std::move(T), std::move(W), sched,
                        "aligned closed form (theta == theta_t), control/deployer_law.hpp");
}

namespace {
/// Paper eq. (16); the feed-forward form adds the nominal tension (digest §10.6).
double brake_law(const DeployerLawParams& law, double L_m, double L_dot_mps, const NominalSample& nominal) {
  double U = law.K_l_Npm * (L_m - nominal.l_m) + law.K_v_Nspm * (L_dot_mps - nominal.l_dot_mps);
  if (law.form == BrakeLawForm::NominalTensionFeedForward) U += nominal.tension_N;
  return U;
}
}  // namespace

double deployer_brake_force(const DeployerLawParams& law, double L_m, double L_dot_mps, const NominalSample& nominal) {
  // A brake only brakes (paper §4, "the deployers only brake"): it cannot pull the tether out.
  return std::max(brake_law(law, L_m, L_dot_mps, nominal), law.min_brake_N);
}

BrakeForceSlopes deployer_brake_force_slopes(const DeployerLawParams& law, double L_m, double L_dot_mps,
                                             const NominalSample& nominal) {
  const double U = brake_law(law, L_m, L_dot_mps, nominal);
  // Below min_brake the force is held and moves with neither L nor L_dot (as in
  // deployer_brake_force); at the kink itself the law's side is taken.
  if (U < law.min_brake_N) return {law.min_brake_N, 0.0, 0.0};
  return {U, law.K_l_Npm, law.K_v_Nspm};
}

const char* to_string(BrakeLawForm f) {
  switch (f) {
    case BrakeLawForm::Literal: return "literal";
    case BrakeLawForm::NominalTensionFeedForward: return "feedforward";
  }
  return "?";
}

BrakeLawForm brake_law_form_from_string(const std::string& s) {
  if (s == "literal") return BrakeLawForm::Literal;
  if (s == "feedforward") return BrakeLawForm::NominalTensionFeedForward;
  throw std::invalid_argument("brake law form '" + s + "': expected 'literal' or 'feedforward'");
}

}  // namespace kosmodyn::control
