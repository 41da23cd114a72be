#include "kosmodyn/models/actuators/reaction_wheel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::actuators {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRpm = 2.0 * kPi / 60.0;

void require(bool ok, const std::string& name, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument("reaction wheel '" + name + "': " + field + " must be " + expected);
}
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void validate(ReactionWheelParams& w) {
  const std::string& n = w.name;
  require(w.axis_B.allFinite() && w.axis_B.norm() > 0.0, n, "axis", "a finite non-zero vector");
  w.axis_B.normalize();
  require(std::isfinite(w.inertia_kgm2) && w.inertia_kgm2 > 0.0, n, "inertia", "finite and > 0 kg m^2");
  require(w.max_speed_rad_s > 0.0 && !std::isnan(w.max_speed_rad_s), n, "max_speed", "> 0 rad/s");
  const WheelDriveParams& d = w.drive;
  require(std::isfinite(d.gain) && d.gain > 0.0, n, "drive.gain", "finite and > 0");
  require(d.max_torque_Nm > 0.0 && !std::isnan(d.max_torque_Nm), n, "max_torque", "> 0 N m");
  require(finite_non_negative(d.threshold_Nm) && d.threshold_Nm < d.max_torque_Nm, n, "drive.threshold",
          "in [0, max_torque)");
  require(finite_non_negative(d.lag_s), n, "drive.lag", "finite and >= 0 s");
  if (d.curve == TorqueSpeedCurve::Linear) {
    require(std::isfinite(w.max_speed_rad_s), n, "max_speed", "finite with the linear torque-speed curve");
    require(finite_non_negative(d.knee_speed_rad_s) && d.knee_speed_rad_s < w.max_speed_rad_s, n,
            "drive.knee_speed", "in [0, max_speed)");
  }
  if (d.curve == TorqueSpeedCurve::Table) {
    const auto& s = d.table_speed_rad_s;
    const auto& k = d.table_factor;
    require(s.size() >= 2 && s.size() == k.size(), n, "drive.torque_speed_table", "at least two (speed, factor) rows");
    require(s.front() == 0.0, n, "drive.torque_speed_table", "a first row at speed 0");
    for (std::size_t i = 0; i < s.size(); ++i) {
      require(std::isfinite(s[i]) && (i == 0 || s[i] > s[i - 1]), n, "drive.torque_speed_table", "speeds strictly ascending");
      require(std::isfinite(k[i]) && k[i] >= 0.0 && k[i] <= 1.0, n, "drive.torque_speed_table", "factors in [0, 1]");
    }
  }
  if (w.mode == WheelCommandMode::Speed)
    require(std::isfinite(d.speed_loop_gain_Nm_s) && d.speed_loop_gain_Nm_s > 0.0, n, "speed_loop_gain",
            "finite and > 0 N m s/rad in speed mode");
  const WheelFrictionParams& f = w.friction;
  require(finite_non_negative(f.coulomb_Nm), n, "friction.coulomb", "finite and >= 0 N m");
  require(finite_non_negative(f.static_Nm) && (f.static_Nm == 0.0 || f.static_Nm >= f.coulomb_Nm), n, "friction.static",
          "0 or >= friction.coulomb");
  require(finite_non_negative(f.stribeck_speed_rad_s), n, "friction.stribeck_speed", "finite and >= 0 rad/s");
  require(finite_non_negative(f.viscous_Nm_s), n, "friction.viscous", "finite and >= 0 N m s/rad");
  require(std::isfinite(w.cogging.amplitude) && std::abs(w.cogging.amplitude) < 1.0, n, "cogging.amplitude", "in (-1, 1)");
  require(w.cogging.pole_pairs >= 0, n, "cogging.pole_pairs", ">= 0");
  require(w.cogging.amplitude == 0.0 || w.cogging.pole_pairs > 0, n, "cogging.pole_pairs", "> 0 with a cogging amplitude");
  require(std::isfinite(w.imbalance.static_kg_m) && std::isfinite(w.imbalance.dynamic_kg_m2) && w.imbalance.position_B.allFinite(),
          n, "imbalance", "finite");
  const WheelPowerParams& p = w.power;
  require(std::isfinite(p.motor_efficiency) && p.motor_efficiency > 0.0 && p.motor_efficiency <= 1.0, n, "power.motor_efficiency",
          "in (0, 1]");
  require(std::isfinite(p.drive_efficiency) && p.drive_efficiency > 0.0 && p.drive_efficiency <= 1.0, n, "power.drive_efficiency",
          "in (0, 1]");
  require(finite_non_negative(p.idle_power_W), n, "power.idle", "finite and >= 0 W");
  // The angle reference: e1 the body axis least aligned with the spin axis, made orthogonal.
  Vec3 ref = Vec3::UnitX();
  if (std::abs(w.axis_B.x()) > std::abs(w.axis_B.y())) ref = Vec3::UnitY();
  if (std::abs(w.axis_B.dot(ref)) > std::abs(w.axis_B.z())) ref = Vec3::UnitZ();
  w.e1_B = (ref - w.axis_B.dot(ref) * w.axis_B).normalized();
  w.e2_B = w.axis_B.cross(w.e1_B);
}

double torque_speed_factor_curve(const ReactionWheelParams& w, double Omega) {
  const double s = std::abs(Omega);
  if (w.drive.curve == TorqueSpeedCurve::Linear) {
    if (s <= w.drive.knee_speed_rad_s) return 1.0;
    return std::max(0.0, (w.max_speed_rad_s - s) / (w.max_speed_rad_s - w.drive.knee_speed_rad_s));
  }
  const auto& v = w.drive.table_speed_rad_s;
  const auto& k = w.drive.table_factor;
  if (s >= v.back()) return k.back();
  const auto it = std::upper_bound(v.begin(), v.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - v.begin());  // v[i-1] <= s < v[i]
  const double f = (s - v[i - 1]) / (v[i] - v[i - 1]);
  return k[i - 1] + f * (k[i] - k[i - 1]);
}

double cogging_factor_sine(const WheelCoggingParams& c, double gamma) {
  return 1.0 + c.amplitude * std::sin(static_cast<double>(c.pole_pairs) * gamma);
}

double sliding_friction_Nm(const WheelFrictionParams& f, double Omega, int direction) {
  double dry = f.coulomb_Nm;
  if (f.static_Nm > f.coulomb_Nm) {
    if (f.stribeck_speed_rad_s > 0.0) {
      const double r = Omega / f.stribeck_speed_rad_s;
      dry += (f.static_Nm - f.coulomb_Nm) * std::exp(-r * r);
    }
  }
  return static_cast<double>(direction) * dry + f.viscous_Nm_s * Omega;
}

double electrical_power_W(const WheelPowerParams& p, double M_e, double Omega) {
  const double mech = M_e * Omega;  // power the motor gives the rotor (negative when braking)
  const double eta = p.motor_efficiency * p.drive_efficiency;
  if (mech >= 0.0) return p.idle_power_W + mech / eta;
  return p.idle_power_W + (p.regenerative ? mech * eta : 0.0);
}

ImbalanceLoad imbalance_load_B(const ReactionWheelParams& w, double Omega, double gamma) {
  ImbalanceLoad out;
  if (!w.imbalance.any()) return out;
  const double c = std::cos(gamma), s = std::sin(gamma), w2 = Omega * Omega;
  const Vec3 e_r = c * w.e1_B + s * w.e2_B;
  const Vec3 e_t = -s * w.e1_B + c * w.e2_B;
  out.force_B = w.imbalance.static_kg_m * w2 * e_r;
  out.torque_B = w.imbalance.position_B.cross(out.force_B) - w.imbalance.dynamic_kg_m2 * w2 * e_t;
  return out;
}

std::vector<std::string> wheel_preset_names() { return {"DM1-20", "DM20-250", "ring", "ball_axis"}; }

ReactionWheelParams wheel_preset(const std::string& name) {
  ReactionWheelParams w;
  w.name = name;
  if (name == "DM1-20") {
    // book §1.11 (seed L1203): up to 0.02 N m; 1 N m s at 6000 rpm; mass 1.5 kg (§4.2).
    w.max_speed_rad_s = 6000.0 * kRpm;
    w.inertia_kgm2 = 1.0 / w.max_speed_rad_s;  // 1.5915e-3 kg m^2 (digest book_ch1 §7.2)
    w.drive.max_torque_Nm = 0.02;
  } else if (name == "DM20-250") {
    // book §4.2 (seed L3428): 20 N m s, 1100 rpm, torque from 0.002 (breakaway) to 0.25 N m.
    w.max_speed_rad_s = 1100.0 * kRpm;
    w.inertia_kgm2 = 20.0 / w.max_speed_rad_s;  // 0.1736 kg m^2 (digest book_ch3_4 §2.2)
    w.drive.max_torque_Nm = 0.25;
    w.drive.threshold_Nm = 0.002;
  } else if (name == "ring") {
    // book §1.11 (seed L1209/1225): Salyut/Almaz ring, up to 200 N m and 1000 N m s at 80 rpm.
    w.max_speed_rad_s = 80.0 * kRpm;
    w.inertia_kgm2 = 1000.0 / w.max_speed_rad_s;  // 119.37 kg m^2
    w.drive.max_torque_Nm = 200.0;
  } else if (name == "ball_axis") {
    // book §1.11 (seed L1242): the magnetically suspended ball wheel, up to 3 N m and 200 N m s
    // about any axis; one axis of it. The book gives neither speed nor rotor inertia: a hollow
    // steel sphere of 0.64 m diameter is assumed to reach 200 N m s at 1000 rpm (an assumption,
    // set inertia or max_speed to override).
    w.max_speed_rad_s = 1000.0 * kRpm;
    w.inertia_kgm2 = 200.0 / w.max_speed_rad_s;
    w.drive.max_torque_Nm = 3.0;
  } else {
    std::string list;
    for (const std::string& p : wheel_preset_names()) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument("unknown reaction wheel preset '" + name + "' (known: " + list + ")");
  }
  return w;
}

}  // namespace kosmodyn::models::actuators
