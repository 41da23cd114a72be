// Monte Carlo campaigns of every scenario kind from Python, in memory: the campaign functions
// (scenario/campaign.hpp, sim/montecarlo.hpp: the same as `kosmodyn montecarlo`) run on C++
// threads with the GIL released (no files: sim::run_campaign writes runs.jsonl and friends, so
// the few lines of its worker loop are repeated here without the I/O); rows and the aggregate come back as dicts, and a single run
// of the campaign (its draws) as a full time series. Only glue: draws, runs, verdicts and
// statistics are the library's.
#include "montecarlo_bindings.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/scenario/dispersion.hpp"
#include "kosmodyn/sim/memory_recorder.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::python {

namespace {

// An int argument in [lo, hi], read without pybind11's conversion (which raises an unhelpful
// TypeError for an int that overflows a C++ integer, and accepts 2**40 runs).
std::optional<long long> integer_arg(const py::object& v, const char* function, const char* name, long long lo,
                                     long long hi, bool optional = true) {
  if (v.is_none() && optional) return std::nullopt;
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_none() || !PyLong_Check(v.ptr()) || PyBool_Check(v.ptr()))
    throw py::type_error(std::string(function) + ": " + name + " must be an int in " + range + ", got " +
                         py::repr(v).cast<std::string>());
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow != 0 || x < lo || x > hi)
    throw py::value_error(std::string(function) + ": " + name + " must be in " + range + ", got " +
                          py::repr(v).cast<std::string>());
  return x;
}

scenario::Campaign load(const std::string& path, std::optional<long long> runs, std::optional<long long> seed) {
  scenario::Campaign c = scenario::load_campaign(path);
  if (runs) {
    // The file's montecarlo.runs has the same bound: one row per run is kept in memory.
    if (*runs < 1 || *runs > scenario::kMaxCampaignRuns)
      throw py::value_error("kosmodyn.monte_carlo: runs must be in [1, " + std::to_string(scenario::kMaxCampaignRuns) +
                            "], got " + std::to_string(*runs));
    c.mc.runs = *runs;
  }
  if (seed) {
    // The CLI's --seed takes non-negative values only; the same rule here.
    if (*seed < 0) throw py::value_error("kosmodyn.monte_carlo: seed must be >= 0, got " + std::to_string(*seed));
    c.mc.seed = *seed;
  }
  return c;
}

}  // namespace

void bind_montecarlo(py::module_& m, JsonToPy json_to_py, ArrayFromVector owned_array) {
  m.def(
      "_monte_carlo",
      [json_to_py](const std::string& path, const py::object& runs_arg, const py::object& threads_arg,
                   const py::object& seed_arg) {
        const char* fn = "kosmodyn.monte_carlo";
        const auto runs = integer_arg(runs_arg, fn, "runs", 1, scenario::kMaxCampaignRuns);
        const long long threads = *integer_arg(threads_arg, fn, "threads", 1, 256, false);  // as the CLI's --threads
        const auto seed = integer_arg(seed_arg, fn, "seed", 0, std::numeric_limits<long long>::max());
        const scenario::Campaign c = load(path, runs, seed);
        const auto n = static_cast<std::size_t>(c.mc.runs);
        std::vector<nlohmann::json> rows(n);
        nlohmann::json aggregate;
        {
          py::gil_scoped_release release;
          std::atomic<std::size_t> next{0};
          auto worker = [&] {
            for (std::size_t i = next++; i < n; i = next++) {
              try {
                rows[i] = scenario::run_campaign_once(c, i);
              } catch (const std::exception& e) {  // documented not to throw; keep the campaign going anyway
                rows[i] = {{"status", "error"}, {"success", false}, {"reason", e.what()}};
              }
              rows[i]["index"] = i;
            }
          };
          const unsigned k = std::max(1u, std::min<unsigned>(static_cast<unsigned>(threads), static_cast<unsigned>(n)));
          std::vector<std::thread> pool;
          for (unsigned j = 1; j < k; ++j) pool.emplace_back(worker);
          worker();
          for (auto& t : pool) t.join();
          aggregate = sim::aggregate_rows(rows);
        }
        py::list out_rows;
        for (const auto& r : rows) out_rows.append(json_to_py(r));
        py::dict out;
        out["rows"] = out_rows;
        out["aggregate"] = json_to_py(aggregate);
        out["seed"] = c.mc.seed;
        out["runs"] = c.mc.runs;
        out["file"] = c.file;
        out["sha256"] = c.sha256;
        return out;
      },
      py::arg("path"), py::arg("runs") = py::none(), py::arg("threads") = 1, py::arg("seed") = py::none());

  m.def(
      "_monte_carlo_rerun",
      [json_to_py, owned_array](const std::string& path, const py::object& index_arg, const py::object& seed_arg) {
        const char* fn = "kosmodyn.monte_carlo_rerun";
        const auto seed = integer_arg(seed_arg, fn, "seed", 0, std::numeric_limits<long long>::max());
        const scenario::Campaign c = load(path, std::nullopt, seed);
        const long long index = *integer_arg(index_arg, fn, "index", 0, std::numeric_limits<long long>::max(), false);
        if (index >= c.mc.runs)
          throw py::value_error("kosmodyn.monte_carlo_rerun: index must be in [0, " + std::to_string(c.mc.runs - 1) +
                                "] (the campaign has " + std::to_string(c.mc.runs) + " runs), got " + std::to_string(index));
        std::unique_ptr<sim::MemoryRecorder> recorder;
        nlohmann::json row;
        {
          py::gil_scoped_release release;
          row = scenario::replay_campaign_run(c, static_cast<std::size_t>(index), [&](const sim::HybridSystem& system) {
            recorder = std::make_unique<sim::MemoryRecorder>(system);
            return std::vector<sim::Observer*>{recorder.get()};
          });
        }
        row["index"] = index;
        row.erase("seed");  // the campaign's row, as monte_carlo() returns it (the seed is out["seed"])
        py::dict series, units;
        for (std::size_t i = 0; i < recorder->signals().size(); ++i) {
          series[py::str(recorder->signals()[i].name)] = owned_array(recorder->column(i));
          units[py::str(recorder->signals()[i].name)] = py::str(recorder->signals()[i].unit);
        }
        py::list reasons;
        for (auto r : recorder->reasons()) reasons.append(py::str(sim::output_reason_name(r)));
        py::dict out;
        out["row"] = json_to_py(row);
        out["time"] = owned_array(recorder->time());
        out["series"] = series;
        out["units"] = units;
        out["reasons"] = reasons;
        out["name"] = c.common.name;
        out["kind"] = c.kind;
        return out;
      },
      py::arg("path"), py::arg("index"), py::arg("seed") = py::none());
}

}  // namespace kosmodyn::python
