// GCC 12 reports a false -Wrestrict inside std::string operator+ as inlined from
// scenario/fields.hpp detail::vec_text (GCC bug 105329); it is not in this file's code.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "kosmodyn/scenario/orbit_scenario.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "kosmodyn/models/disturbances/survey.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::scenario {
namespace {

namespace orb = models::orbit;
namespace env = models::environment;
namespace dist = models::disturbances;
using math::Mat3;
using math::Vec3;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// ---- specs mirroring the file ---------------------------------------------------------------

struct OrbitSpec {
  std::optional<double> altitude_m, semi_major_axis_m;
  double eccentricity = 0, inclination_rad = 0, raan_rad = 0, argp_rad = 0, anomaly_rad = 0;
  bool j2 = true;
};
const FieldTable<OrbitSpec>& orbit_table() {
  static const FieldTable<OrbitSpec> t{
      "orbit",
      "Initial orbit of the centre of mass, as Keplerian elements in the inertial frame (GCRS). Give `altitude` "
      "(circular orbit, above the reference radius) or `semi_major_axis` with `eccentricity`.",
      {
          optional_quantity(&OrbitSpec::altitude_m, "altitude", dim::length, Range::positive(), "Circular orbit: altitude above the reference radius"),
          optional_quantity(&OrbitSpec::semi_major_axis_m, "semi_major_axis", dim::length, Range::positive(), "Ellipse: semi-major axis a"),
          quantity(&OrbitSpec::eccentricity, "eccentricity", dim::none, 0.0, Range::half_open(0.0, 1.0), "Eccentricity e (needs semi_major_axis when > 0)"),
          quantity(&OrbitSpec::inclination_rad, "inclination", dim::angle, required, Range::closed(0.0, 3.14159265358979323846), "Inclination i"),
          quantity(&OrbitSpec::raan_rad, "raan", dim::angle, 0.0, Range{}, "Longitude of the ascending node (0 for an equatorial orbit)"),
          quantity(&OrbitSpec::argp_rad, "argument_of_perigee", dim::angle, 0.0, Range{}, "Argument of perigee (0 for a circular orbit)"),
          quantity(&OrbitSpec::anomaly_rad, "true_anomaly", dim::angle, 0.0, Range{},
                   "True anomaly; for a circular orbit the argument of latitude (from the node)"),
          boolean(&OrbitSpec::j2, "j2", true, "Include the J2 zonal term in the orbit"),
      },
      [](const Node& node, OrbitSpec& o) {
        if (o.altitude_m.has_value() == o.semi_major_axis_m.has_value())
          node.fail("exactly one of `altitude` (circular) or `semi_major_axis`",
                    o.altitude_m ? "both" : "neither");
        if (o.altitude_m && o.eccentricity != 0.0) node.child("eccentricity").fail("0 with `altitude` (use semi_major_axis for an ellipse)");
      }};
  return t;
}

struct PlateSpec {
  std::string name;
  Eigen::Vector3d normal{1, 0, 0}, centre{0, 0, 0};
  double area_m2 = 0, specular = 0;
};
const FieldTable<PlateSpec>& plate_table() {
  static const FieldTable<PlateSpec> t{
      "plate",
      "A flat single-sided plate of the surface (aerodynamics and solar pressure act on its centre).",
      {
          text(&PlateSpec::name, "name", "", "Name for messages"),
          vec3(&PlateSpec::normal, "normal", dim::none, required, "Outer normal, body axes (normalised)"),
          quantity(&PlateSpec::area_m2, "area", dim::area, required, Range::positive(), "Area"),
          vec3(&PlateSpec::centre, "centre", dim::length, required, "Centre of the plate (centre of pressure), body geometry axes"),
          quantity(&PlateSpec::specular, "specular_reflectivity", dim::none, 0.0, Range::closed(0, 1),
                   "Book's epsilon: 0 absorbing, 1 mirror (solar pressure)"),
      },
      [](const Node& node, PlateSpec& p) {
        if (!(p.normal.norm() > 0)) node.child("normal").fail("a non-zero vector");
        p.normal.normalize();
      }};
  return t;
}

struct BoxSpec {
  Eigen::Vector3d edges{1, 1, 1}, centre{0, 0, 0};
  double specular = 0;
};
const FieldTable<BoxSpec>& box_table() {
  static const FieldTable<BoxSpec> t{
      "box",
      "A rectangular bus: six outward plates.",
      {
          vec3(&BoxSpec::edges, "edges", dim::length, required, "Edge lengths along body x, y, z"),
          vec3(&BoxSpec::centre, "centre", dim::length, Eigen::Vector3d::Zero(), "Centre of the box, body geometry axes"),
          quantity(&BoxSpec::specular, "specular_reflectivity", dim::none, 0.0, Range::closed(0, 1), "Specular fraction of every face"),
      },
      [](const Node& node, BoxSpec& b) {
        if (!(b.edges.minCoeff() > 0)) node.child("edges").fail("three positive edge lengths");
      }};
  return t;
}

struct SpacecraftSpec {
  double mass_kg = 0;
  Eigen::Vector3d moments{1, 1, 1}, products{0, 0, 0}, cm{0, 0, 0}, dipole{0, 0, 0};
  std::optional<BoxSpec> box;
  std::vector<PlateSpec> plates;
  double aero_c = 2.0;
};
const FieldTable<SpacecraftSpec>& spacecraft_table() {
  static const FieldTable<SpacecraftSpec> t{
      "spacecraft",
      "The rigid spacecraft: mass, inertia about the centre of mass, surface and residual magnetic dipole.",
      {
          quantity(&SpacecraftSpec::mass_kg, "mass", dim::mass, required, Range::positive(), "Mass (surface forces on the orbit, energy)"),
          vec3(&SpacecraftSpec::moments, "moments_of_inertia", dim::inertia, required, "Axial moments I_x, I_y, I_z about the centre of mass"),
          vec3(&SpacecraftSpec::products, "products_of_inertia", dim::inertia, Eigen::Vector3d::Zero(),
               "Book products I_xy, I_xz, I_yz = sum m x y etc. (positive sums; the tensor carries them with a minus, book §2.1)"),
          vec3(&SpacecraftSpec::cm, "centre_of_mass", dim::length, Eigen::Vector3d::Zero(),
               "Centre of mass in the geometry axes of the plates (torques are about it)"),
          optional_section(&SpacecraftSpec::box, "box", box_table(), "Rectangular bus surface"),
          section_list(&SpacecraftSpec::plates, "plates", plate_table(), "Extra plates (solar arrays, booms)"),
          vec3(&SpacecraftSpec::dipole, "residual_dipole", dim::magnetic_dipole, Eigen::Vector3d::Zero(), "Residual magnetic moment P, body axes"),
          quantity(&SpacecraftSpec::aero_c, "aero_coefficient", dim::none, 2.0, Range::non_negative(),
                   "Free-molecular force coefficient c (book §2.8.2: 2 for the inelastic impact)"),
      }};
  return t;
}

struct AttitudeSpec {
  std::string mode = "free";
  std::string reference = "orbital_book_a";
  Eigen::Vector3d angles{0, 0, 0}, rate{0, 0, 0};
  std::string representation = "quaternion";
};
const FieldTable<AttitudeSpec>& attitude_table() {
  static const FieldTable<AttitudeSpec> t{
      "attitude",
      "Initial attitude: the body relative to a reference frame by three angles of the 1-2-3 sequence (about x, "
      "then the new y, then the new z; book §2.2 Krylov angles roll, yaw, pitch for orbital_book_a; Ex. 2.8 roll, "
      "pitch, yaw for orbital_book_b), and the body rate relative to that frame.",
      {
          choice(&AttitudeSpec::mode, "mode", {"free", "held"}, "free",
                 "free: the attitude moves under the torques; held: ideal stabilisation at the initial attitude relative "
                 "to the orbital frame (only the orbit is integrated; the torques are what a controller must reject)"),
          choice(&AttitudeSpec::reference, "reference", {"orbital_book_a", "orbital_book_b", "inertial"}, "orbital_book_a",
                 "Reference frame: book F_orb-A (y0 radial, z0 = -orbit normal), F_orb-B (z0 radial, y0 = orbit normal) or inertial"),
          vec3(&AttitudeSpec::angles, "angles", dim::angle, Eigen::Vector3d::Zero(), "1-2-3 angles of the body relative to the reference"),
          vec3(&AttitudeSpec::rate, "rate", dim::angular_rate, Eigen::Vector3d::Zero(),
               "Body rate relative to the reference frame, body axes (orbital references add the orbital rate)"),
          choice(&AttitudeSpec::representation, "representation", {"quaternion", "dcm"}, "quaternion", "Integrated attitude representation"),
      },
      [](const Node& node, AttitudeSpec& a) {
        if (a.mode == "held" && a.reference == "inertial") node.child("reference").fail("an orbital reference with mode: held", "inertial");
        if (a.mode == "held" && a.rate.norm() != 0.0) node.child("rate").fail("no relative rate with mode: held");
      }};
  return t;
}

struct AtmosphereSpec {
  double scale = 1.0;
  bool corotating = true;
};
const FieldTable<AtmosphereSpec>& atmosphere_table() {
  static const FieldTable<AtmosphereSpec> t{
      "atmosphere",
      "Piecewise-exponential density of Vallado, Fundamentals of Astrodynamics, Table 8-4 (0-1000 km, static mean).",
      {
          quantity(&AtmosphereSpec::scale, "scale", dim::none, 1.0, Range::positive(), "Density multiplier (bracket solar activity)"),
          boolean(&AtmosphereSpec::corotating, "corotating", true, "The air turns with the Earth"),
      }};
  return t;
}

struct FieldSpec {
  std::string model = "tilted_dipole";
  double tilt_rad = 11.5 * kDeg, pole_longitude_rad = -72.68 * kDeg, B0_T = 0.31e-4, R0_m = 6370e3;
};
const FieldTable<FieldSpec>& field_table() {
  static const FieldTable<FieldSpec> t{
      "field",
      "Geomagnetic field, fixed in the Earth and turning with it: the book's dipole (§6.2.2) or the WMM.",
      {
          choice(&FieldSpec::model, "model", {"tilted_dipole", "aligned_dipole", "wmm"}, "tilted_dipole",
                 "Tilted dipole, the dipole along the Earth's axis (book eq. (6.1)), or the World Magnetic "
                 "Model (WMM-2020/2025, degree 12, picked by the epoch; the other keys do not apply)"),
          quantity(&FieldSpec::tilt_rad, "tilt", dim::angle, 11.5 * kDeg, Range::closed(0, 3.14159265358979323846), "Dipole tilt (book: about 11.5 deg)"),
          quantity(&FieldSpec::pole_longitude_rad, "pole_longitude", dim::angle, -72.68 * kDeg, Range{},
                   "East longitude of the north geomagnetic pole (IGRF-13 2020: -72.68 deg; not in the book)"),
          quantity(&FieldSpec::B0_T, "equatorial_field", dim::magnetic_field, 0.31e-4, Range::non_negative(),
                   "Equatorial field at reference_radius (book §6.2.2: 0.31e-4 T at 6370 km)"),
          quantity(&FieldSpec::R0_m, "reference_radius", dim::length, 6370e3, Range::positive(), "Radius where equatorial_field applies"),
      }};
  return t;
}

struct EnvironmentSpec {
  std::string sun = "low_precision", eclipse = "conical";
  double irradiance = 1361.0;
  AtmosphereSpec atmosphere;
  FieldSpec field;
};
const FieldTable<EnvironmentSpec>& environment_table() {
  static const FieldTable<EnvironmentSpec> t{
      "environment",
      "Sun, shadow, atmosphere and geomagnetic field.",
      {
          choice(&EnvironmentSpec::sun, "sun", {"low_precision", "erfa"}, "low_precision",
                 "Sun ephemeris: Astronomical Almanac low-precision (0.01 deg) or ERFA eraEpv00"),
          choice(&EnvironmentSpec::eclipse, "eclipse", {"none", "cylindrical", "conical"}, "conical",
                 "Earth shadow: none, the book's cylinder (Ex. 2.9), or umbra + penumbra"),
          quantity(&EnvironmentSpec::irradiance, "solar_irradiance", dim::power / dim::area, 1361.0, Range::positive(),
                   "Total solar irradiance at 1 au (Kopp & Lean 2011: 1361 W/m^2)"),
          section(&EnvironmentSpec::atmosphere, "atmosphere", atmosphere_table(), "Atmospheric density"),
          section(&EnvironmentSpec::field, "field", field_table(), "Geomagnetic field"),
      }};
  return t;
}

struct DisturbanceSpec {
  bool gg = true, aero = false, srp = false, mag = false, forces = false;
};
const FieldTable<DisturbanceSpec>& disturbance_table() {
  static const FieldTable<DisturbanceSpec> t{
      "disturbances",
      "Which disturbance torques of book §2.8 act (each can be switched on or off).",
      {
          boolean(&DisturbanceSpec::gg, "gravity_gradient", true, "Gravity-gradient torque, book eq. (2.19)"),
          boolean(&DisturbanceSpec::aero, "aerodynamic", false, "Aerodynamic torque of the plates, book §2.8.2"),
          boolean(&DisturbanceSpec::srp, "solar_pressure", false, "Solar radiation pressure torque, book §2.8.3 (eclipse-aware)"),
          boolean(&DisturbanceSpec::mag, "magnetic", false, "Residual-dipole torque P x B, book §2.8.3"),
          boolean(&DisturbanceSpec::forces, "forces_on_orbit", false, "Aerodynamic and solar-pressure forces also move the orbit"),
      }};
  return t;
}

struct OrbitAttitudeSpec {
  std::string epoch = "2026-03-20T00:00:00Z";
  double dut1_s = 0.0;
  std::string constants = "modern";
  OrbitSpec orbit;
  SpacecraftSpec spacecraft;
  AttitudeSpec attitude;
  EnvironmentSpec environment;
  DisturbanceSpec disturbances;
};
const FieldTable<OrbitAttitudeSpec>& orbit_attitude_table() {
  static const FieldTable<OrbitAttitudeSpec> t{
      "orbit_attitude",
      "Top-level keys of kind `orbit_attitude`: one rigid spacecraft, its orbit, environment and disturbance torques.",
      {
          text(&OrbitAttitudeSpec::epoch, "epoch", "2026-03-20T00:00:00Z", "Scenario epoch t = 0, UTC, YYYY-MM-DDTHH:MM:SSZ"),
          quantity(&OrbitAttitudeSpec::dut1_s, "dut1", dim::time, 0.0, Range::closed(-0.9, 0.9), "UT1 - UTC at the epoch"),
          choice(&OrbitAttitudeSpec::constants, "constants", {"modern", "book"}, "modern",
                 "Earth constants: modern (mu = 398600.4418 km^3/s^2, R = 6378.137 km, J2 = 1.08262668e-3, WGS-84 "
                 "flattening) or the book's (mu = 398602 km^3/s^2, R = 6370 km, sphere)"),
          section(&OrbitAttitudeSpec::orbit, "orbit", orbit_table(), "Initial orbit"),
          section(&OrbitAttitudeSpec::spacecraft, "spacecraft", spacecraft_table(), "The spacecraft"),
          section(&OrbitAttitudeSpec::attitude, "attitude", attitude_table(), "Initial attitude"),
          section(&OrbitAttitudeSpec::environment, "environment", environment_table(), "Environment models"),
          section(&OrbitAttitudeSpec::disturbances, "disturbances", disturbance_table(), "Disturbance switches"),
      }};
  return t;
}

OrbitAttitudeSetup build_setup(const Node& root, const OrbitAttitudeSpec& s, double run_end_s) {
  OrbitAttitudeSetup out;
  env::Epoch epoch;
  try {
    epoch = env::epoch_from_iso8601_utc(s.epoch, s.dut1_s);
  } catch (const std::invalid_argument& e) {
    root.child("epoch").fail("a UTC epoch YYYY-MM-DDTHH:MM:SSZ in 1960..2100", "'" + s.epoch + "' (" + e.what() + ")");
  }
  const orb::CentralBody body = s.constants == "book" ? orb::earth_book() : orb::earth_modern();
  sim::OrbitAttitudeModel& m = out.model;
  m.environment = env::make_environment(epoch, body);
  m.environment.sun_model = s.environment.sun == "erfa" ? env::SunModel::Erfa : env::SunModel::LowPrecision;
  m.environment.eclipse = s.environment.eclipse == "none"          ? env::EclipseModel::None
                          : s.environment.eclipse == "cylindrical" ? env::EclipseModel::Cylindrical
                                                                   : env::EclipseModel::Conical;
  m.environment.solar_irradiance_1au_W_m2 = s.environment.irradiance;
  m.environment.atmosphere.scale = s.environment.atmosphere.scale;
  m.environment.corotating_atmosphere = s.environment.atmosphere.corotating;
  const FieldSpec& f = s.environment.field;
  m.environment.field_model = f.model == "aligned_dipole" ? env::FieldModel::AlignedDipole
                              : f.model == "wmm"          ? env::FieldModel::Wmm
                                                          : env::FieldModel::TiltedDipole;
  if (m.environment.field_model == env::FieldModel::Wmm) {
    // The model in force at the epoch must cover the whole run: the WMM is not extrapolated.
    const Node field = root.child("environment").child("field");
    const Node fn = field.child("model");
    // The dipole's keys mean nothing to the WMM: say so rather than ignore them.
    for (const char* key : {"tilt", "pole_longitude", "equatorial_field", "reference_radius"})
      if (const auto k = field.find(key)) k->fail("no dipole key with field model wmm (it has its own coefficients)", key);
    try {
      const double y0 = env::decimal_year_utc(epoch, 0.0), y1 = env::decimal_year_utc(epoch, run_end_s);
      m.environment.wmm = &env::world_magnetic_model_for(y0);
      if (y1 > m.environment.wmm->valid_to_year)
        throw std::invalid_argument("the run ends at " + std::to_string(y1) + " (decimal year), after the end of " +
                                    m.environment.wmm->name + "'s validity (" +
                                    std::to_string(m.environment.wmm->valid_to_year) + ")");
    } catch (const std::invalid_argument& e) {
      fn.fail("a field model valid over the run", e.what());
    }
  }
  m.environment.dipole.tilt_rad = f.tilt_rad;
  m.environment.dipole.pole_longitude_rad = f.pole_longitude_rad;
  m.environment.dipole.P3_T_m3 = f.B0_T * f.R0_m * f.R0_m * f.R0_m;  // book [6.2-f]: B0 = P3 / r^3
  m.j2 = s.orbit.j2;

  const SpacecraftSpec& sc = s.spacecraft;
  const Node sc_node = root.find("spacecraft") ? root.child("spacecraft") : root.missing_section("spacecraft");
  models::InertiaTensor J;
  try {
    J = models::InertiaTensor::from_moments_and_products(sc.moments.x(), sc.moments.y(), sc.moments.z(), sc.products.x(),
                                                         sc.products.y(), sc.products.z());
  } catch (const std::invalid_argument& e) {
    sc_node.child("moments_of_inertia").fail("a physically realisable inertia tensor", e.what());
  }
  m.rigid = models::make_rigid_body_model(J);
  m.mass_kg = sc.mass_kg;
  m.disturbance.I_B = J.matrix();
  m.disturbance.aero_coefficient = sc.aero_c;
  m.disturbance.residual_dipole_B = sc.dipole;
  if (sc.box) m.disturbance.surface = dist::box_surface(sc.box->edges, sc.box->centre, sc.box->specular);
  m.disturbance.surface.cm_B = sc.cm;
  for (const PlateSpec& p : sc.plates)
    m.disturbance.surface.plates.push_back(dist::Plate{p.name, p.normal, p.area_m2, p.centre, p.specular});
  m.torques.gravity_gradient = s.disturbances.gg;
  m.torques.aerodynamic = s.disturbances.aero;
  m.torques.solar_pressure = s.disturbances.srp;
  m.torques.magnetic = s.disturbances.mag;
  m.surface_forces_on_orbit = s.disturbances.forces;
  if ((m.torques.aerodynamic || m.torques.solar_pressure || m.surface_forces_on_orbit) && m.disturbance.surface.plates.empty())
    root.child("disturbances").fail("a spacecraft surface (spacecraft.box or spacecraft.plates) for aerodynamic or solar-pressure effects",
                                    "no plates");
  m.attitude = models::parse_attitude_representation(s.attitude.representation);

  const OrbitSpec& o = s.orbit;
  const Node orbit_node = root.child("orbit");
  orb::KeplerianElements el;
  if (o.altitude_m) {
    el = orb::circular_elements(body.radius_m + *o.altitude_m, o.inclination_rad, o.raan_rad, o.anomaly_rad);
  } else {
    el = orb::elements_from_semi_major_axis(*o.semi_major_axis_m, o.eccentricity, o.inclination_rad, o.raan_rad, o.argp_rad, o.anomaly_rad);
    if (orb::periapsis_radius(el) <= body.radius_m)
      orbit_node.fail("a perigee above the reference radius " + format_number(body.radius_m) + " m",
                      "perigee radius " + format_number(orb::periapsis_radius(el)) + " m");
  }
  out.orbit = orb::state_from_elements(el, body.mu_m3_s2);
  out.reference = s.attitude.reference;
  out.C_BR = math::dcm_from_angles(math::kSeq123, s.attitude.angles);
  out.w_rel_B = s.attitude.rate;
  if (s.attitude.mode == "held") out.model.held_C_BA = initial_attitude_book_a(out);
  return out;
}

/// Accumulates the disturbance breakdown and the attitude relative to F_orb-A at every output.
class OrbitAttitudeMonitor final : public sim::Observer {
 public:
  explicit OrbitAttitudeMonitor(const sim::spacecraft::SpacecraftSystem& sys) : sys_(sys) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason == sim::OutputReason::EventBefore) return;
    // The disturbance torques at this state: the attitude (the held one relative to F_orb-A, or
    // the integrated one) and the shared environment-and-forces step of the assembly's pipeline.
    const sim::OrbitAttitudeModel& m = sys_.model().base;
    const Vec3 r_I = blocks().r_I.of(x), v_I = blocks().v_I.of(x);
    const Mat3 C_BI = m.held_C_BA ? Mat3(*m.held_C_BA * orb::book_a_from_inertial(r_I, v_I))
                                  : models::dcm_from_attitude_state(m.attitude, blocks().attitude.of(x));
    models::environment::EnvironmentSample env;
    dist::DisturbanceBreakdown torque;
    Vec3 a_I;
    sim::orbit_environment_and_forces(m, t, r_I, v_I, C_BI, env, torque, a_I);
    acc_.add(torque);
    const math::KrylovAngles a = sys_.attitude_book_a(x);
    max_roll_ = std::max(max_roll_, std::abs(a.roll_phi));
    max_yaw_ = std::max(max_yaw_, std::abs(a.yaw_psi));
    max_pitch_ = std::max(max_pitch_, std::abs(a.pitch_theta));
    if (have_prev_ && (prev_pitch_ > 0) != (a.pitch_theta > 0) && t > prev_t_)
      crossings_.push_back(prev_t_ + (t - prev_t_) * prev_pitch_ / (prev_pitch_ - a.pitch_theta));
    prev_t_ = t;
    prev_pitch_ = a.pitch_theta;
    have_prev_ = true;
  }
  void write(nlohmann::json& results) const {
    nlohmann::json b;
    for (dist::Component c : dist::kComponents) {
      const dist::TorqueStats st = acc_.stats(c);
      b[dist::to_string(c)] = {{"max_N_m", st.max_N_m}, {"mean_N_m", st.mean_N_m}, {"rms_N_m", st.rms_N_m}};
    }
    b["dominant"] = dist::to_string(acc_.dominant());
    b["samples"] = acc_.samples();
    results["disturbance_breakdown"] = b;
    nlohmann::json a{{"max_abs_roll_rad", max_roll_}, {"max_abs_yaw_rad", max_yaw_}, {"max_abs_pitch_rad", max_pitch_},
                     {"pitch_zero_crossings", crossings_.size()}};
    if (crossings_.size() >= 3)
      a["pitch_frequency_rad_s"] = 3.14159265358979323846 * static_cast<double>(crossings_.size() - 1) / (crossings_.back() - crossings_.front());
    results["attitude_book_a"] = a;
  }

 private:
  const sim::OrbitAttitudeBlocks& blocks() const { return sys_.body_blocks(); }
  const sim::spacecraft::SpacecraftSystem& sys_;
  dist::BreakdownAccumulator acc_;
  double max_roll_ = 0, max_yaw_ = 0, max_pitch_ = 0, prev_t_ = 0, prev_pitch_ = 0;
  bool have_prev_ = false;
  std::vector<double> crossings_;
};

class OrbitAttitudeJob final : public Job {
 public:
  OrbitAttitudeJob(const OrbitAttitudeSetup& s, const CommonSpec& c)
      : Job(c), setup_(s), system_(orbit_attitude_preset_model(s.model)), monitor_(system_) {
    const std::optional<Mat3> C_BA = initial_attitude_book_a(setup_);
    if (!C_BA) {
      x0_ = system_.initial_state(setup_.orbit, math::quat_from_dcm(setup_.C_BR), setup_.w_rel_B);
    } else {
      const Mat3 C_BI = *C_BA * orb::book_a_from_inertial(setup_.orbit.r_I, setup_.orbit.v_I);
      const Vec3 w_B = C_BI * orb::orbital_frame_rate_I(setup_.orbit.r_I, setup_.orbit.v_I) + setup_.w_rel_B;
      x0_ = system_.initial_state(setup_.orbit, math::quat_from_dcm(C_BI), w_B);
    }
  }
  sim::HybridSystem& system() override { return system_; }
  sim::Vector initial_state() const override { return x0_; }
  std::vector<sim::Observer*> observers() override { return {&monitor_}; }
  void add_results(const sim::RunResult& r, nlohmann::json& results, std::vector<std::string>& warnings) const override {
    monitor_.write(results);
    const double mu = system_.model().base.environment.body.mu_m3_s2;
    const orb::CartesianState s0 = setup_.orbit;
    results["initial_orbital_rate_rad_s"] = s0.r_I.cross(s0.v_I).norm() / s0.r_I.squaredNorm();
    for (const sim::EventRecord& ev : r.events)
      if (ev.name == "sc.ground") warnings.push_back("the spacecraft reached the ground (altitude 0) at t = " + format_number(ev.t_s) + " s");
    if (r.x_end.size() == static_cast<Eigen::Index>(system_.state_size())) {
      const orb::CartesianState s{system_.body_blocks().r_I.of(r.x_end), system_.body_blocks().v_I.of(r.x_end)};
      try {
        const orb::KeplerianElements el = orb::elements_from_state(s, mu);
        results["final_elements"] = {{"p_m", el.p_m}, {"e", el.e}, {"i_rad", el.i_rad}, {"raan_rad", el.raan_rad},
                                     {"argp_rad", el.argp_rad}, {"nu_rad", el.nu_rad}};
      } catch (const std::invalid_argument& e) {
        warnings.push_back(std::string("final elements undefined: ") + e.what());
      }
    }
  }

 private:
  OrbitAttitudeSetup setup_;
  sim::spacecraft::SpacecraftSystem system_;
  sim::Vector x0_;
  mutable OrbitAttitudeMonitor monitor_;
};

}  // namespace

/// The kind `orbit_attitude` is a preset of the spacecraft assembly: the body, its orbit and the
/// disturbances with no components, no clock (no renormalisation), the same state layout and
/// the same recorded signals first (shown equal to the retired hand-written OrbitAttitudeSystem at
/// commit 898a482; docs/validation.md).
sim::spacecraft::SpacecraftModel orbit_attitude_preset_model(const sim::OrbitAttitudeModel& m) {
  sim::spacecraft::SpacecraftModel sc;
  sc.base = m;
  sc.renormalize_at_tick = false;
  return sc;
}


OrbitAttitudeSetup read_orbit_attitude_setup(const Node& root, double run_end_s) {
  return build_setup(root, orbit_attitude_table().read(root), run_end_s);
}

std::optional<Mat3> initial_attitude_book_a(const OrbitAttitudeSetup& s) {
  if (s.reference == "inertial") return std::nullopt;
  if (s.reference == "orbital_book_b") return Mat3(s.C_BR * orb::book_b_from_orbital() * orb::book_a_from_orbital().transpose());
  return s.C_BR;
}

std::string format_breakdown(const dist::BreakdownAccumulator& b) {
  std::string out = "torque              max [N m]     mean [N m]    rms [N m]\n";
  char line[160];
  for (dist::Component c : dist::kComponents) {
    const dist::TorqueStats st = b.stats(c);
    std::snprintf(line, sizeof line, "%-18s  %-12.4e  %-12.4e  %.4e\n", dist::to_string(c).c_str(), st.max_N_m, st.mean_N_m, st.rms_N_m);
    out += line;
  }
  out += "dominant: " + dist::to_string(b.dominant()) + " (" + std::to_string(b.samples()) + " samples)\n";
  return out;
}

DisturbanceSurveyReport survey_scenario_file(const std::string& file, int samples) {
  const LoadedScenario loaded = load_scenario_file(file, builtin_registry());  // full check of the file
  const Node root = Node::load_file(file);
  if (loaded.common.kind != "orbit_attitude")
    root.child("kind").fail("kind orbit_attitude for a disturbance survey", loaded.common.kind);
  const OrbitAttitudeSetup setup = read_orbit_attitude_setup(root.with_known_keys(common_table({"orbit_attitude"}).keys()));
  const std::optional<Mat3> C_BA = initial_attitude_book_a(setup);
  if (!C_BA) root.child("attitude").child("reference").fail("an orbital attitude reference for a survey along the orbit", "inertial");
  const env::EnvironmentModel& m = setup.model.environment;
  const orb::KeplerianElements el = orb::elements_from_state(setup.orbit, m.body.mu_m3_s2);
  DisturbanceSurveyReport r;
  r.breakdown = dist::survey_along_orbit(setup.model.disturbance, setup.model.torques, m, el, *C_BA, samples);
  r.period_s = orb::period(el, m.body.mu_m3_s2);
  r.altitude_m = env::altitude_above_ellipsoid(setup.orbit.r_I, m.earth.pole_I, m.body.radius_m, m.body.flattening);
  char head[512];
  std::snprintf(head, sizeof head, "%s: disturbance torques along one orbit (period %.1f s, initial altitude %.1f km), attitude held\n",
                file.c_str(), r.period_s, r.altitude_m / 1e3);
  r.text = head + format_breakdown(r.breakdown);
  return r;
}

KindInfo orbit_attitude_kind() {
  return {"orbit_attitude", "One rigid spacecraft: orbit (two-body + J2), environment and the disturbance torques of book §2.8.",
          &orbit_attitude_table(), [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
            return std::make_unique<OrbitAttitudeJob>(read_orbit_attitude_setup(root, common.run.t_final_s), common);
          }};
}

}  // namespace kosmodyn::scenario
