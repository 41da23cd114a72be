#pragma once
// Everything a scenario's environment holds, as one const model, and the sample of it at one
// (t, r_I, v_I): density, velocity relative to the atmosphere, Sun, illumination, field.
// A pure function: the sample is recomputed from the model and the state at every call.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kosmodyn/models/environment/atmosphere.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/spherical_harmonic_field.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"

namespace kosmodyn::models::environment {

enum class SunModel { LowPrecision, Erfa };
enum class EclipseModel { None, Cylindrical, Conical };
enum class FieldModel { TiltedDipole, AlignedDipole, Wmm };

struct EnvironmentModel {
  orbit::CentralBody body;  ///< modern constants by default
  EarthOrientation earth;   ///< epoch + precession-nutation (make_earth_orientation)
  SunEphemeris sun;         ///< make_sun_ephemeris(epoch)
  SunModel sun_model = SunModel::LowPrecision;
  EclipseModel eclipse = EclipseModel::Conical;
  double solar_irradiance_1au_W_m2 = 1361.0;  ///< Kopp & Lean 2011
  ExponentialAtmosphere atmosphere;
  bool corotating_atmosphere = true;  ///< the air turns with the Earth (v_rel = v - w_E x r)
  FieldModel field_model = FieldModel::TiltedDipole;
  DipoleField dipole;  ///< AlignedDipole uses its P3 with zero tilt
  /// Wmm: the World Magnetic Model in force at the epoch (world_magnetic_model_for; static data).
  const GaussCoefficients* wmm = nullptr;
};

/// Builds the model for an epoch with the given constants (and defaults for the rest).
EnvironmentModel make_environment(const Epoch& epoch, const orbit::CentralBody& body);

/// What to evaluate (a component that is off costs nothing).
struct EnvironmentNeeds {
  bool atmosphere = true;
  bool sun = true;
  bool field = true;
};

struct EnvironmentSample {
  double altitude_m = 0.0;
  double density_kg_m3 = 0.0;
  Vec3 v_rel_I = Vec3::Zero();     ///< velocity relative to the atmosphere [m/s]
  Vec3 r_sun_I = Vec3::Zero();     ///< geocentric Sun [m]
  Vec3 s_I = Vec3::UnitX();        ///< unit vector spacecraft -> Sun
  double illumination = 1.0;       ///< visible fraction of the solar disc
  double solar_pressure_Pa = 0.0;  ///< p including the illumination
  Vec3 B_I = Vec3::Zero();         ///< geomagnetic induction [T]
};

/// Throws std::domain_error below the surface (from the atmosphere and the eclipse models).
EnvironmentSample sample_environment(const EnvironmentModel& m, const EnvironmentNeeds& needs, double t_s,
                                     const Vec3& r_I, const Vec3& v_I);

}  // namespace kosmodyn::models::environment
