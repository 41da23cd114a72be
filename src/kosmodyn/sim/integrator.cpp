#include "kosmodyn/sim/integrator.hpp"

#include <stdexcept>

#include "kosmodyn/sim/steppers/factories.hpp"
#include "kosmodyn/sim/steppers/stepper_common.hpp"

namespace kosmodyn::sim {

std::vector<std::string> integrator_methods() {
  return {"rk4", "dopri5", "dop853", "cvode", "arkode-erk", "imex-ark", "imex-dop853"};
}

std::unique_ptr<Stepper> make_stepper(const IntegratorOptions& options) {
  detail::validate_options(options);
  const std::string& m = options.method;
  if (m == "rk4") return detail::make_rk4_stepper(options);
  if (m == "dopri5") return detail::make_dopri5_stepper(options);
  if (m == "dop853") return detail::make_dop853_stepper(options);
  if (m == "cvode") return detail::make_cvode_stepper(options);
  if (m == "arkode-erk") return detail::make_arkode_erk_stepper(options);
  if (m == "imex-ark") return detail::make_imex_ark_stepper(options);
  if (m == "imex-dop853") return detail::make_imex_dop853_stepper(options);
  std::string list;
  for (const auto& name : integrator_methods()) list += (list.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown integrator method '" + m + "'; expected one of: " + list);
}

}  // namespace kosmodyn::sim
