// Campaign engines (docs/benchmarks.md, "Campaign engines"): runs per minute of the Fig. 5
// Monte Carlo campaign and of an ADCS campaign (the ADCS day of part 1 shortened to one orbit,
// scenario::load_campaign: the kind-generic engine) on 1 and 2 threads, and the cost of handing
// one run out, measured with a trivial run function on threads and on MPI ranks:
//   build/bench/kosmodyn_bench --benchmark_filter='campaign/threads|adcs_campaign|hand_out/threads'
//   mpirun --oversubscribe --allow-run-as-root -np 2 build/bench/kosmodyn_bench --benchmark_filter='/mpi'
// (under mpirun every rank prints the benchmark line; rank 0's, the master's, is the first one.)
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/campaign_mpi.hpp"

using namespace kosmodyn;
namespace fs = std::filesystem;

namespace {

std::string repo_dir() { return KOSMODYN_SOURCE_DIR; }  // bench/CMakeLists.txt

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// 100 runs of fig5_montecarlo (2500 s each, 8 dispersed parameters) into a fresh folder per
// iteration: what `kosmodyn montecarlo ... --runs 100 --threads K` does after loading; and the
// same on the MPI engine (under mpirun -np P: P - 1 workers, rank 0 the master).
// One benchmark campaign: `runs` runs of `fn` into a fresh folder per iteration, on state.range(0)
// threads or (mpi) on the MPI engine; counters runs_per_min and successes (rank 0's).
void time_campaign(benchmark::State& state, bool mpi, std::size_t runs, const sim::RunFunction& fn, const std::string& name) {
  if (mpi && !sim::launched_under_mpi()) {
    state.SkipWithError("run under mpirun -np 2 (or more)");
    return;
  }
  std::size_t ok = 0;
  for (auto _ : state) {
    sim::CampaignOptions o;
    o.runs = runs;
    o.threads = mpi ? 1 : static_cast<unsigned>(state.range(0));
    o.out_dir = fresh_dir(name).string();
    const auto r = mpi ? sim::run_campaign_mpi(o, fn, nullptr, sim::MpiCampaignOptions{}) : sim::run_campaign(o, fn, nullptr);
    if (!r.worker_rank) ok = r.aggregate["successes"].get<std::size_t>();
    fs::remove_all(o.out_dir);
  }
  // kIsRate divides by the seconds: x 60 gives runs per minute.
  state.counters["runs_per_min"] =
      benchmark::Counter(static_cast<double>(runs * state.iterations()) * 60.0, benchmark::Counter::kIsRate);
  state.counters["successes"] = static_cast<double>(ok);
}

void fig5_campaign(benchmark::State& state, bool mpi) {
  const auto c = scenario::load_tether_spatial_campaign(repo_dir() + "/scenarios/paper/fig5_montecarlo.yaml");
  time_campaign(state, mpi, 100, [&](std::size_t i) { return scenario::run_tether_spatial_once(c, i); }, "fig5");
}
BENCHMARK_CAPTURE(fig5_campaign, threads, false)->ArgName("threads")->Arg(1)->Arg(2)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(fig5_campaign, mpi, true)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// scenarios/acs/adcs_day.yaml (4-wheel pyramid, quaternion PD at 10 Hz, gravity gradient, RK4 at
// 0.1 s) for one orbit of 500 km (5677 s) instead of a day, as a 20-run campaign dispersing the
// inertia (5 %), the initial rate and the initial attitude (a 2 deg rotation): issue 17's ADCS case.
scenario::Campaign adcs_orbit_campaign() {
  std::ifstream in(repo_dir() + "/scenarios/acs/adcs_day.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string day = "t_final: 86400 s";
  text.replace(text.find(day), day.size(), "t_final: 5677 s");
  text +=
      "montecarlo:\n  runs: 20\n  seed: 11\n  dispersions:\n"
      "    - {path: spacecraft.moments_of_inertia, distribution: normal, mode: scale, sigma: 0.05}\n"
      "    - {path: attitude.rate, distribution: normal, sigma: 0.01 deg/s}\n"
      "    - {path: attitude.angles, distribution: uniform_rotation, rotation: angles_123, sigma: 2 deg}\n"
      "  success: {max_pointing_error: 0.5 deg after 3000 s}\n";
  return scenario::load_campaign_text(text, "adcs_orbit_montecarlo.yaml");
}

void adcs_campaign(benchmark::State& state, bool mpi) {
  const scenario::Campaign c = adcs_orbit_campaign();
  time_campaign(state, mpi, static_cast<std::size_t>(c.mc.runs), [&](std::size_t i) { return scenario::run_campaign_once(c, i); }, "adcs");
}
BENCHMARK_CAPTURE(adcs_campaign, threads, false)->ArgName("threads")->Arg(1)->Arg(2)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(adcs_campaign, mpi, true)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

nlohmann::json trivial_row(std::size_t i) {
  return {{"status", "ok"}, {"success", true}, {"reason", "ok"}, {"reason_class", "ok"},
          {"parameters", {{"p", static_cast<double>(i)}}}, {"metrics", {{"m", 1.0}}}};
}

// The engine's own cost per run: a run function that does nothing but return a small row, so
// the time is the hand-out, the journal line and the final files. Per-run figure: the counter
// us_per_run (wall time / runs).
void hand_out(benchmark::State& state, bool mpi) {
  const std::size_t runs = 2000;
  if (mpi && !sim::launched_under_mpi()) {
    state.SkipWithError("run under mpirun -np 2 (or more)");
    return;
  }
  for (auto _ : state) {
    sim::CampaignOptions o;
    o.runs = runs;
    o.out_dir = fresh_dir("handout").string();
    if (mpi)
      sim::run_campaign_mpi(o, trivial_row, nullptr, sim::MpiCampaignOptions{});
    else
      sim::run_campaign(o, trivial_row, nullptr);
    fs::remove_all(o.out_dir);
  }
  state.counters["us_per_run"] = benchmark::Counter(static_cast<double>(runs * state.iterations()) * 1e-6,
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// Fixed iterations: under MPI every rank must enter the same number of campaigns.
BENCHMARK_CAPTURE(hand_out, threads, false)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(hand_out, mpi, true)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
