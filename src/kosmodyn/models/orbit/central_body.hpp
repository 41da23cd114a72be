#pragma once
// Constants of the attracting body (the Earth), always passed as a parameter: no formula in
// kosmodyn hard-wires a value of mu, R or J2.
//
// Two named sets:
//  * earth_modern(): mu = 398600.4418 km^3/s^2 (WGS-84 / IERS), equatorial radius
//    R_E = 6378.137 km (WGS-84), J2 = 1.08262668e-3 (EGM-96/EGM2008 normalised C20 converted),
//    rotation rate 7.292115e-5 rad/s (WGS-84). The library default.
//  * earth_book(): the textbook's mu = 398602 km^3/s^2 and mean radius R = 6370 km
//    (book §2.8.1 after eq. (2.19); digest book_ch2 §5 item 29). The book gives no J2 and no
//    rotation rate; this set keeps the modern J2 and rotation rate so that a book orbit can still
//    be perturbed. Tests that reproduce the book's numbers use this set.
namespace kosmodyn::models::orbit {

struct CentralBody {
  double mu_m3_s2 = 3.986004418e14;       ///< gravitational parameter [m^3/s^2]
  double radius_m = 6378137.0;            ///< reference (equatorial) radius for J2 and altitude [m]
  double j2 = 1.08262668e-3;              ///< second zonal harmonic (unnormalised) [-]
  double rotation_rate_rad_s = 7.292115e-5;  ///< sidereal rotation rate, for a co-rotating atmosphere [rad/s]
  double flattening = 1.0 / 298.257223563;   ///< ellipsoid flattening for altitudes (WGS-84); 0 = sphere
};

/// Modern constants (WGS-84 / EGM2008): the library default.
inline CentralBody earth_modern() { return CentralBody{}; }

/// The book's constants: mu = 398602 km^3/s^2, R = 6370 km (book §2.8.1, digest book_ch2 §5.29).
inline CentralBody earth_book() {
  CentralBody b;
  b.mu_m3_s2 = 398602.0e9;  // book §2.8.1, text after eq. (2.19)
  b.radius_m = 6370.0e3;    // book Ex. 2.7 ("R = 6370 km"), §6.2.2
  b.flattening = 0.0;       // the book's Earth is a sphere (§8.1)
  return b;
}

/// Throws std::invalid_argument when a constant is not finite and positive (J2 may be zero).
void validate(const CentralBody& body);

}  // namespace kosmodyn::models::orbit
