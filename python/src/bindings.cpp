// The compiled half of the `kosmodyn` Python package (python/kosmodyn/ is the other half).
//
// Only glue here: loading, editing and running scenarios through the library, and copying
// results into numpy arrays that own their memory (so no Python object ever points into
// C++ memory that can go away). No physics.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/report/envelope_figure.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/memory_recorder.hpp"
#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/version.hpp"
#include "memory_run.hpp"
#include "montecarlo_bindings.hpp"
#include "yaml_edit.hpp"

namespace py = pybind11;
using namespace kosmodyn;

namespace {

// ---- conversions --------------------------------------------------------------------------

py::object json_to_py(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(json_to_py(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = json_to_py(it.value());
      return d;
    }
    default: return py::none();
  }
}

// The UTF-8 text of a Python str; a lone surrogate (which has no UTF-8 form) is bad input,
// refused with kosmodyn's message instead of pybind11's "Unable to cast".
std::string utf8_of(const py::handle& s, const char* what) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(s.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    throw py::value_error(std::string("kosmodyn: ") + what +
                          " must be text that UTF-8 can hold, got a string with a lone surrogate: " +
                          py::repr(s).cast<std::string>());
  }
  return std::string(data, static_cast<std::size_t>(size));
}

// A Python value as a YAML node: str stays a string (so "100 s" carries its unit), numbers
// are written so that they read back as the same double, lists and dicts nest.
YAML::Node py_to_yaml(const py::handle& v) {
  if (v.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(v)) return YAML::Node(v.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::str>(v)) return YAML::Node(utf8_of(v, "a scenario value"));
  if (py::isinstance<py::int_>(v)) return YAML::Node(py::str(v).cast<std::string>());
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (!std::isfinite(d)) throw py::value_error("kosmodyn: a scenario value must be finite, got " + py::repr(v).cast<std::string>());
    return YAML::Node(sim::format_double(d));
  }
  if (py::isinstance<py::dict>(v)) {
    YAML::Node m(YAML::NodeType::Map);
    for (auto item : v.cast<py::dict>()) m[utf8_of(py::str(item.first), "a scenario key")] = py_to_yaml(item.second);
    return m;
  }
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v)) return py_to_yaml(v.attr("tolist")());  // numpy
  if (py::isinstance<py::sequence>(v)) {
    YAML::Node s(YAML::NodeType::Sequence);
    for (auto e : v.cast<py::sequence>()) s.push_back(py_to_yaml(e));
    return s;
  }
  const py::object o = py::reinterpret_borrow<py::object>(v);
  if (py::hasattr(o, "__index__")) return YAML::Node(py::str(py::int_(o)).cast<std::string>());
  if (py::hasattr(o, "__float__")) return py_to_yaml(py::float_(o));
  throw py::type_error("kosmodyn: cannot write a " + py::str(py::type::of(v)).cast<std::string>() +
                       " into a scenario (expected str, int, float, bool, list or dict)");
}

py::object yaml_to_py(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return py::none();
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    // Numbers as numbers; anything else (units, names) as written.
    try {
      std::size_t used = 0;
      const long long i = std::stoll(s, &used);
      if (used == s.size()) return py::int_(i);
    } catch (const std::exception&) {
    }
    try {
      std::size_t used = 0;
      const double d = std::stod(s, &used);
      if (used == s.size()) return py::float_(d);
    } catch (const std::exception&) {
    }
    if (s == "true") return py::bool_(true);
    if (s == "false") return py::bool_(false);
    return py::str(s);
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto& e : n) l.append(yaml_to_py(e));
    return l;
  }
  py::dict d;
  for (auto it = n.begin(); it != n.end(); ++it) d[py::str(it->first.Scalar())] = yaml_to_py(it->second);
  return d;
}

// A numpy array that owns a copy of `v`.
py::array_t<double> owned_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict run_to_py(const python::MemoryRun& r) {
  py::dict series, units;
  for (std::size_t i = 0; i < r.signals.size(); ++i) {
    series[py::str(r.signals[i].name)] = owned_array(r.columns[i]);
    units[py::str(r.signals[i].name)] = py::str(r.signals[i].unit);
  }
  py::list reasons, events;
  for (auto reason : r.reasons) reasons.append(py::str(sim::output_reason_name(reason)));
  for (const auto& e : r.events) {
    py::dict d;
    d["t_s"] = e.t_s;
    d["name"] = e.name;
    d["index"] = e.index;
    events.append(d);
  }
  py::dict out;
  out["ok"] = r.ok;
  out["failure"] = r.failure;
  out["t_end_s"] = r.t_end_s;
  out["time"] = owned_array(r.t_s);
  out["series"] = series;
  out["units"] = units;
  out["reasons"] = reasons;
  out["events"] = events;
  out["summary"] = json_to_py(r.summary);
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw scenario::ScenarioError(path + ": expected a readable scenario file, got an error opening it (" +
                                  std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- the scenario handle --------------------------------------------------------------------

using RegistryPtr = std::shared_ptr<scenario::Registry>;

RegistryPtr default_registry() {
  static const RegistryPtr r = std::make_shared<scenario::Registry>(scenario::builtin_registry());
  return r;
}

/// A checked scenario: its YAML text (the source of truth), the name used in messages, and
/// the loaded result of the last successful check.
class ScenarioHandle {
 public:
  ScenarioHandle(std::string text, std::string file, RegistryPtr registry)
      : registry_(registry ? std::move(registry) : default_registry()), file_(std::move(file)), text_(std::move(text)) {
    loaded_ = scenario::load_scenario_text(text_, file_, *registry_);
  }

  void set(const std::string& path, const py::handle& value) {
    const YAML::Node v = py_to_yaml(value);
    const python::EditResult edit = python::set_value(text_, file_, path, v);
    // Checked by the loader before anything changes: a bad value leaves the scenario as it was.
    scenario::LoadedScenario fresh = scenario::load_scenario_text(edit.text, file_, *registry_);
    text_ = edit.text;
    loaded_ = std::move(fresh);
    if (!edit.in_place) renumbered_ = true;
  }

  py::object get(const std::string& path) const { return yaml_to_py(python::get_value(text_, file_, path)); }

  py::dict run() {
    const std::string text = text_;  // copied while holding the GIL
    const std::string file = file_;
    const RegistryPtr registry = registry_;
    python::MemoryRun r;
    {
      py::gil_scoped_release release;
      r = python::run_in_memory(text, file, *registry);
    }
    return run_to_py(r);
  }

  const std::string& text() const { return text_; }
  const std::string& file() const { return file_; }
  bool renumbered() const { return renumbered_; }
  const scenario::CommonSpec& common() const { return loaded_.common; }
  std::vector<std::pair<std::string, std::string>> signals() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& s : loaded_.job->system().signals()) out.emplace_back(s.name, s.unit);
    return out;
  }
  const RegistryPtr& registry() const { return registry_; }

 private:
  RegistryPtr registry_;
  std::string file_;
  std::string text_;
  bool renumbered_ = false;
  scenario::LoadedScenario loaded_;
};

// ---- wheel envelopes (control/momentum_envelope.hpp): plain lists in, a dict or SVG text out --

control::Envelope envelope_from_lists(const std::vector<std::array<double, 3>>& axes_B, const std::vector<double>& limits,
                                      const std::string& quantity) {
  if (quantity != "momentum" && quantity != "torque") {
    throw std::invalid_argument("envelope: quantity must be 'momentum' or 'torque', got '" + quantity + "'");
  }
  Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(axes_B.size()));
  for (std::size_t k = 0; k < axes_B.size(); ++k) a.col(static_cast<Eigen::Index>(k)) << axes_B[k][0], axes_B[k][1], axes_B[k][2];
  const Eigen::VectorXd h = Eigen::Map<const Eigen::VectorXd>(limits.data(), static_cast<Eigen::Index>(limits.size()));
  return control::compute_envelope(a, h, quantity == "momentum" ? control::EnvelopeQuantity::Momentum : control::EnvelopeQuantity::Torque);
}

}  // namespace

PYBIND11_MODULE(_kosmodyn, m) {
  m.doc() = "kosmodyn: compiled core of the Python bindings (use the `kosmodyn` package).";
  m.attr("__version__") = kosmodyn::kVersion;

  // ScenarioError is a ValueError: bad input, one line "FILE:LINE: KEY.PATH: expected ..., got ...".
  py::register_exception<scenario::ScenarioError>(m, "ScenarioError", PyExc_ValueError);

  py::class_<scenario::Registry, RegistryPtr>(m, "Registry", "The scenario kinds a scenario can name in `kind:`.")
      .def("kinds", &scenario::Registry::names, "Names of the registered kinds.")
      .def("describe", [](const scenario::Registry& r, const std::string& name) {
        const auto* k = r.find(name);
        if (!k) throw py::key_error("no scenario kind '" + name + "'");
        return k->description;
      });
  m.def("builtin_registry", &default_registry, "The registry of the built-in scenario kinds.");

  py::class_<ScenarioHandle>(m, "_Scenario")
      .def(py::init([](const py::str& text, const py::str& file, RegistryPtr registry) {
             return ScenarioHandle(utf8_of(text, "a scenario text"), utf8_of(file, "a file name"), std::move(registry));
           }),
           py::arg("text"), py::arg("file"), py::arg("registry") = nullptr)
      .def_static(
          "from_file",
          [](const std::string& path, RegistryPtr registry) { return ScenarioHandle(read_file(path), path, std::move(registry)); },
          py::arg("path"), py::arg("registry") = nullptr)
      .def("set", [](ScenarioHandle& s, const py::str& path, const py::handle& value) { s.set(utf8_of(path, "a key path"), value); },
           py::arg("path"), py::arg("value"))
      .def("get", [](const ScenarioHandle& s, const py::str& path) { return s.get(utf8_of(path, "a key path")); }, py::arg("path"))
      .def("run", &ScenarioHandle::run)
      .def_property_readonly("yaml", &ScenarioHandle::text)
      .def_property_readonly("file", &ScenarioHandle::file)
      .def_property_readonly("renumbered", &ScenarioHandle::renumbered)
      .def_property_readonly("name", [](const ScenarioHandle& s) { return s.common().name; })
      .def_property_readonly("kind", [](const ScenarioHandle& s) { return s.common().kind; })
      .def_property_readonly("description", [](const ScenarioHandle& s) { return s.common().description; })
      .def_property_readonly("t_final", [](const ScenarioHandle& s) { return s.common().run.t_final_s; })
      .def_property_readonly("output_interval", [](const ScenarioHandle& s) { return s.common().run.output_interval_s; })
      .def_property_readonly("integrator", [](const ScenarioHandle& s) { return s.common().integrator.method; })
      .def_property_readonly("signals", &ScenarioHandle::signals)
      .def_property_readonly("registry", &ScenarioHandle::registry);

  // Wheel envelopes; std::invalid_argument (bad axes or limits) arrives as ValueError.
  m.def("_axis_set", [](const std::string& name) {
    const Eigen::Matrix3Xd a = control::named_axis_set(name);
    std::vector<std::array<double, 3>> out;
    for (Eigen::Index k = 0; k < a.cols(); ++k) out.push_back({a(0, k), a(1, k), a(2, k)});
    return out;
  }, py::arg("name"));
  m.def("_axis_set_names", &control::named_axis_set_names);
  m.def("_envelope", [](const std::vector<std::array<double, 3>>& axes_B, const std::vector<double>& limits,
                        const std::string& quantity, const std::vector<std::string>& names) {
    // (json_to_py reads a plain json: dict keys then come sorted)
    return json_to_py(nlohmann::json(report::envelope_json(envelope_from_lists(axes_B, limits, quantity), names)));
  }, py::arg("axes_B"), py::arg("limits"), py::arg("quantity"), py::arg("names"));
  m.def("_envelope_svg", [](const std::vector<std::array<double, 3>>& axes_B, const std::vector<double>& limits,
                            const std::string& quantity, const std::string& title) {
    return report::envelope_svg(envelope_from_lists(axes_B, limits, quantity), title);
  }, py::arg("axes_B"), py::arg("limits"), py::arg("quantity"), py::arg("title"));

  python::bind_montecarlo(m, &json_to_py, &owned_array);
}
