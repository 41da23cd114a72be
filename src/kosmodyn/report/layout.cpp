#include "kosmodyn/report/layout.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <tuple>

namespace kosmodyn::report {
namespace {

std::string base_name(const std::string& name) {
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(dot + 1);
}
std::string prefix_name(const std::string& name) {
  const auto dot = name.find('.');
  return dot == std::string::npos ? std::string() : name.substr(0, dot);
}
// The vector a component belongs to: "r_x" -> "r", "q_BI[2]" -> "q_BI"; "" for a scalar.
std::string vector_stem(const std::string& base) {
  if (base.size() > 3 && base.back() == ']') {
    const auto open = base.rfind('[');
    if (open != std::string::npos && open > 0) return base.substr(0, open);
  }
  if (base.size() > 2 && base[base.size() - 2] == '_') {
    const char c = base.back();
    if (c == 'x' || c == 'y' || c == 'z') return base.substr(0, base.size() - 2);
  }
  return "";
}
bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

enum class Family { kLength, kRate, kForce, kAngle, kOther };

// The paper's Fig. 3 panels (digest §3): l and l̇, the angular rates, the tension F_c, and
// (Figs. 4-6) the monitoring angles. Units decide first; names only separate tether lengths
// from other lengths (positions stay with their body).
Family family_of(const SignalInfo& s) {
  const std::string& u = s.unit;
  const std::string base = base_name(s.name);
  const bool tether_named = base == "l" || starts_with(base, "l_") || starts_with(base, "length") ||
                            starts_with(prefix_name(s.name), "tether");
  if ((u == "m" || u == "km" || u == "m/s") && tether_named) return Family::kLength;
  if (u == "1/s" || u == "rad/s" || u == "deg/s" || u == "rpm" || u == "s^-1") return Family::kRate;
  if (u == "N") return Family::kForce;
  if (u == "rad" || u == "deg") return Family::kAngle;
  return Family::kOther;
}

const char* family_title(Family f) {
  switch (f) {
    case Family::kLength: return "Tether length and speed";
    case Family::kRate: return "Spin rates";
    case Family::kForce: return "Tensions and forces";
    case Family::kAngle: return "Angles";
    case Family::kOther: break;
  }
  return "";
}

// A plot with more lines than this is split by name prefix (one plot per body or tether).
constexpr std::size_t kMaxSignalsPerPlot = 8;

}  // namespace

std::vector<PlotGroup> group_signals(const std::vector<SignalInfo>& columns) {
  std::map<Family, std::vector<std::size_t>> families;
  // Other signals: by (prefix, unit, vector stem), so a vector's components share a plot and
  // different scalars of one body and unit share another.
  using Key = std::tuple<std::string, std::string, std::string>;
  std::vector<Key> other_keys;  // first-seen order
  std::map<Key, std::vector<std::size_t>> others;
  for (std::size_t c = 1; c < columns.size(); ++c) {
    const Family f = family_of(columns[c]);
    if (f != Family::kOther) {
      families[f].push_back(c);
      continue;
    }
    const Key key{prefix_name(columns[c].name), columns[c].unit, vector_stem(base_name(columns[c].name))};
    if (!others.count(key)) other_keys.push_back(key);
    others[key].push_back(c);
  }
  std::vector<PlotGroup> groups;
  for (const Family f : {Family::kLength, Family::kRate, Family::kForce, Family::kAngle}) {
    const auto it = families.find(f);
    if (it == families.end()) continue;
    if (it->second.size() <= kMaxSignalsPerPlot) {
      groups.push_back({family_title(f), it->second});
      continue;
    }
    std::vector<std::string> prefixes;
    std::map<std::string, std::vector<std::size_t>> by_prefix;
    for (const std::size_t c : it->second) {
      const auto p = prefix_name(columns[c].name);
      if (!by_prefix.count(p)) prefixes.push_back(p);
      by_prefix[p].push_back(c);
    }
    for (const auto& p : prefixes)
      groups.push_back({std::string(family_title(f)) + (p.empty() ? "" : ": " + p), by_prefix[p]});
  }
  for (const auto& key : other_keys) {
    const auto& [prefix, unit, stem] = key;
    const std::string unit_text = unit.empty() ? "(no unit)" : "[" + unit + "]";
    std::string name = prefix;
    if (!stem.empty()) name += (name.empty() ? "" : ".") + stem;
    groups.push_back({(name.empty() ? "Signals" : name) + " " + unit_text, others[key]});
  }
  return groups;
}

std::vector<std::size_t> event_rows(const TimeSeries& ts) {
  std::vector<std::size_t> rows;
  const auto& t = ts.values.front();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool same_as_prev = i > 0 && t[i] == t[i - 1];
    const bool same_as_next = i + 1 < t.size() && t[i] == t[i + 1];
    if (same_as_prev || same_as_next) rows.push_back(i);
  }
  return rows;
}

namespace {

// Rows of the min/max thinning with a given number of buckets (see plot_rows).
std::vector<std::size_t> bucket_rows(const TimeSeries& ts, const std::vector<std::size_t>& columns,
                                     const std::vector<std::size_t>& always, std::size_t buckets) {
  const std::size_t n = ts.row_count();
  std::vector<std::size_t> rows = always;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets;
    const std::size_t hi = (b + 1) * n / buckets;
    if (lo >= hi) continue;
    rows.push_back(lo);
    for (const std::size_t c : columns) {
      const auto& v = ts.values[c];
      std::size_t imin = hi, imax = hi;
      for (std::size_t i = lo; i < hi; ++i) {
        if (std::isnan(v[i])) continue;
        if (imin == hi || v[i] < v[imin]) imin = i;
        if (imax == hi || v[i] > v[imax]) imax = i;
      }
      if (imin != hi) rows.push_back(imin);
      if (imax != hi) rows.push_back(imax);
    }
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

}  // namespace

std::vector<std::size_t> plot_rows(const TimeSeries& ts, const std::vector<std::size_t>& columns,
                                   std::size_t max_points) {
  const std::size_t n = ts.row_count();
  if (n <= max_points) {
    std::vector<std::size_t> rows(n);
    for (std::size_t i = 0; i < n; ++i) rows[i] = i;
    return rows;
  }
  std::vector<std::size_t> always = event_rows(ts);
  always.push_back(0);
  always.push_back(n - 1);
  const std::size_t used = always.size();
  const std::size_t budget = max_points > used ? max_points - used : 0;
  const std::size_t per_bucket = 2 * columns.size() + 1;  // first row + min + max of each signal
  const std::size_t buckets = std::max<std::size_t>(1, budget / per_bucket);
  auto rows = bucket_rows(ts, columns, always, buckets);
  // Signals often share their extreme rows (x and -x; a monotonic bucket's first row is its
  // minimum or maximum), leaving budget unused: retry with proportionally more buckets, a few
  // times less greedily, and keep the first that fits.
  if (rows.size() > used && rows.size() < max_points * 8 / 10) {
    std::size_t more = buckets * (max_points - used) / (rows.size() - used);
    for (int attempt = 0; attempt < 4 && more > buckets; ++attempt, more = more * 9 / 10) {
      auto finer = bucket_rows(ts, columns, always, std::min(more, n));
      if (finer.size() <= max_points) {
        rows = std::move(finer);
        break;
      }
    }
  }
  return rows;
}

std::vector<std::size_t> frame_rows(std::size_t n, std::size_t max_frames) {
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  const std::size_t stride = std::max<std::size_t>(1, (n + max_frames - 1) / std::max<std::size_t>(1, max_frames));
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

std::array<double, 2> planar_satellite_position(double l, double theta, double theta_t, double r,
                                                int k, int n) {
  const double theta_ok = 2.0 * (k - 1) * std::numbers::pi / n;  // paper eq. (2)-(3), digest §9
  return {r * std::cos(theta + theta_ok) + l * std::cos(theta_t + theta_ok),
          r * std::sin(theta + theta_ok) + l * std::sin(theta_t + theta_ok)};
}

namespace {

// The first number found under one of `keys`, searching summary.json breadth first (so a
// top-level "N" wins over a nested one). A value may also be {"value": x, ...}.
std::optional<double> find_number(const nlohmann::ordered_json& j, const std::vector<std::string>& keys) {
  std::deque<const nlohmann::ordered_json*> queue{&j};
  while (!queue.empty()) {
    const nlohmann::ordered_json* node = queue.front();
    queue.pop_front();
    if (node->is_object()) {
      for (const auto& key : keys) {
        const auto it = node->find(key);
        if (it == node->end()) continue;
        if (it->is_number()) return it->get<double>();
        if (it->is_object() && it->contains("value") && (*it)["value"].is_number())
          return (*it)["value"].get<double>();
      }
      for (const auto& item : node->items()) queue.push_back(&item.value());
    } else if (node->is_array()) {
      for (const auto& item : *node) queue.push_back(&item);
    }
  }
  return std::nullopt;
}

double length_scale(const SignalInfo& s, const std::string& where) {
  if (s.unit == "m") return 1.0;
  if (s.unit == "km") return 1000.0;
  throw InputError(where + ": signal '" + s.name + "' is in [" + s.unit + "], expected [m] or [km]");
}
double angle_scale(const SignalInfo& s, const std::string& where) {
  if (s.unit == "rad") return 1.0;
  if (s.unit == "deg") return std::numbers::pi / 180.0;
  throw InputError(where + ": signal '" + s.name + "' is in [" + s.unit + "], expected [rad] or [deg]");
}

// Position component names a recorder may use for body B: B.r_x (the report's documented
// form), B.r_I_x, and the indexed forms of the rigid_body kind's signals, B.r[0], B.r_I[0].
struct PositionScheme {
  const char* x;
  const char* y;
  const char* z;
};
constexpr PositionScheme kPositionSchemes[] = {
    {"r_x", "r_y", "r_z"}, {"r_I_x", "r_I_y", "r_I_z"}, {"r[0]", "r[1]", "r[2]"}, {"r_I[0]", "r_I[1]", "r_I[2]"}};

std::optional<Playback> playback_from_positions(const TimeSeries& ts, std::size_t max_frames) {
  // Bodies: every prefix with an x and a y position component (z optional: planar recordings).
  std::vector<std::string> names;
  std::vector<const PositionScheme*> schemes;
  for (const auto& col : ts.columns) {
    const auto dot = col.name.rfind('.', col.name.find('['));
    if (dot == std::string::npos) continue;
    const std::string body = col.name.substr(0, dot);
    const std::string comp = col.name.substr(dot + 1);
    for (const auto& scheme : kPositionSchemes) {
      if (comp != scheme.x || ts.find(body + "." + scheme.y) == TimeSeries::npos) continue;
      if (std::find(names.begin(), names.end(), body) != names.end()) break;
      names.push_back(body);
      schemes.push_back(&scheme);
      break;
    }
  }
  if (names.empty()) return std::nullopt;
  const auto hub_it = std::find(names.begin(), names.end(), "hub");
  if (hub_it != names.end()) {  // hub first
    const auto k = hub_it - names.begin();
    std::rotate(names.begin(), hub_it, hub_it + 1);
    std::rotate(schemes.begin(), schemes.begin() + k, schemes.begin() + k + 1);
  }
  const bool have_hub = names.front() == "hub";

  Playback pb;
  pb.source = "positions";
  const auto rows = frame_rows(ts.row_count(), max_frames);
  for (const auto i : rows) pb.t.push_back(ts.values[0][i]);
  bool all_planar = true;
  for (std::size_t n = 0; n < names.size(); ++n) {
    const std::string& name = names[n];
    PlaybackBody body{name, {}, {}, {}};
    const PositionScheme& sc = *schemes[n];
    const std::size_t cx = ts.find(name + "." + sc.x), cy = ts.find(name + "." + sc.y),
                      cz = ts.find(name + "." + sc.z);
    const std::string& where = ts.source;
    const double sx = length_scale(ts.columns[cx], where), sy = length_scale(ts.columns[cy], where);
    const double sz = cz == TimeSeries::npos ? 0.0 : length_scale(ts.columns[cz], where);
    for (const auto i : rows) {
      body.x.push_back(sx * ts.values[cx][i]);
      body.y.push_back(sy * ts.values[cy][i]);
      body.z.push_back(cz == TimeSeries::npos ? 0.0 : sz * ts.values[cz][i]);
      if (body.z.back() != 0.0) all_planar = false;
    }
    pb.bodies.push_back(std::move(body));
  }
  if (have_hub) {
    // Relative to the hub: the formation's shape is what the user looks at, and the hub is
    // the body every tether starts from.
    const PlaybackBody hub = pb.bodies.front();
    for (auto& b : pb.bodies)
      for (std::size_t f = 0; f < pb.t.size(); ++f) {
        b.x[f] -= hub.x[f];
        b.y[f] -= hub.y[f];
        b.z[f] -= hub.z[f];
      }
    pb.hub = 0;
    for (std::size_t b = 1; b < pb.bodies.size(); ++b) pb.tethers.push_back({0, b, {}, {}, {}});
    pb.frame = "positions relative to the hub, axes of the recorded frame";
  } else {
    pb.frame = "positions as recorded";
    pb.notes.push_back("no body named 'hub': tethers are not drawn");
  }
  pb.planar = all_planar;
  return pb;
}

std::optional<Playback> playback_from_planar_model(const TimeSeries& ts, const nlohmann::ordered_json* summary,
                                                   std::size_t max_frames) {
  const std::size_t cl = ts.find("l"), cth = ts.find("theta"), ctt = ts.find("theta_t");
  if (cl == TimeSeries::npos || cth == TimeSeries::npos || ctt == TimeSeries::npos) return std::nullopt;
  const std::string& where = ts.source;
  const double sl = length_scale(ts.columns[cl], where);
  const double sth = angle_scale(ts.columns[cth], where), stt = angle_scale(ts.columns[ctt], where);

  Playback pb;
  pb.source = "planar";
  pb.planar = true;
  pb.frame = "planar model: frame O x0 y0 at the system centre of mass (paper §2, eqs. (2)-(3))";
  int n = 3;  // the paper's formation has three satellites (paper §1)
  double r = 0.0;
  const std::optional<double> n_found =
      summary ? find_number(*summary, {"N", "n_satellites", "satellite_count", "number_of_satellites"})
              : std::nullopt;
  if (n_found && *n_found >= 1 && *n_found <= 64 && std::floor(*n_found) == *n_found)
    n = static_cast<int>(*n_found);
  else
    pb.notes.push_back("summary.json gives no satellite count N: 3 satellites assumed (paper §1)");
  const std::optional<double> r_found =
      summary ? find_number(*summary, {"hub_radius", "r_hub", "r"}) : std::nullopt;
  if (r_found && *r_found >= 0 && std::isfinite(*r_found))
    r = *r_found;
  else
    pb.notes.push_back("summary.json gives no hub radius r: tethers start at the hub centre");
  pb.hub_radius_m = r;

  const auto rows = frame_rows(ts.row_count(), max_frames);
  pb.bodies.push_back({"hub", {}, {}, {}});
  for (int k = 1; k <= n; ++k) pb.bodies.push_back({"sat" + std::to_string(k), {}, {}, {}});
  pb.hub = 0;
  for (int k = 1; k <= n; ++k) pb.tethers.push_back({0, static_cast<std::size_t>(k), {}, {}, {}});
  for (const auto i : rows) {
    const double t = ts.values[0][i];
    const double l = sl * ts.values[cl][i], th = sth * ts.values[cth][i], tt = stt * ts.values[ctt][i];
    pb.t.push_back(t);
    pb.hub_angle.push_back(th);
    pb.bodies[0].x.push_back(0.0);
    pb.bodies[0].y.push_back(0.0);
    pb.bodies[0].z.push_back(0.0);
    for (int k = 1; k <= n; ++k) {
      const auto p = planar_satellite_position(l, th, tt, r, k, n);
      auto& b = pb.bodies[static_cast<std::size_t>(k)];
      b.x.push_back(p[0]);
      b.y.push_back(p[1]);
      b.z.push_back(0.0);
      // The tether leaves the hub at its rim, at angle θ + θ_ok (paper eqs. (2)-(3), l = 0).
      const auto anchor = planar_satellite_position(0.0, th, tt, r, k, n);
      auto& tether = pb.tethers[static_cast<std::size_t>(k - 1)];
      tether.ax.push_back(anchor[0]);
      tether.ay.push_back(anchor[1]);
      tether.az.push_back(0.0);
    }
  }
  return pb;
}

}  // namespace

std::optional<Playback> extract_playback(const TimeSeries& ts, const nlohmann::ordered_json* summary,
                                         std::size_t max_frames) {
  if (auto pb = playback_from_positions(ts, max_frames)) return pb;
  return playback_from_planar_model(ts, summary, max_frames);
}

}  // namespace kosmodyn::report
