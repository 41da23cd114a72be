#pragma once
// What the report shows, decided from the recorded signals alone: which signals share a plot,
// which rows a plot keeps when the series is long, and the formation playback.
#include <array>
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/report/timeseries.hpp"

namespace kosmodyn::report {

/// Signals drawn in one plot (column indices into TimeSeries::columns, never 0 = time).
struct PlotGroup {
  std::string title;
  std::vector<std::size_t> columns;
};

/// Groups the signals the way the paper's Fig. 3 does (paper digest §3): tether length and
/// speed; spin rates; tensions and forces; angles. Every other signal is grouped by its name's
/// prefix (the text before the first dot) and its unit. A family with many members is split by
/// prefix so that no plot becomes unreadable.
std::vector<PlotGroup> group_signals(const std::vector<SignalInfo>& columns);

/// Rows that sit at an event: rows whose time equals the time of the row before or after (the
/// recorder writes both sides of a discontinuity at the same t).
std::vector<std::size_t> event_rows(const TimeSeries& ts);

/// Rows a plot of `columns` keeps: all rows when there are at most `max_points`; otherwise the
/// first and last row, every event row, and per bucket of consecutive rows its first row plus
/// the rows where each signal has its minimum and maximum (so no peak is lost).
std::vector<std::size_t> plot_rows(const TimeSeries& ts, const std::vector<std::size_t>& columns,
                                   std::size_t max_points);

/// Rows used as playback frames: at most about `max_frames`, evenly spaced in row number, plus
/// the last row.
std::vector<std::size_t> frame_rows(std::size_t n, std::size_t max_frames);

/// One body drawn in the playback; positions in metres, one entry per frame.
struct PlaybackBody {
  std::string name;
  std::vector<double> x, y, z;
};

/// One tether: from an anchor to a body. Without its own anchor arrays it starts at the
/// centre of body `from_body`.
struct PlaybackTether {
  std::size_t from_body = 0;
  std::size_t to_body = 0;
  std::vector<double> ax, ay, az;  ///< anchor positions per frame (hub rim in the planar model)
};

/// The formation over time, for the slider-driven scene.
struct Playback {
  std::string source;          ///< "planar" (from l, theta, theta_t) or "positions" (<body>.r_x ...)
  std::string frame;           ///< words for the caption: which origin and axes
  bool planar = false;         ///< all motion in the x-y plane
  std::vector<double> t;       ///< frame times [s]
  std::vector<PlaybackBody> bodies;
  std::vector<PlaybackTether> tethers;
  std::optional<std::size_t> hub;   ///< index of the hub among bodies
  double hub_radius_m = 0.0;        ///< drawn hub size (0 = a dot)
  std::vector<double> hub_angle;    ///< hub rotation angle per frame [rad] (planar model only)
  std::vector<std::string> notes;   ///< assumptions the caption must state
};

/// Satellite positions of the planar model, paper eqs. (2)-(3) with the digest's §9 correction
/// θ_ok = 2(k−1)π/N: r_k = r (cos(θ+θ_ok), sin(θ+θ_ok)) + l (cos(θ_t+θ_ok), sin(θ_t+θ_ok)),
/// in the frame centred at the system CM (which is the hub's CM in the symmetric model).
std::array<double, 2> planar_satellite_position(double l, double theta, double theta_t, double r,
                                                int k, int n);

/// Builds the playback, or nothing when the series holds neither body positions nor the
/// planar model's l, theta, theta_t. `summary` (may be null) gives N and the hub radius r for
/// the planar model. At most `max_frames` frames, evenly spaced in row number.
std::optional<Playback> extract_playback(const TimeSeries& ts, const nlohmann::ordered_json* summary,
                                         std::size_t max_frames);

}  // namespace kosmodyn::report
