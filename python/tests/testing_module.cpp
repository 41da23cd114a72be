// Test-only scenario kinds for the Python tests (not part of the library or the shipped
// module): `rigid_body_test`, a torque-free (or constant-torque) rigid body on the library's
// sim::RigidBodySystem, so the tests can check the bindings against the invariants of
// torque-free motion (energy and |H| constant) without depending on which kinds the library
// registers. The registry it returns is the `kosmodyn.Registry` type of the main module.
#include <pybind11/pybind11.h>

#include <memory>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/rigid_body_system.hpp"

namespace py = pybind11;
using namespace kosmodyn;

namespace {

struct RigidTestSpec {
  Eigen::Vector3d inertia_kg_m2{};
  Eigen::Vector3d w0_B{};
  Eigen::Vector3d torque_B_Nm{};
};

const scenario::FieldTable<RigidTestSpec>& rigid_test_table() {
  using namespace scenario;
  static const FieldTable<RigidTestSpec> t{
      "rigid_body_test", "Top-level keys of the test kind `rigid_body_test`.",
      {
          vec3(&RigidTestSpec::inertia_kg_m2, "inertia", dim::inertia, required, "Principal moments J_x, J_y, J_z"),
          vec3(&RigidTestSpec::w0_B, "initial_rate", dim::angular_rate, required, "Initial body rate w_B"),
          vec3(&RigidTestSpec::torque_B_Nm, "torque", dim::torque, Eigen::Vector3d::Zero(), "Constant body torque"),
      }};
  return t;
}

sim::RigidBodySystemConfig config_of(const RigidTestSpec& s) {
  sim::RigidBodySystemConfig c;
  c.name = "body";
  c.J_B = models::InertiaTensor::diagonal(s.inertia_kg_m2.x(), s.inertia_kg_m2.y(), s.inertia_kg_m2.z());
  c.torque_B_Nm = s.torque_B_Nm;
  return c;
}

class RigidTestJob final : public scenario::Job {
 public:
  RigidTestJob(const RigidTestSpec& s, const scenario::CommonSpec& c) : Job(c), spec_(s), system_(config_of(s)) {}
  sim::HybridSystem& system() override { return system_; }
  sim::Vector initial_state() const override { return system_.initial_state(math::quat_identity(), spec_.w0_B); }

 private:
  RigidTestSpec spec_;
  sim::RigidBodySystem system_;
};

scenario::KindInfo rigid_test_kind() {
  return {"rigid_body_test", "Test-only rigid body (Python tests).", &rigid_test_table(),
          [](const scenario::Node& root, const scenario::CommonSpec& common) -> std::unique_ptr<scenario::Job> {
            return std::make_unique<RigidTestJob>(rigid_test_table().read(root), common);
          }};
}

}  // namespace

PYBIND11_MODULE(_kosmodyn_testing, m) {
  // The Registry type is registered by kosmodyn._kosmodyn; import it first so the returned
  // object is a kosmodyn.Registry.
  py::module_::import("kosmodyn._kosmodyn");
  m.def("registry", [] {
    auto r = std::make_shared<scenario::Registry>();
    r->add(rigid_test_kind());
    return r;
  });
}
