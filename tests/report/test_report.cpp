// The report face: CSV reader (values and error messages), signal grouping, thinning of long
// series, the planar-model playback geometry (paper eqs. (2)-(3)), and the HTML writer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/html.hpp"
#include "kosmodyn/report/layout.hpp"
#include "kosmodyn/report/timeseries.hpp"

using namespace kosmodyn::report;
namespace fs = std::filesystem;

namespace {

TimeSeries parse(const std::string& text, const std::string& source = "run/timeseries.csv") {
  std::istringstream in(text);
  return parse_timeseries_csv(in, source);
}

// The InputError message of parsing `text`, or "" if it parsed.
std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("kosmodyn_test_report_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

std::vector<std::string> titles(const std::vector<PlotGroup>& groups) {
  std::vector<std::string> out;
  for (const auto& g : groups) out.push_back(g.title);
  return out;
}

}  // namespace

// ---- CSV reader ---------------------------------------------------------------------------------

TEST(ReportCsv, HeaderFieldsSplitIntoNameAndUnit) {
  EXPECT_EQ(parse_signal_header("l [m]").name, "l");
  EXPECT_EQ(parse_signal_header("l [m]").unit, "m");
  EXPECT_EQ(parse_signal_header(" sat2.r_x [m] ").name, "sat2.r_x");
  EXPECT_EQ(parse_signal_header("theta_dot [1/s]").unit, "1/s");
  EXPECT_EQ(parse_signal_header("J [kg m^2]").unit, "kg m^2");
  EXPECT_EQ(parse_signal_header("mode").unit, "");
  // The recorder's component names carry an index: the unit is the last group after a space.
  EXPECT_EQ(parse_signal_header("body.q_BI[0] [-]").name, "body.q_BI[0]");
  EXPECT_EQ(parse_signal_header("body.q_BI[0] [-]").unit, "-");
  EXPECT_EQ(parse_signal_header("body.H_I[2] [N m s]").unit, "N m s");
  EXPECT_EQ(parse_signal_header("q[1]").name, "q[1]");
  EXPECT_EQ(parse_signal_header("q[1]").unit, "");
  EXPECT_THROW(parse_signal_header("l [m"), std::invalid_argument);
  EXPECT_THROW(parse_signal_header("[m]"), std::invalid_argument);
  EXPECT_THROW(parse_signal_header("l [m] x"), std::invalid_argument);
  EXPECT_THROW(parse_signal_header("l [[m]"), std::invalid_argument);
}

TEST(ReportCsv, ValuesRoundTripAtFullPrecision) {
  // 0.1 + 0.2 = 0.30000000000000004 needs 17 digits; the reader must give back the same double.
  const TimeSeries ts = parse(
      "t [s],l [m],F_c [N]\r\n"
      "0,0.30000000000000004,-1.2345678901234567e-05\r\n"
      "0.5,+2.5, \r\n"
      "\r\n"
      "1,1e300,nan\r\n");
  ASSERT_EQ(ts.row_count(), 3u);
  ASSERT_EQ(ts.column_count(), 3u);
  EXPECT_EQ(ts.columns[1].name, "l");
  EXPECT_EQ(ts.columns[2].unit, "N");
  EXPECT_EQ(ts.values[1][0], 0.1 + 0.2);
  EXPECT_EQ(ts.values[2][0], -1.2345678901234567e-05);
  EXPECT_EQ(ts.values[1][1], 2.5);
  EXPECT_TRUE(std::isnan(ts.values[2][1]));  // empty field = missing value
  EXPECT_EQ(ts.values[1][2], 1e300);
  EXPECT_TRUE(std::isnan(ts.values[2][2]));
  EXPECT_EQ(ts.find("F_c"), 2u);
  EXPECT_EQ(ts.find("nope"), TimeSeries::npos);
}

TEST(ReportCsv, BadInputNamesFileLineAndColumn) {
  const std::string header = "t [s],l [m],l_dot [m/s]\n";
  std::string msg = parse_error(header + "0,1,2\n1,2\n");
  EXPECT_NE(msg.find("run/timeseries.csv:3: expected 3 fields (as in the header on line 1), found 2"),
            std::string::npos) << msg;

  msg = parse_error(header + "0,1,2\n1,2,3\n2,abc,4\n");
  EXPECT_NE(msg.find("run/timeseries.csv:4: column 2 ('l') is 'abc', expected a number"), std::string::npos)
      << msg;

  msg = parse_error(header + "0,1,2\n2,2,3\n1,2,3\n");
  EXPECT_NE(msg.find("run/timeseries.csv:4: time 1 s is earlier than the previous row's 2 s"), std::string::npos)
      << msg;

  msg = parse_error("x [m],l [m]\n0,1\n");
  EXPECT_NE(msg.find("run/timeseries.csv:1: the first column must be time in seconds, 't [s]'; found 'x [m]'"),
            std::string::npos) << msg;

  msg = parse_error("t [s],l [m],l [m]\n0,1,1\n");
  EXPECT_NE(msg.find("run/timeseries.csv:1: column 'l' appears twice"), std::string::npos) << msg;

  msg = parse_error("t [s],l [m\n");
  EXPECT_NE(msg.find("run/timeseries.csv:1: header field 2: unbalanced brackets in 'l [m'"), std::string::npos) << msg;

  msg = parse_error("");
  EXPECT_NE(msg.find("run/timeseries.csv: the file is empty"), std::string::npos) << msg;

  msg = parse_error(header);
  EXPECT_NE(msg.find("no data row"), std::string::npos) << msg;

  msg = parse_error(header + "0,\"1,2\n");
  EXPECT_NE(msg.find("run/timeseries.csv:2: a quoted field is not closed"), std::string::npos) << msg;

  msg = parse_error(header + ",1,2\n");
  EXPECT_NE(msg.find("run/timeseries.csv:2: the time is '', expected a finite number"), std::string::npos) << msg;
}

TEST(ReportCsv, MissingFileAndFolderAreNamed) {
  try {
    read_timeseries_csv("/nonexistent/kosmodyn/timeseries.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/kosmodyn/timeseries.csv: cannot open"), std::string::npos);
  }
  const fs::path dir = fresh_dir("empty_run");
  try {
    read_run(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("timeseries.csv: missing"), std::string::npos) << e.what();
  }
}

TEST(ReportCsv, SummarySyntaxErrorGivesLineAndColumn) {
  // The stray '}' is on line 3, column 8.
  try {
    parse_summary_json("{\n  \"N\": 3,\n  \"r\": }\n", "run/summary.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run/summary.json:3:8: not valid JSON"), std::string::npos) << e.what();
  }
}

// ---- grouping and thinning -----------------------------------------------------------------------

TEST(ReportLayout, PlanarSignalsGroupLikeThePapersFigure3) {
  const TimeSeries ts = parse(
      "t [s],l [m],l_dot [m/s],theta [rad],theta_t [rad],theta_dot [1/s],theta_t_dot [1/s],F_c [N],"
      "M_theta [N m],energy [J]\n0,1,2,3,4,5,6,7,8,9\n");
  const auto groups = group_signals(ts.columns);
  ASSERT_EQ(titles(groups), (std::vector<std::string>{"Tether length and speed", "Spin rates",
                                                       "Tensions and forces", "Angles", "Signals [N m]",
                                                       "Signals [J]"}));
  EXPECT_EQ(groups[0].columns, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(groups[1].columns, (std::vector<std::size_t>{5, 6}));
  EXPECT_EQ(groups[2].columns, (std::vector<std::size_t>{7}));
  EXPECT_EQ(groups[3].columns, (std::vector<std::size_t>{3, 4}));
}

TEST(ReportLayout, ComponentSignalsGroupByPrefixAndUnit) {
  std::string header = "t [s]";
  std::string row = "0";
  for (const char* body : {"hub", "sat1", "sat2"}) {
    for (const char* c : {"r_x", "r_y", "r_z"}) {
      header += std::string(",") + body + "." + c + " [m]";
      row += ",0";
    }
    for (const char* c : {"w_x", "w_y", "w_z"}) {
      header += std::string(",") + body + "." + c + " [rad/s]";
      row += ",0";
    }
  }
  header += ",tether1.length [m],tether1.tension [N]";
  row += ",0,0";
  const TimeSeries ts = parse(header + "\n" + row + "\n");
  const auto groups = group_signals(ts.columns);
  // Nine body rates are more than one plot holds: one rate plot per body.
  EXPECT_EQ(titles(groups), (std::vector<std::string>{"Tether length and speed", "Spin rates: hub", "Spin rates: sat1",
                                                      "Spin rates: sat2", "Tensions and forces", "hub.r [m]",
                                                      "sat1.r [m]", "sat2.r [m]"}));
  EXPECT_EQ(groups[5].columns, (std::vector<std::size_t>{1, 2, 3}));
}

TEST(ReportLayout, RecorderComponentNamesGroupByVector) {
  // The signals the rigid_body kind declares (SpacecraftSystem::build_rigid_body_signals,
  // src/kosmodyn/sim/spacecraft/spacecraft_system.cpp).
  const TimeSeries ts = parse(
      "t [s],b.q_BI[0] [-],b.q_BI[1] [-],b.q_BI[2] [-],b.q_BI[3] [-],b.w_B[0] [rad/s],b.w_B[1] [rad/s],"
      "b.w_B[2] [rad/s],b.H_I[0] [N m s],b.H_I[1] [N m s],b.H_I[2] [N m s],b.T [J],b.attitude_defect [-]\n"
      "0,1,0,0,0,0,0,0,0,0,0,0,0\n");
  const auto groups = group_signals(ts.columns);
  EXPECT_EQ(titles(groups), (std::vector<std::string>{"Spin rates", "b.q_BI [-]", "b.H_I [N m s]", "b [J]", "b [-]"}));
  EXPECT_EQ(groups[1].columns, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(groups[4].columns, (std::vector<std::size_t>{12}));
}

TEST(ReportLayout, EventRowsAreTheRowsSharingATime) {
  const TimeSeries ts = parse("t [s],x [m]\n0,0\n1,1\n1,5\n2,2\n3,3\n3,4\n3,6\n4,0\n");
  EXPECT_EQ(event_rows(ts), (std::vector<std::size_t>{1, 2, 4, 5, 6}));
}

TEST(ReportLayout, ThinningKeepsPeaksEventsAndEnds) {
  // 100 000 rows of a slow sine with one narrow spike and one event (a repeated time).
  const std::size_t n = 100000, spike = 61231, event = 40000;
  std::ostringstream csv;
  csv.precision(17);
  csv << "t [s],x [m],y [m]\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i == event + 1 ? event : i);  // rows event and event+1 share t
    const double x = std::sin(1e-4 * static_cast<double>(i)) + (i == spike ? 50.0 : 0.0);
    csv << t << ',' << x << ',' << -x << '\n';
  }
  const TimeSeries ts = parse(csv.str());
  const auto rows = plot_rows(ts, {1, 2}, 5000);
  EXPECT_LE(rows.size(), 5000u + 2u);
  EXPECT_GE(rows.size(), 4000u);  // the budget is used, not wasted
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_EQ(rows.front(), 0u);
  EXPECT_EQ(rows.back(), n - 1);
  const auto has = [&](std::size_t r) { return std::find(rows.begin(), rows.end(), r) != rows.end(); };
  EXPECT_TRUE(has(spike));
  EXPECT_TRUE(has(event));
  EXPECT_TRUE(has(event + 1));
  // A short series is kept whole.
  EXPECT_EQ(plot_rows(parse("t [s],x [m]\n0,1\n1,2\n2,3\n"), {1}, 5000), (std::vector<std::size_t>{0, 1, 2}));
}

// ---- playback ------------------------------------------------------------------------------------

TEST(ReportPlayback, PlanarPositionsFollowPaperEquations2And3) {
  // paper eqs. (2)-(3) with θ_ok = 2(k−1)π/N (digest §9): worked by hand.
  auto p = planar_satellite_position(10.0, 0.0, 0.0, 2.0, 1, 3);
  EXPECT_NEAR(p[0], 12.0, 1e-14);
  EXPECT_NEAR(p[1], 0.0, 1e-14);
  p = planar_satellite_position(10.0, std::numbers::pi / 2, 0.0, 2.0, 1, 3);  // hub turned 90°
  EXPECT_NEAR(p[0], 10.0, 1e-14);
  EXPECT_NEAR(p[1], 2.0, 1e-14);
  p = planar_satellite_position(10.0, 0.0, 0.0, 2.0, 2, 3);
  EXPECT_NEAR(p[0], 12.0 * std::cos(2 * std::numbers::pi / 3), 1e-14);
  EXPECT_NEAR(p[1], 12.0 * std::sin(2 * std::numbers::pi / 3), 1e-14);
  // With θ = θ_t the satellites form an equilateral triangle of side √3 (l + r) (plane geometry).
  const double l = 1000.0, r = 2.0, th = 0.7;
  const auto a = planar_satellite_position(l, th, th, r, 1, 3);
  const auto b = planar_satellite_position(l, th, th, r, 2, 3);
  const auto c = planar_satellite_position(l, th, th, r, 3, 3);
  const double side = std::sqrt(3.0) * (l + r);
  EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), side, 1e-11);
  EXPECT_NEAR(std::hypot(b[0] - c[0], b[1] - c[1]), side, 1e-11);
  EXPECT_NEAR(std::hypot(c[0] - a[0], c[1] - a[1]), side, 1e-11);
}

TEST(ReportPlayback, PlanarModelUsesNAndHubRadiusFromSummary) {
  const TimeSeries ts = parse("t [s],l [m],theta [deg],theta_t [rad]\n0,10,0,0\n1,20,90,0\n");
  const nlohmann::ordered_json summary = {{"model", {{"N", 4}, {"hub_radius", {{"value", 2.0}, {"unit", "m"}}}}}};
  const auto pb = extract_playback(ts, &summary, 2000);
  ASSERT_TRUE(pb.has_value());
  EXPECT_EQ(pb->source, "planar");
  ASSERT_EQ(pb->bodies.size(), 5u);  // hub + 4 satellites
  ASSERT_EQ(pb->tethers.size(), 4u);
  EXPECT_EQ(pb->hub_radius_m, 2.0);
  EXPECT_TRUE(pb->notes.empty());
  // Frame 1: θ = 90° (converted from deg), θ_t = 0, l = 20, r = 2, satellite 1 at (20, 2).
  EXPECT_NEAR(pb->bodies[1].x[1], 20.0, 1e-13);
  EXPECT_NEAR(pb->bodies[1].y[1], 2.0, 1e-13);
  EXPECT_NEAR(pb->tethers[0].ax[1], 0.0, 1e-13);  // its tether leaves the hub rim at (0, 2)
  EXPECT_NEAR(pb->tethers[0].ay[1], 2.0, 1e-13);
  EXPECT_NEAR(pb->hub_angle[1], std::numbers::pi / 2, 1e-15);

  const auto bare = extract_playback(ts, nullptr, 2000);
  ASSERT_TRUE(bare.has_value());
  EXPECT_EQ(bare->bodies.size(), 4u);  // N = 3 assumed, and said so
  EXPECT_EQ(bare->notes.size(), 2u);
}

TEST(ReportPlayback, RecordedPositionsAreShownRelativeToTheHub) {
  const TimeSeries ts = parse(
      "t [s],sat1.r_x [m],sat1.r_y [m],sat1.r_z [m],hub.r_x [m],hub.r_y [m],hub.r_z [m],l [m]\n"
      "0,110,20,3,100,10,0,1\n"
      "1,150,40,6,120,20,1,1\n");
  const auto pb = extract_playback(ts, nullptr, 2000);
  ASSERT_TRUE(pb.has_value());
  EXPECT_EQ(pb->source, "positions");
  ASSERT_EQ(pb->bodies.size(), 2u);
  EXPECT_EQ(pb->bodies[0].name, "hub");
  EXPECT_EQ(pb->bodies[1].name, "sat1");
  EXPECT_FALSE(pb->planar);
  EXPECT_EQ(pb->bodies[1].x[1], 30.0);
  EXPECT_EQ(pb->bodies[1].y[1], 20.0);
  EXPECT_EQ(pb->bodies[1].z[1], 5.0);
  EXPECT_EQ(pb->bodies[0].x[1], 0.0);
  ASSERT_EQ(pb->tethers.size(), 1u);
  EXPECT_EQ(pb->tethers[0].from_body, 0u);
  EXPECT_EQ(pb->tethers[0].to_body, 1u);
  // The indexed form of the recorder (B.r_I[0] ...) is read too.
  const auto indexed = extract_playback(
      parse("t [s],hub.r_I[0] [m],hub.r_I[1] [m],hub.r_I[2] [m],s.r_I[0] [km],s.r_I[1] [km],s.r_I[2] [km]\n"
            "0,1,2,3,0.002,0.004,0.006\n"),
      nullptr, 2000);
  ASSERT_TRUE(indexed.has_value());
  ASSERT_EQ(indexed->bodies.size(), 2u);
  EXPECT_EQ(indexed->bodies[1].name, "s");
  EXPECT_EQ(indexed->bodies[1].x[0], 1.0);  // 2 m − 1 m, km converted
  EXPECT_EQ(indexed->bodies[1].z[0], 3.0);
  // No positions and no planar triple: no playback.
  EXPECT_FALSE(extract_playback(parse("t [s],x [m]\n0,1\n"), nullptr, 2000).has_value());
}

TEST(ReportPlayback, FramesAreThinnedEvenlyAndKeepTheLastRow) {
  std::ostringstream csv;
  csv << "t [s],l [m],theta [rad],theta_t [rad]\n";
  for (int i = 0; i <= 10000; ++i) csv << i << ",1,0,0\n";
  const auto pb = extract_playback(parse(csv.str()), nullptr, 2000);
  ASSERT_TRUE(pb.has_value());
  EXPECT_LE(pb->t.size(), 2001u);
  EXPECT_EQ(pb->t.front(), 0.0);
  EXPECT_EQ(pb->t.back(), 10000.0);
}

// ---- HTML ----------------------------------------------------------------------------------------

namespace {
// The JSON embedded in the page, parsed back.
nlohmann::ordered_json embedded_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"kosmodyn-data\">";
  const auto b = page.find(open);
  const auto e = page.find("</script>", b);
  EXPECT_NE(b, std::string::npos);
  return nlohmann::ordered_json::parse(page.substr(b + open.size(), e - b - open.size()));
}
}  // namespace

TEST(ReportHtml, PageEmbedsLibrariesAndTheSeriesAtFullPrecision) {
  if (assets::uplot_js().empty()) GTEST_SKIP() << "built without report/node_modules (run scripts/install-deps.sh)";
  RunData run;
  run.title = "kosmodyn run: </script><b>x";
  run.series = parse(
      "t [s],l [m],F_c [N]\n"
      "0,0.30000000000000004,1\n"
      "1,2,\n"
      "1,2.5,3\n");
  run.summary = nlohmann::ordered_json{{"N", 3}, {"note", "a </script> in a string"},
                               {"constraints", {{{"name", "F_c >= F_min"}, {"pass", true}}}}};
  run.summary_source = "run/summary.json";
  const std::string page = render_report_html(run, {});
  EXPECT_EQ(page.find("<!--KOSMODYN:"), std::string::npos);  // every marker filled
  EXPECT_NE(page.find("var uPlot="), std::string::npos);
  EXPECT_NE(page.find("window.kosmodynReport"), std::string::npos);
  EXPECT_NE(page.find("<title>kosmodyn run: &lt;/script&gt;&lt;b&gt;x</title>"), std::string::npos);
  // Exactly the script elements of the template: nothing in the data or libraries closed one early.
  const auto count = [](std::string_view text, std::string_view what) {
    std::size_t n = 0;
    for (auto p = text.find(what); p != std::string_view::npos; p = text.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(page, "</script"), count(assets::template_html(), "</script"));
  EXPECT_EQ(count(assets::template_html(), "</script"), 4u);

  const nlohmann::ordered_json data = embedded_data(page);
  EXPECT_EQ(data["title"], run.title);
  EXPECT_EQ(data["summary"]["note"], "a </script> in a string");
  ASSERT_EQ(data["groups"].size(), 2u);
  const auto& length = data["groups"][0];
  EXPECT_EQ(length["title"], "Tether length and speed");
  EXPECT_EQ(length["series"][0]["name"], "l");
  EXPECT_EQ(length["series"][0]["unit"], "m");
  EXPECT_EQ(length["series"][0]["values"][0].get<double>(), 0.1 + 0.2);  // 17 digits survive
  EXPECT_EQ(length["t"], nlohmann::ordered_json({0.0, 1.0, 1.0}));
  EXPECT_EQ(length["events"], nlohmann::ordered_json({1.0}));
  const auto& force = data["groups"][1];
  EXPECT_TRUE(force["series"][0]["values"][1].is_null());  // missing value -> gap
  EXPECT_TRUE(data["playback"].is_null());
  EXPECT_EQ(data["inputs"]["rows"], 3);
}

TEST(ReportHtml, WriteReportAndTheCliCommand) {
  if (assets::uplot_js().empty()) GTEST_SKIP() << "built without report/node_modules (run scripts/install-deps.sh)";
  const fs::path dir = fresh_dir("cli_run");
  write_file(dir / "timeseries.csv", "t [s],l [m],theta [rad],theta_t [rad]\n0,2,0,0\n1,3,0.1,0.1\n");
  write_file(dir / "summary.json", "{\"N\": 3, \"hub_radius\": 2}");
  const fs::path out = write_report(dir);
  EXPECT_EQ(out, dir / "report.html");
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::ordered_json data = embedded_data(ss.str());
  EXPECT_EQ(data["playback"]["source"], "planar");
  EXPECT_EQ(data["playback"]["bodies"].size(), 4u);
  EXPECT_FALSE(fs::exists(dir / "report.html.tmp"));

  // The CLI: success, then a bad CSV gives exit status 1 and the file:line message.
  const std::string bin = KOSMODYN_BINARY;
  const fs::path log = dir / "cli.log";
  EXPECT_EQ(std::system(("\"" + bin + "\" report \"" + dir.string() + "\" > \"" + log.string() + "\" 2>&1").c_str()), 0);
  write_file(dir / "timeseries.csv", "t [s],l [m]\n0,1\n1,x\n");
  const int status = std::system(("\"" + bin + "\" report \"" + dir.string() + "\" > \"" + log.string() + "\" 2>&1").c_str());
  EXPECT_NE(status, 0);
  std::ifstream lf(log);
  std::stringstream ls;
  ls << lf.rdbuf();
  EXPECT_NE(ls.str().find("timeseries.csv:3: column 2 ('l') is 'x', expected a number"), std::string::npos) << ls.str();
}

TEST(ReportHtml, SummaryKeepsTheFilesKeyOrder) {
  if (assets::uplot_js().empty()) GTEST_SKIP() << "built without report/node_modules (run scripts/install-deps.sh)";
  RunData run;
  run.title = "order";
  run.series = parse("t [s],x [m]\n0,1\n");
  run.summary = parse_summary_json("{\"scenario\": 1, \"run\": {\"ok\": true, \"b\": 1, \"a\": 2}, \"final\": 3}", "s.json");
  const auto data = embedded_data(render_report_html(run, {}));
  std::vector<std::string> keys, inner;
  for (const auto& item : data["summary"].items()) keys.push_back(item.key());
  for (const auto& item : data["summary"]["run"].items()) inner.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "run", "final"}));
  EXPECT_EQ(inner, (std::vector<std::string>{"ok", "b", "a"}));
}
