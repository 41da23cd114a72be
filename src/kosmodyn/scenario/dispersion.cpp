#include "kosmodyn/scenario/dispersion.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::scenario {

namespace {

std::vector<double> read_values(const Node& n, const Dimension& d, int width) {
  if (width == 1) return {n.as_quantity(d)};
  if (n.is_list() || (n.is_map() && n.has("value") && n.child("value").is_list())) {
    const Eigen::Vector3d v = n.as_vec3(d);
    return {v[0], v[1], v[2]};
  }
  const double x = n.as_quantity(d);
  return {x, x, x};
}

}  // namespace

MonteCarloSpec read_montecarlo(const Node& node, const std::vector<DispersibleParameter>& parameters) {
  node.require_map("keys of the montecarlo section");
  node.reject_unknown_keys({"runs", "seed", "dispersions"});
  MonteCarloSpec mc;
  mc.runs = node.integer_or("runs", 100, Range::closed(1, static_cast<double>(kMaxCampaignRuns)));
  mc.seed = node.integer_or("seed", 1, Range::non_negative());
  std::vector<std::string> names;
  for (const auto& p : parameters) names.push_back(p.name);
  if (auto list = node.find("dispersions")) {
    for (const Node& e : list->elements("a list of dispersions")) {
      e.require_map("keys of a dispersion");
      e.reject_unknown_keys({"parameter", "distribution", "mode", "per_satellite", "mean", "sigma", "low", "high"});
      DispersionSpec d;
      d.parameter = e.choice("parameter", names);
      const DispersibleParameter* p = nullptr;
      for (const auto& q : parameters)
        if (q.name == d.parameter) p = &q;
      d.width = p->width;
      d.distribution = e.choice("distribution", {"normal", "uniform", "truncated_normal"});
      d.mode = e.choice_or("mode", {"add", "scale", "set"}, "add");
      d.per_satellite = e.boolean_or("per_satellite", false);
      if (d.per_satellite && !p->per_satellite)
        e.child("per_satellite").fail("false (" + d.parameter + " is not a per-satellite parameter)", "true");
      d.where = e.file() + ":" + std::to_string(e.line()) + ": " + e.path();
      const Dimension dd = d.mode == "scale" ? dim::none : p->dimension;
      const double mean_default = d.mode == "scale" ? 1.0 : 0.0;
      if (auto m = e.find("mean")) d.mean = read_values(*m, dd, d.width);
      else if (d.mode == "set" && d.distribution != "uniform") e.child("mean", "the mean (mode set)");
      else d.mean.assign(static_cast<std::size_t>(d.width), mean_default);
      if (d.distribution != "uniform") {
        d.sigma = read_values(e.child("sigma", "a standard deviation"), dd, d.width);
        for (double s : d.sigma)
          if (!(s >= 0.0)) e.child("sigma").fail("a standard deviation >= 0");
      }
      if (d.distribution != "normal") {
        d.low = read_values(e.child("low", "a lower bound"), dd, d.width);
        d.high = read_values(e.child("high", "an upper bound"), dd, d.width);
        for (int i = 0; i < d.width; ++i)
          if (!(d.low[static_cast<std::size_t>(i)] < d.high[static_cast<std::size_t>(i)]))
            e.child("high").fail("high > low in every component");
        if (d.distribution == "truncated_normal")
          for (int i = 0; i < d.width; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (d.mean[k] < d.low[k] || d.mean[k] > d.high[k]) e.child("mean").fail("a mean inside [low, high]");
          }
      }
      mc.dispersions.push_back(std::move(d));
    }
  }
  return mc;
}

std::vector<double> draw(const DispersionSpec& d, sim::CounterRng& rng) {
  std::vector<double> v(static_cast<std::size_t>(d.width));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (d.distribution == "uniform") {
      v[i] = rng.uniform(d.low[i], d.high[i]);
    } else if (d.distribution == "normal") {
      v[i] = d.mean[i] + d.sigma[i] * rng.normal();
    } else {  // truncated_normal by rejection (the acceptance is >= 1/2 when the mean is inside
              // the bounds and they are at least ~0.7 sigma away; the limit guards odd inputs)
      int tries = 0;
      do {
        v[i] = d.mean[i] + d.sigma[i] * rng.normal();
        if (++tries > 10000)
          throw std::runtime_error(d.where + ": truncated normal: no draw inside [low, high] in 10000 tries");
      } while (v[i] < d.low[i] || v[i] > d.high[i]);
    }
  }
  return v;
}

double apply_mode(const DispersionSpec& d, double nominal, double drawn) {
  if (d.mode == "scale") return nominal * drawn;
  if (d.mode == "set") return drawn;
  return nominal + drawn;
}

Eigen::Vector4d draw_uniform_quaternion(sim::CounterRng& rng) {
  constexpr double two_pi = 6.283185307179586476925;
  const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  Eigen::Vector4d q(b * std::cos(two_pi * u3), a * std::sin(two_pi * u2), a * std::cos(two_pi * u2), b * std::sin(two_pi * u3));
  return q / q.norm();
}

Eigen::Vector3d draw_rotation_vector(const std::vector<double>& sigma, sim::CounterRng& rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = sigma[static_cast<std::size_t>(sigma.size() == 3 ? i : 0)] * rng.normal();
  return v;
}

Eigen::Vector4d quaternion_product(const Eigen::Vector4d& p, const Eigen::Vector4d& q) {
  const double p0 = p[0], q0 = q[0];
  const Eigen::Vector3d pv = p.tail<3>(), qv = q.tail<3>();
  Eigen::Vector4d r;
  r[0] = p0 * q0 - pv.dot(qv);
  r.tail<3>() = p0 * qv + q0 * pv + pv.cross(qv);
  return r;
}

Eigen::Vector4d quaternion_from_rotation_vector(const Eigen::Vector3d& v) {
  const double a = v.norm();
  Eigen::Vector4d q;
  q[0] = std::cos(0.5 * a);
  // sin(a/2)/a -> 1/2 as a -> 0 (series below 1e-8 rad, where the quotient loses digits)
  const double k = a > 1e-8 ? std::sin(0.5 * a) / a : 0.5 - a * a / 48.0;
  q.tail<3>() = k * v;
  return q;
}

Eigen::Vector3d rotation_vector_from_quaternion(const Eigen::Vector4d& q_in) {
  Eigen::Vector4d q = q_in / q_in.norm();
  if (q[0] < 0) q = -q;  // the same rotation; angle in [0, pi]
  const double s = q.tail<3>().norm();
  const double a = 2.0 * std::atan2(s, q[0]);
  if (s < 1e-15) return 2.0 * q.tail<3>();
  return (a / s) * q.tail<3>();
}

}  // namespace kosmodyn::scenario
