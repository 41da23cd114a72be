#include "kosmodyn/report/attitude.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/report/layout.hpp"

namespace kosmodyn::report {
namespace {

constexpr std::size_t npos = TimeSeries::npos;
constexpr const char* kXYZ[] = {"x", "y", "z"};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The column `name` when it exists with unit `unit` ("" = any unit), else npos.
std::size_t column(const TimeSeries& ts, const std::string& name, const std::string& unit = "") {
  const std::size_t c = ts.find(name);
  if (c == npos || (!unit.empty() && ts.columns[c].unit != unit)) return npos;
  return c;
}

// Appends the columns of `names` that exist (in `unit`, when given).
void add_existing(const TimeSeries& ts, std::vector<std::size_t>& out, const std::vector<std::string>& names,
                  const std::string& unit = "") {
  for (const auto& n : names)
    if (const std::size_t c = column(ts, n, unit); c != npos) out.push_back(c);
}

std::vector<std::string> components(const std::string& vec) {
  return {vec + ".x", vec + ".y", vec + ".z"};
}

// summary.json's results.<key> as an array (a run's summary nests it under "results"; a
// hand-written one may have it at the top).
const nlohmann::ordered_json* results_array(const nlohmann::ordered_json* summary, const char* key) {
  if (!summary || !summary->is_object()) return nullptr;
  for (const auto* node : {summary->contains("results") ? &(*summary)["results"] : nullptr, summary}) {
    if (node && node->is_object() && node->contains(key) && (*node)[key].is_array()) return &(*node)[key];
  }
  return nullptr;
}

std::optional<double> number_field(const nlohmann::ordered_json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  const double v = j[key].get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kRadPerSToRpm = 60.0 / (2.0 * std::numbers::pi);

AttitudePlot error_plot(const TimeSeries& ts, std::vector<std::string>& notes) {
  AttitudePlot p{"error", "Attitude error", {}, "rad", "deg", kRadToDeg, {}};
  // attitude_pd modules: <pd>.error_B.{x,y,z} [rad]
  for (const auto& col : ts.columns) {
    if (col.unit != "rad" || !ends_with(col.name, ".error_B.x")) continue;
    const std::string stem = col.name.substr(0, col.name.size() - 2);
    add_existing(ts, p.columns, components(stem), "rad");
  }
  // single-axis modules (relay, single-axis PD, tachometric): <name>.angle [rad], one dot
  for (std::size_t c = 1; c < ts.columns.size(); ++c) {
    const auto& col = ts.columns[c];
    if (col.unit == "rad" && ends_with(col.name, ".angle") && col.name.find('.') == col.name.size() - 6)
      p.columns.push_back(c);
  }
  if (p.columns.empty()) {
    add_existing(ts, p.columns, {"book_a.roll", "book_a.yaw", "book_a.pitch"}, "rad");
    if (!p.columns.empty()) {
      p.title = "Attitude angles (book sequence a: roll, yaw, pitch)";
      notes.push_back("no attitude-control module records an error: the book's angles are shown instead");
    }
  }
  return p;
}

AttitudePlot wheel_speed_plot(const TimeSeries& ts, const std::vector<std::string>& wheels,
                              const nlohmann::ordered_json* summary, std::vector<std::string>& notes) {
  AttitudePlot p{"wheel_speeds", "Wheel speeds", {}, "rad/s", "rpm", kRadPerSToRpm, {}};
  for (const auto& w : wheels) add_existing(ts, p.columns, {w + ".Omega"});
  const auto* listed = results_array(summary, "wheels");
  if (!listed && !wheels.empty()) notes.push_back("summary.json lists no wheels: no speed limits drawn");
  for (std::size_t i = 0; listed && i < p.columns.size(); ++i) {
    const std::string& name = ts.columns[p.columns[i]].name;
    const std::string wheel = name.substr(0, name.size() - std::string(".Omega").size());
    if (ts.columns[p.columns[i]].unit != "rad/s") continue;  // the limit is in rad/s
    for (const auto& w : *listed) {
      if (!w.is_object() || !w.contains("name") || w["name"] != wheel) continue;
      if (const auto lim = number_field(w, "speed_limit_rad_s"); lim && *lim > 0) {
        p.limits.push_back({*lim, wheel, i});
        p.limits.push_back({-*lim, wheel, i});
      }
    }
  }
  return p;
}

std::optional<AttitudePlayback> attitude_playback(const TimeSeries& ts, std::size_t max_frames) {
  std::size_t cq[4];
  for (int i = 0; i < 4; ++i)
    if ((cq[i] = column(ts, "q_BI.q" + std::to_string(i))) == npos) return std::nullopt;
  auto vec_columns = [&](const std::string& stem, const std::string& unit, std::size_t (&c)[3]) {
    for (int i = 0; i < 3; ++i)
      if ((c[i] = column(ts, stem + "." + kXYZ[i], unit)) == npos) return false;
    return true;
  };
  std::size_t ch[3], cs[3], cr[3];
  const bool have_h = vec_columns("h_wheels_B", "N m s", ch);
  const bool have_sun = vec_columns("sun_B", "", cs);
  const bool have_r = vec_columns("r_I", "m", cr);

  AttitudePlayback pb;
  const char* axis_names[] = {"body x", "body y", "body z"};
  for (const char* n : axis_names) pb.arrows.push_back({n, "axis", {}, {}, {}});
  if (have_h) pb.arrows.push_back({"h_wheels", "momentum", {}, {}, {}});
  if (have_sun) pb.arrows.push_back({"Sun", "direction", {}, {}, {}});
  if (have_r) pb.arrows.push_back({"nadir", "direction", {}, {}, {}});
  bool sun_seen = false;
  const double nan = std::nan("");
  auto push = [](AttitudeArrow& a, const math::Vec3& v) {
    a.x.push_back(v.x());
    a.y.push_back(v.y());
    a.z.push_back(v.z());
  };
  auto read3 = [&](const std::size_t (&c)[3], std::size_t row) {
    return math::Vec3(ts.values[c[0]][row], ts.values[c[1]][row], ts.values[c[2]][row]);
  };
  for (const std::size_t row : frame_rows(ts.row_count(), max_frames)) {
    pb.t.push_back(ts.values[0][row]);
    const math::Quat q(ts.values[cq[0]][row], ts.values[cq[1]][row], ts.values[cq[2]][row], ts.values[cq[3]][row]);
    const bool q_ok = q.allFinite() && q.norm() > 0.0;
    // C_BI takes inertial components to body components (math/rotation.hpp); its rows are the
    // body axes in inertial components, and C_BI^T carries a body-frame vector to inertial.
    const math::Mat3 C_BI = q_ok ? math::dcm_from_quat(math::quat_normalized(q)) : math::Mat3::Constant(nan);
    std::size_t k = 0;
    for (int i = 0; i < 3; ++i) push(pb.arrows[k++], C_BI.row(i).transpose());
    if (have_h) {
      const math::Vec3 h_I = C_BI.transpose() * read3(ch, row);
      push(pb.arrows[k++], h_I);
      if (h_I.allFinite()) pb.max_momentum_N_m_s = std::max(pb.max_momentum_N_m_s, h_I.norm());
    }
    if (have_sun) {
      const math::Vec3 s_B = read3(cs, row);
      const bool ok = s_B.allFinite() && s_B.norm() > 0.0;
      sun_seen = sun_seen || ok;
      push(pb.arrows[k++], ok ? math::Vec3(C_BI.transpose() * s_B.normalized()) : math::Vec3::Constant(nan));
    }
    if (have_r) {
      const math::Vec3 r_I = read3(cr, row);
      push(pb.arrows[k++], r_I.allFinite() && r_I.norm() > 0.0 ? math::Vec3(-r_I.normalized()) : math::Vec3::Constant(nan));
    }
  }
  if (have_sun && !sun_seen) pb.notes.push_back("sun_B is zero throughout (no Sun model in this run): no Sun arrow");
  if (!have_h) pb.notes.push_back("no h_wheels_B recorded: no momentum arrow");
  return pb;
}

std::vector<PhasePlane> phase_planes(const TimeSeries& ts, const nlohmann::ordered_json* summary,
                                     std::vector<std::string>& notes) {
  std::vector<PhasePlane> out;
  const auto* relays = results_array(summary, "relays");
  if (!relays) return out;
  for (const auto& r : *relays) {
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string()) continue;
    const std::string name = r["name"].get<std::string>();
    const auto k1 = number_field(r, "k1"), k2 = number_field(r, "k2_s");
    const auto on = number_field(r, "sigma_on"), off = number_field(r, "sigma_off");
    const std::size_t ca = column(ts, name + ".angle", "rad"), cr = column(ts, name + ".rate", "rad/s");
    if (!k1 || !k2 || !on || !off) {
      notes.push_back("relay " + name + ": summary.json lacks k1, k2_s, sigma_on or sigma_off: no phase plane");
      continue;
    }
    if (ca == npos || cr == npos) {
      notes.push_back("relay " + name + ": no " + name + ".angle [rad] and " + name + ".rate [rad/s] recorded: no phase plane");
      continue;
    }
    PhasePlane pp{name, *k1, *k2, *on, *off, ca, cr, {}, {}, {}};
    if (r.contains("predicted_cycle") && r["predicted_cycle"].is_object()) {
      const auto& c = r["predicted_cycle"];
      try {
        pp.predicted_phi_rad = c.at("phi_rad").get<std::vector<double>>();
        pp.predicted_rate_rad_s = c.at("rate_rad_s").get<std::vector<double>>();
        pp.predicted_label = c.at("label").get<std::string>();
        pp.predicted_period_s = c.at("period_s").get<double>();
      } catch (const nlohmann::json::exception&) {
        pp.predicted_phi_rad.clear();
        pp.predicted_rate_rad_s.clear();
        notes.push_back("relay " + name + ": summary.json's predicted_cycle is incomplete: not drawn");
      }
      if (pp.predicted_phi_rad.size() != pp.predicted_rate_rad_s.size()) {
        pp.predicted_phi_rad.clear();
        pp.predicted_rate_rad_s.clear();
      }
    }
    out.push_back(std::move(pp));
  }
  return out;
}

// The envelopes of results.distributions (written by the spacecraft kind when a distribution reads
// the wheel speeds). A malformed entry is skipped with a note.
std::vector<EnvelopeView> envelope_views(const nlohmann::ordered_json* summary, std::vector<std::string>& notes) {
  std::vector<EnvelopeView> out;
  const auto* dists = results_array(summary, "distributions");
  if (!dists) return out;
  for (const auto& d : *dists) {
    if (!d.is_object() || !d.contains("name") || !d["name"].is_string()) continue;
    const std::string name = d["name"].get<std::string>();
    for (const auto& [key, which] : {std::pair{"envelope_all_wheels", "all wheels"}, std::pair{"envelope_working_wheels", "working wheels"}}) {
      if (!d.contains(key)) continue;
      const auto& e = d[key];
      EnvelopeView v{name, which, 0, {}, {}, {}, 0.0, 0.0};
      try {
        v.working_wheels = e.at("working_wheels").get<std::size_t>();
        for (const auto& p : e.at("vertices_B_N_m_s")) v.vertices_B.push_back({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
        for (const auto& f : e.at("face_vertices")) v.faces.push_back(f.get<std::vector<int>>());
        v.support = e.at("face_support_N_m_s").get<std::vector<double>>();
        v.inscribed = e.at("inscribed_radius_N_m_s").get<double>();
        v.circumscribed = e.at("circumscribed_radius_N_m_s").get<double>();
      } catch (const nlohmann::json::exception&) {
        notes.push_back("distribution " + name + ": summary.json's " + key + " is incomplete: no envelope view");
        continue;
      }
      bool ok = v.support.size() == v.faces.size() && !v.faces.empty();
      for (const auto& f : v.faces)
        for (int i : f) ok = ok && i >= 0 && static_cast<std::size_t>(i) < v.vertices_B.size();
      if (!ok) {
        notes.push_back("distribution " + name + ": summary.json's " + key + " has faces that do not match its vertices: no envelope view");
        continue;
      }
      out.push_back(std::move(v));
    }
    // the working envelope is drawn only when it differs (a wheel failed)
    if (out.size() >= 2 && out[out.size() - 1].distribution == name && out[out.size() - 2].distribution == name &&
        out.back().working_wheels == out[out.size() - 2].working_wheels)
      out.pop_back();
  }
  return out;
}

}  // namespace

bool is_spacecraft_run(const TimeSeries& ts, const nlohmann::ordered_json* summary, std::string* why) {
  if (summary && summary->is_object()) {
    const auto kind_is_spacecraft = [](const nlohmann::ordered_json& j) {
      return j.is_object() && j.contains("kind") && j["kind"] == "spacecraft";
    };
    if ((summary->contains("scenario") && kind_is_spacecraft((*summary)["scenario"])) || kind_is_spacecraft(*summary)) {
      if (why) *why = "summary.json: scenario kind spacecraft";
      return true;
    }
  }
  if (ts.find("q_BI.q0") != npos && ts.find("h_wheels_B.x") != npos) {
    if (why) *why = "signals q_BI.q0 and h_wheels_B.x";
    return true;
  }
  return false;
}

std::vector<std::string> wheel_names(const TimeSeries& ts) {
  std::vector<std::string> out;
  for (const auto& col : ts.columns) {
    if (!ends_with(col.name, ".Omega")) continue;
    const std::string prefix = col.name.substr(0, col.name.size() - 6);
    if (!prefix.empty() && ts.find(prefix + ".mode") != npos) out.push_back(prefix);
  }
  return out;
}

std::optional<AttitudeSection> extract_attitude(const TimeSeries& ts, const nlohmann::ordered_json* summary,
                                                std::size_t max_frames) {
  AttitudeSection s;
  if (!is_spacecraft_run(ts, summary, &s.detected_by)) return std::nullopt;
  s.wheels = wheel_names(ts);
  if (!summary) s.notes.push_back("no summary.json: no wheel speed limits and no relay phase planes");

  std::vector<AttitudePlot> plots;
  plots.push_back(error_plot(ts, s.notes));
  {
    AttitudePlot p{"rates", "Body rates w_B", {}, "rad/s", "deg/s", kRadToDeg, {}};
    add_existing(ts, p.columns, components("w_B"));
    plots.push_back(std::move(p));
  }
  plots.push_back(wheel_speed_plot(ts, s.wheels, summary, s.notes));
  {
    AttitudePlot p{"wheel_torques", "Wheel torques on the body", {}, "", "", 1.0, {}};
    for (const auto& w : s.wheels) add_existing(ts, p.columns, {w + ".torque"});
    plots.push_back(std::move(p));
  }
  {
    AttitudePlot p{"momentum", "Angular momentum: wheels (body axes), total (inertial)", {}, "", "", 1.0, {}};
    add_existing(ts, p.columns, components("h_wheels_B"));
    add_existing(ts, p.columns, components("H_I"));
    add_existing(ts, p.columns, {"H.norm"});
    plots.push_back(std::move(p));
  }
  {
    // wheel_distribution with wheel_speeds: how far the working wheels' momentum is from the
    // boundary of their momentum envelope (it drops at a wheel failure: the envelope shrinks)
    AttitudePlot p{"envelope_margin", "Wheel momentum: distance to the envelope boundary", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".envelope_margin")) p.columns.push_back(c);
    plots.push_back(std::move(p));
  }
  {
    AttitudePlot p{"power", "Power", {}, "", "", 1.0, {}};
    add_existing(ts, p.columns, {"power"});
    for (const auto& w : s.wheels) add_existing(ts, p.columns, {w + ".power"});
    plots.push_back(std::move(p));
  }
  {
    // momentum unloading (issue 16): the wheels' stored momentum per body axis with each jet
    // unloading module's on (H_p) and off (H_0) levels, the modules' activity, and the dipoles
    // of the magnetorquers (what acts) and of the modules that command them
    AttitudePlot u{"unloading", "Stored momentum h_wheels_B with the unloading levels H_p, H_0", {}, "", "", 1.0, {}};
    add_existing(ts, u.columns, components("h_wheels_B"));
    if (const auto* listed = results_array(summary, "unloading"); listed && u.columns.size() == 3) {
      for (const auto& mod : *listed) {
        if (!mod.is_object() || !mod.contains("on_level_Nms") || !mod.contains("off_level_Nms")) continue;
        const std::string name = mod.contains("name") && mod["name"].is_string() ? mod["name"].get<std::string>() : "unloading";
        for (std::size_t i = 0; i < 3; ++i) {
          const auto& on = mod["on_level_Nms"];
          const auto& off = mod["off_level_Nms"];
          if (!on.is_array() || !off.is_array() || on.size() != 3 || off.size() != 3 || !on[i].is_number() || !off[i].is_number()) continue;
          for (const double sign : {1.0, -1.0}) {
            u.limits.push_back({sign * on[i].get<double>(), name + " H_p", i});
            u.limits.push_back({sign * off[i].get<double>(), name + " H_0", i});
          }
        }
      }
    }
    if (!u.limits.empty()) plots.push_back(std::move(u));
    AttitudePlot act{"unloading_active", "Unloading active (1: on)", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".active") && ts.columns[c].unit == "1") act.columns.push_back(c);
    plots.push_back(std::move(act));
    AttitudePlot d{"dipoles", "Magnetic dipoles: acting (magnetorquers) and commanded", {}, "", "", 1.0, {}};
    add_existing(ts, d.columns, components("dipole.magnetorquers_B"));
    for (std::size_t c = 0; c < ts.columns.size(); ++c) {
      const std::string& n = ts.columns[c].name;
      if (n.size() > 11 && (ends_with(n, ".dipole_B.x") || ends_with(n, ".dipole_B.y") || ends_with(n, ".dipole_B.z")) &&
          n.rfind("dipole.", 0) != 0)
        d.columns.push_back(c);
    }
    plots.push_back(std::move(d));
  }
  {
    // ---- unloading modules (issue 16, three_magnet, gravity_unloading; also magnetic_unloading and
    // meteor_relay): the modules whose levels are scalars. On |k| (three_magnet with trigger
    // total_momentum, magnetic_unloading with hysteresis): |H_I| = |J w + H| with H_p, H_0;
    // meteor_relay's levels are on H_x and H_z; the gravity-gradient manoeuvre's commanded pitch
    // offset beside the body's pitch in F_orb-A and the pitch wheel's momentum it dumps
    const auto* listed = results_array(summary, "unloading");
    AttitudePlot k{"unloading_total", "Total momentum |J w + H| with the unloading levels on |k|", {}, "", "", 1.0, {}};
    add_existing(ts, k.columns, {"H.norm"});
    AttitudePlot meteor{"unloading_meteor", "Stored momentum H_x, H_z with the Meteor relay's levels H_p, H_0", {}, "", "", 1.0, {}};
    add_existing(ts, meteor.columns, {"h_wheels_B.x", "h_wheels_B.z"});
    if (listed) {
      for (const auto& mod : *listed) {
        if (!mod.is_object() || !mod.contains("kind") || !mod["kind"].is_string()) continue;
        if (!mod.contains("on_level_Nms") || !mod["on_level_Nms"].is_number() || !mod["off_level_Nms"].is_number()) continue;
        const std::string kind = mod["kind"].get<std::string>();
        const std::string name = mod.contains("name") && mod["name"].is_string() ? mod["name"].get<std::string>() : kind;
        const double on = mod["on_level_Nms"].get<double>(), off = mod["off_level_Nms"].get<double>();
        const bool on_k = kind == "cross_product" || (kind == "three_magnet" && mod.value("trigger", "") == "total_momentum");
        if (on_k && k.columns.size() == 1) {
          k.limits.push_back({on, name + " H_p", 0});
          k.limits.push_back({off, name + " H_0", 0});
        }
        if (kind == "meteor" && meteor.columns.size() == 2) {
          for (std::size_t i = 0; i < 2; ++i)
            for (const double sign : {1.0, -1.0}) {
              meteor.limits.push_back({sign * on, name + " H_p", i});
              meteor.limits.push_back({sign * off, name + " H_0", i});
            }
        }
      }
    }
    if (!k.limits.empty()) plots.push_back(std::move(k));
    if (!meteor.limits.empty()) plots.push_back(std::move(meteor));
    AttitudePlot modes{"unloading_modes", "Three-magnet mode (0 detumbling, 1 unloading), gravity manoeuvre phase (1 turn, 2 hold, 3 back)", {}, "", "", 1.0, {}};
    if (listed)  // the listed modules' own mode or phase (a wheel's `.mode` is not one)
      for (const auto& mod : *listed) {
        if (!mod.is_object() || !mod.contains("name") || !mod["name"].is_string()) continue;
        const std::string kind = mod.value("kind", "");
        if (kind == "three_magnet") add_existing(ts, modes.columns, {mod["name"].get<std::string>() + ".mode"});
        if (kind == "gravity_gradient") add_existing(ts, modes.columns, {mod["name"].get<std::string>() + ".phase"});
      }
    plots.push_back(std::move(modes));
    AttitudePlot gg{"gravity_unloading", "Gravity-gradient unloading: commanded pitch offset and the body's pitch (F_orb-A)", {}, "rad", "deg", kRadToDeg, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".offset.z") && ts.columns[c].unit == "rad") gg.columns.push_back(c);
    if (!gg.columns.empty()) {
      add_existing(ts, gg.columns, {"book_a.pitch"});
      plots.push_back(std::move(gg));
      AttitudePlot hz{"gravity_unloading_momentum", "Pitch wheel momentum h_wheels_B.z during the manoeuvre", {}, "", "", 1.0, {}};
      add_existing(ts, hz.columns, {"h_wheels_B.z"});
      plots.push_back(std::move(hz));
    }
  }
  {
    // ---- axis hand-over (issue 16, F18): each axis_select's mode per body axis (a column
    // <name>.selected[i]: 1 while the secondary loop, e.g. the jet relay of closed-loop unloading,
    // holds the axis) and, with it, the relays' angles with their dead band +-sigma_on/k1
    AttitudePlot mode{"axis_handover", "Axis hand-over per body axis (1: handed to the secondary loop, e.g. the jets)", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c) {
      const std::string& n = ts.columns[c].name;
      if (ts.columns[c].unit == "1" && (ends_with(n, ".selected[0]") || ends_with(n, ".selected[1]") || ends_with(n, ".selected[2]")))
        mode.columns.push_back(c);
    }
    if (!mode.columns.empty()) {
      plots.push_back(std::move(mode));
      AttitudePlot band{"handover_attitude", "Relay channels' attitude error with the dead band +-sigma_on/k1", {}, "rad", "deg", kRadToDeg, {}};
      if (const auto* relays = results_array(summary, "relays"))
        for (const auto& r : *relays) {
          if (!r.is_object() || !r.contains("name") || !r["name"].is_string()) continue;
          const auto k1 = number_field(r, "k1"), on = number_field(r, "sigma_on");
          const std::string name = r["name"].get<std::string>();
          const std::size_t c = column(ts, name + ".angle", "rad");
          if (!k1 || !on || c == npos || !(*k1 > 0)) continue;
          band.columns.push_back(c);
          for (const double sign : {1.0, -1.0}) band.limits.push_back({sign * *on / *k1, name + " dead band", band.columns.size() - 1});
        }
      if (!band.columns.empty()) plots.push_back(std::move(band));
    }
  }
  {
    // ---- earth acquisition (issue 13): each earth_acquisition module's mode (a column <name>.mode with
    // a <name>.nadir_error beside it: a wheel's .mode has none) and its measured Sun and nadir errors
    AttitudePlot modes{"acquisition_mode", "Earth acquisition mode (0 rate damping, 1 Sun search, 2 Sun pointing, 3 Earth search, 4 nadir hold)", {}, "", "", 1.0, {}};
    AttitudePlot errors{"acquisition_errors", "Earth acquisition: measured Sun and nadir errors (0 while not valid)", {}, "rad", "deg", kRadToDeg, {}};
    for (const auto& col : ts.columns) {
      if (!ends_with(col.name, ".nadir_error")) continue;
      const std::string prefix = col.name.substr(0, col.name.size() - 12);
      if (prefix.empty() || ts.find(prefix + ".mode") == npos) continue;
      add_existing(ts, modes.columns, {prefix + ".mode"});
      add_existing(ts, errors.columns, {prefix + ".sun_error", prefix + ".nadir_error"});
    }
    if (!modes.columns.empty()) {
      plots.push_back(std::move(modes));
      plots.push_back(std::move(errors));
    }
    // ---- yaw from the Sun in nadir hold (issue 13): the yaw error in use and the Sun-nadir angle
    // that gates it, and the source (1 Sun, 2 gyro hold)
    AttitudePlot yaw{"acquisition_yaw", "Nadir hold yaw from the Sun: yaw error in use and measured Sun-nadir angle (0 while not valid)", {}, "rad", "deg", kRadToDeg, {}};
    AttitudePlot source{"acquisition_yaw_source", "Nadir hold yaw source (0 off, 1 Sun sensor, 2 gyro hold)", {}, "", "", 1.0, {}};
    for (const auto& col : ts.columns) {
      if (!ends_with(col.name, ".yaw_source")) continue;
      const std::string prefix = col.name.substr(0, col.name.size() - 11);
      add_existing(ts, yaw.columns, {prefix + ".yaw_error", prefix + ".sun_nadir_angle"});
      add_existing(ts, source.columns, {prefix + ".yaw_source"});
    }
    if (!yaw.columns.empty()) {
      plots.push_back(std::move(yaw));
      plots.push_back(std::move(source));
    }
  }
  {
    // ---- sun coordinator (issue 13, S9): each sun_coordinator (a column <name>.tracking_error with a
    // <name>.gimbal[0] beside it): its mode, its gimbal angles and its tracking error against the
    // book's 1' (§1.6 L665)
    AttitudePlot modes{"sun_coordinator_mode", "Sun coordinator mode (0 search, 1 capture, 2 track, 3 hold)", {}, "", "", 1.0, {}};
    AttitudePlot gimbal{"sun_coordinator_gimbal", "Sun coordinator gimbal angles (outer, inner)", {}, "rad", "deg", kRadToDeg, {}};
    AttitudePlot error{"sun_coordinator_error",
                       "Sun coordinator tracking error (the measured direction while valid, else the line of sight) against 1 arcmin",
                       {}, "rad", "arcmin", 60.0 * kRadToDeg, {}};
    for (const auto& col : ts.columns) {
      if (!ends_with(col.name, ".tracking_error")) continue;
      const std::string prefix = col.name.substr(0, col.name.size() - std::string(".tracking_error").size());
      if (prefix.empty() || ts.find(prefix + ".gimbal[0]") == npos) continue;
      add_existing(ts, modes.columns, {prefix + ".mode"});
      add_existing(ts, gimbal.columns, {prefix + ".gimbal[0]", prefix + ".gimbal[1]"});
      add_existing(ts, error.columns, {col.name});
      error.limits.push_back({1.0 / 60.0 / kRadToDeg, prefix + " 1'", error.columns.size() - 1});
    }
    if (!error.columns.empty()) {
      plots.push_back(std::move(modes));
      plots.push_back(std::move(gimbal));
      plots.push_back(std::move(error));
    }
  }
  {
    // jets (issue 14): their torque on the body, and the propellant left in each tank
    AttitudePlot p{"jet_torque", "Jet torque on the body", {}, "", "", 1.0, {}};
    add_existing(ts, p.columns, components("torque.jets_B"));
    plots.push_back(std::move(p));
    AttitudePlot f{"propellant", "Propellant", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".propellant")) f.columns.push_back(c);
    plots.push_back(std::move(f));
  }
  {
    // control moment gyros (issue 15): each CMG's gimbal angle and latched rate (a CMG is a column
    // <name>.angle with a <name>.momentum_B.x beside it: a relay records .angle and .rate too), every
    // steering module's singularity measure det(A A^T), the CMGs' momentum and their torque -dh/dt
    std::vector<std::string> cmgs;
    for (const auto& col : ts.columns) {
      if (!ends_with(col.name, ".angle") || col.unit != "rad") continue;
      const std::string n = col.name.substr(0, col.name.size() - std::string(".angle").size());
      if (ts.find(n + ".momentum_B.x") != npos) cmgs.push_back(n);
    }
    AttitudePlot a{"cmg_angles", "CMG gimbal angles", {}, "rad", "deg", kRadToDeg, {}};
    AttitudePlot r{"cmg_rates", "CMG gimbal rates (latched)", {}, "rad/s", "deg/s", kRadToDeg, {}};
    for (const auto& n : cmgs) {
      add_existing(ts, a.columns, {n + ".angle"}, "rad");
      add_existing(ts, r.columns, {n + ".rate"}, "rad/s");
    }
    plots.push_back(std::move(a));
    plots.push_back(std::move(r));
    AttitudePlot d{"cmg_singularity", "CMG singularity measure det(A A^T) (0: singular)", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".gram_determinant")) d.columns.push_back(c);
    plots.push_back(std::move(d));
    AttitudePlot h{"cmg_momentum", "CMG momentum h_cmg_B and torque on the body -dh/dt", {}, "", "", 1.0, {}};
    add_existing(ts, h.columns, components("h_cmg_B"));
    add_existing(ts, h.columns, components("torque.cmgs_B"));
    plots.push_back(std::move(h));
    // ---- rotor suspension (issue 15, G17/G18): each suspended rotor's tilt relative to its gimbal
    AttitudePlot tilt{"cmg_rotor_tilt", "CMG rotor tilt relative to the gimbal (alpha1 about h, alpha2 about g x h)", {}, "rad", "mrad", 1e3, {}};
    for (const auto& n : cmgs) add_existing(ts, tilt.columns, {n + ".tilt_gimbal", n + ".tilt_sensitivity"}, "rad");
    plots.push_back(std::move(tilt));
  }
  {
    // ---- DGCMG / VSCMG steering (issue 15): each double gimbal's inner angle with the lock guard's limit
    // (results.cmg_steering[].inner_limit_rad) and the lock at +-90 deg; each DGCMG steering module's lock
    // measure min |cos gamma| and its lock_limited flag; each vscmg module's singularity measure delta
    // (its .determinant) and wheel weight W_s; every variable-speed rotor's speed
    AttitudePlot in{"dgcmg_inner_angles", "DGCMG inner gimbal angles, the lock guard's limit and the lock (+-90 deg)", {}, "rad", "deg", kRadToDeg, {}};
    AttitudePlot lk{"dgcmg_lock", "DGCMG lock measure min |cos inner| (0: locked) and the lock guard's flag", {}, "", "", 1.0, {}};
    AttitudePlot vs{"vscmg_singularity", "VSCMG singularity measure delta = det(D D^T)/G^6 and wheel weight W_s = W_s0 exp(-mu delta)", {}, "", "", 1.0, {}};
    AttitudePlot om{"vscmg_rotor_speeds", "CMG rotor speeds", {}, "rad/s", "rpm", kRadPerSToRpm, {}};
    const auto* steering = results_array(summary, "cmg_steering");
    for (const auto& col : ts.columns) {
      if (ends_with(col.name, ".inner_angle") && col.unit == "rad") {
        const std::string n = col.name.substr(0, col.name.size() - std::string(".inner_angle").size());
        const std::size_t series = in.columns.size();
        add_existing(ts, in.columns, {col.name});
        for (const auto& st : steering ? *steering : nlohmann::ordered_json::array()) {
          const auto lim = number_field(st, "inner_limit_rad");
          if (!lim || !(*lim > 0) || !st.contains("cmgs") || !st["cmgs"].is_array()) continue;
          for (const auto& cn : st["cmgs"])
            if (cn.is_string() && cn.get<std::string>() == n) {
              in.limits.push_back({*lim, n + " limit", series});
              in.limits.push_back({-*lim, n + " limit", series});
            }
        }
        in.limits.push_back({std::numbers::pi / 2, n + " lock", series});
        in.limits.push_back({-std::numbers::pi / 2, n + " lock", series});
      }
      if (ends_with(col.name, ".rotor_speed") && col.unit == "rad/s") add_existing(ts, om.columns, {col.name});
      if (ends_with(col.name, ".lock_measure")) {
        const std::string n = col.name.substr(0, col.name.size() - std::string(".lock_measure").size());
        add_existing(ts, lk.columns, {col.name, n + ".lock_limited"});
      }
      if (ends_with(col.name, ".wheel_weight")) {
        const std::string n = col.name.substr(0, col.name.size() - std::string(".wheel_weight").size());
        add_existing(ts, vs.columns, {n + ".determinant", col.name});
      }
    }
    plots.push_back(std::move(in));
    plots.push_back(std::move(lk));
    plots.push_back(std::move(vs));
    plots.push_back(std::move(om));
  }
  {
    // ---- solar arrays (issue 16): each array's angle against the Sun's angle about its axis (theta*),
    // the misalignment, and the power (an array is a column <name>.ideal_angle)
    std::vector<std::string> arrays;
    for (const auto& col : ts.columns)
      if (ends_with(col.name, ".ideal_angle")) arrays.push_back(col.name.substr(0, col.name.size() - std::string(".ideal_angle").size()));
    AttitudePlot a{"solar_array_angles", "Solar-array angle and the Sun's angle about the array axis", {}, "rad", "deg", kRadToDeg, {}};
    AttitudePlot e{"solar_array_misalignment", "Solar-array misalignment (Sun from the normal, about the axis) and Sun angle", {}, "rad", "deg",
                   kRadToDeg, {}};
    AttitudePlot w{"solar_array_power", "Solar-array power", {}, "W", "W", 1.0, {}};
    for (const auto& n : arrays) {
      add_existing(ts, a.columns, {n + ".angle", n + ".ideal_angle"}, "rad");
      add_existing(ts, e.columns, {n + ".misalignment", n + ".sun_angle"}, "rad");
      add_existing(ts, w.columns, {n + ".power"}, "W");
    }
    plots.push_back(std::move(a));
    plots.push_back(std::move(e));
    plots.push_back(std::move(w));
  }
  // estimators (issue 13): the error against the truth beside +-3 sigma, per MEKF
  for (std::size_t c = 0; c < ts.columns.size(); ++c) {
    const std::string& n = ts.columns[c].name;
    if (!ends_with(n, ".attitude_error_B.x")) continue;
    const std::string est = n.substr(0, n.size() - std::string(".attitude_error_B.x").size());
    AttitudePlot p{"estimation_" + est, "Estimation error of " + est + " against the truth, with +-3 sigma", {}, "rad", "arcsec",
                   180.0 / 3.14159265358979323846 * 3600.0, {}};
    add_existing(ts, p.columns, components(est + ".attitude_error_B"), "rad");
    add_existing(ts, p.columns, components(est + ".three_sigma_B"), "rad");
    add_existing(ts, p.columns, components(est + ".minus_three_sigma_B"), "rad");
    plots.push_back(std::move(p));
  }
  // sensors (issue 13): each rate gyro's output against the true rate, and every validity flag
  for (std::size_t c = 0; c < ts.columns.size(); ++c) {
    const std::string& n = ts.columns[c].name;
    if (!ends_with(n, ".rate_B.x") || n == "w_B.x") continue;
    const std::string g = n.substr(0, n.size() - std::string(".rate_B.x").size());
    if (ts.find(g + ".valid") == npos) continue;  // a sensor's (it has a validity flag), not a module's
    AttitudePlot p{"sensor_" + g, "Rate sensor " + g + " against the true rate", {}, "rad/s", "deg/s", kRadToDeg, {}};
    add_existing(ts, p.columns, components(n.substr(0, n.size() - 2)), "rad/s");
    add_existing(ts, p.columns, components("w_B"), "rad/s");
    plots.push_back(std::move(p));
  }
  {
    AttitudePlot p{"validity", "Sensor and estimator validity (1 valid)", {}, "", "", 1.0, {}};
    for (std::size_t c = 0; c < ts.columns.size(); ++c)
      if (ends_with(ts.columns[c].name, ".valid")) p.columns.push_back(c);
    plots.push_back(std::move(p));
  }
  for (auto& p : plots)
    if (!p.columns.empty()) s.plots.push_back(std::move(p));

  s.playback = attitude_playback(ts, max_frames);
  if (!s.playback) s.notes.push_back("no q_BI.q0 ... q_BI.q3 recorded: no attitude playback");
  s.phase_planes = phase_planes(ts, summary, s.notes);
  s.envelopes = envelope_views(summary, s.notes);
  s.cmg_envelopes = cmg_envelope_views(ts, summary, s.notes);  // ---- CMG envelope (issue 15)
  return s;
}

}  // namespace kosmodyn::report
