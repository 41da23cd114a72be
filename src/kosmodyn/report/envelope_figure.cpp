// JSON and SVG of a wheel envelope (envelope_figure.hpp).
#include "kosmodyn/report/envelope_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace kosmodyn::report {

using control::Envelope;
using math::Vec3;

namespace {

nlohmann::ordered_json vec(const Vec3& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

// The wheels of face/edge/vertex bookkeeping: per wheel +1/-1 saturated, 0 free or failed.
std::vector<int> wheel_signs_of_generators(const Envelope& e, const std::vector<int>& generator_signs) {
  std::vector<int> s(static_cast<std::size_t>(e.axes_B.cols()), 0);
  for (std::size_t g = 0; g < e.generators.size(); ++g) {
    for (std::size_t w = 0; w < e.generators[g].wheels.size(); ++w) {
      s[e.generators[g].wheels[w]] = generator_signs[g] * e.generators[g].orientation[w];
    }
  }
  return s;
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string num(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sig(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A perceptually ordered ramp (dark blue -> teal -> yellow, the stops of matplotlib's viridis),
// so that the order of the shades reads the same in grey print.
std::string ramp(double t) {
  static const std::array<std::array<double, 3>, 5> stops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  t = std::clamp(t, 0.0, 1.0) * (stops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - static_cast<double>(i);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(stops[i][0] + f * (stops[i + 1][0] - stops[i][0]))),
                static_cast<int>(std::lround(stops[i][1] + f * (stops[i + 1][1] - stops[i][1]))),
                static_cast<int>(std::lround(stops[i][2] + f * (stops[i + 1][2] - stops[i][2]))));
  return buf;
}

struct View {
  std::string name;
  Vec3 toward_viewer;  // unit, from the centre to the viewer
  Vec3 up;             // a body direction drawn upwards (made orthogonal below)
};

}  // namespace

nlohmann::ordered_json envelope_json(const Envelope& e, const std::vector<std::string>& wheel_names) {
  using J = nlohmann::ordered_json;
  const auto nw = static_cast<std::size_t>(e.axes_B.cols());
  auto name = [&](std::size_t k) { return wheel_names.size() == nw ? wheel_names[k] : "wheel " + std::to_string(k + 1); };
  const std::string unit = control::quantity_unit(e.quantity);
  J j;
  j["quantity"] = control::quantity_name(e.quantity);
  j["unit"] = unit;
  J wheels = J::array();
  for (std::size_t k = 0; k < nw; ++k) {
    wheels.push_back({{"name", name(k)}, {"axis_B", vec(e.axes_B.col(static_cast<Eigen::Index>(k)))},
                      {"limit", e.limits[static_cast<Eigen::Index>(k)]}, {"working", e.limits[static_cast<Eigen::Index>(k)] > 0.0}});
  }
  j["wheels"] = wheels;
  j["face_count"] = e.faces.size();
  j["vertex_count"] = e.vertices_B.size();
  j["edge_count"] = e.edges.size();
  j["volume"] = e.volume;
  j["volume_unit"] = "(" + unit + ")^3";
  j["inscribed_radius"] = e.inscribed_radius;
  j["circumscribed_radius"] = e.circumscribed_radius;
  j["total_limit"] = e.total_limit;
  j["chi_min"] = e.chi_min;
  j["chi_max"] = e.chi_max;
  j["non_sphericity"] = (e.circumscribed_radius - e.inscribed_radius) / e.inscribed_radius;
  J axes = J::object();
  const std::array<std::pair<const char*, Vec3>, 3> body{{{"x", Vec3::UnitX()}, {"y", Vec3::UnitY()}, {"z", Vec3::UnitZ()}}};
  for (const auto& [label, d] : body) {
    axes[label] = {{"capacity", control::capacity(e, d)}, {"support", control::support(e, d)}, {"chi", control::chi(e, d)}};
  }
  j["body_axes"] = axes;
  J gens = J::array();
  for (const auto& g : e.generators) gens.push_back({{"direction_B", vec(g.direction_B)}, {"limit", g.limit}, {"wheels", g.wheels}});
  j["generators"] = gens;
  J faces = J::array();
  for (const auto& f : e.faces) {
    std::vector<int> gs(e.generators.size(), 0);
    for (std::size_t g = 0; g < e.generators.size(); ++g) {
      if (std::find(f.generators.begin(), f.generators.end(), g) == f.generators.end()) {
        gs[g] = f.normal_B.dot(e.generators[g].direction_B) > 0.0 ? 1 : -1;
      }
    }
    J sat = J::array(), free = J::array();
    const std::vector<int> ws = wheel_signs_of_generators(e, gs);
    for (std::size_t k = 0; k < nw; ++k) {
      if (e.limits[static_cast<Eigen::Index>(k)] <= 0.0) continue;
      if (ws[k] != 0) {
        sat.push_back({{"wheel", k}, {"sign", ws[k]}});
      } else {
        free.push_back(k);
      }
    }
    faces.push_back({{"normal_B", vec(f.normal_B)}, {"support", f.support}, {"centre_B", vec(f.centre_B)},
                     {"vertices", f.vertices}, {"free_wheels", free}, {"saturated_wheels", sat}});
  }
  j["faces"] = faces;
  J verts = J::array();
  for (std::size_t v = 0; v < e.vertices_B.size(); ++v) {
    verts.push_back({{"position_B", vec(e.vertices_B[v])}, {"wheel_signs", wheel_signs_of_generators(e, e.vertex_signs[v])}});
  }
  j["vertices"] = verts;
  J edges = J::array();
  for (const auto& ed : e.edges) edges.push_back({{"vertices", ed.vertices}, {"free_wheels", e.generators[ed.generator].wheels}});
  j["edges"] = edges;
  return j;
}

std::string envelope_svg(const Envelope& e, const std::string& title) {
  const double panel = 360.0, top = 56.0, bar_w = 170.0;
  const double width = 2 * panel + bar_w, height = top + 2 * panel + 10.0;
  const double R = e.circumscribed_radius;
  const double k = 0.36 * panel / R;  // R maps to 130 px: the axis arrows (1.2 R) and labels fit
  const std::string unit = control::quantity_unit(e.quantity);
  double lo = e.faces.front().support, hi = lo;
  for (const auto& f : e.faces) {
    lo = std::min(lo, f.support);
    hi = std::max(hi, f.support);
  }
  const bool uniform = hi - lo <= 1e-9 * hi;
  auto shade = [&](double s) { return ramp(uniform ? 0.5 : (s - lo) / (hi - lo)); };

  // Which faces border each edge (to tell the hidden edges of a view).
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> edge_faces;
  for (std::size_t fi = 0; fi < e.faces.size(); ++fi) {
    const auto& vs = e.faces[fi].vertices;
    for (std::size_t t = 0; t < vs.size(); ++t) {
      const std::size_t a = vs[t], b = vs[(t + 1) % vs.size()];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(fi);
    }
  }

  const std::array<View, 4> views{{{"oblique view", Vec3(1.0, 0.75, 0.5).normalized(), Vec3::UnitZ()},
                                   {"along +x (y right, z up)", Vec3::UnitX(), Vec3::UnitZ()},
                                   {"along +y (z right, x up)", Vec3::UnitY(), Vec3::UnitX()},
                                   {"along +z (x right, y up)", Vec3::UnitZ(), Vec3::UnitY()}}};
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width, 0) << "\" height=\"" << num(height, 0)
    << "\" viewBox=\"0 0 " << num(width, 0) << " " << num(height, 0) << "\" font-family=\"sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"12\" y=\"22\" font-size=\"16\" font-weight=\"bold\">" << xml_escape(title) << "</text>\n"
    << "<text x=\"12\" y=\"42\" font-size=\"12\">" << e.faces.size() << " faces, " << e.vertices_B.size() << " vertices, "
    << e.edges.size() << " edges; V = " << sig(e.volume) << " (" << xml_escape(unit) << ")^3; r = " << sig(e.inscribed_radius)
    << ", R = " << sig(e.circumscribed_radius) << " " << xml_escape(unit) << "; chi_min = " << sig(e.chi_min)
    << ", chi_max = " << sig(e.chi_max) << "</text>\n";
  for (std::size_t vi = 0; vi < views.size(); ++vi) {
    const View& v = views[vi];
    const Vec3 d = v.toward_viewer;
    const Vec3 right = v.up.cross(d).normalized();
    const Vec3 up = d.cross(right);
    const double ox = (vi % 2) * panel, oy = top + static_cast<double>(vi / 2) * panel;
    const double cx = ox + panel / 2, cy = oy + panel / 2;
    auto px = [&](const Vec3& p) { return num(cx + k * p.dot(right)) + "," + num(cy - k * p.dot(up)); };
    s << "<g>\n<rect x=\"" << num(ox + 4) << "\" y=\"" << num(oy + 4) << "\" width=\"" << num(panel - 8) << "\" height=\""
      << num(panel - 8) << "\" fill=\"none\" stroke=\"#ccc\"/>\n"
      << "<text x=\"" << num(ox + 12) << "\" y=\"" << num(oy + 22) << "\" font-size=\"12\">" << xml_escape(v.name) << "</text>\n"
      << "<circle cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\"" << num(k * R)
      << "\" fill=\"none\" stroke=\"#999\" stroke-dasharray=\"2,3\"/>\n";
    std::vector<bool> front(e.faces.size());
    for (std::size_t fi = 0; fi < e.faces.size(); ++fi) front[fi] = e.faces[fi].normal_B.dot(d) > 1e-9;
    // Front faces of a convex body never overlap each other: no depth sorting needed.
    for (std::size_t fi = 0; fi < e.faces.size(); ++fi) {
      if (!front[fi]) continue;
      s << "<polygon points=\"";
      for (std::size_t t = 0; t < e.faces[fi].vertices.size(); ++t) s << (t ? " " : "") << px(e.vertices_B[e.faces[fi].vertices[t]]);
      s << "\" fill=\"" << shade(e.faces[fi].support) << "\" fill-opacity=\"0.9\" stroke=\"#222\" stroke-width=\"1\"/>\n";
    }
    // Hidden edges over the faces, dashed and light: an edge with no front face beside it.
    for (const auto& [key, fs] : edge_faces) {
      if (std::any_of(fs.begin(), fs.end(), [&](std::size_t f) { return front[f]; })) continue;
      // Twice, a dark wide dash under a white narrow one, so that it shows on every shade.
      const std::string ends = "x1=\"" + num(cx + k * e.vertices_B[key.first].dot(right)) + "\" y1=\"" +
                               num(cy - k * e.vertices_B[key.first].dot(up)) + "\" x2=\"" +
                               num(cx + k * e.vertices_B[key.second].dot(right)) + "\" y2=\"" +
                               num(cy - k * e.vertices_B[key.second].dot(up)) + "\"";
      s << "<line " << ends << " stroke=\"#222\" stroke-opacity=\"0.5\" stroke-width=\"2\" stroke-dasharray=\"4,3\"/>\n"
        << "<line " << ends << " stroke=\"#fff\" stroke-width=\"0.8\" stroke-dasharray=\"4,3\"/>\n";
    }
    // Body axes from the centre, drawn over the body: references, not geometry.
    const std::array<std::pair<const char*, Vec3>, 3> axes{{{"x", Vec3::UnitX()}, {"y", Vec3::UnitY()}, {"z", Vec3::UnitZ()}}};
    for (const auto& [label, a] : axes) {
      const Vec3 tip = 1.2 * R * a;
      if (std::hypot(tip.dot(right), tip.dot(up)) < 0.1 * R) {
        s << "<text x=\"" << num(cx + 6) << "\" y=\"" << num(cy - 6) << "\" font-size=\"11\" fill=\"#c00\">" << label
          << " (toward you)</text>\n";
        continue;
      }
      s << "<line x1=\"" << num(cx) << "\" y1=\"" << num(cy) << "\" x2=\"" << num(cx + k * tip.dot(right)) << "\" y2=\""
        << num(cy - k * tip.dot(up)) << "\" stroke=\"#c00\" stroke-width=\"1.2\"/>\n"
        << "<text x=\"" << num(cx + 1.08 * k * tip.dot(right) - 3) << "\" y=\"" << num(cy - 1.08 * k * tip.dot(up) + 4)
        << "\" font-size=\"12\" fill=\"#c00\">" << label << "</text>\n";
    }
    s << "</g>\n";
  }
  // Colour bar of the face distances (= capacity along each face's normal; its minimum is r).
  const double bx = 2 * panel + 20, by = top + 40, bh = 2 * panel - 120;
  s << "<text x=\"" << num(bx - 8) << "\" y=\"" << num(by - 24) << "\" font-size=\"11\">face distance</text>\n"
    << "<text x=\"" << num(bx - 8) << "\" y=\"" << num(by - 10) << "\" font-size=\"11\">= H(normal), " << xml_escape(unit)
    << "</text>\n";
  const int steps = 40;
  for (int i = 0; i < steps; ++i) {
    const double t = 1.0 - (i + 0.5) / steps;
    s << "<rect x=\"" << num(bx) << "\" y=\"" << num(by + bh * i / steps) << "\" width=\"18\" height=\"" << num(bh / steps + 0.5)
      << "\" fill=\"" << (uniform ? ramp(0.5) : ramp(t)) << "\"/>\n";
  }
  s << "<rect x=\"" << num(bx) << "\" y=\"" << num(by) << "\" width=\"18\" height=\"" << num(bh)
    << "\" fill=\"none\" stroke=\"#222\"/>\n";
  if (uniform) {
    s << "<text x=\"" << num(bx + 24) << "\" y=\"" << num(by + bh / 2 + 4) << "\" font-size=\"11\">" << sig(lo)
      << "</text>\n<text x=\"" << num(bx + 24) << "\" y=\"" << num(by + bh / 2 + 18) << "\" font-size=\"10\">(all faces)</text>\n";
  } else {
    s << "<text x=\"" << num(bx + 24) << "\" y=\"" << num(by + 8) << "\" font-size=\"11\">" << sig(hi) << "</text>\n"
      << "<text x=\"" << num(bx + 24) << "\" y=\"" << num(by + bh) << "\" font-size=\"11\">" << sig(lo) << " = r</text>\n";
  }
  s << "<text x=\"" << num(bx - 8) << "\" y=\"" << num(by + bh + 24) << "\" font-size=\"10\">dotted circle: R</text>\n"
    << "<text x=\"" << num(bx - 8) << "\" y=\"" << num(by + bh + 38) << "\" font-size=\"10\">dashed: hidden edges</text>\n"
    << "</svg>\n";
  return s.str();
}

}  // namespace kosmodyn::report
