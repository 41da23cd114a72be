#include "kosmodyn/sim/orbit_attitude_model.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"

namespace kosmodyn::sim {

using math::Mat3;
using math::Vec3;

namespace env = models::environment;
namespace dist = models::disturbances;
namespace orb = models::orbit;

void validate(const OrbitAttitudeModel& m) {
  orb::validate(m.environment.body);
  dist::validate(m.disturbance);
  if ((m.disturbance.I_B - m.rigid.J_B).cwiseAbs().maxCoeff() > 1e-9 * m.rigid.J_B.cwiseAbs().maxCoeff())
    throw std::invalid_argument("orbit_attitude: the disturbance model's inertia differs from the rigid body's");
  if (!(m.mass_kg > 0.0) || !std::isfinite(m.mass_kg)) throw std::invalid_argument("orbit_attitude: mass must be finite and > 0 kg");
  env::validate(m.environment.dipole);
  if (m.held_C_BA && (!m.held_C_BA->allFinite() || math::dcm_orthonormality_error(*m.held_C_BA) > 1e-9 ||
                      m.held_C_BA->determinant() < 0.0))
    throw std::invalid_argument("orbit_attitude: the held attitude must be a rotation matrix");
}

}  // namespace kosmodyn::sim
