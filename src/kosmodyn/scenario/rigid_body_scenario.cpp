#include "kosmodyn/scenario/rigid_body_scenario.hpp"

#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <set>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"

namespace kosmodyn::scenario {

namespace {

// ---- specs (mirror the file) ---------------------------------------------------------------

struct BodySpec {
  std::string name;
  std::optional<Eigen::Vector3d> principal_moments;
  std::optional<Eigen::Matrix3d> inertia;
  std::string attitude_state;
  models::InertiaTensor J_B;  // derived in the check
};

struct AttitudeSpec {
  std::vector<double> quaternion;
  std::optional<Eigen::Vector3d> angles;
  std::string sequence;
  math::Quat q_BI = math::quat_identity();  // derived in the check
};

struct RotorSpecYaml {
  std::string name;
  Eigen::Vector3d axis{};
  double axial_inertia = 0;
  double speed = 0;
  double motor_torque = 0;
};

struct TorqueSpec {
  Eigen::Vector3d body{}, inertial{};
};

struct RigidBodyScenarioSpec {
  BodySpec body;
  AttitudeSpec initial_attitude;
  Eigen::Vector3d initial_rate{};
  TorqueSpec torque;
  std::vector<RotorSpecYaml> rotors;
  std::string rotor_drive;
  double renormalize_period = 0;
  double energy_warning = 0;
};

const std::vector<std::string>& sequence_names() {
  static const std::vector<std::string> names{"1-2-3", "1-3-2", "2-1-3", "2-3-1", "3-1-2", "3-2-1",
                                              "1-2-1", "1-3-1", "2-1-2", "2-3-2", "3-1-3", "3-2-3"};
  return names;
}

math::AxisSequence parse_sequence(const std::string& s) {
  return math::AxisSequence{{s[0] - '0', s[2] - '0', s[4] - '0'}};
}

// ---- tables --------------------------------------------------------------------------------

const FieldTable<BodySpec>& body_table() {
  static const FieldTable<BodySpec> t{
      "rigid_body.body",
      "The body: name, inertia about the centre of mass in body axes (rotors counted as locked), and how the "
      "attitude is integrated. Give exactly one of `principal_moments` and `inertia`.",
      {
          text(&BodySpec::name, "name", "body", "Name; prefixes the state and signal names (`body.w_B[0]`)"),
          optional_vec3(&BodySpec::principal_moments, "principal_moments", dim::inertia,
                        "Principal moments I_x, I_y, I_z (body axes = principal axes)"),
          optional_mat3(&BodySpec::inertia, "inertia", dim::inertia,
                        "Full inertia tensor J (off-diagonal = minus the products of inertia, book §2.1)"),
          choice(&BodySpec::attitude_state, "attitude_state", {"quaternion", "dcm"}, "quaternion",
                 "Integrated attitude: quaternion q_BI or direction-cosine matrix C_BI (paper eqs. (18), (20))"),
      },
      [](const Node& node, BodySpec& b) {
        if (b.principal_moments.has_value() == b.inertia.has_value()) {
          node.fail("exactly one of principal_moments and inertia", b.inertia ? "both" : "neither");
        }
        const char* key = b.inertia ? "inertia" : "principal_moments";
        try {
          b.J_B = b.inertia ? models::InertiaTensor(*b.inertia)
                            : models::InertiaTensor::diagonal((*b.principal_moments)[0], (*b.principal_moments)[1],
                                                              (*b.principal_moments)[2]);
          const auto check = models::check_inertia(b.J_B.matrix());
          if (!check.positive_definite) throw std::invalid_argument("a moment of inertia is zero (not positive definite)");
        } catch (const std::invalid_argument& e) {
          node.child(key).fail("a physically realisable, positive-definite inertia tensor", e.what());
        }
      }};
  return t;
}

const FieldTable<AttitudeSpec>& attitude_table() {
  static const FieldTable<AttitudeSpec> t{
      "rigid_body.initial_attitude",
      "Initial attitude of the body relative to the inertial frame, either as the quaternion q_BI "
      "(Hamilton, scalar first; docs/conventions.md) or as three angles of a rotation sequence from the inertial "
      "frame to the body (C_BI = R(a3) R(a2) R(a1), passive). Left out: identity.",
      {
          quantity_list(&AttitudeSpec::quaternion, "quaternion", dim::none, Range{},
                        "q_BI = [q0, q1, q2, q3], scalar first, norm 1 within 1e-6 (normalised on load)"),
          optional_vec3(&AttitudeSpec::angles, "angles", dim::angle, "Three angles of `sequence`"),
          choice(&AttitudeSpec::sequence, "sequence", sequence_names(), "3-2-1", "Axis sequence of `angles` (body axes, in order)"),
      },
      [](const Node& node, AttitudeSpec& a) {
        const bool has_q = node.has("quaternion");
        if (has_q && a.angles) node.fail("at most one of quaternion and angles", "both");
        if (node.has("sequence") && !a.angles) node.child("sequence").fail("angles given with the sequence", "no angles");
        if (has_q) {
          const Node qn = node.child("quaternion");
          if (a.quaternion.size() != 4) qn.fail("a list of 4 numbers [q0, q1, q2, q3]");
          const math::Quat q(a.quaternion[0], a.quaternion[1], a.quaternion[2], a.quaternion[3]);
          if (!(std::abs(q.norm() - 1.0) <= 1e-6)) qn.fail("a unit quaternion (norm 1 within 1e-6)", "norm " + format_number(q.norm()));
          a.q_BI = math::quat_normalized(q);
        } else if (a.angles) {
          a.q_BI = math::quat_from_dcm(math::dcm_from_angles(parse_sequence(a.sequence), *a.angles));
        }
      }};
  return t;
}

const FieldTable<RotorSpecYaml>& rotor_table() {
  static const FieldTable<RotorSpecYaml> t{
      "rigid_body.rotor",
      "A rotor (wheel) spinning about a fixed axis of the body; its speed is relative to the body.",
      {
          text(&RotorSpecYaml::name, "name", required, "Name; prefixes its state and signals (`wheel1.Omega`)"),
          vec3(&RotorSpecYaml::axis, "axis", dim::none, required, "Spin axis in body axes (normalised on load)"),
          quantity(&RotorSpecYaml::axial_inertia, "axial_inertia", dim::inertia, required, Range::positive(),
                   "Moment of inertia of the rotor about its axis"),
          quantity(&RotorSpecYaml::speed, "speed", dim::angular_rate, 0.0, Range{}, "Initial speed relative to the body"),
          quantity(&RotorSpecYaml::motor_torque, "motor_torque", dim::torque, 0.0, Range{},
                   "Constant axial motor torque (rotor_drive: motor_torque only)"),
      },
      [](const Node& node, RotorSpecYaml& r) {
        if (!(r.axis.norm() > 0.0)) node.child("axis").fail("a non-zero axis", "[0, 0, 0]");
      }};
  return t;
}

const FieldTable<TorqueSpec>& torque_table() {
  static const FieldTable<TorqueSpec> t{
      "rigid_body.torque",
      "Constant external torque about the centre of mass: M_B = body + C_BI inertial. Left out: torque-free.",
      {
          vec3(&TorqueSpec::body, "body", dim::torque, Eigen::Vector3d::Zero(), "Torque fixed in body axes"),
          vec3(&TorqueSpec::inertial, "inertial", dim::torque, Eigen::Vector3d::Zero(), "Torque fixed in inertial axes"),
      }};
  return t;
}

const FieldTable<RigidBodyScenarioSpec>& rigid_body_table() {
  static const FieldTable<RigidBodyScenarioSpec> t{
      "rigid_body",
      "One rigid body, or a gyrostat with fixed-axis rotors (a preset of the spacecraft assembly, docs/rigid_body.md): "
      "Euler's equations with the attitude integrated as a quaternion or a DCM.",
      {
          section(&RigidBodyScenarioSpec::body, "body", body_table(), "The body"),
          section(&RigidBodyScenarioSpec::initial_attitude, "initial_attitude", attitude_table(), "Initial attitude q_BI"),
          vec3(&RigidBodyScenarioSpec::initial_rate, "initial_rate", dim::angular_rate, Eigen::Vector3d::Zero(),
               "Initial body rate w_BI_B (relative to inertial, body axes)"),
          section(&RigidBodyScenarioSpec::torque, "torque", torque_table(), "Constant external torque"),
          section_list(&RigidBodyScenarioSpec::rotors, "rotors", rotor_table(), "Rotors (empty: a plain rigid body)"),
          choice(&RigidBodyScenarioSpec::rotor_drive, "rotor_drive", {"constant_speed", "motor_torque"}, "constant_speed",
                 "constant_speed: ideal speed loops hold each rotor's speed; motor_torque: each rotor is driven by its "
                 "motor_torque (0 = free-spinning)"),
          quantity(&RigidBodyScenarioSpec::renormalize_period, "renormalize_period", dim::time, 0.0, Range::non_negative(),
                   "Re-normalise the attitude state at this period (0: never; the RHS itself never normalises)"),
          quantity(&RigidBodyScenarioSpec::energy_warning, "energy_warning", dim::none, 1e-8, Range::positive(),
                   "Warn when a conserved energy or angular momentum drifts by more than this (relative)"),
      },
      [](const Node& node, RigidBodyScenarioSpec& s) {
        std::set<std::string> names{s.body.name};
        const auto rotor_nodes = node.has("rotors") ? node.child("rotors").elements() : std::vector<Node>{};
        for (std::size_t k = 0; k < s.rotors.size(); ++k) {
          if (!names.insert(s.rotors[k].name).second)
            rotor_nodes[k].child("name").fail("a name not used by the body or another rotor", "\"" + s.rotors[k].name + "\"");
          if (s.rotor_drive == "constant_speed" && s.rotors[k].motor_torque != 0.0)
            rotor_nodes[k].child("motor_torque").fail("no motor_torque with rotor_drive: constant_speed", "a torque");
        }
        // The body's inertia counts the rotors as locked: without their axial inertia it must stay
        // positive definite (said here with the keys of this kind, before the assembly says it).
        Eigen::Matrix3d J_free = s.body.J_B.matrix();
        for (const auto& r : s.rotors) {
          const Eigen::Vector3d a = r.axis.normalized();
          J_free -= r.axial_inertia * a * a.transpose();
        }
        if (!s.rotors.empty() && Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J_free).eigenvalues().minCoeff() <= 0.0)
          node.child("rotors").fail("rotors whose axial inertia the body's inertia includes (body.principal_moments or body.inertia count the rotors as locked)",
                                    "axial inertia beyond the body's");
      }};
  return t;
}

// ---- the job -------------------------------------------------------------------------------

sim::RigidBodySystemConfig make_config(const RigidBodyScenarioSpec& s) {
  sim::RigidBodySystemConfig c;
  c.name = s.body.name;
  c.J_B = s.body.J_B;
  c.attitude = s.body.attitude_state == "dcm" ? models::AttitudeRepresentation::Dcm : models::AttitudeRepresentation::Quaternion;
  c.rotor_drive = s.rotor_drive == "motor_torque" ? models::RotorDrive::MotorTorque : models::RotorDrive::ConstantSpeed;
  for (const auto& r : s.rotors) {
    c.rotors.push_back(models::RotorSpec{r.name, r.axis.normalized(), r.axial_inertia});
    if (c.rotor_drive == models::RotorDrive::MotorTorque) c.motor_torque_Nm.push_back(r.motor_torque);
  }
  c.torque_B_Nm = s.torque.body;
  c.torque_I_Nm = s.torque.inertial;
  c.renormalize_period_s = s.renormalize_period;
  return c;
}

}  // namespace

/// The kind `rigid_body` is a preset of the spacecraft assembly: a body without an orbit, its
/// rotors as reaction wheels held at their speed by ideal loops (constant_speed) or driven by a
/// constant motor torque (motor_torque), a constant torque in body and inertial axes, and the
/// renormalisation as the clock. Same state layout and signals as the retired hand-written RigidBodySystem
/// (shown equal to it at commit 898a482; docs/validation.md).
sim::spacecraft::SpacecraftModel rigid_body_preset_model(const sim::RigidBodySystemConfig& c, const std::vector<double>& speeds) {
  namespace sc = sim::spacecraft;
  sc::SpacecraftModel m;
  m.orbit = false;
  m.body_name = c.name;
  m.signal_style = sc::SpacecraftModel::Signals::RigidBody;
  m.energy_accounting = false;
  m.base.rigid = models::make_rigid_body_model(c.J_B);
  m.base.disturbance.I_B = c.J_B.matrix();
  m.base.torques = models::disturbances::DisturbanceSwitches{false, false, false, false};
  m.base.j2 = false;
  m.base.attitude = c.attitude;
  m.renormalize_at_tick = c.renormalize_period_s > 0.0;
  m.base_period_s = c.renormalize_period_s > 0.0 ? c.renormalize_period_s : 1.0;
  for (std::size_t k = 0; k < c.rotors.size(); ++k) {
    sc::WheelComponent w;
    w.params.name = c.rotors[k].name;
    w.params.axis_B = c.rotors[k].axis_B;
    w.params.inertia_kgm2 = c.rotors[k].axial_inertia_kgm2;
    w.initial_speed_rad_s = k < speeds.size() ? speeds[k] : 0.0;
    if (c.rotor_drive == models::RotorDrive::ConstantSpeed) {
      w.held_speed = true;
    } else {
      // the wheel's command is the torque on the body: the opposite of the motor's on the rotor
      w.fixed_command = -(k < c.motor_torque_Nm.size() ? c.motor_torque_Nm[k] : 0.0);
    }
    m.wheels.push_back(w);
  }
  if (!c.torque_B_Nm.isZero(0.0) || !c.torque_I_Nm.isZero(0.0)) m.constant_torques.push_back({"torque", c.torque_B_Nm, c.torque_I_Nm});
  return m;
}

namespace {

class RigidBodyJob final : public Job {
 public:
  RigidBodyJob(const RigidBodyScenarioSpec& spec, const CommonSpec& common)
      : Job(common), spec_(spec), system_(rigid_body_preset_model(make_config(spec), speeds(spec))) {
    x0_ = system_.initial_state({}, spec_.initial_attitude.q_BI, spec_.initial_rate);
  }

  sim::HybridSystem& system() override { return system_; }

  sim::Vector initial_state() const override { return x0_; }

  void add_results(const sim::RunResult& r, nlohmann::json& results, std::vector<std::string>& warnings) const override {
    if (static_cast<std::size_t>(r.x_end.size()) != system_.state_size() || !r.x_end.allFinite()) return;
    const sim::Vector& x0 = x0_;
    const auto att = system_.body_blocks().attitude.of(r.x_end);
    const math::Quat q = models::quat_from_attitude_state(system_.model().base.attitude, att);
    const Eigen::Vector3d w = system_.body_rate_B(r.x_end);
    results["final_q_BI"] = {q[0], q[1], q[2], q[3]};
    results["final_w_B_rad_s"] = {w[0], w[1], w[2]};
    results["attitude_defect_final"] = models::attitude_defect(system_.model().base.attitude, att);
    if (!system_.has_invariants()) return;
    // Torque-free (or work-free) motion: energy and inertial angular momentum are integrals
    // of the exact motion, so their drift measures the integration error.
    const double e0 = system_.energy(0.0, x0), e1 = system_.energy(r.t_end_s, r.x_end);
    const Eigen::Vector3d h0 = system_.angular_momentum_I(0.0, x0), h1 = system_.angular_momentum_I(r.t_end_s, r.x_end);
    const double de = e0 != 0.0 ? std::abs(e1 - e0) / std::abs(e0) : std::abs(e1 - e0);
    const double dh = h0.norm() != 0.0 ? (h1 - h0).norm() / h0.norm() : (h1 - h0).norm();
    results["energy_relative_drift"] = de;
    results["angular_momentum_relative_drift"] = dh;
    const bool ok = de <= spec_.energy_warning && dh <= spec_.energy_warning;
    results["invariants_verdict"] = ok ? "conserved" : "drifted";
    if (!ok) {
      warnings.push_back("energy drift " + format_number(de) + " or angular momentum drift " + format_number(dh) +
                         " exceeds energy_warning = " + format_number(spec_.energy_warning) +
                         " in torque-free motion: tighten integrator.rtol/atol");
    }
  }

 private:
  static std::vector<double> speeds(const RigidBodyScenarioSpec& s) {
    std::vector<double> out;
    for (const auto& r : s.rotors) out.push_back(r.speed);
    return out;
  }
  RigidBodyScenarioSpec spec_;
  sim::spacecraft::SpacecraftSystem system_;
  sim::Vector x0_;
};

}  // namespace

KindInfo rigid_body_kind() {
  return {"rigid_body", "One rigid body or gyrostat with fixed-axis rotors, torque-free or under a constant torque.",
          &rigid_body_table(), [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
            return std::make_unique<RigidBodyJob>(rigid_body_table().read(root), common);
          }};
}

}  // namespace kosmodyn::scenario
