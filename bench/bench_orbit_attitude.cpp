// Cost of one right-hand side of the orbit + attitude system (the orbit_attitude kind's preset of
// the spacecraft assembly) with every disturbance on
// (conical eclipse, low-precision Sun, tilted dipole, exponential air, 8 plates), and of the
// environment sample alone; the World Magnetic Model field on its own.
#include <benchmark/benchmark.h>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/disturbances/surfaces.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/scenario/orbit_scenario.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace {
using namespace kosmodyn;
namespace env = models::environment;
namespace orb = models::orbit;

sim::OrbitAttitudeModel make_model(bool all, bool wmm = false) {
  sim::OrbitAttitudeModel m;
  const env::Epoch epoch = env::epoch_from_utc(2026, 3, 20, 0, 0, 0.0);
  m.environment = env::make_environment(epoch, orb::earth_modern());
  if (wmm) {
    m.environment.field_model = env::FieldModel::Wmm;
    m.environment.wmm = &env::world_magnetic_model_for(env::decimal_year_utc(epoch, 0.0));
  }
  const math::Mat3 J = models::InertiaTensor::diagonal(6000, 2000, 6500).matrix();
  m.rigid = models::make_rigid_body_model(models::InertiaTensor(J));
  m.disturbance.I_B = J;
  m.disturbance.surface = models::disturbances::box_surface(math::Vec3(2, 2, 2), math::Vec3::Zero(), 0.1);
  m.disturbance.surface.cm_B = math::Vec3(0.1, 0.2, 0.2);
  m.disturbance.residual_dipole_B = math::Vec3(0.5, 0, 0);
  m.torques.gravity_gradient = true;
  m.torques.aerodynamic = m.torques.solar_pressure = m.torques.magnetic = all;
  return m;
}

void run_rhs(benchmark::State& state, bool all, bool wmm = false) {
  sim::spacecraft::SpacecraftSystem sys(scenario::orbit_attitude_preset_model(make_model(all, wmm)));
  const orb::CartesianState s =
      orb::state_from_elements(orb::circular_elements(6878e3, 0.9, 0.5, 0.3), sys.model().base.environment.body.mu_m3_s2);
  // at 0.03 rad of pitch relative to F_orb-A, turning with it
  const math::Mat3 C_BI = math::passive_rotation(3, 0.03) * orb::book_a_from_inertial(s.r_I, s.v_I);
  const sim::Vector x = sys.initial_state(s, math::quat_from_dcm(C_BI), C_BI * orb::orbital_frame_rate_I(s.r_I, s.v_I));
  sim::Vector dx(x.size());
  double t = 0.0;
  for (auto _ : state) {
    sys.derivatives(t, x, dx);
    benchmark::DoNotOptimize(dx.data());
    t += 1e-3;
  }
}

void BM_OrbitAttitudeRhs_GravityGradientJ2(benchmark::State& state) { run_rhs(state, false); }
void BM_OrbitAttitudeRhs_AllDisturbances(benchmark::State& state) { run_rhs(state, true); }
BENCHMARK(BM_OrbitAttitudeRhs_GravityGradientJ2);
BENCHMARK(BM_OrbitAttitudeRhs_AllDisturbances);
// The same with the World Magnetic Model (degree 12) instead of the dipole.
void BM_OrbitAttitudeRhs_AllDisturbancesWmm(benchmark::State& state) { run_rhs(state, true, true); }
BENCHMARK(BM_OrbitAttitudeRhs_AllDisturbancesWmm);

// One evaluation of the WMM-2025 field (degree and order 12).
void BM_WmmField(benchmark::State& state) {
  const env::GaussCoefficients& c = env::world_magnetic_model_for(2026.2);
  math::Vec3 r(3.0e6, -5.5e6, 2.9e6);
  for (auto _ : state) {
    benchmark::DoNotOptimize(env::spherical_harmonic_field_E(c, r, 2026.2));
    r.x() += 1.0;
  }
}
BENCHMARK(BM_WmmField);
}  // namespace
