#pragma once
// Constructors of the concrete steppers; make_stepper (integrator.cpp) picks one by name.
#include <memory>

#include "kosmodyn/sim/integrator.hpp"

namespace kosmodyn::sim::detail {

std::unique_ptr<Stepper> make_rk4_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_dopri5_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_dop853_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_cvode_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_arkode_erk_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_imex_ark_stepper(const IntegratorOptions& options);
std::unique_ptr<Stepper> make_imex_dop853_stepper(const IntegratorOptions& options);

}  // namespace kosmodyn::sim::detail
