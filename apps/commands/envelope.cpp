// kosmodyn envelope SET_OR_SCENARIO [--h-max NMS] [--m-max NM] [--out DIR] [--json]
// The momentum (and torque) envelope of a set of reaction wheels (control/momentum_envelope.hpp;
// book §4.6.2, digest book_ch3_4 §2.9): faces, vertices, volume, radii, the book's chi
// coefficients and the capacity along the body axes, printed as a table (or, with --json, as
// JSON), and written to DIR/envelope.json and DIR/envelope.svg (DIR/envelope_torque.svg too).
//
// The wheels come either from a named axis set with limits from the command line, or from the
// reaction_wheel actuators of a `spacecraft` scenario: axes as loaded, momentum limit J Omega_max,
// torque limit max_torque. Exit 0, or 2 for bad input (the message names what was wrong).
//
// kosmodyn envelope cmg:PRESET --cmg-momentum NMS [--cmg-rate DEG_S] [--beta DEG,...]
//                   [--singular-directions N] [--out DIR] [--json]
// A CMG cluster preset (control/cmg_cluster.hpp; book §5.1, §5.6, digest book_ch5 §1.10–§1.12):
// the momentum envelope S by its support function (width and chi along the body axes, the global
// capacity range), the state at the gimbal angles beta (momentum, singularity class, saturation
// margin, Gram determinant), the torque envelope W at beta (a zonotope, as for wheels; its area for
// the planar clusters) and the singular surfaces as point sets (envelope.json "singular_surfaces",
// pattern 0 = the envelope S) for plotting. Writes DIR/envelope.json and, for a 3-D W,
// DIR/envelope_torque.svg.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "options.hpp"
#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_envelope.hpp"
#include "kosmodyn/control/cmg_steering.hpp"
#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/report/envelope_figure.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/scenario/spacecraft_scenario.hpp"

namespace kosmodyn::cli {

namespace {

namespace fs = std::filesystem;
using control::Envelope;
using control::EnvelopeQuantity;

struct EnvelopeArgs {
  std::string target;
  std::vector<double> h_max_Nms, m_max_Nm;
  std::optional<double> alpha_deg, beta1_deg;
  std::string cone_axis;
  std::vector<std::string> failed;
  std::string out_dir;
  bool json = false;
  // cmg:PRESET targets
  std::optional<double> cmg_momentum_Nms;
  std::optional<double> cmg_rate_deg_s;
  std::vector<double> beta_deg;
  std::optional<int> singular_directions;
};

/// The wheels the envelope is computed for.
struct WheelSet {
  std::string label;  // "pyramid4", or the scenario file
  std::vector<std::string> names;
  Eigen::Matrix3Xd axes_B;
  Eigen::VectorXd h_max_Nms, m_max_Nm;  // m_max empty: no torque envelope
  std::string torque_note;              // why there is none
};

[[noreturn]] void bad(const std::string& msg) { throw scenario::ScenarioError("kosmodyn envelope: " + msg); }

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

Eigen::VectorXd limits_for(const std::vector<double>& given, Eigen::Index n, const std::string& option) {
  if (given.size() != 1 && static_cast<Eigen::Index>(given.size()) != n) {
    bad(option + ": expected one value or one per wheel (" + std::to_string(n) + "), got " + std::to_string(given.size()));
  }
  Eigen::VectorXd h(n);
  for (Eigen::Index k = 0; k < n; ++k) h[k] = given.size() == 1 ? given[0] : given[static_cast<std::size_t>(k)];
  return h;
}

WheelSet named_set(const EnvelopeArgs& a) {
  WheelSet w;
  w.label = a.target;
  const bool cone = a.target == "pyramid4" || a.target == "cone5" || a.target == "cone6";
  if (!cone && (a.alpha_deg || a.beta1_deg || !a.cone_axis.empty())) {
    bad("--alpha, --beta1 and --cone-axis apply to pyramid4, cone5 and cone6, not to " + a.target);
  }
  if (cone) {
    if (a.alpha_deg && !(*a.alpha_deg > 0.0 && *a.alpha_deg < 90.0)) {
      bad("--alpha: expected a cone half-angle in (0, 90) deg, got " + num(*a.alpha_deg));
    }
    const double d2r = math::kPi / 180.0;
    const double alpha = a.alpha_deg ? *a.alpha_deg * d2r : control::book_cone_half_angle_rad();
    const double beta1 = a.beta1_deg ? *a.beta1_deg * d2r : (a.target == "pyramid4" ? 0.25 * math::kPi : 0.0);
    int axis = 0;
    if (a.cone_axis == "y") axis = 1;
    else if (a.cone_axis == "z") axis = 2;
    else if (!a.cone_axis.empty() && a.cone_axis != "x") bad("--cone-axis: expected x, y or z, got " + a.cone_axis);
    const int n = a.target == "pyramid4" ? 4 : a.target == "cone5" ? 5 : 6;
    w.axes_B = control::cone_axes(n, alpha, beta1, axis);
  } else {
    w.axes_B = control::named_axis_set(a.target);
  }
  for (Eigen::Index k = 0; k < w.axes_B.cols(); ++k) w.names.push_back("wheel " + std::to_string(k + 1));
  if (a.h_max_Nms.empty()) bad("a named set needs the per-wheel momentum limit: --h-max NMS (N m s)");
  w.h_max_Nms = limits_for(a.h_max_Nms, w.axes_B.cols(), "--h-max");
  if (!a.m_max_Nm.empty()) {
    w.m_max_Nm = limits_for(a.m_max_Nm, w.axes_B.cols(), "--m-max");
  } else {
    w.torque_note = "no --m-max given";
  }
  return w;
}

WheelSet scenario_set(const EnvelopeArgs& a) {
  if (!a.h_max_Nms.empty() || !a.m_max_Nm.empty() || a.alpha_deg || a.beta1_deg || !a.cone_axis.empty()) {
    bad("--h-max, --m-max, --alpha, --beta1 and --cone-axis are for named sets; a scenario's wheels bring their own (" +
        a.target + ")");
  }
  // The loaded model, checked as `kosmodyn check` checks it: axes normalised, limits in SI.
  const scenario::SpacecraftSetup setup = scenario::load_spacecraft_file(a.target);
  const auto& wheels = setup.model.wheels;
  WheelSet w;
  w.label = a.target;
  const auto n = static_cast<Eigen::Index>(wheels.size());
  if (n < 3) {
    bad(a.target + ": " + std::to_string(n) + " reaction wheel" + (n == 1 ? "" : "s") +
        ", an envelope needs at least 3 (with axes spanning three dimensions)");
  }
  w.axes_B.resize(3, n);
  w.h_max_Nms.resize(n);
  w.m_max_Nm.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& p = wheels[static_cast<std::size_t>(k)].params;
    w.names.push_back(p.name);
    w.axes_B.col(k) = p.axis_B;
    // Momentum limit J Omega_max (the wheel's momentum relative to the body; book §4.6.2 H*).
    w.h_max_Nms[k] = p.max_momentum_Nms();
    if (!std::isfinite(w.h_max_Nms[k])) {
      bad(a.target + ": reaction wheel '" + p.name + "' has no max_speed, so no momentum limit; the envelope needs one");
    }
    // The drive's saturation is the largest control torque the wheel gives (book §4.8.1 M_max).
    w.m_max_Nm[k] = p.drive.max_torque_Nm;
    if (!std::isfinite(w.m_max_Nm[k]) && w.torque_note.empty()) w.torque_note = "reaction wheel '" + p.name + "' has no max_torque";
  }
  if (!w.torque_note.empty()) w.m_max_Nm.resize(0);
  return w;
}

// --failed: wheel names (scenario) or 1-based numbers; their limits become 0.
void apply_failures(WheelSet& w, const std::vector<std::string>& failed) {
  for (const std::string& f : failed) {
    Eigen::Index hit = -1;
    for (std::size_t k = 0; k < w.names.size(); ++k) {
      if (w.names[k] == f || std::to_string(k + 1) == f) hit = static_cast<Eigen::Index>(k);
    }
    if (hit < 0) {
      std::string names;
      for (std::size_t k = 0; k < w.names.size(); ++k) names += (k ? ", " : "") + w.names[k] + " (" + std::to_string(k + 1) + ")";
      bad("--failed: no wheel '" + f + "', expected one of " + names);
    }
    w.h_max_Nms[hit] = 0.0;
    if (w.m_max_Nm.size() > 0) w.m_max_Nm[hit] = 0.0;
  }
}

Envelope compute(const WheelSet& w, const Eigen::VectorXd& limits, EnvelopeQuantity q) {
  try {
    return control::compute_envelope(w.axes_B, limits, q);
  } catch (const std::invalid_argument& e) {
    bad(w.label + ": " + e.what());  // bad input, not an internal error: exit 2
  }
}

void print_table(std::ostream& o, const Envelope& e) {
  const std::string u = control::quantity_unit(e.quantity);
  o << control::quantity_name(e.quantity) << " envelope [" << u << "]: " << e.working_wheels << " working wheel"
    << (e.working_wheels == 1 ? "" : "s") << ", sum of limits " << num(e.total_limit) << " " << u << "\n"
    << "  faces " << e.faces.size() << ", vertices " << e.vertices_B.size() << ", edges " << e.edges.size() << "\n"
    << "  volume                     " << num(e.volume) << " (" << u << ")^3\n"
    << "  inscribed radius r         " << num(e.inscribed_radius) << " " << u << "   chi_min " << num(e.chi_min) << "\n"
    << "  circumscribed radius R     " << num(e.circumscribed_radius) << " " << u << "   chi_max " << num(e.chi_max) << "\n"
    << "  non-sphericity (R - r)/r   " << num((e.circumscribed_radius - e.inscribed_radius) / e.inscribed_radius) << "\n";
  const std::array<std::pair<const char*, math::Vec3>, 3> axes{
      {{"x", math::Vec3::UnitX()}, {"y", math::Vec3::UnitY()}, {"z", math::Vec3::UnitZ()}}};
  for (const auto& [label, d] : axes) {
    o << "  capacity along body " << label << "      " << num(control::capacity(e, d)) << " " << u << "   chi "
      << num(control::chi(e, d)) << "   (width " << num(control::support(e, d)) << ")\n";
  }
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

// ---- cmg:PRESET ------------------------------------------------------------------------------
nlohmann::ordered_json vec_json(const math::Vec3& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

std::string singularity_name(control::CmgSingularity k) {
  switch (k) {
    case control::CmgSingularity::None: return "none";
    case control::CmgSingularity::Internal: return "internal";
    case control::CmgSingularity::External: return "external (saturated)";
  }
  return "none";
}

int run_cmg_envelope(const EnvelopeArgs& a) {
  const std::string preset = a.target.substr(4);
  if (!a.h_max_Nms.empty() || !a.m_max_Nm.empty() || a.alpha_deg || a.beta1_deg || !a.cone_axis.empty() || !a.failed.empty()) {
    bad("--h-max, --m-max, --alpha, --beta1, --cone-axis and --failed are for wheel sets, not for " + a.target);
  }
  if (!a.cmg_momentum_Nms) bad(a.target + " needs the rotor momentum of each CMG: --cmg-momentum NMS (N m s)");
  const double G = *a.cmg_momentum_Nms;
  const double rate_deg = a.cmg_rate_deg_s.value_or(12.0);  // book §1.12: 12 deg/s
  control::CmgCluster c;
  try {
    c = control::named_cmg_cluster(preset, G, rate_deg * math::kPi / 180.0);
  } catch (const std::invalid_argument& e) {
    bad(a.target + ": " + e.what());
  }
  const int n = c.size();
  control::CmgVector beta = control::CmgVector::Zero(n);
  if (!a.beta_deg.empty()) {
    if (static_cast<int>(a.beta_deg.size()) != n)
      bad("--beta: expected " + std::to_string(n) + " gimbal angles for " + a.target + ", got " + std::to_string(a.beta_deg.size()));
    for (int i = 0; i < n; ++i) beta[i] = a.beta_deg[static_cast<std::size_t>(i)] * math::kPi / 180.0;
  }
  // 2^(n-1) sign patterns per direction: fewer directions for the 10-CMG icosahedron.
  const int dirs = a.singular_directions.value_or(n > 6 ? 40 : 400);
  if (dirs < 1 || dirs > 20000) bad("--singular-directions: expected 1..20000, got " + std::to_string(dirs));

  nlohmann::ordered_json doc;
  doc["source"] = a.target;
  nlohmann::ordered_json cl;
  cl["preset"] = preset;
  cl["cmgs"] = n;
  cl["momentum_Nms"] = G;
  cl["gimbal_rate_limit_rad_s"] = c.gimbal_rate_limit_rad_s;
  cl["gimbal_axes"] = nlohmann::ordered_json::array();
  cl["spin_refs"] = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i) {
    cl["gimbal_axes"].push_back(vec_json(c.gimbal_axes_B.col(i)));
    cl["spin_refs"].push_back(vec_json(c.spin_refs_B.col(i)));
  }
  doc["cluster"] = cl;
  nlohmann::ordered_json mom;
  mom["unit"] = "N m s";
  mom["sum_of_momenta"] = n * G;
  const std::array<std::pair<const char*, math::Vec3>, 3> axes{
      {{"x", math::Vec3::UnitX()}, {"y", math::Vec3::UnitY()}, {"z", math::Vec3::UnitZ()}}};
  for (const auto& [label, d] : axes) {
    mom["body_axes"][label] = {{"width", control::cmg_support_function(c, d)}, {"chi", control::cmg_chi(c, d)}};
  }
  const control::CapacityRange range = control::cmg_capacity_range(c);
  mom["width_min"] = range.min_Nms;
  mom["width_min_direction"] = vec_json(range.min_direction_B);
  mom["width_max"] = range.max_Nms;
  mom["width_max_direction"] = vec_json(range.max_direction_B);
  doc["momentum"] = mom;

  nlohmann::ordered_json st;
  st["beta_rad"] = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i) st["beta_rad"].push_back(beta[i]);
  st["momentum_Nms"] = vec_json(control::cluster_momentum_B(c, beta));
  const control::SingularityClass sc = control::classify_singularity(c, beta);
  const control::SingularityMeasures sm = control::singularity_measures(control::torque_jacobian(c, beta));
  const bool planar = preset == "pair" || preset == "parallel3";
  std::string sing = singularity_name(sc.kind);
  double gram = sm.gram_determinant;
  if (planar) {
    // A parallel group only acts in its plane: judge it by the 2 x n system (5.10).
    gram = control::parallel_group_steering(beta, 0.0, 0.0).determinant;
    sing = gram < 1e-12 ? "singular (in the plane of the rotors)" : "none (in the plane of the rotors)";
  }
  st["singularity"] = sing;
  st["min_singular_value"] = planar ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(sc.min_singular_value);
  st["gram_determinant"] = gram;
  st["saturation_margin"] = control::saturation_margin(c, beta);
  doc["state"] = st;

  std::optional<Envelope> W;
  std::string torque_note;
  if (sc.kind == control::CmgSingularity::None || sc.min_singular_value > 1e-9) {
    try {
      W = control::cmg_torque_envelope(c, beta);
    } catch (const std::invalid_argument&) {
      torque_note = "the torque directions do not span three dimensions at this beta";
    }
  } else {
    torque_note = "singular state: W is flat";
  }
  if (planar) {
    torque_note = "planar cluster: W is a 2n-gon in the plane perpendicular to the gimbals";
    doc["torque_area_Nm2"] = std::pow(G * c.gimbal_rate_limit_rad_s, 2) * control::parallel_group_w_area(beta);
  }
  doc["torque"] = W ? report::envelope_json(*W) : nlohmann::ordered_json(nullptr);
  if (!W) doc["torque_note"] = torque_note;

  nlohmann::ordered_json surf = nlohmann::ordered_json::array();
  if (!planar) {
    std::vector<nlohmann::ordered_json> by_pattern(static_cast<std::size_t>(1) << n);
    for (const auto& p : control::singular_surface_points(c, dirs)) {
      auto& j = by_pattern[static_cast<std::size_t>(p.pattern)];
      if (j.is_null()) j = {{"pattern", p.pattern}, {"external", p.external}, {"points_Nms", nlohmann::ordered_json::array()}};
      j["points_Nms"].push_back(vec_json(G * p.H_normalised));
    }
    for (auto& j : by_pattern)
      if (!j.is_null()) surf.push_back(std::move(j));
  }
  doc["singular_surfaces"] = surf;

  const fs::path dir = !a.out_dir.empty() ? fs::path(a.out_dir) : fs::path("results") / ("envelope_cmg_" + preset);
  fs::create_directories(dir);
  write_text(dir / "envelope.json", doc.dump(2) + "\n");
  if (W) write_text(dir / "envelope_torque.svg", report::envelope_svg(*W, a.target + ": torque envelope W at beta"));
  if (a.json) {
    std::cout << doc.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << a.target << ": " << n << " CMGs of " << num(G) << " N m s, gimbal rate limit " << num(rate_deg) << " deg/s\n"
            << "momentum envelope S [N m s]: sum of momenta " << num(n * G) << "\n";
  for (const auto& [label, d] : axes) {
    std::cout << "  width along body " << label << "         " << num(control::cmg_support_function(c, d)) << "   chi "
              << num(control::cmg_chi(c, d)) << "\n";
  }
  std::cout << "  width over all directions  " << num(range.min_Nms) << " .. " << num(range.max_Nms) << "\n"
            << "state at beta: H = (" << num(st["momentum_Nms"][0]) << ", " << num(st["momentum_Nms"][1]) << ", "
            << num(st["momentum_Nms"][2]) << ") N m s, singularity " << sing << ", Gram determinant "
            << num(gram) << ", saturation margin " << num(st["saturation_margin"].get<double>()) << "\n";
  if (W) {
    std::cout << "torque envelope W at beta: the zonotope of the CMG torque directions, limit G lambda* each"
              << " (\"wheels\" below are the CMGs)\n";
    print_table(std::cout, *W);
  } else {
    std::cout << "torque envelope: " << torque_note;
    if (planar) std::cout << ", area " << num(doc["torque_area_Nm2"].get<double>()) << " (N m)^2";
    std::cout << "\n";
  }
  std::cout << "singular surfaces: " << surf.size() << " sign patterns\n"
            << "wrote " << (dir / "envelope.json").string() << (W ? ", " + (dir / "envelope_torque.svg").string() : std::string())
            << "\n";
  return kExitOk;
}

int run_envelope(const EnvelopeArgs& a) {
  if (a.target.rfind("cmg:", 0) == 0) return run_cmg_envelope(a);
  if (a.cmg_momentum_Nms || a.cmg_rate_deg_s || !a.beta_deg.empty() || a.singular_directions) {
    bad("--cmg-momentum, --cmg-rate, --beta and --singular-directions are for cmg:PRESET targets, not for " + a.target);
  }
  const auto names = control::named_axis_set_names();
  const bool is_set = std::find(names.begin(), names.end(), a.target) != names.end();
  if (!is_set && !fs::exists(a.target)) {
    std::string list;
    for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
    bad("expected a named axis set (" + list + ") or a spacecraft scenario file, got '" + a.target + "' (no such file)");
  }
  WheelSet w;
  try {
    w = is_set ? named_set(a) : scenario_set(a);
  } catch (const std::invalid_argument& e) {
    bad(a.target + ": " + e.what());  // e.g. a cone half-angle out of range: bad input, exit 2
  }
  apply_failures(w, a.failed);
  const Envelope h = compute(w, w.h_max_Nms, EnvelopeQuantity::Momentum);
  std::optional<Envelope> m;
  if (w.m_max_Nm.size() > 0) m = compute(w, w.m_max_Nm, EnvelopeQuantity::Torque);

  const fs::path dir = !a.out_dir.empty() ? fs::path(a.out_dir)
                                          : fs::path("results") / (is_set ? "envelope_" + a.target : fs::path(a.target).stem().string());
  fs::create_directories(dir);
  nlohmann::ordered_json doc;
  doc["source"] = w.label;
  doc["momentum"] = report::envelope_json(h, w.names);
  doc["torque"] = m ? report::envelope_json(*m, w.names) : nlohmann::ordered_json(nullptr);
  if (!m) doc["torque_note"] = w.torque_note;
  write_text(dir / "envelope.json", doc.dump(2) + "\n");
  write_text(dir / "envelope.svg", report::envelope_svg(h, w.label + ": momentum envelope"));
  if (m) write_text(dir / "envelope_torque.svg", report::envelope_svg(*m, w.label + ": torque envelope"));

  if (a.json) {
    std::cout << doc.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << w.label << ": " << w.axes_B.cols() << " wheels\n";
  print_table(std::cout, h);
  if (m) {
    print_table(std::cout, *m);
  } else {
    std::cout << "torque envelope: not computed (" << w.torque_note << ")\n";
  }
  std::cout << "wrote " << (dir / "envelope.json").string() << ", " << (dir / "envelope.svg").string()
            << (m ? ", " + (dir / "envelope_torque.svg").string() : std::string()) << "\n";
  return kExitOk;
}

}  // namespace

void add_envelope_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<EnvelopeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "envelope", "Momentum and torque envelopes of a wheel set (book §4.6.2) or a CMG cluster (cmg:PRESET, book §5.6)");
  std::string sets;
  for (const auto& s : control::named_axis_set_names()) sets += (sets.empty() ? "" : ", ") + s;
  cmd->add_option("target", a->target, "A named axis set (" + sets + "), a spacecraft scenario file (YAML), or cmg:PRESET")->required();
  cmd->add_option("--h-max", a->h_max_Nms, "Named set: momentum limit per wheel [N m s], one value or one per wheel (comma-separated)")
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--m-max", a->m_max_Nm, "Named set: torque limit per wheel [N m] for the torque envelope, one or one per wheel")
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--alpha", a->alpha_deg, "pyramid4/cone5/cone6: cone half-angle [deg] (default arctan sqrt 2 = 54.7356)")
      ->check(finite_number());
  cmd->add_option("--beta1", a->beta1_deg, "pyramid4/cone5/cone6: azimuth of the first wheel [deg] (default 45 for pyramid4, 0 for cones)")
      ->check(finite_number());
  cmd->add_option("--cone-axis", a->cone_axis, "pyramid4/cone5/cone6: body axis of the cone, x (default), y or z");
  cmd->add_option("--failed", a->failed, "Wheels taken as failed (limit 0): names or 1-based numbers, comma-separated")->delimiter(',');
  cmd->add_option("--out", a->out_dir, "Output directory (default: results/envelope_<set> or results/<scenario file stem>)");
  cmd->add_flag("--json", a->json, "Print the JSON document instead of the table");
  std::string cmgs;
  for (const auto& s : control::named_cmg_cluster_names()) cmgs += (cmgs.empty() ? "" : ", ") + s;
  cmd->add_option("--cmg-momentum", a->cmg_momentum_Nms, "cmg:PRESET (" + cmgs + "): rotor momentum G of each CMG [N m s]")
      ->check(finite_number());
  cmd->add_option("--cmg-rate", a->cmg_rate_deg_s, "cmg:PRESET: gimbal rate limit [deg/s] (default 12, book §1.12)")
      ->check(finite_number());
  cmd->add_option("--beta", a->beta_deg, "cmg:PRESET: gimbal angles [deg], one per CMG, comma-separated (default all 0)")
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--singular-directions", a->singular_directions, "cmg:PRESET: directions sampled for the singular surfaces (default 400)");
  cmd->callback([a, &action] { action = [a] { return run_envelope(*a); }; });
}

}  // namespace kosmodyn::cli
