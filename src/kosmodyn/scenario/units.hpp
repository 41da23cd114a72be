#pragma once
// Physical dimensions and unit strings for scenario files.
//
// Inside kosmodyn everything is SI. A scenario value may carry a unit ("10 deg", "3000 rpm",
// "500 km", "320 kg m^2", "0.1 1/s"); it is converted here, once, at the boundary.
//
// A dimension is a vector of integer exponents over the base quantities m, kg, s, A, K and,
// kept separate on purpose, rad: angles are dimensionless in SI, but a scenario that writes
// "10 deg" for a length, or "3000 rpm" for a frequency in 1/s, is almost surely wrong, so an
// angle must be written where an angle is expected and nowhere else.
//
// Unit grammar: factors separated by spaces or '*', each a symbol from the table in units.cpp
// with an optional integer exponent ("m^2", "s^-1"); at most one '/' after which every factor
// is in the denominator ("kg m^2/s", "deg/s", "1/s", "N m s"). There are no general SI
// prefixes: the table lists the symbols that are accepted (km, mm, mN, uT, ...), so a typo
// cannot silently become a prefix.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kosmodyn::scenario {

struct Dimension {
  // exponents of m, kg, s, A, K, rad
  std::array<int, 6> e{};
  /// Optional wording for quantities that share exponents (a torque and an energy are both
  /// kg m^2 s^-2): "a torque" and its unit examples. Not part of the comparison.
  const char* phrase = nullptr;
  const char* examples = nullptr;
  friend bool operator==(const Dimension& a, const Dimension& b) { return a.e == b.e; }
  Dimension operator*(const Dimension& o) const;
  Dimension operator/(const Dimension& o) const;
  Dimension pow(int n) const;
};

namespace dim {
inline constexpr Dimension none{{0, 0, 0, 0, 0, 0}};
inline constexpr Dimension length{{1, 0, 0, 0, 0, 0}};
inline constexpr Dimension mass{{0, 1, 0, 0, 0, 0}};
inline constexpr Dimension time{{0, 0, 1, 0, 0, 0}};
inline constexpr Dimension current{{0, 0, 0, 1, 0, 0}};
inline constexpr Dimension temperature{{0, 0, 0, 0, 1, 0}};
inline constexpr Dimension angle{{0, 0, 0, 0, 0, 1}};
inline constexpr Dimension angular_rate{{0, 0, -1, 0, 0, 1}};          // rad/s
inline constexpr Dimension angular_acceleration{{0, 0, -2, 0, 0, 1}};  // rad/s^2
inline constexpr Dimension rate{{0, 0, -1, 0, 0, 0}};                  // 1/s (frequency, gain)
inline constexpr Dimension velocity{{1, 0, -1, 0, 0, 0}};
inline constexpr Dimension acceleration{{1, 0, -2, 0, 0, 0}};
inline constexpr Dimension area{{2, 0, 0, 0, 0, 0}};
inline constexpr Dimension volume{{3, 0, 0, 0, 0, 0}};
inline constexpr Dimension density{{-3, 1, 0, 0, 0, 0}};
inline constexpr Dimension linear_density{{-1, 1, 0, 0, 0, 0}};       // kg/m
inline constexpr Dimension force{{1, 1, -2, 0, 0, 0}};
inline constexpr Dimension impulse{{1, 1, -1, 0, 0, 0}};              // N s
inline constexpr Dimension torque{{2, 1, -2, 0, 0, 0}, "a torque", "N m, mN m"};  // N m
inline constexpr Dimension energy{{2, 1, -2, 0, 0, 0}, "an energy", "J, kJ"};     // J (same exponents as torque)
inline constexpr Dimension power{{2, 1, -3, 0, 0, 0}};
inline constexpr Dimension inertia{{2, 1, 0, 0, 0, 0}};               // kg m^2
inline constexpr Dimension angular_momentum{{2, 1, -1, 0, 0, 0}};     // N m s
inline constexpr Dimension pressure{{-1, 1, -2, 0, 0, 0}};
inline constexpr Dimension stiffness{{0, 1, -2, 0, 0, 0}};            // N/m
inline constexpr Dimension damping{{0, 1, -1, 0, 0, 0}};              // N s/m
inline constexpr Dimension torsional_stiffness{{2, 1, -2, 0, 0, -1}};  // N m/rad
inline constexpr Dimension torsional_damping{{2, 1, -1, 0, 0, -1}};    // N m s/rad
inline constexpr Dimension gravitational_parameter{{3, 0, -2, 0, 0, 0}};  // m^3/s^2
inline constexpr Dimension magnetic_field{{0, 1, -2, -1, 0, 0}};      // T
inline constexpr Dimension magnetic_dipole{{2, 0, 0, 1, 0, 0}};       // A m^2
}  // namespace dim

/// "a length", "an angular rate", or for an unnamed dimension "a quantity in kg m^2 s^-3".
std::string dimension_phrase(const Dimension& d);
/// SI unit of a dimension as written in the docs and the CSV header: "m", "rad/s", "kg m^2".
std::string si_unit(const Dimension& d);
/// A few accepted unit examples for a dimension, for error messages: "m, km".
std::string unit_examples(const Dimension& d);

struct Unit {
  double factor = 1.0;  ///< value_SI = value * factor
  Dimension dimension;
};

/// Parses a unit expression. Returns nullopt and sets `error` (a short phrase: "unknown unit
/// 'kmh'") when it cannot.
std::optional<Unit> parse_unit(std::string_view text, std::string* error = nullptr);

/// The symbols accepted in unit expressions, in table order (for the generated reference).
struct UnitSymbol {
  std::string_view symbol;
  double factor;
  Dimension dimension;
  std::string_view note;
};
const std::vector<UnitSymbol>& unit_symbols();

/// Shortest text that reads back as exactly the same double ("0.1", "1e-09", "6378137").
std::string format_number(double v);

}  // namespace kosmodyn::scenario
