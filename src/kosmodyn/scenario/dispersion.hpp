#pragma once
// Dispersions of a Monte Carlo campaign: which parameters vary and how (docs/montecarlo.md).
//
//   montecarlo:
//     runs: 200
//     seed: 42
//     dispersions:
//       - {parameter: separation.omega0, distribution: normal, sigma: [0.01, 0.01, 0.005] rad/s}
//       - {parameter: satellites.thrust, distribution: uniform, mode: scale, low: 0.95, high: 1.05, per_satellite: true}
//       - {parameter: hub.cm_offset, distribution: truncated_normal, sigma: 0.05 m, low: -0.1 m, high: 0.1 m}
//
// mode add (default): nominal + draw; scale: nominal * draw (dimensionless); set: draw.
// Vectors take a list of 3 or one value for all components. Draws are made in declaration
// order from the run's counter-based stream (sim::CounterRng), per satellite in index order.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/scenario/units.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::scenario {

/// A parameter a kind allows to disperse.
struct DispersibleParameter {
  std::string name;       ///< "separation.omega0"
  Dimension dimension;    ///< of the parameter (add and set modes)
  int width = 1;          ///< 1 (scalar) or 3 (vector)
  bool per_satellite = false;  ///< may be drawn independently for every satellite
  std::string description;
};

struct DispersionSpec {
  std::string parameter;     ///< a tether_spatial parameter name, or the key path (campaign.hpp)
  std::string distribution;  ///< normal | uniform | truncated_normal | uniform_rotation (campaign.hpp)
  std::string mode = "add";  ///< add | scale | set
  bool per_satellite = false;
  std::vector<double> mean, sigma, low, high;  ///< SI (or dimensionless for scale), size width
  int width = 1;
  std::string where;  ///< "FILE:LINE: montecarlo.dispersions[i]" for messages
};

/// The most runs a campaign may have (montecarlo.runs and `kosmodyn montecarlo --runs`): the
/// campaign keeps one row per run in memory, and a million runs of seconds each is already
/// weeks of CPU time; more is a typing mistake, refused before anything is allocated.
inline constexpr long long kMaxCampaignRuns = 1'000'000;

struct MonteCarloSpec {
  long long runs = 100;
  long long seed = 1;
  std::vector<DispersionSpec> dispersions;
};

/// Reads a `montecarlo:` section against the kind's parameter list. Throws ScenarioError with
/// the file, line and key path (unknown parameter, missing sigma, low >= high, ...).
MonteCarloSpec read_montecarlo(const Node& node, const std::vector<DispersibleParameter>& parameters);

/// One draw (width values) of a dispersion from the stream.
std::vector<double> draw(const DispersionSpec& d, sim::CounterRng& rng);
/// Applies a draw to a nominal value (component-wise): add, scale or set.
double apply_mode(const DispersionSpec& d, double nominal, double drawn);

/// A rotation drawn uniformly over SO(3) (the Haar measure) as a unit quaternion [q0, q1, q2,
/// q3], scalar first: Shoemake's subgroup algorithm (K. Shoemake, "Uniform random rotations",
/// Graphics Gems III, 1992) from three uniforms u1, u2, u3 of the stream:
///   q = (sqrt(u1) cos 2 pi u3, sqrt(1 - u1) sin 2 pi u2, sqrt(1 - u1) cos 2 pi u2, sqrt(u1) sin 2 pi u3).
/// Its rotation angle has the density (1 - cos a) / pi on [0, pi] (mean pi/2 + 2/pi).
Eigen::Vector4d draw_uniform_quaternion(sim::CounterRng& rng);
/// A small rotation: a rotation vector with independent N(0, sigma_i^2) components (rad).
Eigen::Vector3d draw_rotation_vector(const std::vector<double>& sigma, sim::CounterRng& rng);
/// Hamilton product p * q of quaternions, scalar first.
Eigen::Vector4d quaternion_product(const Eigen::Vector4d& p, const Eigen::Vector4d& q);
/// The unit quaternion of a rotation vector (angle |v| about v / |v|), scalar first.
Eigen::Vector4d quaternion_from_rotation_vector(const Eigen::Vector3d& v);
/// The rotation vector of a unit quaternion (angle in [0, pi]).
Eigen::Vector3d rotation_vector_from_quaternion(const Eigen::Vector4d& q);

}  // namespace kosmodyn::scenario
