#include "kosmodyn/models/orbit/frames.hpp"

#include <stdexcept>

namespace kosmodyn::models::orbit {

Mat3 orbital_from_inertial(const Vec3& r_I, const Vec3& v_I) {
  const Vec3 h = r_I.cross(v_I);
  const double rn = r_I.norm(), hn = h.norm();
  if (!(rn > 0.0) || !(hn > 0.0) || !std::isfinite(hn))
    throw std::invalid_argument("orbital frame needs a finite position off the centre and a velocity not parallel to it");
  const Vec3 x = r_I / rn;
  const Vec3 z = h / hn;
  const Vec3 y = z.cross(x);
  Mat3 C;
  C.row(0) = x.transpose();
  C.row(1) = y.transpose();
  C.row(2) = z.transpose();
  return C;
}

Vec3 orbital_frame_rate_I(const Vec3& r_I, const Vec3& v_I) {
  return r_I.cross(v_I) / r_I.squaredNorm();
}

Vec3 orbital_frame_rate_I(const Vec3& r_I, const Vec3& v_I, const Vec3& a_I) {
  // dz/dt = (r x a)/|h| - z (z . (r x a))/|h| has a component along -y only when a has a normal
  // component; it equals w x z, which fixes the x component of w: w_x = r (a . z) / |h|.
  const Vec3 h = r_I.cross(v_I);
  const double hn = h.norm();
  const Vec3 x = r_I.normalized();
  const Vec3 z = h / hn;
  return h / r_I.squaredNorm() + (r_I.norm() * a_I.dot(z) / hn) * x;
}

Mat3 book_a_from_orbital() {
  Mat3 C;
  C << 0, 1, 0,   // x0_A = transverse = y_O
       1, 0, 0,   // y0_A = radial = x_O
       0, 0, -1;  // z0_A = -orbit normal = -z_O
  return C;
}

Mat3 book_b_from_orbital() {
  Mat3 C;
  C << 0, 1, 0,  // x0_B = transverse = y_O
       0, 0, 1,  // y0_B = +orbit normal = z_O
       1, 0, 0;  // z0_B = radial = x_O
  return C;
}

Mat3 book_a_from_inertial(const Vec3& r_I, const Vec3& v_I) { return book_a_from_orbital() * orbital_from_inertial(r_I, v_I); }
Mat3 book_b_from_inertial(const Vec3& r_I, const Vec3& v_I) { return book_b_from_orbital() * orbital_from_inertial(r_I, v_I); }

}  // namespace kosmodyn::models::orbit
