// The report's attitude-control section (src/kosmodyn/report/attitude.cpp): when a run counts as a
// spacecraft run, which wheels are found, which plots are built from which signals, the speed
// limit lines and the relays' phase planes from summary.json, and the playback's vectors in
// inertial axes (rows of C_BI, C_BI^T v_B, -r_I/|r_I|). Last, the same decisions on a real run of
// scenarios/acs/relay_wheel.yaml (shortened), so the signal names cannot drift from the recorder's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "kosmodyn/report/html.hpp"

using namespace kosmodyn::report;
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

TimeSeries parse(const std::string& text) {
  std::istringstream in(text);
  return parse_timeseries_csv(in, "run/timeseries.csv");
}

// A CSV with the given header fields and `rows` rows of value `v` in every column but time.
TimeSeries series(const std::vector<std::string>& fields, int rows = 3, double v = 0.5) {
  std::ostringstream text;
  text << "t [s]";
  for (const auto& f : fields) text << ',' << f;
  text << '\n';
  for (int r = 0; r < rows; ++r) {
    text << r;
    for (std::size_t i = 0; i < fields.size(); ++i) text << ',' << v;
    text << '\n';
  }
  return parse(text.str());
}

std::vector<std::string> names(const TimeSeries& ts, const std::vector<std::size_t>& columns) {
  std::vector<std::string> out;
  for (const auto c : columns) out.push_back(ts.columns[c].name);
  return out;
}

const AttitudePlot* plot(const AttitudeSection& s, const std::string& id) {
  for (const auto& p : s.plots)
    if (p.id == id) return &p;
  return nullptr;
}

// The signals the spacecraft assembly records (sim/spacecraft/spacecraft_system.cpp,
// build_layout_and_signals) for two wheels, one attitude PD and one relay; trimmed to those
// the section reads plus a few it must leave alone.
const std::vector<std::string> kSpacecraftFields = {
    "r_I.x [m]", "r_I.y [m]", "r_I.z [m]", "q_BI.q0 [1]", "q_BI.q1 [1]", "q_BI.q2 [1]", "q_BI.q3 [1]",
    "w_B.x [rad/s]", "w_B.y [rad/s]", "w_B.z [rad/s]", "book_a.roll [rad]", "book_a.yaw [rad]", "book_a.pitch [rad]",
    "h_wheels_B.x [N m s]", "h_wheels_B.y [N m s]", "h_wheels_B.z [N m s]", "H_I.x [N m s]", "H_I.y [N m s]",
    "H_I.z [N m s]", "H.norm [N m s]", "power [W]", "sun_B.x [1]", "sun_B.y [1]", "sun_B.z [1]",
    "rw1.Omega [rad/s]", "rw1.torque [N m]", "rw1.power [W]", "rw1.mode [1]",
    "rwB.Omega [rad/s]", "rwB.torque [N m]", "rwB.power [W]", "rwB.mode [1]",
    "spinner.Omega [rad/s]",  // no spinner.mode: not a wheel
    "truth.q_BI.q0 [1]", "truth.wheel_speed[0] [rad/s]",
    "pd.error_B.x [rad]", "pd.error_B.y [rad]", "pd.error_B.z [rad]", "pd.rate_error_B.x [rad/s]",
    "relay.angle [rad]", "relay.rate [rad/s]", "relay.sigma [1]"};

json spacecraft_summary() {
  return json::parse(R"({
    "scenario": {"kind": "spacecraft", "name": "test"},
    "results": {
      "wheels": [{"name": "rw1", "max_abs_speed_rad_s": 3, "speed_limit_rad_s": 628.3185307179587},
                 {"name": "rwB", "max_abs_speed_rad_s": 2}],
      "relays": [{"name": "relay", "k1": 1.0, "k2_s": 10.0, "sigma_on": 0.0035, "sigma_off": 0.0026},
                 {"name": "ghost", "k1": 1.0, "k2_s": 10.0, "sigma_on": 0.0035, "sigma_off": 0.0026}]
    }})");
}

}  // namespace

TEST(ReportAttitude, SpacecraftRunIsTheKindInSummaryOrTheAttitudeAndWheelSignals) {
  const TimeSeries generic = series({"l [m]", "q_BI.q0 [1]"});
  std::string why;
  EXPECT_FALSE(is_spacecraft_run(generic, nullptr));
  EXPECT_FALSE(extract_attitude(generic, nullptr, 100).has_value());
  const json other = json::parse(R"({"scenario": {"kind": "tether_planar"}})");
  EXPECT_FALSE(is_spacecraft_run(generic, &other));
  const json numeric = json::parse(R"({"scenario": 1})");  // not an object: ignored
  EXPECT_FALSE(is_spacecraft_run(generic, &numeric));

  const json by_kind = json::parse(R"({"scenario": {"kind": "spacecraft"}})");
  EXPECT_TRUE(is_spacecraft_run(generic, &by_kind, &why));
  EXPECT_EQ(why, "summary.json: scenario kind spacecraft");
  const TimeSeries by_signals = series({"q_BI.q0 [1]", "h_wheels_B.x [N m s]"});
  EXPECT_TRUE(is_spacecraft_run(by_signals, nullptr, &why));
  EXPECT_EQ(why, "signals q_BI.q0 and h_wheels_B.x");
  EXPECT_TRUE(is_spacecraft_run(by_signals, &other));  // the signals suffice
}

TEST(ReportAttitude, WheelsAreThePrefixesWithOmegaAndMode) {
  const TimeSeries ts = series(kSpacecraftFields);
  EXPECT_EQ(wheel_names(ts), (std::vector<std::string>{"rw1", "rwB"}));
  EXPECT_TRUE(wheel_names(series({"a.Omega [rad/s]", "b.mode [1]"})).empty());
}

TEST(ReportAttitude, PlotsCollectTheSignalsAnAttitudeEngineerReads) {
  const TimeSeries ts = series(kSpacecraftFields);
  const json summary = spacecraft_summary();
  const auto s = extract_attitude(ts, &summary, 100);
  ASSERT_TRUE(s.has_value());
  std::vector<std::string> ids;
  for (const auto& p : s->plots) ids.push_back(p.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"error", "rates", "wheel_speeds", "wheel_torques", "momentum", "power"}));

  const auto* error = plot(*s, "error");
  EXPECT_EQ(names(ts, error->columns), (std::vector<std::string>{"pd.error_B.x", "pd.error_B.y", "pd.error_B.z", "relay.angle"}));
  EXPECT_EQ(error->recorded_unit, "rad");
  EXPECT_EQ(error->display_unit, "deg");
  EXPECT_DOUBLE_EQ(error->display_factor, 180.0 / std::numbers::pi);
  EXPECT_EQ(names(ts, plot(*s, "rates")->columns), (std::vector<std::string>{"w_B.x", "w_B.y", "w_B.z"}));
  EXPECT_EQ(plot(*s, "rates")->display_unit, "deg/s");
  const auto* speeds = plot(*s, "wheel_speeds");
  EXPECT_EQ(names(ts, speeds->columns), (std::vector<std::string>{"rw1.Omega", "rwB.Omega"}));
  EXPECT_EQ(speeds->display_unit, "rpm");
  EXPECT_DOUBLE_EQ(speeds->display_factor, 60.0 / (2.0 * std::numbers::pi));
  EXPECT_EQ(names(ts, plot(*s, "wheel_torques")->columns), (std::vector<std::string>{"rw1.torque", "rwB.torque"}));
  EXPECT_EQ(names(ts, plot(*s, "momentum")->columns),
            (std::vector<std::string>{"h_wheels_B.x", "h_wheels_B.y", "h_wheels_B.z", "H_I.x", "H_I.y", "H_I.z", "H.norm"}));
  EXPECT_EQ(names(ts, plot(*s, "power")->columns), (std::vector<std::string>{"power", "rw1.power", "rwB.power"}));
}

TEST(ReportAttitude, EnvelopeMarginsGetTheirOwnPlot) {
  // a wheel_distribution with wheel_speeds records <name>.envelope_margin (issue 12)
  const TimeSeries ts = series({"q_BI.q0 [1]", "h_wheels_B.x [N m s]", "rw1.Omega [rad/s]", "rw1.mode [1]",
                                "dist.envelope_margin [N m s]", "spare.envelope_margin [N m s]"});
  const auto s = extract_attitude(ts, nullptr, 100);
  ASSERT_TRUE(s.has_value());
  const auto* p = plot(*s, "envelope_margin");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(names(ts, p->columns), (std::vector<std::string>{"dist.envelope_margin", "spare.envelope_margin"}));
}

TEST(ReportAttitude, EnvelopesComeFromTheSummaryAndTheWorkingOneOnlyAfterAFailure) {
  const TimeSeries ts = series({"q_BI.q0 [1]", "h_wheels_B.x [N m s]"});
  // a cube (3 orthogonal wheels, h = 1): 8 vertices, 6 faces at distance 1
  const std::string cube = R"("vertices_B_N_m_s": [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]],
      "face_vertices": [[0,1,2,3],[4,5,6,7],[0,1,5,4],[2,3,7,6],[1,2,6,5],[0,3,7,4]], "face_support_N_m_s": [1,1,1,1,1,1],
      "inscribed_radius_N_m_s": 1, "circumscribed_radius_N_m_s": 1.7320508)";
  const json failed = json::parse(R"({"results": {"distributions": [{"name": "dist",
      "envelope_all_wheels": {"working_wheels": 4, )" + cube + R"(}, "envelope_working_wheels": {"working_wheels": 3, )" + cube + "}}]}}");
  const auto s = extract_attitude(ts, &failed, 10);
  ASSERT_TRUE(s.has_value());
  ASSERT_EQ(s->envelopes.size(), 2u);
  EXPECT_EQ(s->envelopes[0].which, "all wheels");
  EXPECT_EQ(s->envelopes[1].which, "working wheels");
  EXPECT_EQ(s->envelopes[1].faces.size(), 6u);
  EXPECT_DOUBLE_EQ(s->envelopes[1].inscribed, 1.0);
  const json healthy = json::parse(R"({"results": {"distributions": [{"name": "dist",
      "envelope_all_wheels": {"working_wheels": 3, )" + cube + R"(}, "envelope_working_wheels": {"working_wheels": 3, )" + cube + "}}]}}");
  EXPECT_EQ(extract_attitude(ts, &healthy, 10)->envelopes.size(), 1u);  // nothing failed: one view
  const json broken = json::parse(R"({"results": {"distributions": [{"name": "dist", "envelope_all_wheels": {"working_wheels": 3,
      "vertices_B_N_m_s": [[0,0,0]], "face_vertices": [[0,1,2]], "face_support_N_m_s": [1], "inscribed_radius_N_m_s": 1,
      "circumscribed_radius_N_m_s": 1}}]}})");
  const auto b = extract_attitude(ts, &broken, 10);
  EXPECT_TRUE(b->envelopes.empty());
  bool noted = false;
  for (const auto& n : b->notes) noted = noted || n.find("do not match its vertices") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(ReportAttitude, WithoutAnErrorSignalTheBookAnglesAreShown) {
  const TimeSeries ts = series({"q_BI.q0 [1]", "h_wheels_B.x [N m s]", "book_a.roll [rad]", "book_a.yaw [rad]",
                                "book_a.pitch [rad]", "truth.w_B.x [rad/s]"});
  const auto s = extract_attitude(ts, nullptr, 100);
  ASSERT_TRUE(s.has_value());
  const auto* error = plot(*s, "error");
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(names(ts, error->columns), (std::vector<std::string>{"book_a.roll", "book_a.yaw", "book_a.pitch"}));
  EXPECT_NE(error->title.find("book sequence a"), std::string::npos);
  // Plots without any of their signals are left out (no w_B, no wheels here).
  EXPECT_EQ(plot(*s, "rates"), nullptr);
  EXPECT_EQ(plot(*s, "wheel_speeds"), nullptr);
  EXPECT_TRUE(s->wheels.empty());
  EXPECT_FALSE(s->playback.has_value());  // q_BI.q1..q3 missing
}

TEST(ReportAttitude, SpeedLimitLinesComeFromSummaryWhereFinite) {
  const TimeSeries ts = series(kSpacecraftFields);
  const json summary = spacecraft_summary();
  const auto s = extract_attitude(ts, &summary, 100);
  const auto* speeds = plot(*s, "wheel_speeds");
  // rw1 has a limit (both signs, drawn with series 0); rwB has none in summary.json.
  ASSERT_EQ(speeds->limits.size(), 2u);
  EXPECT_DOUBLE_EQ(speeds->limits[0].value, 628.3185307179587);
  EXPECT_DOUBLE_EQ(speeds->limits[1].value, -628.3185307179587);
  EXPECT_EQ(speeds->limits[0].label, "rw1");
  EXPECT_EQ(speeds->limits[0].series, 0u);
  for (const auto& p : s->plots) {
    if (p.id != "wheel_speeds") {
      EXPECT_TRUE(p.limits.empty()) << p.id;
    }
  }

  // Without summary.json: no limits, no phase planes, and the section says so.
  const auto bare = extract_attitude(ts, nullptr, 100);
  ASSERT_TRUE(bare.has_value());
  EXPECT_TRUE(plot(*bare, "wheel_speeds")->limits.empty());
  EXPECT_TRUE(bare->phase_planes.empty());
  ASSERT_FALSE(bare->notes.empty());
  EXPECT_NE(bare->notes.front().find("no summary.json"), std::string::npos);
}

TEST(ReportAttitude, PhasePlanesAreTheSummarysRelaysWithRecordedAngleAndRate) {
  const TimeSeries ts = series(kSpacecraftFields);
  const json summary = spacecraft_summary();
  const auto s = extract_attitude(ts, &summary, 100);
  ASSERT_EQ(s->phase_planes.size(), 1u);
  const PhasePlane& pp = s->phase_planes[0];
  EXPECT_EQ(pp.relay, "relay");
  EXPECT_DOUBLE_EQ(pp.k1, 1.0);
  EXPECT_DOUBLE_EQ(pp.k2_s, 10.0);
  EXPECT_DOUBLE_EQ(pp.sigma_on, 0.0035);
  EXPECT_DOUBLE_EQ(pp.sigma_off, 0.0026);
  EXPECT_EQ(ts.columns[pp.angle_column].name, "relay.angle");
  EXPECT_EQ(ts.columns[pp.rate_column].name, "relay.rate");
  // "ghost" has no recorded signals: named in a note, no plane.
  bool noted = false;
  for (const auto& n : s->notes) noted = noted || n.find("relay ghost") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(ReportAttitude, PlaybackVectorsAreInInertialAxes) {
  // q_BI: B turned +90 deg about z from I (Hamilton, scalar first). Then C_BI = [[0,1,0],[-1,0,0],
  // [0,0,1]] (math/rotation.hpp): body x is inertial +y, body y is inertial -x, body z is z.
  const double c = std::sqrt(0.5);
  const TimeSeries ts = parse(
      "t [s],r_I.x [m],r_I.y [m],r_I.z [m],q_BI.q0 [1],q_BI.q1 [1],q_BI.q2 [1],q_BI.q3 [1],"
      "h_wheels_B.x [N m s],h_wheels_B.y [N m s],h_wheels_B.z [N m s],sun_B.x [1],sun_B.y [1],sun_B.z [1]\n"
      "0,7e6,0,0,1,0,0,0,0.5,0,0,0,0,0\n"
      "1,0,0,-7e6," + std::to_string(c) + ",0,0," + std::to_string(c) + ",2,0,0,0.6,0,0.8\n");
  const auto s = extract_attitude(ts, nullptr, 100);
  ASSERT_TRUE(s && s->playback);
  const AttitudePlayback& pb = *s->playback;
  ASSERT_EQ(pb.t, (std::vector<double>{0.0, 1.0}));
  std::vector<std::string> arrow_names;
  for (const auto& a : pb.arrows) arrow_names.push_back(a.name);
  EXPECT_EQ(arrow_names, (std::vector<std::string>{"body x", "body y", "body z", "h_wheels", "Sun", "nadir"}));
  auto at = [&](std::size_t arrow, std::size_t f) { return std::vector<double>{pb.arrows[arrow].x[f], pb.arrows[arrow].y[f], pb.arrows[arrow].z[f]}; };
  auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(a[i] - b[i]) < 1e-6)) return false;  // std::to_string keeps 6 decimals of c
    return true;
  };
  // frame 0: identity
  EXPECT_TRUE(near(at(0, 0), {1, 0, 0}));
  EXPECT_TRUE(near(at(3, 0), {0.5, 0, 0}));
  EXPECT_TRUE(std::isnan(pb.arrows[4].x[0]));  // sun_B = 0: not drawn at this frame
  EXPECT_TRUE(near(at(5, 0), {-1, 0, 0}));     // nadir = -r_I/|r_I|
  // frame 1: 90 deg about z
  EXPECT_TRUE(near(at(0, 1), {0, 1, 0}));
  EXPECT_TRUE(near(at(1, 1), {-1, 0, 0}));
  EXPECT_TRUE(near(at(2, 1), {0, 0, 1}));
  EXPECT_TRUE(near(at(3, 1), {0, 2, 0}));       // h_I = C_BI^T h_B
  EXPECT_TRUE(near(at(4, 1), {0, 0.6, 0.8}));   // Sun, unit
  EXPECT_TRUE(near(at(5, 1), {0, 0, 1}));
  EXPECT_NEAR(pb.max_momentum_N_m_s, 2.0, 1e-6);
}

TEST(ReportAttitude, PageDataHoldTheSectionOnlyForSpacecraftRuns) {
  if (assets::uplot_js().empty()) GTEST_SKIP() << "built without report/node_modules (run scripts/install-deps.sh)";
  RunData generic;
  generic.series = series({"l [m]", "F_c [N]"});
  EXPECT_TRUE(report_data(generic, {})["attitude"].is_null());

  RunData run;
  run.series = series(kSpacecraftFields, 50, 0.25);
  run.summary = spacecraft_summary();
  const json data = report_data(run, {});
  const json& att = data["attitude"];
  ASSERT_TRUE(att.is_object());
  EXPECT_EQ(att["wheels"], json({"rw1", "rwB"}));
  const json& speeds = att["plots"][2];
  EXPECT_EQ(speeds["id"], "wheel_speeds");
  EXPECT_EQ(speeds["display"]["from"], "rad/s");
  EXPECT_EQ(speeds["display"]["unit"], "rpm");
  ASSERT_EQ(speeds["series"].size(), 2u);
  EXPECT_EQ(speeds["series"][0]["unit"], "rad/s");  // recorded values; the page converts
  EXPECT_EQ(speeds["series"][0]["values"][0].get<double>(), 0.25);
  ASSERT_EQ(speeds["limits"].size(), 2u);
  EXPECT_EQ(speeds["limits"][0]["series"], 0);
  ASSERT_EQ(att["phase_planes"].size(), 1u);
  EXPECT_EQ(att["phase_planes"][0]["relay"], "relay");
  EXPECT_EQ(att["phase_planes"][0]["angle"].size(), 50u);
  EXPECT_EQ(att["playback"]["t"].size(), 50u);
  EXPECT_EQ(att["playback"]["arrows"].size(), 6u);
  // The generic groups are still all there.
  EXPECT_FALSE(data["groups"].empty());
}

TEST(ReportAttitude, ARealRelayWheelRunGivesTheSection) {
  // scenarios/acs/relay_wheel.yaml with a short run, through `kosmodyn run` (which writes the report).
  const fs::path dir = fs::temp_directory_path() / "kosmodyn_test_report_attitude";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(fs::path(KOSMODYN_SOURCE_DIR) / "scenarios/acs/relay_wheel.yaml");
  std::stringstream yaml;
  yaml << in.rdbuf();
  const std::string shortened = std::regex_replace(yaml.str(), std::regex("\nrun:[^\n]*"), "\nrun: {t_final: 300 s, output_interval: 10 s}");
  ASSERT_NE(shortened, yaml.str());
  std::ofstream(dir / "relay_wheel.yaml") << shortened;
  std::ostringstream cmd;
  cmd << '"' << KOSMODYN_BINARY << "\" run " << dir / "relay_wheel.yaml" << " --out " << dir / "out" << " --no-report > "
      << dir / "log" << " 2>&1";
  ASSERT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
  const RunData run = read_run(dir / "out");
  const auto s = extract_attitude(run.series, &*run.summary, 2000);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->detected_by, "summary.json: scenario kind spacecraft");
  EXPECT_EQ(s->wheels, (std::vector<std::string>{"rw"}));
  EXPECT_EQ(names(run.series, plot(*s, "error")->columns), (std::vector<std::string>{"relay.angle"}));
  const auto* speeds = plot(*s, "wheel_speeds");
  ASSERT_EQ(speeds->limits.size(), 2u);
  EXPECT_NEAR(speeds->limits[0].value, 6000.0 * 2.0 * std::numbers::pi / 60.0, 1e-9);  // max_speed: 6000 rpm
  ASSERT_EQ(s->phase_planes.size(), 1u);
  EXPECT_DOUBLE_EQ(s->phase_planes[0].sigma_on, 0.00349066);
  EXPECT_DOUBLE_EQ(s->phase_planes[0].sigma_off, 0.00261799);
  EXPECT_DOUBLE_EQ(s->phase_planes[0].k2_s, 10.0);
  ASSERT_TRUE(s->playback.has_value());
  EXPECT_EQ(s->playback->arrows.size(), 6u);
  EXPECT_TRUE(s->notes.empty()) << s->notes.front();
}

TEST(ReportAttitude, CmgGimbalAnglesRatesAndSingularityGetTheirPlots) {
  // the assembly's CMG signals (issue 15): <cmg>.angle, .rate, .momentum_B; a relay's .angle and .rate
  // (no .momentum_B) are not a CMG's
  const TimeSeries ts = series({"q_BI.q0 [1]", "c1.angle [rad]", "c1.rate [rad/s]", "c1.momentum_B.x [N m s]", "c2.angle [rad]",
                                "c2.rate [rad/s]", "c2.momentum_B.x [N m s]", "relay.angle [rad]", "relay.rate [rad/s]",
                                "steer.gram_determinant [1]", "h_cmg_B.x [N m s]", "h_cmg_B.y [N m s]", "h_cmg_B.z [N m s]",
                                "torque.cmgs_B.x [N m]", "torque.cmgs_B.y [N m]", "torque.cmgs_B.z [N m]"});
  const json summary = json::parse(R"({"scenario": {"kind": "spacecraft", "name": "t"}, "results": {}})");
  const auto s = extract_attitude(ts, &summary, 100);
  ASSERT_TRUE(s.has_value());
  const auto* a = plot(*s, "cmg_angles");
  const auto* r = plot(*s, "cmg_rates");
  const auto* d = plot(*s, "cmg_singularity");
  const auto* h = plot(*s, "cmg_momentum");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(r, nullptr);
  ASSERT_NE(d, nullptr);
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(names(ts, a->columns), (std::vector<std::string>{"c1.angle", "c2.angle"}));
  EXPECT_EQ(names(ts, r->columns), (std::vector<std::string>{"c1.rate", "c2.rate"}));
  EXPECT_EQ(a->display_unit, "deg");
  EXPECT_EQ(names(ts, d->columns), (std::vector<std::string>{"steer.gram_determinant"}));
  EXPECT_EQ(h->columns.size(), 6u);
}

namespace {

TEST(ReportAttitude, UnloadingLevelsAreDrawnOnTheStoredMomentumAndDipolesGetTheirPlot) {
  // summary.json's results.unloading (a jet_unloading module, issue 16): +-H_p and +-H_0 per body
  // axis on that axis' h_wheels_B series; the modules' `active` flags; the acting dipole of the
  // magnetorquers and each commanding module's dipole_B
  const TimeSeries ts = series({"q_BI.q0 [1]", "h_wheels_B.x [N m s]", "h_wheels_B.y [N m s]", "h_wheels_B.z [N m s]", "unload.active [1]",
                                "dipole.magnetorquers_B.x [A m^2]", "dipole.magnetorquers_B.y [A m^2]", "dipole.magnetorquers_B.z [A m^2]",
                                "mu.dipole_B.x [A m^2]", "mu.dipole_B.y [A m^2]", "mu.dipole_B.z [A m^2]"});
  const json summary = json::parse(R"({"scenario": {"kind": "spacecraft"}, "results": {"unloading": [
      {"name": "unload", "kind": "jet", "on_level_Nms": [2, 3, 4], "off_level_Nms": [0.5, 0.6, 0.7]}]}})");
  const auto s = extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  const auto* u = plot(*s, "unloading");
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(names(ts, u->columns), (std::vector<std::string>{"h_wheels_B.x", "h_wheels_B.y", "h_wheels_B.z"}));
  ASSERT_EQ(u->limits.size(), 12u);
  EXPECT_EQ(u->limits[0].value, 2.0);
  EXPECT_EQ(u->limits[0].label, "unload H_p");
  EXPECT_EQ(u->limits[0].series, 0u);
  EXPECT_EQ(u->limits[1].value, 0.5);
  EXPECT_EQ(u->limits[2].value, -2.0);
  EXPECT_EQ(u->limits[11].value, -0.7);
  EXPECT_EQ(u->limits[11].series, 2u);
  EXPECT_EQ(names(ts, plot(*s, "unloading_active")->columns), (std::vector<std::string>{"unload.active"}));
  EXPECT_EQ(names(ts, plot(*s, "dipoles")->columns),
            (std::vector<std::string>{"dipole.magnetorquers_B.x", "dipole.magnetorquers_B.y", "dipole.magnetorquers_B.z", "mu.dipole_B.x",
                                      "mu.dipole_B.y", "mu.dipole_B.z"}));
  // without the summary's levels, no unloading plot (the stored momentum is in "momentum")
  const json bare = json::parse(R"({"scenario": {"kind": "spacecraft"}})");
  EXPECT_EQ(plot(*extract_attitude(ts, &bare, 10), "unloading"), nullptr);
}

}  // namespace
