// Momentum and torque envelopes (zonotopes) of wheel sets: momentum_envelope.hpp says what and why.
#include "kosmodyn/control/momentum_envelope.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace kosmodyn::control {

namespace {

// Two unit axes closer than this in direction (|a x b|) are one generator. Scenario axes are
// normalised from short integer lists ([1, 1, 1]) and presets from closed forms, so genuine
// parallels agree to ~1e-16; 1e-9 rad leaves room for axes typed with 10 digits.
constexpr double kParallelTol = 1e-9;
// A generator is in a face's plane when |n . d| is below this (coplanar axes, same reasoning).
constexpr double kCoplanarTol = 1e-9;
// |axis| must be 1 within this: the axes are directions, their length would scale the wheel's limit.
constexpr double kUnitTol = 1e-9;
// Singular-value ratio below which the working axes are taken not to span 3-D.
constexpr double kRankTol = 1e-9;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("momentum envelope: " + what); }

int sign_of(double v) { return v > 0.0 ? 1 : -1; }

struct FaceBuild {
  EnvelopeFace face;
  std::vector<std::vector<int>> vertex_signs;  // the polygon's vertices as generator sign vectors, in order
};

// The polygon of the face with outward normal n whose in-plane generators are `in_plane`: its
// vertices are c + sum_{g in plane} s_g h_g d_g with c = sum_{g not in plane} sign(n.d_g) h_g d_g.
// Walking round a zonogon flips the in-plane signs one at a time in the order of the generators'
// angles in the plane: from all "-" to all "+" and back. Orienting each generator to an angle in
// [0, pi) about n and sorting by it gives the counter-clockwise order.
FaceBuild build_face(const std::vector<EnvelopeGenerator>& gens, const Vec3& n, const std::vector<std::size_t>& in_plane) {
  FaceBuild fb;
  EnvelopeFace& f = fb.face;
  f.normal_B = n;
  f.generators = in_plane;
  const std::size_t m = gens.size();
  std::vector<int> base(m, 0);
  std::vector<bool> is_in(m, false);
  for (std::size_t g : in_plane) is_in[g] = true;
  f.support = 0.0;
  f.centre_B = Vec3::Zero();
  for (std::size_t g = 0; g < m; ++g) {
    if (is_in[g]) continue;
    const double nd = n.dot(gens[g].direction_B);
    base[g] = sign_of(nd);
    f.support += gens[g].limit * std::abs(nd);
    f.centre_B += base[g] * gens[g].limit * gens[g].direction_B;
  }
  const Vec3 u = gens[in_plane.front()].direction_B;
  const Vec3 w = n.cross(u);
  struct Oriented {
    std::size_t g;
    int o;
    double angle;
  };
  std::vector<Oriented> order;
  for (std::size_t g : in_plane) {
    const Vec3& d = gens[g].direction_B;
    double a = std::atan2(w.dot(d), u.dot(d));
    int o = 1;
    // Angles in [0, pi): a generator and its opposite are the same segment. The first generator
    // is u itself, angle 0 exactly.
    if (a < 0.0 || a >= math::kPi) {
      o = -1;
      a = a < 0.0 ? a + math::kPi : a - math::kPi;
    }
    order.push_back({g, o, a});
  }
  std::sort(order.begin(), order.end(), [](const Oriented& x, const Oriented& y) { return x.angle < y.angle; });
  std::vector<int> s = base;
  for (const auto& e : order) s[e.g] = -e.o;  // the start: every in-plane generator at its "-" end
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& e : order) {
      fb.vertex_signs.push_back(s);
      s[e.g] = -s[e.g];
    }
  }
  return fb;
}

Vec3 vertex_from_signs(const std::vector<EnvelopeGenerator>& gens, const std::vector<int>& s) {
  Vec3 v = Vec3::Zero();
  for (std::size_t g = 0; g < gens.size(); ++g) v += s[g] * gens[g].limit * gens[g].direction_B;
  return v;
}

}  // namespace

std::string quantity_name(EnvelopeQuantity q) { return q == EnvelopeQuantity::Momentum ? "momentum" : "torque"; }
std::string quantity_unit(EnvelopeQuantity q) { return q == EnvelopeQuantity::Momentum ? "N m s" : "N m"; }

Envelope compute_envelope(const Eigen::Matrix3Xd& axes_B, const Eigen::VectorXd& limits, EnvelopeQuantity quantity) {
  const std::string unit = quantity_unit(quantity);
  const Eigen::Index n = axes_B.cols();
  if (n < 3) fail("expected at least 3 wheel axes, got " + std::to_string(n));
  if (limits.size() != n) {
    fail("expected one " + quantity_name(quantity) + " limit per wheel (" + std::to_string(n) + "), got " +
         std::to_string(limits.size()));
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vec3 a = axes_B.col(k);
    if (!a.allFinite()) fail("axis of wheel " + std::to_string(k + 1) + " is not finite");
    if (std::abs(a.norm() - 1.0) > kUnitTol) {
      fail("axis of wheel " + std::to_string(k + 1) + " has length " + fmt(a.norm()) +
           ", expected a unit vector (normalise it)");
    }
    if (!std::isfinite(limits[k]) || limits[k] < 0.0) {
      fail(quantity_name(quantity) + " limit of wheel " + std::to_string(k + 1) + " is " + fmt(limits[k]) + " " + unit +
           ", expected a finite value >= 0 (0 marks a failed wheel)");
    }
  }

  Envelope e;
  e.quantity = quantity;
  e.axes_B = axes_B;
  e.limits = limits;

  // Working wheels, merged into generators (parallel or opposite axes add their limits).
  std::vector<Eigen::Index> working;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (limits[k] > 0.0) working.push_back(k);
  }
  e.working_wheels = working.size();
  if (working.size() < 3) {
    fail("expected at least 3 wheels with a limit > 0, got " + std::to_string(working.size()));
  }
  {
    Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(working.size()));
    for (std::size_t i = 0; i < working.size(); ++i) a.col(static_cast<Eigen::Index>(i)) = axes_B.col(working[i]);
    const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(a);
    const Eigen::Vector3d sv = svd.singularValues();
    int rank = 0;
    for (int i = 0; i < 3; ++i) rank += sv[i] > kRankTol * sv[0] ? 1 : 0;
    if (rank < 3) {
      fail(std::string("the axes of the working wheels span only ") + (rank == 1 ? "a line" : "a plane") + " (rank " +
           std::to_string(rank) + "), expected rank 3: the envelope would be flat and give no capacity off " +
           (rank == 1 ? "that line" : "that plane"));
    }
  }
  for (Eigen::Index k : working) {
    const Vec3 a = axes_B.col(k);
    bool merged = false;
    for (auto& g : e.generators) {
      if (g.direction_B.cross(a).norm() <= kParallelTol) {
        g.limit += limits[k];
        g.wheels.push_back(static_cast<std::size_t>(k));
        g.orientation.push_back(sign_of(g.direction_B.dot(a)));
        merged = true;
        break;
      }
    }
    if (!merged) e.generators.push_back({a, limits[k], {static_cast<std::size_t>(k)}, {1}});
  }
  const auto& gens = e.generators;
  const std::size_t m = gens.size();

  // Faces: one plane per set of coplanar generators, found from its two lowest-numbered
  // generators (so a plane of three or more coplanar axes is made once, not once per pair).
  std::map<std::vector<int>, std::size_t> vertex_index;
  std::set<std::pair<std::size_t, std::size_t>> edge_seen;
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      const Vec3 c = gens[i].direction_B.cross(gens[j].direction_B);
      const Vec3 nrm = c / c.norm();  // non-zero: parallel generators were merged
      std::vector<std::size_t> in_plane;
      for (std::size_t k = 0; k < m; ++k) {
        if (std::abs(nrm.dot(gens[k].direction_B)) <= kCoplanarTol) in_plane.push_back(k);
      }
      if (in_plane.size() < 2 || in_plane[0] != i || in_plane[1] != j) continue;
      for (double side : {1.0, -1.0}) {
        FaceBuild fb = build_face(gens, side * nrm, in_plane);
        EnvelopeFace& f = fb.face;
        for (const auto& s : fb.vertex_signs) {
          auto [it, fresh] = vertex_index.emplace(s, e.vertices_B.size());
          if (fresh) {
            e.vertices_B.push_back(vertex_from_signs(gens, s));
            e.vertex_signs.push_back(s);
          }
          f.vertices.push_back(it->second);
        }
        const std::size_t nv = f.vertices.size();
        for (std::size_t t = 0; t < nv; ++t) {
          const std::size_t a = f.vertices[t], b = f.vertices[(t + 1) % nv];
          if (!edge_seen.emplace(std::min(a, b), std::max(a, b)).second) continue;
          // The one generator whose sign differs between the two ends.
          std::size_t g = 0;
          for (std::size_t k = 0; k < m; ++k) {
            if (e.vertex_signs[a][k] != e.vertex_signs[b][k]) g = k;
          }
          e.edges.push_back({{a, b}, g});
        }
        e.faces.push_back(std::move(f));
      }
    }
  }
  // Euler's formula holds for every convex polytope: a failure means the tolerances above
  // disagreed with each other for nearly coplanar or nearly parallel axes.
  const auto V = static_cast<long>(e.vertices_B.size()), E = static_cast<long>(e.edges.size()),
             F = static_cast<long>(e.faces.size());
  if (V - E + F != 2) {
    fail("inconsistent face structure (V - E + F = " + std::to_string(V - E + F) +
         "): axes nearly but not exactly coplanar or parallel (within ~1e-9); make them exact or separate them");
  }

  // Volume: 8 sum over 3-subsets of h_i h_j h_k |det(a_i, a_j, a_k)| (digest §7 item 16), over the
  // wheels themselves (parallel pairs contribute det = 0, so merging changes nothing here).
  double vol = 0.0;
  for (std::size_t i = 0; i < working.size(); ++i) {
    for (std::size_t j = i + 1; j < working.size(); ++j) {
      const Vec3 cij = axes_B.col(working[i]).cross(axes_B.col(working[j]));
      const double hij = limits[working[i]] * limits[working[j]];
      for (std::size_t k = j + 1; k < working.size(); ++k) {
        vol += hij * limits[working[k]] * std::abs(cij.dot(axes_B.col(working[k])));
      }
    }
  }
  e.volume = 8.0 * vol;
  e.inscribed_radius = std::numeric_limits<double>::infinity();
  for (const auto& f : e.faces) e.inscribed_radius = std::min(e.inscribed_radius, f.support);
  e.circumscribed_radius = 0.0;
  for (const auto& v : e.vertices_B) e.circumscribed_radius = std::max(e.circumscribed_radius, v.norm());
  e.total_limit = limits.sum();
  e.chi_min = e.inscribed_radius / e.total_limit;
  e.chi_max = e.circumscribed_radius / e.total_limit;
  return e;
}

double support(const Envelope& e, const Vec3& direction_B) {
  const double len = direction_B.norm();
  if (!(len > 0.0) || !std::isfinite(len)) fail("direction must be a finite non-zero vector");
  const Vec3 d = direction_B / len;
  double s = 0.0;
  for (const auto& g : e.generators) s += g.limit * std::abs(d.dot(g.direction_B));
  return s;
}

double capacity(const Envelope& e, const Vec3& direction_B) {
  const double len = direction_B.norm();
  if (!(len > 0.0) || !std::isfinite(len)) fail("direction must be a finite non-zero vector");
  const Vec3 d = direction_B / len;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : e.faces) {
    const double nd = f.normal_B.dot(d);
    if (nd > 0.0) best = std::min(best, f.support / nd);
  }
  return best;
}

double chi(const Envelope& e, const Vec3& direction_B) { return capacity(e, direction_B) / e.total_limit; }

bool contains(const Envelope& e, const Vec3& x_B, double rel_tol) {
  const double tol = rel_tol * e.total_limit;
  for (const auto& f : e.faces) {
    if (f.normal_B.dot(x_B) > f.support + tol) return false;
  }
  return true;
}

std::string point_class_name(PointClass c) {
  switch (c) {
    case PointClass::Interior: return "interior";
    case PointClass::Face: return "face";
    case PointClass::Edge: return "edge";
    case PointClass::Vertex: return "vertex";
    case PointClass::Outside: return "outside";
  }
  return "?";
}

PointClassification classify_point(const Envelope& e, const Vec3& x_B, double rel_tol) {
  if (!x_B.allFinite()) fail("point to classify is not finite");
  PointClassification pc;
  pc.wheel_saturation.assign(static_cast<std::size_t>(e.axes_B.cols()), 0);
  const double tol = rel_tol * e.total_limit;
  for (std::size_t i = 0; i < e.faces.size(); ++i) {
    const double d = e.faces[i].normal_B.dot(x_B) - e.faces[i].support;
    if (d > tol) {
      pc.kind = PointClass::Outside;
      pc.active_faces.clear();
      return pc;
    }
    if (d >= -tol) pc.active_faces.push_back(i);
  }
  const std::size_t na = pc.active_faces.size();
  pc.kind = na == 0 ? PointClass::Interior : na == 1 ? PointClass::Face : na == 2 ? PointClass::Edge : PointClass::Vertex;
  // A generator outside the plane of any active face is saturated, at the sign that face's normal
  // gives it; its wheels are at their limits (with their own orientation).
  for (std::size_t fi : pc.active_faces) {
    const EnvelopeFace& f = e.faces[fi];
    for (std::size_t g = 0; g < e.generators.size(); ++g) {
      if (std::find(f.generators.begin(), f.generators.end(), g) != f.generators.end()) continue;
      const int s = sign_of(f.normal_B.dot(e.generators[g].direction_B));
      for (std::size_t w = 0; w < e.generators[g].wheels.size(); ++w) {
        pc.wheel_saturation[e.generators[g].wheels[w]] = s * e.generators[g].orientation[w];
      }
    }
  }
  for (int s : pc.wheel_saturation) pc.saturated_wheels += s != 0 ? 1 : 0;
  return pc;
}

// ---- axis sets ------------------------------------------------------------------------------------

double book_cone_half_angle_rad() { return std::atan(std::sqrt(2.0)); }  // digest §2.9: alpha = arctan sqrt 2

Eigen::Matrix3Xd cone_axes(int n, double alpha_rad, double beta1_rad, int cone_axis) {
  if (n < 3) fail("a cone needs at least 3 wheels, got " + std::to_string(n));
  if (!(alpha_rad > 0.0 && alpha_rad < 0.5 * math::kPi)) {
    fail("cone half-angle alpha must be in (0, pi/2) rad, got " + fmt(alpha_rad) + " rad");
  }
  if (!std::isfinite(beta1_rad)) fail("cone phase beta1 must be finite");
  if (cone_axis < 0 || cone_axis > 2) fail("cone axis must be 0 (x), 1 (y) or 2 (z), got " + std::to_string(cone_axis));
  // (c, u, w) a right-handed cyclic permutation of (x, y, z), so that cone_axis 0 is the book's
  // h_i1 = cos alpha, h_i2 = sin alpha cos beta_i, h_i3 = sin alpha sin beta_i (book §4.6.2).
  const int c = cone_axis, u = (cone_axis + 1) % 3, w = (cone_axis + 2) % 3;
  Eigen::Matrix3Xd a = Eigen::Matrix3Xd::Zero(3, n);
  for (int k = 0; k < n; ++k) {
    const double b = beta1_rad + math::kTwoPi * k / n;
    a(c, k) = std::cos(alpha_rad);
    a(u, k) = std::sin(alpha_rad) * std::cos(b);
    a(w, k) = std::sin(alpha_rad) * std::sin(b);
  }
  return a;
}

Eigen::Matrix3Xd pyramid4_axes(double alpha_rad, double beta1_rad) { return cone_axes(4, alpha_rad, beta1_rad, 0); }

Eigen::Matrix3Xd orthogonal3_axes() { return Eigen::Matrix3Xd::Identity(3, 3); }

Eigen::Matrix3Xd standby_3_plus_1_axes() {
  Eigen::Matrix3Xd a(3, 4);
  a.leftCols(3) = Eigen::Matrix3d::Identity();
  a.col(3) = Vec3(1.0, 1.0, 1.0) / std::sqrt(3.0);  // book §4.1: at equal angles to the three
  return a;
}

std::vector<std::string> named_axis_set_names() { return {"orthogonal3", "pyramid4", "cone5", "cone6", "standby3+1"}; }

Eigen::Matrix3Xd named_axis_set(const std::string& name) {
  const double alpha = book_cone_half_angle_rad();
  if (name == "orthogonal3") return orthogonal3_axes();
  if (name == "pyramid4") return pyramid4_axes(alpha, 0.25 * math::kPi);  // book §4.6.2: beta1 = pi/4
  if (name == "cone5") return cone_axes(5, alpha, 0.0, 0);
  if (name == "cone6") return cone_axes(6, alpha, 0.0, 0);
  if (name == "standby3+1") return standby_3_plus_1_axes();
  std::string names;
  for (const auto& s : named_axis_set_names()) names += (names.empty() ? "" : ", ") + s;
  fail("unknown axis set '" + name + "', expected one of " + names);
}

}  // namespace kosmodyn::control
