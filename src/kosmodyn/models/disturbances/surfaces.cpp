#include "kosmodyn/models/disturbances/surfaces.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::disturbances {

void validate(const SurfaceModel& s) {
  if (!s.cm_B.allFinite()) throw std::invalid_argument("surface model: centre of mass must be finite");
  for (std::size_t k = 0; k < s.plates.size(); ++k) {
    const Plate& p = s.plates[k];
    const std::string who = "plate " + (p.name.empty() ? std::to_string(k) : "'" + p.name + "'");
    if (!p.normal_B.allFinite() || std::abs(p.normal_B.norm() - 1.0) > 1e-9)
      throw std::invalid_argument(who + ": normal must be a unit vector");
    if (!(p.area_m2 >= 0.0) || !std::isfinite(p.area_m2)) throw std::invalid_argument(who + ": area must be finite and >= 0 m^2");
    if (!p.centre_B.allFinite()) throw std::invalid_argument(who + ": centre must be finite");
    if (!(p.specular_reflectivity >= 0.0 && p.specular_reflectivity <= 1.0))
      throw std::invalid_argument(who + ": specular reflectivity must be in [0, 1]");
  }
}

SurfaceModel box_surface(const Vec3& e, const Vec3& c, double eps) {
  SurfaceModel s;
  s.cm_B = Vec3::Zero();
  const char* names[3][2] = {{"+x", "-x"}, {"+y", "-y"}, {"+z", "-z"}};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      Plate p;
      p.name = names[axis][side];
      const double sgn = side == 0 ? 1.0 : -1.0;
      p.normal_B = Vec3::Zero();
      p.normal_B[axis] = sgn;
      p.area_m2 = e[a1] * e[a2];
      p.centre_B = c;
      p.centre_B[axis] += sgn * 0.5 * e[axis];
      p.specular_reflectivity = eps;
      s.plates.push_back(p);
    }
  }
  return s;
}

}  // namespace kosmodyn::models::disturbances
