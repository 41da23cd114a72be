#include "kosmodyn/models/kinematics.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models {
namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

void check_size(AttitudeRepresentation rep, Eigen::Index n, const char* what) {
  if (n != static_cast<Eigen::Index>(attitude_state_size(rep))) {
    throw std::invalid_argument(std::string(what) + ": attitude block of " + to_string(rep) + " needs " +
                                std::to_string(attitude_state_size(rep)) + " numbers, got " + std::to_string(n));
  }
}

Mat3 load_dcm(const ConstAttitudeView& att) { return Eigen::Map<const RowMat3>(att.data()); }

void store_dcm(const Mat3& C, AttitudeView att) { Eigen::Map<RowMat3>(att.data()) = C; }

}  // namespace

std::string attitude_block_suffix(AttitudeRepresentation rep) {
  return rep == AttitudeRepresentation::Quaternion ? "q_BI" : "C_BI";
}

std::string to_string(AttitudeRepresentation rep) {
  return rep == AttitudeRepresentation::Quaternion ? "quaternion" : "dcm";
}

AttitudeRepresentation parse_attitude_representation(const std::string& name) {
  if (name == "quaternion") return AttitudeRepresentation::Quaternion;
  if (name == "dcm") return AttitudeRepresentation::Dcm;
  throw std::invalid_argument("attitude representation '" + name + "' unknown (expected \"quaternion\" or \"dcm\")");
}

void set_attitude(AttitudeRepresentation rep, const Quat& q_BI, AttitudeView att) {
  check_size(rep, att.size(), "set_attitude");
  const Quat q = math::quat_normalized(q_BI);
  if (rep == AttitudeRepresentation::Quaternion) {
    att = q;
  } else {
    store_dcm(math::dcm_from_quat(q), att);
  }
}

Mat3 dcm_from_attitude_state(AttitudeRepresentation rep, const ConstAttitudeView& att) {
  check_size(rep, att.size(), "dcm_from_attitude_state");
  if (rep == AttitudeRepresentation::Quaternion) {
    // The DCM of q/|q| without the square root: its entries are quadratic in q, so dividing the
    // DCM of q by |q|^2 is the same rotation (this sits in every attitude right-hand side).
    const Quat q(att);
    const double n2 = q.squaredNorm();
    if (!(n2 > 0.0) || !std::isfinite(n2)) throw std::domain_error("quaternion of zero or non-finite norm");
    return math::dcm_from_quat(q) * (1.0 / n2);
  }
  return load_dcm(att);
}

Quat quat_from_attitude_state(AttitudeRepresentation rep, const ConstAttitudeView& att) {
  check_size(rep, att.size(), "quat_from_attitude_state");
  if (rep == AttitudeRepresentation::Quaternion) return math::quat_normalized(Quat(att));
  return math::quat_from_dcm(math::orthonormalize(load_dcm(att)).C);
}

double attitude_defect(AttitudeRepresentation rep, const ConstAttitudeView& att) {
  check_size(rep, att.size(), "attitude_defect");
  if (rep == AttitudeRepresentation::Quaternion) return std::abs(att.norm() - 1.0);
  return math::dcm_orthonormality_error(load_dcm(att));
}

void normalize_attitude(AttitudeRepresentation rep, AttitudeView att) {
  check_size(rep, att.size(), "normalize_attitude");
  if (rep == AttitudeRepresentation::Quaternion) {
    att = math::quat_normalized(Quat(att));
  } else {
    store_dcm(math::orthonormalize(load_dcm(att)).C, att);
  }
}

void attitude_derivative(AttitudeRepresentation rep, const ConstAttitudeView& att, const Vec3& w_B, AttitudeView att_dot) {
  if (rep == AttitudeRepresentation::Quaternion) {
    // dq/dt = 0.5 q (x) (0, w_B), docs/conventions.md
    const Eigen::Map<const Quat> q(att.data());
    Eigen::Map<Quat>(att_dot.data()) = math::quat_derivative(q, w_B);
  } else {
    // Euler-Poisson, paper eq. (18): dC_BI/dt = -[w_B x] C_BI
    const Eigen::Map<const RowMat3> C(att.data());
    Eigen::Map<RowMat3>(att_dot.data()) = -math::skew(w_B) * C;
  }
}

}  // namespace kosmodyn::models
