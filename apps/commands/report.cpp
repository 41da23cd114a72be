// `kosmodyn report RUN_DIR`: a thin face over kosmodyn::report::write_report.
#include "report.hpp"
#include "options.hpp"

#include <iostream>
#include <memory>

#include "kosmodyn/report/campaign.hpp"
#include "kosmodyn/report/html.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"

namespace {

struct ReportArgs {
  std::string run_dir;
  std::string format = "html";  // html | hdf5 (a campaign folder's runs.jsonl -> campaign.h5)
  kosmodyn::report::ReportOptions options;
};

}  // namespace

void add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write DIR/report.html, one file that opens offline. For a run folder (timeseries.csv): plots, the "
      "verdicts of summary.json and a playback of the formation. For a Monte Carlo campaign folder "
      "(campaign.csv, campaign.h5 or runs.jsonl): success rate, histograms, scatter plots and the failed runs");
  cmd->add_option("DIR", args->run_dir, "run folder (timeseries.csv, summary.json) or campaign folder (campaign.csv, campaign.h5 or runs.jsonl)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--max-points", args->options.max_plot_points,
                  "rows per plot above which long series are thinned (minima, maxima and events kept)")
      ->capture_default_str()
      ->check(kosmodyn::cli::integer_in(100, 10000000));
  cmd->add_option("--frames", args->options.max_frames, "at most this many playback frames")
      ->capture_default_str()
      ->check(kosmodyn::cli::integer_in(2, 1000000));
  cmd->add_option("--format", args->format,
                  "html: write DIR/report.html; hdf5: export a campaign folder's runs.jsonl to DIR/campaign.h5 "
                  "(docs/montecarlo.md, HDF5 store)")
      ->capture_default_str()
      ->check(CLI::IsMember({"html", "hdf5"}) & CLI::Validator([](std::string& f) {
        return f == "hdf5" && !kosmodyn::sim::hdf5_built_in() ? "hdf5: " + kosmodyn::sim::hdf5_missing_message()
                                                             : std::string();
      }, "", ""));
  cmd->callback([args] {
    try {
      const auto written = args->format == "hdf5" ? kosmodyn::sim::export_campaign_hdf5(args->run_dir)
                                                  : kosmodyn::report::write_folder_report(args->run_dir, args->options);
      std::cout << "kosmodyn: wrote " << written.string() << "\n";
    } catch (const std::exception& e) {
      std::cerr << "kosmodyn report: " << e.what() << "\n";
      throw CLI::RuntimeError(1);
    }
  });
}
