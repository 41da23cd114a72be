#include "kosmodyn/models/sensors/star_tracker.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}
bool angle_ok(double a) { return std::isfinite(a) && a >= 0.0 && a < math::kPi; }

Quat to_quat(const Vec4& v) { return Quat(v[0], v[1], v[2], v[3]); }

}  // namespace

void validate(const StarTrackerParams& p) {
  const std::string who = "star tracker '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 3, who, "axes", "3 (error angles about camera x, y, z)");
  for (int i = 0; i < 3; ++i)
    require(p.chain.loss_limit[i] == kInf && p.chain.linear_limit[i] == kInf && p.chain.range[i] == kInf, who,
            "loss_limit, linear_limit, range", "unset for a star tracker (its input is an error angle, not a signal)");
  require(p.max_rate_rad_s > 0.0 && !std::isnan(p.max_rate_rad_s), who, "max_rate", "> 0 rad/s (inf: no limit)");
  require(angle_ok(p.sun_exclusion_rad), who, "sun_exclusion", "in [0, 180) deg");
  require(angle_ok(p.earth_exclusion_rad), who, "earth_exclusion", "in [0, 180) deg");
  require(angle_ok(p.moon_exclusion_rad), who, "moon_exclusion", "in [0, 180) deg");
  require(std::isfinite(p.earth_radius_m) && p.earth_radius_m > 0.0, who, "earth_radius", "finite and > 0 m");
}

StarTrackerState make_star_tracker_state(const NoiseStream& noise) { return {make_chain_state(noise)}; }

ChainOutput sample_star_tracker(const StarTrackerParams& p, StarTrackerState& s, double t_s, const Quat& q_BI,
                                const Vec3& w_B, const Vec3& sun_B, const Vec3& earth_B, const Vec3& moon_B) {
  std::uint32_t flags = 0;
  const Vec3 boresight_B = p.chain.C_SB.row(2).transpose();
  if (!(w_B.norm() <= p.max_rate_rad_s)) flags |= kFlagRateTooHigh;
  if (angle_between(boresight_B, sun_B) < p.sun_exclusion_rad && !sun_occulted_by_earth(sun_B, earth_B, p.earth_radius_m))
    flags |= kFlagSunExcluded;
  const double earth_distance = earth_B.norm();
  const double earth_radius_angle = earth_distance > p.earth_radius_m ? std::asin(p.earth_radius_m / earth_distance) : math::kPi;
  if (angle_between(boresight_B, earth_B) < earth_radius_angle + p.earth_exclusion_rad) flags |= kFlagEarthExcluded;
  if (moon_B.squaredNorm() > 0.0 && angle_between(boresight_B, moon_B) < p.moon_exclusion_rad) flags |= kFlagMoonExcluded;
  const bool available = flags == 0;
  if (!available) flags |= kFlagUnavailable;

  const Vec3 e = sample_errors(p.chain, s.chain, t_s, flags);
  Vec3 eq = e;
  for (int i = 0; i < 3; ++i) eq[i] = quantize(e[i], p.chain.lsb[i]);
  const double angle = eq.norm();
  const Mat3 C_errS = angle > 0.0 ? math::dcm_from_quat(math::quat_from_axis_angle(eq / angle, angle)) : Mat3::Identity();
  const Mat3 C_BI_measured = p.chain.C_SB.transpose() * C_errS * p.chain.C_SB * math::dcm_from_quat(q_BI);
  const Quat q = math::quat_canonical(math::quat_from_dcm(C_BI_measured));
  return finish(p.chain, s.chain, t_s, Vec4(q[0], q[1], q[2], q[3]), available, flags);
}

StarTrackerParams star_tracker_preset(const std::string& name, const Mat3& C_SB, double period_s, double sigma) {
  StarTrackerParams p;
  p.name = name;
  p.chain.axes = 3;
  p.chain.period_s = period_s;
  p.chain.C_SB = C_SB;
  p.chain.white_sigma = Vec3(sigma, sigma, 10.0 * sigma);  // book §1.7 L718: roll 10x worse
  return p;
}

FusedAttitude fuse_two_cameras(const ChainOutput& c1, const Mat3& C_S1B, const ChainOutput& c2, const Mat3& C_S2B) {
  FusedAttitude f;
  if (!c1.valid && !c2.valid) return f;
  if (c1.valid != c2.valid) {
    f.q_BI = to_quat(c1.valid ? c1.value : c2.value);
    f.valid = true;
    f.cameras = 1;
    return f;
  }
  // Boresights in body axes (known mounting) and in inertial axes (as each camera measured them).
  const Vec3 b1_B = C_S1B.row(2).transpose(), b2_B = C_S2B.row(2).transpose();
  if (b1_B.cross(b2_B).norm() < std::sin(math::kPi / 180.0)) return f;
  const Vec3 b1_I = math::dcm_from_quat(to_quat(c1.value)).transpose() * b1_B;
  const Vec3 b2_I = math::dcm_from_quat(to_quat(c2.value)).transpose() * b2_B;
  auto triad = [](const Vec3& a, const Vec3& b) {
    const Vec3 u = (a + b).normalized(), v = (a - b).normalized(), w = u.cross(v);
    Mat3 M;
    M.col(0) = u;
    M.col(1) = v;
    M.col(2) = w;
    return M;
  };
  const Mat3 C_BI = triad(b1_B, b2_B) * triad(b1_I, b2_I).transpose();
  f.q_BI = math::quat_canonical(math::quat_from_dcm(C_BI));
  f.valid = true;
  f.cameras = 2;
  return f;
}

}  // namespace kosmodyn::models::sensors
