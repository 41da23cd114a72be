#pragma once
// A Monte Carlo campaign of ANY scenario kind (docs/montecarlo.md):
//
//   montecarlo:
//     runs: 20
//     seed: 7
//     dispersions:
//       - {path: spacecraft.moments_of_inertia, distribution: normal, mode: scale, sigma: 0.05}
//       - {path: "sensors[*].bias", distribution: normal, sigma: 0.001 deg/s}   # one draw per sensor
//       - {path: attitude.quaternion, distribution: uniform_rotation}          # Haar-uniform attitude
//       - {path: "actuators[rw2].friction.coulomb", distribution: uniform, low: 0, high: 1e-3 N m, mode: set}
//     success:
//       max_pointing_error: 0.1 deg after 600 s
//       max_wheel_speed_fraction: 0.9
//
// Each dispersion names a numeric key of the scenario by its path (scenario/key_path.hpp); run i
// draws its values from sim::CounterRng(seed, i) in declaration order (a [*] path: per element,
// in list order), writes them as SI numbers into the parsed tree, and builds the run with the
// kind's own loader: a dispersed scenario is loaded and checked exactly like a nominal one.
// A key left out of the file takes the default the kind's table documents.
//
// Every run row (the shape sim::RunFunction returns) has parameters (the dispersed values by
// concrete path), metrics (the kind's, below) and a verdict (success, reason, reason_class):
// the kind's own verdict (tether formation, planar constraints, an integration failure) and then
// the `success` bounds in declaration order; the first one missed is the reason.
//
// A tether_spatial file whose dispersions all use the kind's parameter names
// (tether_spatial_dispersible(), e.g. per_satellite thrust) and that has no `success` bounds runs
// through the tether campaign of tether_spatial_scenario.hpp, unchanged: the same rows, bytes and
// draws as before this file existed.
#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/scenario/dispersion.hpp"
#include "kosmodyn/scenario/key_path.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::scenario {

struct TetherSpatialCampaign;
}  // namespace kosmodyn::scenario
namespace kosmodyn::control {
class NominalProgram;
}  // namespace kosmodyn::control
namespace kosmodyn::scenario {

/// One place a dispersion writes to, found at load: its concrete path and nominal SI value.
struct DispersionTarget {
  std::string path;                 ///< "sensors[gyro].bias"
  std::vector<KeyStep> steps;       ///< indices and keys only
  std::vector<double> nominal;      ///< SI; size 1 (scalar), 3 (vector, rotation vector) or 4 (quaternion)
  bool is_list = false;             ///< written as a list (even of one)
  std::optional<Dimension> dimension;  ///< from the unit written (or the documented default); none: bare SI number
};

/// A dispersion of a key path: the distribution (DispersionSpec: normal | uniform |
/// truncated_normal | uniform_rotation, mode add | scale | set) and where it applies.
struct PathDispersion {
  DispersionSpec spec;
  /// uniform_rotation: how the key holds an attitude: quaternion (4 numbers, scalar first),
  /// rotation_vector (3 angles: a misalignment) or angles_123 (the 1-2-3 angles of `attitude.angles`).
  std::string rotation;
  std::vector<DispersionTarget> targets;
};

/// A metric a kind computes for every run (docs/montecarlo.md lists them per kind).
struct MetricInfo {
  std::string name;       ///< "pointing_error": the success keys are max_<name> and min_<name>
  Dimension dimension;    ///< of the value (the unit of the row's column)
  bool windowed = false;  ///< a maximum over the recorded samples, which a bound may take `after` a time
  std::string description;
};
/// The metrics of a kind (empty for an unknown kind).
const std::vector<MetricInfo>& campaign_metrics(const std::string& kind);

/// One success bound: metric <= limit (max_) or >= limit (min_), over t >= after_s.
struct SuccessBound {
  std::string key;         ///< "max_pointing_error"
  std::string metric;      ///< "pointing_error"
  bool upper = true;       ///< max_ (true) or min_ (false)
  double limit = 0;        ///< SI
  std::optional<double> after_s;
  std::string written;     ///< as written, for the reason ("0.1 deg after 600 s")
  std::string unit;        ///< the unit the limit is written in ("deg"; "" for a bare SI number)
  double unit_factor = 1;  ///< SI per that unit
  std::string column;      ///< the row's metric it is checked against ("max_pointing_error_after_600s_rad")
  std::string where;       ///< "FILE:LINE: montecarlo.success.max_pointing_error"
};

/// A scenario file of any kind, read for a campaign.
struct Campaign {
  std::string file;
  std::string sha256;
  std::string name;
  std::string kind;
  std::string text;                      ///< the file's bytes: every run parses them again
  CommonSpec common;                     ///< of the nominal file
  MonteCarloSpec mc;                     ///< runs, seed, the dispersions as declared
  std::vector<PathDispersion> dispersions;  ///< the same with their targets (not for the tether engine)
  std::vector<SuccessBound> success;
  /// montecarlo.series: signals every run records on the grid k * interval (a whole multiple of
  /// run.output_interval), into its row's "series" (sim/campaign_hdf5.hpp: /series/ in campaign.h5).
  struct SeriesSpec {
    std::vector<std::string> signals;
    double interval_s = 0;
  };
  std::optional<SeriesSpec> series;
  std::shared_ptr<const Registry> registry;
  /// Set when the file runs through the tether campaign (the parameter names, see above).
  std::shared_ptr<const TetherSpatialCampaign> tether;
  /// tether_spatial through key paths: the deployers' program planned from the undispersed file.
  std::shared_ptr<const control::NominalProgram> tether_program;
};

/// Reads a scenario file of any registered kind with its `montecarlo` section (runs 100, seed 1
/// and no dispersions when it has none). Checks the nominal scenario with its kind's loader,
/// every dispersion path, distribution and value, and every success key. Throws ScenarioError
/// "FILE:LINE: KEY.PATH: expected ..., got ..." for any bad input.
Campaign load_campaign(const std::string& file_path);
/// The same from text (`file_name` in messages); `registry` null: the built-in kinds. (A file
/// for the tether campaign, see above, is read again from `file_name`.)
/// After loading, mc.seed may be changed (`--seed`); every function below uses c.mc.seed.
Campaign load_campaign_text(const std::string& text, const std::string& file_name,
                            std::shared_ptr<const Registry> registry = nullptr);

/// What manifest.json records and --resume checks (file, hash, seed, generator).
nlohmann::json campaign_identity(const Campaign& c);

/// Run `index`: its draws, the loaded case, the simulation and the verdict, as the row
/// sim::RunFunction returns: {status (ok | failed | error), success, reason, reason_class,
/// parameters, metrics, timing}. Never throws for a failed or invalid run (status failed or
/// error, with the reason). `observers` see the run.
nlohmann::json run_campaign_once(const Campaign& c, std::size_t index, const std::vector<sim::Observer*>& observers = {});

/// Replays run `index` alone with its full time series: writes OUT_DIR/timeseries.csv (every
/// signal at every recorded instant) and OUT_DIR/row.json (the row, with index and seed), and
/// returns the row. The draws are those of the campaign. Throws std::runtime_error for I/O
/// problems.
nlohmann::json rerun_campaign_run(const Campaign& c, std::size_t index, const std::string& out_dir);

/// Builds the observers of one replayed run from its system (a CSV writer, an in-memory recorder,
/// ...); they must outlive the call that uses them, so the factory owns them (e.g. in a holder the
/// caller keeps) and returns plain pointers.
using ObserverFactory = std::function<std::vector<sim::Observer*>(const sim::HybridSystem& system)>;
/// Replays run `index` with the observers the factory builds for its system, and returns the row
/// (with index and seed). Throws what the run's setup throws (a replay is asked for by name: an
/// invalid run is an error here, not a row).
nlohmann::json replay_campaign_run(const Campaign& c, std::size_t index, const ObserverFactory& make_observers);

/// The parameter values run `index` draws (the row's "parameters"), without running it.
nlohmann::json campaign_draws(const Campaign& c, std::size_t index);

}  // namespace kosmodyn::scenario
