#pragma once
// Yaw from the Sun in the nadir hold of the Earth acquisition (issue 13): the book's Sun-Earth
// orientation (digest book_ch1 §1 "Sun-Earth orientation", book §1.3 L349, §1.6 L638; G4): the
// yaw axis along the local vertical and a second body axis in the solar-meridian plane (the plane
// of the radius vector and the Sun), pointing to the Sun's side. With the horizon sensor holding
// the boresight d on the measured nadir n, the remaining freedom is the yaw about n; it is set so
// that the chosen body axis p (perpendicular to d) lies in the plane of n and the measured Sun s.
//
// Measurement (flight software only: the Sun sensor's s and the horizon sensor's n, no truth):
//   p_h = p - (p.n) n,  s_h = s - (s.n) n        (the projections on the local horizontal)
//   psi = atan2(n . (p_h x s_h), p_h . s_h)       (signed angle about n from p_h to s_h)
// A body turned by +psi about n brings p into the solar meridian on the Sun's side, so the yaw
// part of the nadir hold's error vector is e_yaw = psi n (the same sense as e = d x n).
//
// Singular geometry: with the Sun near nadir or zenith s_h -> 0 and psi is undefined (and its
// reference turns by ~180 deg within a short pass, at the rate w0 cos(beta)/sin(beta) at noon for
// an orbit of Sun angle beta). The measurement is used only while
//   gate < eta < pi - gate,   eta = angle(s, n)
// (below the horizon, i.e. eta small, LEO is in eclipse anyway). Outside the gate and in eclipse
// (the Sun sensor invalid) the yaw is held by gyro integration (see sun_earth_yaw_hold).
#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Vec3;

struct SunEarthYawParams {
  bool enabled = false;
  Vec3 sun_plane_axis_B = Vec3::UnitX();  ///< p: unit, perpendicular to the nadir boresight d
  double gate_rad = 0.0;                  ///< in (0, pi/2): used while gate < angle(s, n) < pi - gate
  double yaw_error_limit_rad = 0.0;       ///< > 0: the P term's yaw error is clipped to +-this (slew)
};
/// Throws std::invalid_argument naming the bad field; d the nadir boresight (unit).
void validate(const SunEarthYawParams& p, const Vec3& nadir_axis_B);

enum class YawSource : int { Off = 0, Sun = 1, GyroHold = 2 };

struct SunEarthYawMeasurement {
  bool usable = false;              ///< inside the gate (the Sun valid is the caller's to check)
  double yaw_error_rad = 0.0;       ///< psi in (-pi, pi]; 0 when not usable
  double sun_nadir_angle_rad = 0.0; ///< eta = angle(s, n)
};

/// psi and eta from the unit Sun s and unit nadir n (body axes), p the axis to put in the plane.
SunEarthYawMeasurement sun_earth_yaw_error(const Vec3& sun_plane_axis_B, const Vec3& nadir_B, const Vec3& sun_B, double gate_rad);

/// The gyro hold: the yaw error to the last measured Sun-Earth reference, carried on from the last
/// Sun sample's psi by the gyro (rectangle rule): hold' = hold - (w . n) dt. The body goes on to
/// (and stays at) the yaw the reference had when the Sun was lost, so that a slew the Sun leaves
/// the sensor's field during is completed. w . n is the yaw rate relative to the orbital frame
/// (the orbit rate w0 h is perpendicular to nadir).
inline double sun_earth_yaw_hold(double hold_rad, const Vec3& rate_B, const Vec3& nadir_B, double dt_s) { return hold_rad - rate_B.dot(nadir_B) * dt_s; }

}  // namespace kosmodyn::control
