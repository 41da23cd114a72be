#pragma once
// The chord ("secant", "засечки") infrared Earth horizon sensor and its estimator (book §1.5
// L467-578, Figs. 1.16-1.24; digest book_ch1 [E5.2]-[E5.5], §3.1, S2, S3).
//
// Geometry. In the sensor frame S (+z_S the boresight, nominally the nadir; nadir_pointing_mounting
// puts it on body -y) a direction is given by its angle rho from the boresight and its azimuth psi
// from +x_S towards +y_S. Fixed mirrors turn the rotating instantaneous field of view into n radial
// chords at the azimuths psi_i = psi_1 + (i - 1) 360 deg / n (book: psi_i = psi_0 (i - 1)). Chord i
// starts on the scan circle rho = R (in space) and runs inwards while the window is open, to at
// most rho = R - c_max; the detector's threshold marks the IR horizon where the line of sight
// enters the Earth's disc, so the chord's length is c_i = R - rho_edge (book: "R defines the start
// of each chord, r the end"). Exact truth (DERIVED; the book gives the linear model only): with
// n_S the unit nadir and beta = asin(R_h / |r|) (book (1.1)), a line of sight d(rho, psi) =
// (sin rho cos psi, sin rho sin psi, cos rho) is on the Earth when d . n_S >= cos beta, i.e.
//   A cos(rho - phi) >= cos beta,   A = sqrt(a^2 + b^2), a = n_x cos psi + n_y sin psi, b = n_z,
//   phi = atan2(a, b):  the Earth covers rho in [phi - delta, phi + delta], delta = acos(cos beta / A),
// and the scan going inwards from R meets it at rho_edge = phi + delta. Readings:
//   Crossing       R > rho_edge >= R - c_max:  c = R - rho_edge
//   StartsOnEarth  the window opens on the Earth (no rising edge): c = 0, saturated
//   NoEarth        no Earth in the window (A < cos beta, or the disc beyond): c = c_max, saturated
// so the sensor's static characteristic (book Fig. 1.23: a linear zone of 1-2 deg, then
// saturation, and no signal far from the vertical) comes out of the geometry. Each chord gets
// white noise and the timing quantisation, then is clipped to [0, c_max].
// Sun glint (book L467, §3.1 item 7): chord i's slit photodiode watches the sector of azimuths
// psi_i +- glint_half_width out to R + glint_margin from the boresight; a chord whose sector holds
// the (unocculted) Sun is excluded, and the Sun-present flag is set.
//
// Estimator (book [E5.3], [E5.4]), on the m >= 3 chords kept: the linear model
//   c_i = R - (r + x cos psi_i + y sin psi_i)
// by least squares (the 3 x 3 normal equations), or, with all n chords of a symmetric pattern
// (sum cos = sum sin = sum sin cos = 0), the closed form
//   r = R - mean(c),  x = -sum(c cos psi) / sum(cos^2 psi),  y = -sum(c sin psi) / sum(sin^2 psi).
// (x, y) is the Earth centre's offset from the boresight in the (rho, psi) plane, so the
// estimated nadir is n_S = (sin rho cos psi, sin rho sin psi, cos rho) with rho = |(x, y)|,
// psi = atan2(y, x) (direction_from_boresight_offset); roll and pitch follow from it in body axes (sensor_geometry.hpp, book G2).
// The linear model is exact to first order; with a symmetric pattern the second-order term
// (x sin psi - y cos psi)^2 / (2 r) has no first harmonic and drops out of x and y.
// Outputs: roll and pitch through the chain (axes 2, rad: bias, noise, faults, delay, the
// chain's linear_limit if wanted), Earth-present and Sun-present flags, the estimate of r (the
// Earth's angular radius, i.e. the altitude), the chords.
#include <array>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"

namespace kosmodyn::models::sensors {

inline constexpr int kMaxChords = 8;
inline constexpr std::uint32_t kFlagEarthAbsent = kFlagModel << 0;     ///< no chord saw the Earth
inline constexpr std::uint32_t kFlagTooFewChords = kFlagModel << 1;    ///< fewer than min_chords kept
inline constexpr std::uint32_t kFlagSunInField = kFlagModel << 2;      ///< a chord masked by Sun glint

enum class ChordReading : std::uint8_t { Crossing, StartsOnEarth, NoEarth };
enum class HorizonEstimator : std::uint8_t {
  Auto,          ///< the closed form with all chords of a symmetric pattern, least squares otherwise
  LeastSquares,  ///< always the normal equations
};

struct ChordHorizonSensorParams {
  std::string name;
  OutputChainParams chain;  ///< axes 2: roll, pitch [rad]; C_SB: boresight = sensor z
  int chords = 4;           ///< n (book: 4, 6, 8)
  double first_azimuth_rad = 0.0;  ///< psi_1
  double scan_radius_rad = 0.0;    ///< R: the chords' start, off the boresight
  double window_rad = 0.0;         ///< c_max: the longest chord (R - c_max >= 0)
  double chord_noise_rad = 0.0;    ///< white noise of each chord, 1 sigma
  double chord_lsb_rad = 0.0;      ///< timing quantisation as an angle (0: none)
  double horizon_radius_m = 6371.0e3;  ///< the radius of the IR horizon's sphere
  double glint_margin_rad = 0.0;       ///< glint sectors reach R + margin off the boresight
  double glint_half_width_rad = 0.0;   ///< half-width of each glint sector in azimuth
  HorizonEstimator estimator = HorizonEstimator::Auto;
  bool exclude_saturated = false;  ///< drop StartsOnEarth/NoEarth chords (a smarter processor)
  int min_chords = 3;              ///< book: at least 3
};

/// Chords of one scan (truth or measured).
struct Chords {
  std::array<double, kMaxChords> azimuth_rad{};
  std::array<double, kMaxChords> length_rad{};
  std::array<ChordReading, kMaxChords> reading{};
  std::array<bool, kMaxChords> glint{};  ///< masked by the Sun
};

/// Exact chord lengths for the unit nadir n_S (sensor axes) and the Earth's angular radius beta.
Chords chord_geometry(const ChordHorizonSensorParams& p, const Vec3& n_S, double beta_rad);

struct HorizonEstimate {
  double r_rad = 0.0, x_rad = 0.0, y_rad = 0.0;
  int chords_used = 0;
  bool closed_form = false;
  bool ok = false;
};
/// Book [E5.3]: least squares over the chords with use[i] (>= 3, not collinear in the model).
HorizonEstimate estimate_least_squares(const std::array<double, kMaxChords>& psi, const std::array<double, kMaxChords>& c,
                                       const std::array<bool, kMaxChords>& use, int n, double R);
/// Book [E5.4]: the closed form over all n chords (the pattern must be symmetric).
HorizonEstimate estimate_symmetric(const std::array<double, kMaxChords>& psi, const std::array<double, kMaxChords>& c, int n,
                                   double R);
/// sum cos = sum sin = sum sin cos = 0 to 1e-12 (book's condition for [E5.4]).
bool symmetric_pattern(const std::array<double, kMaxChords>& psi, int n);

struct HorizonSensorState {
  OutputChainState chain;
};

struct HorizonSensorOutput {
  ChainOutput attitude;  ///< value[0] roll, value[1] pitch [rad]
  bool earth_present = false;
  bool sun_present = false;
  int chords_used = 0;
  bool closed_form = false;
  double r_estimate_rad = 0.0;  ///< the Earth's angular radius estimate (at the measurement, not delayed)
  Chords chords;                ///< as measured (noisy, masked), at the measurement
};

void validate(const ChordHorizonSensorParams& p);
HorizonSensorState make_horizon_sensor_state(const NoiseStream& noise);

/// One scan. earth_B: Earth centre minus spacecraft position, body axes [m] (= -C_BI r_I);
/// sun_B: unit Sun direction, body axes.
HorizonSensorOutput sample_chord_horizon_sensor(const ChordHorizonSensorParams& p, HorizonSensorState& s, double t_s,
                                                const Vec3& earth_B, const Vec3& sun_B);

/// A chord sensor designed for altitudes [H_min, H_max] (DERIVED; the book gives no R or c_max):
/// R = beta(H_min) + margin, c_max = R - beta(H_max) + margin, so that at every design altitude
/// the chords cross the horizon with `margin` to spare each way (the linear zone); glint sectors
/// of 360/n deg reaching 5 deg past R; chord noise sized so that roll and pitch have 1-sigma
/// `accuracy_rad` with the closed form (sigma_c = accuracy sqrt(n / 2)); book L568: 2.5-4'.
/// Book units: n = 6 for LEO (H 450-1000 km, L467-469), 8 for GEO (L504), 4 (L593-605).
ChordHorizonSensorParams chord_horizon_sensor_preset(const std::string& name, int chords, double H_min_m, double H_max_m,
                                                     double margin_rad, double accuracy_rad, double period_s,
                                                     double horizon_radius_m = 6371.0e3);

}  // namespace kosmodyn::models::sensors
