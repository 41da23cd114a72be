#pragma once
// Which disturbance dominates (book §2.8.4): statistics of each torque component along an
// orbit, either accumulated from any sequence of breakdowns (an integrated run) or sampled on a
// Kepler orbit with the body held at a fixed attitude relative to the book's orbital frame
// F_orb-A (orbital pointing), which needs no integrator.
#include <array>
#include <string>

#include "kosmodyn/models/disturbances/disturbance_torques.hpp"
#include "kosmodyn/models/orbit/elements.hpp"

namespace kosmodyn::models::disturbances {

enum class Component { GravityGradient = 0, Aerodynamic, SolarPressure, Magnetic, Total };
inline constexpr std::array<Component, 5> kComponents{Component::GravityGradient, Component::Aerodynamic,
                                                     Component::SolarPressure, Component::Magnetic, Component::Total};
std::string to_string(Component c);  ///< "gravity_gradient", "aerodynamic", "solar_pressure", "magnetic", "total"
const Vec3& torque_of(const DisturbanceBreakdown& d, Component c);

struct TorqueStats {
  double max_N_m = 0.0;
  double mean_N_m = 0.0;  ///< mean of |M|
  double rms_N_m = 0.0;
};

class BreakdownAccumulator {
 public:
  void add(const DisturbanceBreakdown& d);
  int samples() const { return n_; }
  TorqueStats stats(Component c) const;
  /// The component (not Total) with the largest maximum |M|; GravityGradient when all are zero.
  Component dominant() const;

 private:
  int n_ = 0;
  std::array<double, 5> max_{}, sum_{}, sum_sq_{};
};

/// Samples one period of the Kepler orbit `el` (no J2: a survey, not a propagation) at
/// `samples` equally spaced times from t0 [s after the epoch], the body at C_BA relative to
/// F_orb-A. Throws std::invalid_argument for an open orbit or samples < 1.
BreakdownAccumulator survey_along_orbit(const DisturbanceBody& body, const DisturbanceSwitches& on,
                                        const environment::EnvironmentModel& m, const orbit::KeplerianElements& el,
                                        const Mat3& C_BA, int samples, double t0_s = 0.0);

}  // namespace kosmodyn::models::disturbances
