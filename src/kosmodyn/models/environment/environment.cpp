#include "kosmodyn/models/environment/environment.hpp"

#include "kosmodyn/models/disturbances/solar_pressure.hpp"
#include "kosmodyn/models/environment/eclipse.hpp"

namespace kosmodyn::models::environment {

EnvironmentModel make_environment(const Epoch& epoch, const orbit::CentralBody& body) {
  EnvironmentModel m;
  m.body = body;
  m.earth = make_earth_orientation(epoch);
  m.sun = make_sun_ephemeris(epoch);
  return m;
}

EnvironmentSample sample_environment(const EnvironmentModel& m, const EnvironmentNeeds& needs, double t,
                                     const Vec3& r_I, const Vec3& v_I) {
  EnvironmentSample s;
  s.altitude_m = altitude_above_ellipsoid(r_I, m.earth.pole_I, m.body.radius_m, m.body.flattening);
  if (needs.atmosphere) {
    s.density_kg_m3 = density_exponential(m.atmosphere, s.altitude_m);
    s.v_rel_I = v_I;
    if (m.corotating_atmosphere) s.v_rel_I -= earth_angular_velocity_I(m.earth, m.body.rotation_rate_rad_s).cross(r_I);
  }
  if (needs.sun) {
    s.r_sun_I = (m.sun_model == SunModel::Erfa) ? sun_position_erfa_I(m.earth.epoch, t) : sun_position_low_precision_I(m.sun, t);
    const Vec3 d = s.r_sun_I - r_I;
    const double dn = d.norm();
    s.s_I = d / dn;
    switch (m.eclipse) {
      case EclipseModel::None: s.illumination = 1.0; break;
      case EclipseModel::Cylindrical: s.illumination = illumination_cylindrical(r_I, s.r_sun_I, m.body.radius_m); break;
      case EclipseModel::Conical: s.illumination = illumination_conical(r_I, s.r_sun_I, m.body.radius_m, kSolarRadius_m); break;
    }
    s.solar_pressure_Pa = s.illumination * disturbances::solar_pressure_at(dn, m.solar_irradiance_1au_W_m2);
  }
  if (needs.field) {
    if (m.field_model == FieldModel::AlignedDipole) {
      s.B_I = dipole_field(r_I, m.earth.pole_I, m.dipole.P3_T_m3);
    } else if (m.field_model == FieldModel::Wmm) {
      if (m.wmm == nullptr) throw std::logic_error("environment: field model wmm without coefficients");
      const Mat3 C_EI = earth_fixed_from_inertial(m.earth, t);
      s.B_I = C_EI.transpose() * spherical_harmonic_field_E(*m.wmm, C_EI * r_I, decimal_year_utc(m.earth.epoch, t));
    } else {
      s.B_I = dipole_field_I(m.dipole, earth_fixed_from_inertial(m.earth, t), r_I);
    }
  }
  return s;
}

}  // namespace kosmodyn::models::environment
