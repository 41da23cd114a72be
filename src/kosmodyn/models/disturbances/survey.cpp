#include "kosmodyn/models/disturbances/survey.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/models/orbit/frames.hpp"

namespace kosmodyn::models::disturbances {

std::string to_string(Component c) {
  switch (c) {
    case Component::GravityGradient: return "gravity_gradient";
    case Component::Aerodynamic: return "aerodynamic";
    case Component::SolarPressure: return "solar_pressure";
    case Component::Magnetic: return "magnetic";
    case Component::Total: return "total";
  }
  return "?";
}

const Vec3& torque_of(const DisturbanceBreakdown& d, Component c) {
  switch (c) {
    case Component::GravityGradient: return d.gravity_gradient_B;
    case Component::Aerodynamic: return d.aerodynamic_B;
    case Component::SolarPressure: return d.solar_pressure_B;
    case Component::Magnetic: return d.magnetic_B;
    case Component::Total: break;
  }
  return d.total_B;
}

void BreakdownAccumulator::add(const DisturbanceBreakdown& d) {
  for (Component c : kComponents) {
    const auto k = static_cast<std::size_t>(c);
    const double m = torque_of(d, c).norm();
    max_[k] = std::max(max_[k], m);
    sum_[k] += m;
    sum_sq_[k] += m * m;
  }
  ++n_;
}

TorqueStats BreakdownAccumulator::stats(Component c) const {
  const auto k = static_cast<std::size_t>(c);
  TorqueStats s;
  if (n_ == 0) return s;
  s.max_N_m = max_[k];
  s.mean_N_m = sum_[k] / n_;
  s.rms_N_m = std::sqrt(sum_sq_[k] / n_);
  return s;
}

Component BreakdownAccumulator::dominant() const {
  Component best = Component::GravityGradient;
  for (Component c : {Component::Aerodynamic, Component::SolarPressure, Component::Magnetic})
    if (max_[static_cast<std::size_t>(c)] > max_[static_cast<std::size_t>(best)]) best = c;
  return best;
}

BreakdownAccumulator survey_along_orbit(const DisturbanceBody& body, const DisturbanceSwitches& on,
                                        const environment::EnvironmentModel& m, const orbit::KeplerianElements& el,
                                        const Mat3& C_BA, int samples, double t0) {
  if (samples < 1) throw std::invalid_argument("disturbance survey needs at least one sample");
  const double T = orbit::period(el, m.body.mu_m3_s2);  // throws for an open orbit
  const environment::EnvironmentNeeds needs = needs_of(on);
  BreakdownAccumulator acc;
  for (int k = 0; k < samples; ++k) {
    const double dt = T * k / samples;
    const orbit::CartesianState s = orbit::state_from_elements(orbit::propagate_two_body(el, m.body.mu_m3_s2, dt), m.body.mu_m3_s2);
    const Mat3 C_BI = C_BA * orbit::book_a_from_inertial(s.r_I, s.v_I);
    const environment::EnvironmentSample env = environment::sample_environment(m, needs, t0 + dt, s.r_I, s.v_I);
    acc.add(disturbance_torques(body, on, m, env, s.r_I, C_BI));
  }
  return acc;
}

}  // namespace kosmodyn::models::disturbances
