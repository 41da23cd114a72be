#include "kosmodyn/scenario/dispersion.hpp"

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

}  // namespace kosmodyn::scenario
