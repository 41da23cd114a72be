#include "kosmodyn/scenario/jet_loop_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::scenario {

namespace sc = sim::spacecraft;
namespace act = models::actuators;

namespace {

/// The relay's applied state at every observation: its switch-ons (0 -> +-1) with the rate about
/// its axis then, and the tanks' propellant at the grid.
class RelayWatch final : public sim::Observer {
 public:
  RelayWatch(const sc::SpacecraftSystem& sys, std::size_t relay) : sys_(sys), relay_(relay) {
    const auto decls = sys.signals();
    const std::string want = sys.model().relays[relay].name + ".rate";
    for (std::size_t i = 0; i < decls.size(); ++i)
      if (decls[i].name == want) rate_index_ = static_cast<Eigen::Index>(i);
    y_.resize(static_cast<Eigen::Index>(decls.size()));
  }
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason == sim::OutputReason::EventBefore) return;
    const int state = static_cast<int>(std::lround(sys_.bus()[sys_.model().relays[relay_].out_state]));
    if (last_state_ == 0 && state != 0) {
      sys_.outputs(t, x, y_);
      double p = 0.0;
      for (std::size_t k = 0; k < sys_.model().tanks.size(); ++k) p += sys_.tank_propellant_kg(x, k);
      ons.push_back({t, state, rate_index_ >= 0 ? y_[rate_index_] : 0.0, p});
    }
    last_state_ = state;
  }
  struct On {
    double t;
    int side;
    double rate;
    double propellant_kg;  ///< in every tank, at the switch-on
  };
  std::vector<On> ons;

 private:
  const sc::SpacecraftSystem& sys_;
  std::size_t relay_;
  Eigen::Index rate_index_ = -1;
  int last_state_ = 0;
  sim::Vector y_;
};

}  // namespace

control::JetLoopRequest jet_loop_request(const sc::SpacecraftModel& m, std::size_t k, std::vector<std::string>& notes) {
  const sc::RelayModule& r = m.relays.at(k);
  control::JetLoopRequest q;

  // The thrusters the relay's state fires, per sign: each side's torque about the relay's axis,
  // its mass flow and its delays. The request's single thruster is the equivalent one: thrust
  // P = flow w and arm L = M / P (same torque, same fuel).
  struct Side {
    double torque = 0, flow = 0, w = -1, tau0 = -1, tau1 = -1, min_on = 0;
    int n = 0;
  } side[2];
  for (const sc::ThrusterComponent& th : m.thrusters) {
    if (th.command_kind != sc::ThrusterCommandKind::Level || th.command.offset != r.out_state || !th.command.wired()) continue;
    Side& s = side[th.fire_when > 0 ? 0 : 1];
    const act::ThrusterParams& p = th.params;
    const double w = act::exhaust_velocity_m_s(p);
    if (s.n > 0 && (std::abs(w - s.w) > 1e-9 * w || p.opening_delay_s != s.tau0 || p.closing_delay_s != s.tau1))
      throw std::invalid_argument("phase-plane: the thrusters fired by " + r.name + ".state differ in exhaust velocity or delays ('" + p.name +
                                  "'): the single-axis prediction needs them equal");
    s.torque += act::torque_B(p)[r.axis];
    s.flow += act::mass_flow_kg_s(p);
    s.w = w;
    s.tau0 = p.opening_delay_s;
    s.tau1 = p.closing_delay_s;
    s.min_on = std::max(s.min_on, p.min_on_s);
    ++s.n;
  }
  if (side[0].n == 0 || side[1].n == 0)
    throw std::invalid_argument("phase-plane: relay " + r.name + " fires no thruster for " + (side[0].n == 0 ? "+1" : "-1") +
                                " (thrusters with command: " + r.name + ".state, fire_when positive and negative)");
  if (!(side[0].torque > 0.0) || !(side[1].torque < 0.0))
    throw std::invalid_argument("phase-plane: the thrusters fired on +1 (-1) by " + r.name + " must give a positive (negative) torque about its axis");
  const double M = side[0].torque;
  if (std::abs(M + side[1].torque) > 1e-9 * M || std::abs(side[0].flow - side[1].flow) > 1e-9 * side[0].flow ||
      side[0].tau0 != side[1].tau0 || side[0].tau1 != side[1].tau1)
    throw std::invalid_argument("phase-plane: the two sides of " + r.name + " differ (torque, flow or delays): the prediction needs a symmetric relay");
  // the inertia about the axis, the rotors counted free (they do not turn with the body under jets)
  double J = m.base.rigid.J_B(r.axis, r.axis);
  for (const sc::WheelComponent& w : m.wheels) J -= w.params.inertia_kgm2 * w.params.axis_B[r.axis] * w.params.axis_B[r.axis];
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(r.axis);
  for (int i = 0; i < 3; ++i)
    if (i != r.axis && std::abs(m.base.rigid.J_B(r.axis, i)) > 0.0) notes.push_back("products of inertia about the relay's axis are neglected");
  q.inertia_kgm2 = J;
  q.exhaust_velocity_m_s = side[0].w;
  q.thrust_N = side[0].flow * side[0].w;
  q.arm_m = M / q.thrust_N;
  q.min_on_s = std::max(r.min_on_s, side[0].min_on);
  q.gains.k1 = r.k1;
  q.gains.k2 = r.k2;
  q.gains.sigma_on = r.sigma_on;
  q.gains.sigma_off = r.sigma_off;
  q.delay_s = r.delay_s + side[0].tau0;
  q.closing_delay_s = r.delay_s + side[0].tau1;
  double M_B = 0.0;
  for (const sc::ConstantTorqueComponent& c : m.constant_torques) {
    M_B += c.torque_B.dot(e);
    if (c.torque_I.squaredNorm() > 0.0) notes.push_back("constant_torque '" + c.name + "': its inertial part is not counted");
  }
  if (M_B != 0.0) q.disturbance_torque_Nm = M_B;
  const auto& tq = m.base.torques;
  if (tq.gravity_gradient || tq.aerodynamic || tq.solar_pressure || tq.magnetic)
    notes.push_back("environment torques act in the run; the prediction counts only the constant torques");
  return q;
}

JetLoopCheck check_jet_loop(LoadedScenario& loaded, const std::string& relay_name, bool simulate) {
  auto* sys = dynamic_cast<sc::SpacecraftSystem*>(&loaded.job->system());
  if (sys == nullptr) throw std::invalid_argument("phase-plane: the scenario is not of kind spacecraft");
  const sc::SpacecraftModel& m = sys->model();
  if (m.relays.empty()) throw std::invalid_argument("phase-plane: the scenario has no relay in flight_software");
  std::size_t k = 0;
  if (relay_name.empty()) {
    if (m.relays.size() > 1) throw std::invalid_argument("phase-plane: the scenario has " + std::to_string(m.relays.size()) + " relays: name one with --relay");
  } else {
    k = m.relays.size();
    for (std::size_t i = 0; i < m.relays.size(); ++i)
      if (m.relays[i].name == relay_name) k = i;
    if (k == m.relays.size()) throw std::invalid_argument("phase-plane: no relay '" + relay_name + "' in flight_software");
  }
  JetLoopCheck out;
  out.relay = m.relays[k].name;
  out.request = jet_loop_request(m, k, out.notes);
  control::JetLoopRequest& q = out.request;
  if (!simulate) return out;

  RelayWatch watch(*sys, k);
  std::vector<sim::Observer*> obs{&watch};
  for (sim::Observer* o : loaded.job->observers()) obs.push_back(o);
  const sim::RunResult res = sim::simulate(*sys, loaded.job->initial_state(), loaded.job->run_options(), obs);
  if (!res.ok) throw std::runtime_error("phase-plane: the run failed: " + res.failure);
  MeasuredJetCycle c;
  c.t_from_s = 0.5 * res.t_end_s;
  c.t_to_s = res.t_end_s;
  std::vector<RelayWatch::On> late;
  for (const auto& o : watch.ons)
    if (o.t > c.t_from_s) late.push_back(o);
  if (late.size() < 3) {
    out.notes.push_back("fewer than 3 switch-ons in the second half of the run: no measured cycle");
    return out;
  }
  double sum = 0, lo = 1e300, hi = -1e300, left = 0, right = 0;
  int n_left = 0, n_right = 0;
  for (std::size_t i = 2; i < late.size(); ++i) {
    const double d = late[i].t - late[i - 2].t;
    sum += d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  for (const auto& o : late) {
    if (o.side > 0) {
      ++c.pulses_positive;
      left += std::abs(o.rate);
      ++n_left;
    } else {
      ++c.pulses_negative;
      right += o.rate;
      ++n_right;
    }
  }
  c.period_s = sum / static_cast<double>(late.size() - 2);
  c.period_spread_s = hi - lo;
  c.rate_left_rad_s = n_left ? left / n_left : 0.0;
  c.rate_right_rad_s = n_right ? right / n_right : 0.0;
  // fuel over whole periods: from the first switch-on of the window to the last one an even
  // number of switch-ons later (both read at the switch-on instants)
  const std::size_t last = late.size() - 1 - (late.size() - 1) % 2;
  const double t0 = late.front().t, t1 = late[last].t;
  if (!m.tanks.empty() && t1 > t0) c.mean_fuel_rate_kg_s = (late.front().propellant_kg - late[last].propellant_kg) / (t1 - t0);
  out.measured = c;
  // the two-sided cycle the run settled into: its coast rate
  if (!q.disturbance_torque_Nm && n_left > 0) q.cycle_rate_rad_s = c.rate_left_rad_s;
  return out;
}

PhasePlaneCurve predicted_cycle_curve(const control::JetLoopRequest& q) {
  PhasePlaneCurve c;
  const control::JetLoopPrediction p = control::predict_jet_loop(q);
  const double eps = p.accel_rad_s2, h0 = q.delay_s, dt = p.pulse_torque_time_s;
  // one pulse of torque sign s from (phi, rate): the coast of the delay h0, then the arc
  auto pulse = [&](double phi, double rate, double s) {
    phi += rate * h0;
    c.phi_rad.push_back(phi);
    c.rate_rad_s.push_back(rate);
    for (int i = 1; i <= 16; ++i) {
      const double t = dt * i / 16.0;
      c.phi_rad.push_back(phi + rate * t + 0.5 * s * eps * t * t);
      c.rate_rad_s.push_back(rate + s * eps * t);
    }
  };
  if (p.one_sided_finite) {
    const control::FinitePulseOneSidedCycle& o = *p.one_sided_finite;
    if (!o.exists) return c;
    // the disturbance bends the coast into a parabola; the pulses fire on one line only
    const double eps_B = *q.disturbance_torque_Nm / q.inertia_kgm2;
    const double side = o.line_side;  // +1: the right line (eps_B > 0), the jets push back with -M
    const double r0 = side * o.switch_on_rate_rad_s;  // the rate at the switch-on, toward the line
    double phi = o.phi_on_rad, rate = r0;
    // delay and pulse under the disturbance too: phi'' = -side eps + eps_B
    const double a_pulse = -side * eps + eps_B;
    phi += rate * h0 + 0.5 * eps_B * h0 * h0;
    rate += eps_B * h0;
    for (int i = 0; i <= 16; ++i) {
      const double t = dt * i / 16.0;
      c.phi_rad.push_back(phi + rate * t + 0.5 * a_pulse * t * t);
      c.rate_rad_s.push_back(rate + a_pulse * t);
    }
    phi += rate * dt + 0.5 * a_pulse * dt * dt;
    rate += a_pulse * dt;
    // the coast back to the switch-on point: phi'' = eps_B, until the rate is r0 again
    const double t_coast = (r0 - rate) / eps_B;
    for (int i = 1; i <= 32; ++i) {
      const double t = t_coast * i / 32.0;
      c.phi_rad.push_back(phi + rate * t + 0.5 * eps_B * t * t);
      c.rate_rad_s.push_back(rate + eps_B * t);
    }
    c.label = "predicted one-sided cycle (finite pulse; one pulse every T, the book counts two per period)";
    c.period_s = o.elementary_period_s;
    c.mean_fuel_rate_kg_s = o.mean_fuel_rate_kg_s;
    return c;
  }
  const control::FinitePulseCycle& f = p.two_sided_finite;
  if (!f.exists) return c;
  // right line: moving right at b, the jets give -M; then left at -a to the left line, +M
  pulse(f.phi_on_right_rad, f.rate_right_rad_s, -1.0);
  pulse(f.phi_on_left_rad, -f.rate_left_rad_s, +1.0);
  c.phi_rad.push_back(f.phi_on_right_rad);  // the coast back to the start closes the loop
  c.rate_rad_s.push_back(f.rate_right_rad_s);
  c.label = "predicted symmetric two-sided cycle (finite pulse)";
  c.period_s = f.period_s;
  c.mean_fuel_rate_kg_s = f.mean_fuel_rate_kg_s;
  return c;
}

}  // namespace kosmodyn::scenario
