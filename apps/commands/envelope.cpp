// kosmodyn envelope SET_OR_SCENARIO [--h-max NMS] [--m-max NM] [--out DIR] [--json]
// The momentum (and torque) envelope of a set of reaction wheels (control/momentum_envelope.hpp;
// book §4.6.2, digest book_ch3_4 §2.9): faces, vertices, volume, radii, the book's chi
// coefficients and the capacity along the body axes, printed as a table (or, with --json, as
// JSON), and written to DIR/envelope.json and DIR/envelope.svg (DIR/envelope_torque.svg too).
//
// The wheels come either from a named axis set with limits from the command line, or from the
// reaction_wheel actuators of a `spacecraft` scenario: axes as loaded, momentum limit J Omega_max,
// torque limit max_torque. Exit 0, or 2 for bad input (the message names what was wrong).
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

int run_envelope(const EnvelopeArgs& a) {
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
      "envelope", "Momentum and torque envelopes of a wheel set (book §4.6.2): volume, radii, chi, capacities, a picture");
  std::string sets;
  for (const auto& s : control::named_axis_set_names()) sets += (sets.empty() ? "" : ", ") + s;
  cmd->add_option("target", a->target, "A named axis set (" + sets + ") or a spacecraft scenario file (YAML)")->required();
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
  cmd->callback([a, &action] { action = [a] { return run_envelope(*a); }; });
}

}  // namespace kosmodyn::cli
