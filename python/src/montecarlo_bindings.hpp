#pragma once
// Monte Carlo functions of the _kosmodyn module (built when the spatial campaign API exists).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <vector>

namespace kosmodyn::python {

namespace py = pybind11;
using JsonToPy = py::object (*)(const nlohmann::json&);
using ArrayFromVector = py::array_t<double> (*)(const std::vector<double>&);

/// Adds _monte_carlo(path, runs, threads, seed) and _monte_carlo_rerun(path, index, seed).
void bind_montecarlo(py::module_& m, JsonToPy json_to_py, ArrayFromVector owned_array);

}  // namespace kosmodyn::python
