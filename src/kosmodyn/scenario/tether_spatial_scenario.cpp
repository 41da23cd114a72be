#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <set>
#include <stdexcept>

#include "kosmodyn/sim/planar_deployment_system.hpp"

namespace kosmodyn::scenario {

using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

const FieldTable<SpatialHubSpec>& hub_table() {
  static const FieldTable<SpatialHubSpec> t{
      "tether_spatial.hub", "The central spacecraft (a rigid body).",
      {
          quantity(&SpatialHubSpec::mass_kg, "mass", dim::mass, 200.0, Range::positive(), "m_c (paper Table 1)"),
          quantity(&SpatialHubSpec::radius_m, "radius", dim::length, 2.0, Range::non_negative(),
                   "r: tether attachments at this radius about the geometric centre (paper Table 1)"),
          vec3(&SpatialHubSpec::inertia_kgm2, "inertia", dim::inertia, Vector3d(320, 320, 320),
               "Principal moments about the CM (paper Table 2; Fig. 5: [320, 320, 352])"),
          vec3(&SpatialHubSpec::cm_offset_m, "cm_offset", dim::length, Vector3d::Zero(),
               "CM relative to the geometric centre, hub axes (Fig. 5: [0.2, 0, 0] m = 0.1 r along x_c)"),
          quantity(&SpatialHubSpec::k_theta_Nms, "k_theta", dim::angular_momentum, -100.0, Range{std::nullopt, 0.0},
                   "Alignment torque gain of eq. (11), <= 0 (Table 1: -100 kg m^2/s)"),
      }};
  return t;
}

const FieldTable<SpatialSatelliteOverride>& override_table() {
  using O = SpatialSatelliteOverride;
  static const FieldTable<O> t{
      "tether_spatial.satellite_override", "Per-satellite values that differ from the common ones.",
      {
          integer(&O::index, "index", required, Range::at_least(1), "Satellite number, 1-based"),
          optional_quantity(&O::mass_kg, "mass", dim::mass, Range::positive(), "Mass"),
          optional_quantity(&O::stiffness_N, "stiffness", dim::force, Range::positive(), "Tether C = ES"),
          optional_quantity(&O::thrust_N, "thrust", dim::force, Range::non_negative(), "Thrust F_0"),
          optional_quantity(&O::thrust_angle_rad, "thrust_angle", dim::angle, {}, "Thrust angle phi"),
          optional_quantity(&O::size_m, "size", dim::length, Range::non_negative(), "Attachment offset r_k (rigid)"),
          optional_quantity(&O::rate_damping_Nms, "rate_damping", dim::angular_momentum, Range{std::nullopt, 0.0},
                            "K_omega of eq. (25)"),
          optional_quantity(&O::reel_inertia_kg, "reel_inertia", dim::mass, Range::positive(), "m_in"),
          optional_vec3(&O::inertia_kgm2, "inertia", dim::inertia, "Principal moments"),
          optional_vec3(&O::thrust_offset_m, "thrust_offset", dim::length, "Thrust point rel. to the CM, body axes"),
          optional_quantity(&O::attach_angle_rad, "attach_angle", dim::angle, {},
                            "Azimuth of the hub attachment and tether about z_c (default 2 pi (k-1)/N)"),
          optional_quantity(&O::separation_speed_mps, "separation_speed", dim::velocity, Range::non_negative(),
                            "This satellite's V_r"),
          optional_vec3(&O::separation_velocity_error_mps, "separation_velocity_error", dim::velocity,
                        "Added to this satellite's V_rk, hub axes"),
          optional_vec3(&O::thrust_misalignment_rad, "thrust_misalignment", dim::angle,
                        "Rotation vector of the thrust line (rigid; point masses use its z part as a phi error)"),
      }};
  return t;
}

const FieldTable<SpatialSatellitesSpec>& satellites_table() {
  using S = SpatialSatellitesSpec;
  static const FieldTable<S> t{
      "tether_spatial.satellites", "The satellites (common values, then per-satellite overrides).",
      {
          integer(&S::count, "count", 3LL, Range::at_least(1), "Number N of satellites (the paper: 3)"),
          choice(&S::model, "model", {"point", "rigid"}, "point", "Point masses or rigid bodies (paper §7)"),
          quantity(&S::mass_kg, "mass", dim::mass, 20.0, Range::positive(), "m (paper Table 1)"),
          vec3(&S::inertia_kgm2, "inertia", dim::inertia, Vector3d(0.32, 0.32, 0.32), "Principal moments (Table 2)"),
          quantity(&S::size_m, "size", dim::length, 0.2, Range::non_negative(),
                   "r_k: attachment offset along e_x toward the hub (rigid; Table 2)"),
          quantity(&S::stiffness_N, "stiffness", dim::force, 7070.0, Range::positive(), "C = ES (Table 2)"),
          quantity(&S::reel_inertia_kg, "reel_inertia", dim::mass, 0.2, Range::positive(), "m_in of eq. (15) (Table 2)"),
          quantity(&S::thrust_N, "thrust", dim::force, 2.0, Range::non_negative(), "F_0 (Table 1)"),
          quantity(&S::thrust_angle_rad, "thrust_angle", dim::angle, kPi / 3.0, {}, "phi (Table 1: 60 deg)"),
          vec3(&S::thrust_offset_m, "thrust_offset", dim::length, Vector3d::Zero(),
               "Thrust point rel. to the CM, body axes (a thrust line missing the CM, eq. (19))"),
          quantity(&S::rate_damping_Nms, "rate_damping", dim::angular_momentum, 0.0, Range{std::nullopt, 0.0},
                   "K_omega of eq. (25) (Fig. 6: -0.1 kg m^2/s)"),
          choice(&S::thrust_plane, "thrust_plane", {"inertial_spin_axis", "hub_z"}, "inertial_spin_axis",
                 "Point masses: thrust in the plane of the tether and this normal"),
          section_list(&S::overrides, "overrides", override_table(), "Per-satellite values"),
      }};
  return t;
}

const FieldTable<SpatialDeployerSpec>& deployer_table() {
  using D = SpatialDeployerSpec;
  static const FieldTable<D> t{
      "tether_spatial.deployer", "Brake-only deployers, eq. (15)-(16).",
      {
          choice(&D::law, "law", {"literal", "feedforward"}, "feedforward",
                 "Brake law: eq. (16) as printed, or with the nominal tension fed forward (docs/tether_spatial.md)"),
          quantity(&D::K_l, "K_l", dim::stiffness, 0.2, Range::non_negative(), "Length gain (Table 2: 0.2 kg/s^2)"),
          quantity(&D::K_v, "K_v", dim::damping, 7.8, Range::non_negative(), "Rate gain (Table 2: 7.8 kg/s)"),
          boolean(&D::hold_after_t2, "hold_after_t2", true, "Lock the reels from t2 on (digest §10.2)"),
          quantity(&D::min_brake_N, "min_brake", dim::force, 0.0, Range::non_negative(), "Smallest brake force"),
          choice(&D::initial_state, "initial_state", {"preloaded", "reel_equilibrium", "paper"}, "reel_equilibrium",
                 "Tethers and reels at t = 0: stretched to the nominal tension F_c(0) with the reel at the opening "
                 "rate (preloaded); at the tension that keeps the stretch steady under the brake law "
                 "(reel_equilibrium); unstretched, L(0) = l0, L'(0) = V_r, the paper's l(0), l'(0) (paper). "
                 "docs/tether_spatial.md"),
          quantity(&D::lock_time_s, "lock_time", dim::time, 0.0, Range::closed(0.0, 1e4),
                   "The lock at t2 (hold_after_t2) as a finite brake: the reel's speed ramped linearly to zero over "
                   "this time; 0: stopped at once (docs/tether_spatial.md, \"The lock at t2\")"),
      }};
  return t;
}

/// How long the planar program may take to reach omega_end: t2 plus ten times t2, at least 1e4 s
/// (Table 1: t_end = 1713 s with t2 = 600 s). A program that needs longer is refused; this bounds
/// what `check` and `run` spend on an infeasible program (issue 19: 11-19 s and unbounded memory).
double planar_program_horizon_s(double t2_s) { return t2_s + std::max(10.0 * t2_s, 1e4); }

const FieldTable<SpatialNominalSpec>& nominal_table() {
  using N = SpatialNominalSpec;
  static const FieldTable<N> t{
      "tether_spatial.nominal", "The nominal program the deployers track (part 1; paper eq. (9)-(11)).",
      {
          choice(&N::source, "source", {"planar", "aligned_closed_form"}, "planar",
                 "planar: run of the planar model of part 1 (same Table 1 data, l(0) = l0, k_theta = nominal.k_theta); "
                 "aligned_closed_form: its closed form with theta = theta_t (docs/tether_spatial.md)"),
          quantity(&N::brake_gain_kgps, "brake_gain", dim::damping, 0.202, Range::positive(), "k_v of eq. (10) (Table 1)"),
          quantity(&N::spin_rate0_radps, "spin_rate0", dim::angular_rate, 0.1, Range::positive(), "omega_0 (Table 1)"),
          quantity(&N::spin_rate_end_radps, "spin_rate_end", dim::angular_rate, 0.1, Range::positive(), "omega_end (Table 1)"),
          quantity(&N::separation_speed_mps, "separation_speed", dim::velocity, 0.1, Range::non_negative(), "V_r (Table 1)"),
          quantity(&N::l0_m, "l0", dim::length, 0.01, Range::positive(), "Initial length (not in the paper, digest §10.1)"),
          quantity(&N::k_theta_Nms, "k_theta", dim::angular_momentum, -100.0, Range{std::nullopt, 0.0},
                   "source planar: hub gain of eq. (11) in the planar program (Table 1: -100 kg m^2/s; "
                   "independent of hub.k_theta)"),
          quantity(&N::t1_s, "t1", dim::time, 200.0, Range::closed(0.0, 1e6), "End of thrust arc 1 (Table 1: tau_1 = 20)"),
          quantity(&N::t2_s, "t2", dim::time, 600.0, Range::closed(0.0, 1e6), "Start of arc 3 (Table 1: tau_2 = 60)"),
          optional_quantity(&N::hub_inertia_kgm2, "hub_inertia", dim::inertia, Range::positive(),
                            "The hub's z inertia the program is planned with: the design value (Table 1: 320 kg m^2); default: "
                            "hub.inertia's z. A disturbed hub then acts on the plant only (the deployers do not know it)"),
          quantity(&N::dt_s, "table_step", dim::time, 0.5, Range::positive(),
                   "Spacing of the tabulated program (planar: output grid of the planar run, plus its event times)"),
      },
      [](const Node& n, N& v) {
        if (v.t2_s < v.t1_s) n.child("t2").fail("t2 >= t1");
        // the planar program is tabulated at table_step up to its t_end, which check and run wait
        // for at most planar_program_horizon_s: bound the rows (memory) before running it
        const double rows = planar_program_horizon_s(v.t2_s) / v.dt_s;
        if (rows > 2e6)
          (n.has("table_step") ? n.child("table_step") : n).fail("a table_step giving at most 2e6 rows over the program's horizon of " +
                                                                   format_number(planar_program_horizon_s(v.t2_s)) + " s",
                                                               format_number(v.dt_s) + " s (" + std::to_string(std::llround(rows)) + " rows)");
      }};
  return t;
}

const FieldTable<SpatialSeparationSpec>& separation_table() {
  using S = SpatialSeparationSpec;
  static const FieldTable<S> t{
      "tether_spatial.separation", "Separation from the rigid spinning assembly, eq. (22)-(24).",
      {
          vec3(&S::omega0_radps, "omega0", dim::angular_rate, Vector3d(0, 0, 0.1),
               "Assembly angular velocity in hub axes (Fig. 5: [0.05, -0.05, 0.1] rad/s)"),
          optional_quantity(&S::speed_mps, "speed", dim::velocity, Range::non_negative(),
                            "V_r of every satellite, radial (default: nominal.separation_speed)"),
          optional_quantity(&S::l0_m, "l0", dim::length, Range::positive(), "Gap at separation (default: nominal.l0)"),
          vec3(&S::velocity_error_mps, "velocity_error", dim::velocity, Vector3d::Zero(), "Added to every V_rk, hub axes"),
      }};
  return t;
}

const FieldTable<SpatialOrbitSpec>& orbit_table() {
  using O = SpatialOrbitSpec;
  static const FieldTable<O> t{
      "tether_spatial.orbit", "Circular orbit of the system CM and Earth gravity (point mass).",
      {
          boolean(&O::enabled, "enabled", true, "false: no orbit and no gravity (a free system)"),
          quantity(&O::altitude_m, "altitude", dim::length, 500e3, Range::positive(), "H (Table 2: 500 km)"),
          quantity(&O::inclination_rad, "inclination", dim::angle, 0.0, {}, "Not given by the paper"),
          quantity(&O::raan_rad, "raan", dim::angle, 0.0, {}, "Not given by the paper"),
          quantity(&O::arg_latitude_rad, "arg_latitude", dim::angle, 0.0, {}, "Argument of latitude at t = 0"),
          quantity(&O::mu_m3ps2, "mu", dim::gravitational_parameter, 3.986004418e14, Range::positive(),
                   "Earth GM (WGS-84)"),
          boolean(&O::j2, "j2", false, "Add the J2 term (models/orbit; the paper uses a point mass, eq. (12))"),
          boolean(&O::gravity_gradient, "gravity_gradient", false,
                  "Gravity-gradient torque on the hub and rigid satellites (book §2.8.1; the paper neglects it)"),
      }};
  return t;
}

const FieldTable<SpatialSuccessSpec>& success_table() {
  using S = SpatialSuccessSpec;
  static const FieldTable<S> t{
      "tether_spatial.success", "Verdict of a run (docs/tether_spatial.md).",
      {
          quantity(&S::length_tol, "length_tol", dim::none, 0.02, Range::positive(), "|L - l_end| / l_end at the end"),
          quantity(&S::speed_tol_mps, "speed_tol", dim::velocity, 0.5, Range::positive(), "|d_dot| at the end"),
          quantity(&S::spin_tol, "spin_tol", dim::none, 0.10, Range::positive(), "|Omega - omega_end| / omega_end"),
          quantity(&S::symmetry_tol_rad, "symmetry_tol", dim::angle, 0.1745, Range::positive(), "Spacing error at the end"),
          quantity(&S::alpha_c_max_rad, "alpha_c_max", dim::angle, 1.5707963267948966, Range::positive(),
                   "Largest angle between a tether and the hub surface normal at its attachment; the run stops there "
                   "(90 deg: the tether touches the hub)"),
      }};
  return t;
}

Field<TetherSpatialSpec> montecarlo_field() {
  FieldDoc doc{"montecarlo", "section", "", "", "optional",
               "Campaign: runs, seed, dispersions (docs/montecarlo.md); used by `kosmodyn montecarlo`"};
  return {doc, [](const Node& parent, TetherSpatialSpec& out) {
            // only the tether campaign's section is read here; a path campaign's is read and
            // checked by scenario/campaign.cpp (which `kosmodyn check` also loads)
            if (auto c = parent.find("montecarlo"); c && is_tether_parameter_campaign(*c))
              out.montecarlo = read_montecarlo(*c, tether_spatial_dispersible());
          }};
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("tether_spatial: " + what);
}

SpatialSatelliteOverride& override_for(TetherSpatialSpec& spec, std::size_t k) {
  for (auto& o : spec.satellites.overrides)
    if (o.index == static_cast<long long>(k + 1)) return o;
  spec.satellites.overrides.push_back({});
  spec.satellites.overrides.back().index = static_cast<long long>(k + 1);
  return spec.satellites.overrides.back();
}

/// The nominal program of part 1 from the spatial case's own data (symmetric: the common
/// satellite values; the hub inertia about z).
control::NominalProgram aligned_program_for(const TetherSpatialSpec& spec, std::size_t N) {
  control::AlignedProgramParams ap;
  ap.satellites = static_cast<int>(N);
  ap.hub_inertia_kgm2 = spec.nominal.hub_inertia_kgm2.value_or(spec.hub.inertia_kgm2.z());
  ap.satellite_mass_kg = spec.satellites.mass_kg;
  ap.hub_radius_m = spec.hub.radius_m;
  ap.thrust_N = spec.satellites.thrust_N;
  ap.thrust_angle_rad = spec.satellites.thrust_angle_rad;
  ap.brake_gain_kgps = spec.nominal.brake_gain_kgps;
  ap.separation_speed_mps = spec.nominal.separation_speed_mps;
  ap.spin_rate0_radps = spec.nominal.spin_rate0_radps;
  ap.spin_rate_end_radps = spec.nominal.spin_rate_end_radps;
  ap.l0_m = spec.nominal.l0_m;
  ap.t1_s = spec.nominal.t1_s;
  ap.t2_s = spec.nominal.t2_s;
  ap.dt_s = spec.nominal.dt_s;
  ap.t_final_s = 0.0;  // the table ends 10 steps after t_end (the end values hold afterwards)
  return control::aligned_nominal_program(ap);
}

/// The planar model's run (sim::build_nominal_trajectory) on the same data: l(0) = nominal.l0
/// (the spatial tethers start at the same length), k_theta = nominal.k_theta (eq. (11), Table 1:
/// -100), J = the hub's z inertia. The run stops at t_end; the end values hold afterwards. The schedule is the
/// planar run's: t1, the end of braking t2 (the reel arrest) and t_end (omega_end reached).
control::NominalProgram planar_program_for(const TetherSpatialSpec& spec, std::size_t N) {
  sim::PlanarDeploymentConfig pc;
  pc.model.satellite_count = static_cast<int>(N);
  pc.model.hub_inertia_kgm2 = spec.nominal.hub_inertia_kgm2.value_or(spec.hub.inertia_kgm2.z());
  pc.model.hub_radius_m = spec.hub.radius_m;
  pc.model.satellite_mass_kg = spec.satellites.mass_kg;
  pc.program.thrust_N = spec.satellites.thrust_N;
  pc.program.thrust_angle_rad = spec.satellites.thrust_angle_rad;
  pc.program.t1_s = spec.nominal.t1_s;
  pc.program.t2_s = spec.nominal.t2_s;
  pc.program.brake_gain_kgps = spec.nominal.brake_gain_kgps;
  pc.program.hub_gain_kgm2ps = spec.nominal.k_theta_Nms;
  pc.program.omega_end_radps = spec.nominal.spin_rate_end_radps;
  pc.initial.l0_m = spec.nominal.l0_m;
  pc.initial.separation_speed_mps = spec.nominal.separation_speed_mps;
  pc.initial.omega0_radps = spec.nominal.spin_rate0_radps;
  pc.stop_at_t_end = true;
  // Long enough for any physical spin-up (Table 1: t_end = 1713 s); a program that does not
  // reach omega_end by then is rejected by build_nominal_trajectory.
  sim::RunOptions o = sim::default_planar_run_options(planar_program_horizon_s(spec.nominal.t2_s));
  o.output_interval_s = spec.nominal.dt_s;
  sim::NominalRun run;
  try {
    run = sim::build_nominal_trajectory(pc, o);
  } catch (const std::exception& e) {
    // the keys that shape the planned spin-up, in the order a user would look at them: the message
    // is reported at the first of them the file has (throw_model_error)
    throw std::invalid_argument(std::string("satellites.thrust_angle, satellites.thrust, nominal.spin_rate_end, nominal.spin_rate0, "
                                            "nominal.brake_gain, nominal.t1, nominal.t2 (nominal.source = planar): the planned deployment ") +
                                e.what());
  }
  control::ThrustSchedule sch;
  sch.t1_s = spec.nominal.t1_s;
  sch.t2_s = run.result.end_of_braking_time_s;
  sch.t_end_s = run.result.t_end_s;
  return control::NominalProgram(std::move(run.trajectory), sch, "planar model (sim::build_nominal_trajectory)");
}

control::NominalProgram nominal_program_for(const TetherSpatialSpec& spec, std::size_t N) {
  return spec.nominal.source == "aligned_closed_form" ? aligned_program_for(spec, N) : planar_program_for(spec, N);
}

}  // namespace

const FieldTable<TetherSpatialSpec>& tether_spatial_table() {
  using T = TetherSpatialSpec;
  static const FieldTable<T> t{
      "tether_spatial", "Top-level keys of kind `tether_spatial` (paper eq. (12)-(25)).",
      {
          section(&T::hub, "hub", hub_table(), "Hub"),
          section(&T::satellites, "satellites", satellites_table(), "Satellites"),
          section(&T::deployer, "deployer", deployer_table(), "Deployers"),
          section(&T::nominal, "nominal", nominal_table(), "Nominal program"),
          section(&T::separation, "separation", separation_table(), "Separation"),
          section(&T::orbit, "orbit", orbit_table(), "Orbit and gravity"),
          section(&T::success, "success", success_table(), "Success criteria"),
          montecarlo_field(),
      },
      [](const Node& n, T& s) {
        for (const auto& o : s.satellites.overrides)
          if (o.index > s.satellites.count)
            n.child("satellites").fail("override indices <= count (" + std::to_string(s.satellites.count) + ")",
                                       "index " + std::to_string(o.index));
      }};
  return t;
}

namespace {
/// The compiled case; the program is built from spec unless given.
TetherSpatialCase compile_case(const TetherSpatialSpec& spec, std::shared_ptr<const control::NominalProgram> program) {
  TetherSpatialCase c;
  const auto N = static_cast<std::size_t>(spec.satellites.count);
  require(N >= 1, "satellites.count must be >= 1");
  const bool rigid = spec.satellites.model == "rigid";
  auto& m = c.model;
  m.hub.mass_kg = spec.hub.mass_kg;
  m.hub.J_B = spec.hub.inertia_kgm2.asDiagonal();
  m.hub.k_theta_Nms = spec.hub.k_theta_Nms;
  m.hub.centre_B = -spec.hub.cm_offset_m;  // the CM is offset from the geometric centre (paper §7)
  m.gravity.enabled = spec.orbit.enabled;
  m.gravity.mu_m3ps2 = spec.orbit.mu_m3ps2;
  m.gravity.j2_enabled = spec.orbit.j2;
  m.gravity.gravity_gradient = spec.orbit.gravity_gradient;
  m.point_thrust_plane =
      spec.satellites.thrust_plane == "hub_z" ? models::PointThrustPlane::HubZ : models::PointThrustPlane::InertialSpinAxis;
  const double l0 = spec.separation.l0_m.value_or(spec.nominal.l0_m);
  const double Vr = spec.separation.speed_mps.value_or(spec.nominal.separation_speed_mps);
  for (std::size_t k = 0; k < N; ++k) {
    const SpatialSatelliteOverride* o = nullptr;
    for (const auto& q : spec.satellites.overrides)
      if (q.index == static_cast<long long>(k + 1)) o = &q;
    auto pick = [&](std::optional<double> SpatialSatelliteOverride::*f, double def) { return o && (o->*f) ? *(o->*f) : def; };
    auto pick3 = [&](std::optional<Vector3d> SpatialSatelliteOverride::*f, const Vector3d& def) {
      return o && (o->*f) ? *(o->*f) : def;
    };
    models::SpatialSatellite s;
    s.mass_kg = pick(&SpatialSatelliteOverride::mass_kg, spec.satellites.mass_kg);
    s.rigid = rigid;
    s.J_B = pick3(&SpatialSatelliteOverride::inertia_kgm2, spec.satellites.inertia_kgm2).asDiagonal();
    const double size = pick(&SpatialSatelliteOverride::size_m, spec.satellites.size_m);
    s.attach_B = rigid ? Vector3d(size, 0, 0) : Vector3d::Zero();  // e_x points to the hub (digest §10.8)
    const double az = pick(&SpatialSatelliteOverride::attach_angle_rad, 2.0 * kPi * static_cast<double>(k) / static_cast<double>(N));
    const Vector3d dir(std::cos(az), std::sin(az), 0.0);
    // Attachments at radius r about the geometric centre; the CM is offset (digest §10.11).
    s.hub_attach_B = spec.hub.radius_m * dir - spec.hub.cm_offset_m;
    s.stiffness_N = pick(&SpatialSatelliteOverride::stiffness_N, spec.satellites.stiffness_N);
    s.reel_inertia_kg = pick(&SpatialSatelliteOverride::reel_inertia_kg, spec.satellites.reel_inertia_kg);
    s.thrust_N = pick(&SpatialSatelliteOverride::thrust_N, spec.satellites.thrust_N);
    const Vector3d mis = pick3(&SpatialSatelliteOverride::thrust_misalignment_rad, Vector3d::Zero());
    const double phi = pick(&SpatialSatelliteOverride::thrust_angle_rad, spec.satellites.thrust_angle_rad);
    s.thrust_angle_rad = phi + (rigid ? 0.0 : mis.z());
    Vector3d dirB = models::nominal_rigid_thrust_dir_B(phi);
    if (mis.norm() > 0.0) dirB = Eigen::AngleAxisd(mis.norm(), mis.normalized()) * dirB;
    s.thrust_dir_B = dirB.normalized();
    s.thrust_point_B = pick3(&SpatialSatelliteOverride::thrust_offset_m, spec.satellites.thrust_offset_m);
    s.rate_damping_Nms = pick(&SpatialSatelliteOverride::rate_damping_Nms, spec.satellites.rate_damping_Nms);
    m.satellites.push_back(s);
    c.ic.tether_dir_B.push_back(dir);
    c.ic.l0_m.push_back(l0);
    const double vr = pick(&SpatialSatelliteOverride::separation_speed_mps, Vr);
    c.ic.V_r_B.push_back(vr * dir + spec.separation.velocity_error_mps +
                         pick3(&SpatialSatelliteOverride::separation_velocity_error_mps, Vector3d::Zero()));
  }
  models::validate(m);

  c.program = program != nullptr ? std::move(program) : std::make_shared<const control::NominalProgram>(nominal_program_for(spec, N));

  control::DeployerLawParams law;
  law.form = control::brake_law_form_from_string(spec.deployer.law);
  law.K_l_Npm = spec.deployer.K_l;
  law.K_v_Nspm = spec.deployer.K_v;
  law.hold_after_t2 = spec.deployer.hold_after_t2;
  law.min_brake_N = spec.deployer.min_brake_N;
  law.lock_time_s = spec.deployer.lock_time_s;
  c.deployers.assign(N, law);

  c.ic.orbit = spec.orbit.enabled;
  c.ic.altitude_m = spec.orbit.altitude_m;
  c.ic.inclination_rad = spec.orbit.inclination_rad;
  c.ic.raan_rad = spec.orbit.raan_rad;
  c.ic.arg_latitude_rad = spec.orbit.arg_latitude_rad;
  c.ic.w0_B = spec.separation.omega0_radps;
  using Start = sim::SpatialInitialConditions::TetherStart;
  c.ic.tether_start = spec.deployer.initial_state == "reel_equilibrium" ? Start::ReelEquilibrium
                      : spec.deployer.initial_state == "paper"          ? Start::Paper
                                                                        : Start::Preloaded;

  c.success.length_tol_rel = spec.success.length_tol;
  c.success.speed_tol_mps = spec.success.speed_tol_mps;
  c.success.spin_tol_rel = spec.success.spin_tol;
  c.success.symmetry_tol_rad = spec.success.symmetry_tol_rad;
  c.success.alpha_c_max_rad = spec.success.alpha_c_max_rad;
  return c;
}
}  // namespace

TetherSpatialCase compile_tether_spatial(const TetherSpatialSpec& spec) { return compile_case(spec, nullptr); }

TetherSpatialCase compile_tether_spatial(const TetherSpatialSpec& spec,
                                        std::shared_ptr<const control::NominalProgram> program) {
  return compile_case(spec, std::move(program));
}

TetherSpatialJob::TetherSpatialJob(const TetherSpatialCase& c, const CommonSpec& common)
    : Job(common),
      system_(c.model, c.program, c.deployers,
              sim::SpatialSystemOptions{c.success.alpha_c_max_rad}),
      monitor_(system_, c.success) {
  x0_ = system_.initial_state(c.ic);
}

nlohmann::json summary_json(const sim::SpatialRunSummary& s) {
  return {{"final_length_error_m", s.final_length_error_m},
          {"final_speed_error_mps", s.final_speed_error_mps},
          {"max_tracking_error_m", s.max_tracking_error_m},
          {"max_alpha_sat_rad", s.max_alpha_sat_rad},
          {"max_alpha_hub_rad", s.max_alpha_hub_rad},
          {"max_alpha_surface_rad", s.max_alpha_surface_rad},
          {"final_alpha_sat_rad", s.final_alpha_sat_rad},
          {"min_tension_N", s.min_tension_N},
          {"min_tension_after_lock_N", s.min_tension_after_lock_N},
          {"min_tension_after_lock_dt_s", s.min_tension_after_lock_dt_s},
          {"final_spin_rate_radps", s.final_spin_rate_radps},
          {"final_spin_rate_normal_radps", s.final_spin_rate_normal_radps},
          {"final_spin_axis_tilt_rad", s.final_spin_axis_tilt_rad},
          {"final_spin_error_rel", s.final_spin_error_rel},
          {"max_symmetry_error_rad", s.max_symmetry_error_rad},
          {"final_symmetry_error_rad", s.final_symmetry_error_rad},
          {"slack_events", s.slack_events},
          {"t_end_s", s.t_end_s}};
}

void TetherSpatialJob::add_results(const sim::RunResult& result, nlohmann::json& results,
                                   std::vector<std::string>& warnings) const {
  const auto s = monitor_.summary(result);
  results["success"] = s.success;
  results["verdict"] = s.reason;
  results["metrics"] = summary_json(s);
  results["nominal_program"] = {{"source", system_.program().source()},
                                {"t1_s", system_.program().schedule().t1_s},
                                {"t2_s", system_.program().schedule().t2_s},
                                {"t_end_s", system_.program().schedule().t_end_s}};
  if (!s.success) warnings.push_back("formation not achieved: " + s.reason);
}

KindInfo tether_spatial_kind() {
  return {"tether_spatial", "Spatial tethered formation: hub, N satellites, elastic tethers, deployers (paper eq. (12)-(25))",
          &tether_spatial_table(), [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
            const TetherSpatialSpec spec = tether_spatial_table().read(root);
            try {
              return std::make_unique<TetherSpatialJob>(compile_tether_spatial(spec), common);
            } catch (const std::invalid_argument& e) {
              // The bodies at separation depend on separation.l0, hub.radius and satellites.size;
              // the separation section is where the initial gap is set.
              const std::string m = e.what();
              if (m.rfind("initial conditions:", 0) == 0)
                for (const char* key : {"separation", "satellites"})
                  if (const auto s = root.find(key)) s->fail("a physical tether_spatial scenario", m);
              throw_model_error(root, "a physical tether_spatial scenario", m);
            }
          }};
}

const std::vector<DispersibleParameter>& tether_spatial_dispersible() {
  static const std::vector<DispersibleParameter> p = {
      {"separation.omega0", dim::angular_rate, 3, false, "assembly rate, hub axes"},
      {"separation.speed", dim::velocity, 1, true, "V_r"},
      {"separation.velocity_error", dim::velocity, 3, true, "added to V_rk, hub axes (speed and direction errors)"},
      {"separation.l0", dim::length, 1, false, "gap at separation"},
      {"hub.cm_offset", dim::length, 3, false, "hub CM offset"},
      {"hub.inertia", dim::inertia, 3, false, "hub principal moments (inertia asymmetry)"},
      {"hub.k_theta", dim::angular_momentum, 1, false, "eq. (11) gain"},
      {"satellites.mass", dim::mass, 1, true, "satellite mass"},
      {"satellites.stiffness", dim::force, 1, true, "tether C = ES"},
      {"satellites.thrust", dim::force, 1, true, "thrust magnitude"},
      {"satellites.thrust_angle", dim::angle, 1, true, "thrust angle phi"},
      {"satellites.thrust_misalignment", dim::angle, 3, true, "thrust-line rotation vector"},
      {"satellites.rate_damping", dim::angular_momentum, 1, true, "K_omega"},
      {"deployer.K_l", dim::stiffness, 1, false, "deployer length gain"},
      {"deployer.K_v", dim::damping, 1, false, "deployer rate gain"},
  };
  return p;
}

bool is_tether_parameter_campaign(const Node& mc) {
  if (mc.has("success") || mc.has("series")) return false;
  const auto list = mc.find("dispersions");
  if (!list || !list->is_list()) return true;
  std::set<std::string> names;
  for (const auto& p : tether_spatial_dispersible()) names.insert(p.name);
  for (const Node& e : list->elements()) {
    if (!e.is_map() || e.has("path") || !e.has("parameter")) return false;
    const Node p = e.child("parameter");
    if (!p.is_scalar() || !names.count(p.as_string())) return false;
  }
  return true;
}

nlohmann::json apply_dispersions(const MonteCarloSpec& mc, std::uint64_t index, TetherSpatialSpec& spec) {
  sim::CounterRng rng(static_cast<std::uint64_t>(mc.seed), index);
  nlohmann::json drawn = nlohmann::json::object();
  const auto N = static_cast<std::size_t>(spec.satellites.count);
  auto v3 = [](const std::vector<double>& v) { return Vector3d(v[0], v[1], v[2]); };
  auto mode3 = [](const DispersionSpec& d, const Vector3d& nom, const std::vector<double>& x) {
    return Vector3d(apply_mode(d, nom[0], x[0]), apply_mode(d, nom[1], x[1]), apply_mode(d, nom[2], x[2]));
  };
  auto record = [&](const std::string& name, const nlohmann::json& value) { drawn[name] = value; };
  auto as_json = [](const Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  for (const auto& d : mc.dispersions) {
    const std::string& p = d.parameter;
    if (!d.per_satellite) {
      const auto x = draw(d, rng);
      auto scalar = [&](double& target) {
        target = apply_mode(d, target, x[0]);
        record(p, target);
      };
      auto vector = [&](Vector3d& target) {
        target = mode3(d, target, x);
        record(p, as_json(target));
      };
      if (p == "separation.omega0") vector(spec.separation.omega0_radps);
      else if (p == "separation.velocity_error") vector(spec.separation.velocity_error_mps);
      else if (p == "hub.cm_offset") vector(spec.hub.cm_offset_m);
      else if (p == "hub.inertia") vector(spec.hub.inertia_kgm2);
      else if (p == "hub.k_theta") scalar(spec.hub.k_theta_Nms);
      else if (p == "deployer.K_l") scalar(spec.deployer.K_l);
      else if (p == "deployer.K_v") scalar(spec.deployer.K_v);
      else if (p == "separation.l0") {
        double v = spec.separation.l0_m.value_or(spec.nominal.l0_m);
        scalar(v);
        spec.separation.l0_m = v;
      } else if (p == "separation.speed") {
        // All satellites together; the nominal program keeps its own V_r.
        double v = spec.separation.speed_mps.value_or(spec.nominal.separation_speed_mps);
        scalar(v);
        spec.separation.speed_mps = v;
      } else {
        // A satellite parameter drawn once for all satellites: applied to each one's value.
        for (std::size_t k = 0; k < N; ++k) {
          auto& o = override_for(spec, k);
          auto sc = [&](std::optional<double>& f, double def) { f = apply_mode(d, f.value_or(def), x[0]); };
          auto vc = [&](std::optional<Vector3d>& f) { f = mode3(d, f.value_or(Vector3d::Zero()), x); };
          if (p == "satellites.mass") sc(o.mass_kg, spec.satellites.mass_kg);
          else if (p == "satellites.stiffness") sc(o.stiffness_N, spec.satellites.stiffness_N);
          else if (p == "satellites.thrust") sc(o.thrust_N, spec.satellites.thrust_N);
          else if (p == "satellites.thrust_angle") sc(o.thrust_angle_rad, spec.satellites.thrust_angle_rad);
          else if (p == "satellites.rate_damping") sc(o.rate_damping_Nms, spec.satellites.rate_damping_Nms);
          else if (p == "satellites.thrust_misalignment") vc(o.thrust_misalignment_rad);
        }
        record(p, d.width == 1 ? nlohmann::json(x[0]) : as_json(v3(x)));
      }
      continue;
    }
    for (std::size_t k = 0; k < N; ++k) {
      const auto x = draw(d, rng);
      auto& o = override_for(spec, k);
      const std::string name = p + "#" + std::to_string(k + 1);
      auto sc = [&](std::optional<double>& f, double def) {
        f = apply_mode(d, f.value_or(def), x[0]);
        record(name, *f);
      };
      auto vc = [&](std::optional<Vector3d>& f) {
        f = mode3(d, f.value_or(Vector3d::Zero()), x);
        record(name, as_json(*f));
      };
      if (p == "separation.speed") sc(o.separation_speed_mps, spec.separation.speed_mps.value_or(spec.nominal.separation_speed_mps));
      else if (p == "separation.velocity_error") vc(o.separation_velocity_error_mps);
      else if (p == "satellites.mass") sc(o.mass_kg, spec.satellites.mass_kg);
      else if (p == "satellites.stiffness") sc(o.stiffness_N, spec.satellites.stiffness_N);
      else if (p == "satellites.thrust") sc(o.thrust_N, spec.satellites.thrust_N);
      else if (p == "satellites.thrust_angle") sc(o.thrust_angle_rad, spec.satellites.thrust_angle_rad);
      else if (p == "satellites.rate_damping") sc(o.rate_damping_Nms, spec.satellites.rate_damping_Nms);
      else if (p == "satellites.thrust_misalignment") vc(o.thrust_misalignment_rad);
    }
  }
  return drawn;
}

TetherSpatialCampaign load_tether_spatial_campaign(const std::string& file_path) {
  TetherSpatialCampaign c;
  c.file = file_path;
  // The same reading as every scenario: a UTF-8 file name, the size limit, a clear message.
  const std::string text = read_scenario_file(file_path);
  c.sha256 = sha256_hex(text);
  const Node root = Node::load_string(text, file_path);
  const std::vector<std::string> common_keys = {"name", "description", "kind", "integrator", "run"};
  const auto kinds = std::vector<std::string>{"tether_spatial"};
  if (root.is_map() && root.has("kind") && root.child("kind").is_scalar() && root.child("kind").as_string() != "tether_spatial")
    root.child("kind").fail("kind tether_spatial (the only kind with Monte Carlo dispersions)");
  c.common = common_table(kinds).read(root.with_known_keys(tether_spatial_table().keys()));
  c.spec = tether_spatial_table().read(root.with_known_keys(common_keys));
  if (c.spec.montecarlo) c.mc = *c.spec.montecarlo;
  try {
    // The undispersed case must be valid; its program is the one every run tracks.
    c.nominal_program = compile_tether_spatial(c.spec).program;
  } catch (const std::invalid_argument& e) {
    throw_model_error(root, "a physical tether_spatial scenario", e.what());
  }
  return c;
}

PreparedSpatialRun prepare_tether_spatial_run(const TetherSpatialCampaign& c, std::size_t index) {
  PreparedSpatialRun p;
  TetherSpatialSpec spec = c.spec;
  p.parameters = apply_dispersions(c.mc, index, spec);
  p.job = std::make_unique<TetherSpatialJob>(
      c.nominal_program ? compile_tether_spatial(spec, c.nominal_program) : compile_tether_spatial(spec), c.common);
  return p;
}

nlohmann::json run_prepared(PreparedSpatialRun& p, const std::vector<sim::Observer*>& observers) {
  nlohmann::json row = {{"status", "error"}, {"success", false}, {"reason", ""}, {"parameters", p.parameters}};
  std::vector<sim::Observer*> obs = p.job->observers();
  obs.insert(obs.end(), observers.begin(), observers.end());
  const sim::RunResult res = sim::simulate(p.job->system(), p.job->initial_state(), p.job->run_options(), obs);
  const sim::SpatialRunSummary s = p.job->monitor().summary(res);
  row["status"] = res.ok ? "ok" : "failed";
  row["success"] = s.success;
  row["reason"] = s.reason;
  row["reason_class"] = s.reason_class;
  row["metrics"] = summary_json(s);
  row["metrics"]["steps"] = res.stats.steps;
  row["metrics"]["rhs_evaluations"] = res.stats.rhs_evaluations;
  row["timing"] = {{"wall_time_s", res.wall_time_s}};  // not a metric: it varies from run to run
  return row;
}

nlohmann::json run_tether_spatial_once(const TetherSpatialCampaign& c, std::size_t index,
                                       const std::vector<sim::Observer*>& observers) {
  try {
    PreparedSpatialRun p = prepare_tether_spatial_run(c, index);
    return run_prepared(p, observers);
  } catch (const std::exception& e) {
    return {{"status", "error"},
            {"success", false},
            {"reason", std::string("invalid run: ") + e.what()},
            {"reason_class", "invalid run"}};
  }
}

}  // namespace kosmodyn::scenario
