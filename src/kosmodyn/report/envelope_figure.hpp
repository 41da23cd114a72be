#pragma once
// Output of a wheel envelope (control/momentum_envelope.hpp) for `kosmodyn envelope` and the
// Python bindings: a JSON description (faces with normals and support values, vertices, edges,
// the figures of merit) and an SVG picture (orthographic views of the zonotope, front faces
// shaded by their distance from the centre, i.e. the capacity along their normals, hidden edges
// dashed). Plain text out; no physics here.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/control/momentum_envelope.hpp"

namespace kosmodyn::report {

/// The envelope as JSON. Indices (wheels, vertices, faces) are 0-based into the arrays of the
/// same object. `wheel_names` may be empty (then "wheel 1", "wheel 2", ...) or name every wheel.
nlohmann::ordered_json envelope_json(const control::Envelope& e, const std::vector<std::string>& wheel_names = {});

/// A standalone SVG document: four orthographic views (oblique, and along +x, +y, +z of the
/// body), a colour bar of the face distances and a title line.
std::string envelope_svg(const control::Envelope& e, const std::string& title);

}  // namespace kosmodyn::report
