#include "kosmodyn/scenario/units.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::scenario {

Dimension Dimension::operator*(const Dimension& o) const {
  Dimension r;
  for (std::size_t i = 0; i < e.size(); ++i) r.e[i] = e[i] + o.e[i];
  return r;
}
Dimension Dimension::operator/(const Dimension& o) const {
  Dimension r;
  for (std::size_t i = 0; i < e.size(); ++i) r.e[i] = e[i] - o.e[i];
  return r;
}
Dimension Dimension::pow(int n) const {
  Dimension r;
  for (std::size_t i = 0; i < e.size(); ++i) r.e[i] = e[i] * n;
  return r;
}

namespace {

struct NamedDimension {
  Dimension d;
  std::string_view phrase;
  std::string_view si;
  std::string_view examples;
};

// Named dimensions for messages and docs. Torque and energy share exponents (N m = J).
const std::vector<NamedDimension>& named_dimensions() {
  static const std::vector<NamedDimension> table{
      {dim::none, "a dimensionless number", "1", "a bare number"},
      {dim::length, "a length", "m", "m, km, mm"},
      {dim::mass, "a mass", "kg", "kg, g"},
      {dim::time, "a time", "s", "s, min, h, day"},
      {dim::current, "an electric current", "A", "A, mA"},
      {dim::temperature, "a temperature", "K", "K"},
      {dim::angle, "an angle", "rad", "rad, deg"},
      {dim::angular_rate, "an angular rate", "rad/s", "rad/s, deg/s, rpm"},
      {dim::angular_acceleration, "an angular acceleration", "rad/s^2", "rad/s^2, deg/s^2"},
      {dim::rate, "a rate", "1/s", "1/s, Hz"},
      {dim::velocity, "a velocity", "m/s", "m/s, km/s"},
      {dim::acceleration, "an acceleration", "m/s^2", "m/s^2"},
      {dim::area, "an area", "m^2", "m^2, cm^2"},
      {dim::volume, "a volume", "m^3", "m^3"},
      {dim::density, "a density", "kg/m^3", "kg/m^3"},
      {dim::linear_density, "a mass per length", "kg/m", "kg/m, g/m"},
      {dim::force, "a force", "N", "N, mN"},
      {dim::impulse, "an impulse", "N s", "N s"},
      {dim::torque, "a torque or energy", "N m", "N m, mN m, J"},
      {dim::power, "a power", "W", "W, kW"},
      {dim::inertia, "a moment of inertia", "kg m^2", "kg m^2"},
      {dim::angular_momentum, "an angular momentum", "N m s", "N m s"},
      {dim::pressure, "a pressure", "Pa", "Pa, kPa"},
      {dim::stiffness, "a stiffness", "N/m", "N/m"},
      {dim::damping, "a damping coefficient", "N s/m", "N s/m"},
      {dim::torsional_stiffness, "a torsional stiffness", "N m/rad", "N m/rad, N m/deg"},
      {dim::torsional_damping, "a torsional damping", "N m s/rad", "N m s/rad"},
      {dim::gravitational_parameter, "a gravitational parameter", "m^3/s^2", "m^3/s^2, km^3/s^2"},
      {dim::magnetic_field, "a magnetic flux density", "T", "T, uT, nT"},
      {dim::magnetic_dipole, "a magnetic dipole moment", "A m^2", "A m^2"},
  };
  return table;
}

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& n : named_dimensions())
    if (n.d == d) return &n;
  return nullptr;
}

std::string composed_si(const Dimension& d) {
  static constexpr std::array<std::string_view, 6> symbols{"m", "kg", "s", "A", "K", "rad"};
  std::string num, den;
  for (std::size_t i = 0; i < 6; ++i) {
    int p = d.e[i];
    if (p == 0) continue;
    std::string& s = p > 0 ? num : den;
    if (!s.empty()) s += ' ';
    s += symbols[i];
    int a = std::abs(p);
    if (a != 1) {
      s += '^';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "^" + std::string
      s += std::to_string(a);
    }
  }
  if (num.empty() && den.empty()) return "1";
  if (den.empty()) return num;
  std::string out = num.empty() ? std::string("1") : num;
  out += '/';
  const bool paren = den.find(' ') != std::string::npos;
  if (paren) out += '(';
  out += den;
  if (paren) out += ')';
  return out;
}

constexpr double kDeg = math::kPi / 180.0;

}  // namespace

std::string dimension_phrase(const Dimension& d) {
  if (d.phrase) return d.phrase;
  if (const auto* n = find_named(d)) return std::string(n->phrase);
  return "a quantity in " + composed_si(d);
}

std::string si_unit(const Dimension& d) {
  if (const auto* n = find_named(d)) return std::string(n->si);
  return composed_si(d);
}

std::string unit_examples(const Dimension& d) {
  if (d.examples) return d.examples;
  if (const auto* n = find_named(d)) return std::string(n->examples);
  return composed_si(d);
}

const std::vector<UnitSymbol>& unit_symbols() {
  using namespace dim;
  // Exact definitions: minute, hour and day are exact multiples of the SI second; deg, arcmin,
  // arcsec and rev are exact fractions of 2 pi rad; rpm is one revolution per minute.
  static const std::vector<UnitSymbol> table{
      {"m", 1.0, length, "metre"},
      {"km", 1e3, length, ""},
      {"cm", 1e-2, length, ""},
      {"mm", 1e-3, length, ""},
      {"um", 1e-6, length, "micrometre"},
      {"kg", 1.0, mass, "kilogram"},
      {"g", 1e-3, mass, "gram"},
      {"s", 1.0, time, "second"},
      {"ms", 1e-3, time, ""},
      {"us", 1e-6, time, "microsecond"},
      {"min", 60.0, time, "minute"},
      {"h", 3600.0, time, "hour"},
      {"day", 86400.0, time, "day of 86400 s"},
      {"A", 1.0, current, "ampere"},
      {"mA", 1e-3, current, ""},
      {"K", 1.0, temperature, "kelvin (no offset scales)"},
      {"rad", 1.0, angle, "radian"},
      {"mrad", 1e-3, angle, ""},
      {"urad", 1e-6, angle, "microradian"},
      {"deg", kDeg, angle, "degree"},
      {"arcmin", kDeg / 60.0, angle, "minute of arc"},
      {"arcsec", kDeg / 3600.0, angle, "second of arc"},
      {"rev", 2.0 * math::kPi, angle, "revolution"},
      {"rpm", 2.0 * math::kPi / 60.0, angular_rate, "revolution per minute"},
      {"Hz", 1.0, rate, "hertz (1/s, not an angular rate)"},
      {"kHz", 1e3, rate, ""},
      {"N", 1.0, force, "newton"},
      {"kN", 1e3, force, ""},
      {"mN", 1e-3, force, ""},
      {"uN", 1e-6, force, "micronewton"},
      {"J", 1.0, energy, "joule"},
      {"kJ", 1e3, energy, ""},
      {"W", 1.0, power, "watt"},
      {"mW", 1e-3, power, ""},
      {"kW", 1e3, power, ""},
      {"Pa", 1.0, pressure, "pascal"},
      {"kPa", 1e3, pressure, ""},
      {"T", 1.0, magnetic_field, "tesla"},
      {"mT", 1e-3, magnetic_field, ""},
      {"uT", 1e-6, magnetic_field, ""},
      {"nT", 1e-9, magnetic_field, ""},
      {"1", 1.0, none, "dimensionless (as in 1/s)"},
  };
  return table;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool set_error(std::string* error, std::string msg) {
  if (error) *error = std::move(msg);
  return false;
}

// One side of the '/': a product of factors "sym" or "sym^n".
bool parse_product(std::string_view text, Unit& out, std::string* error) {
  out = Unit{1.0, dim::none};
  std::size_t i = 0;
  bool any = false;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '*')) ++i;
    if (i >= text.size()) break;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '*') ++j;
    std::string_view factor = text.substr(i, j - i);
    i = j;
    std::string_view sym = factor;
    int power = 1;
    if (auto caret = factor.find('^'); caret != std::string_view::npos) {
      sym = factor.substr(0, caret);
      std::string_view ptext = factor.substr(caret + 1);
      auto [p, ec] = std::from_chars(ptext.data(), ptext.data() + ptext.size(), power);
      if (ec != std::errc() || p != ptext.data() + ptext.size() || ptext.empty())
        return set_error(error, "bad exponent in '" + std::string(factor) + "'");
    }
    const UnitSymbol* found = nullptr;
    for (const auto& u : unit_symbols())
      if (u.symbol == sym) found = &u;
    if (!found) return set_error(error, "unknown unit '" + std::string(sym) + "'");
    out.factor *= std::pow(found->factor, power);
    out.dimension = out.dimension * found->dimension.pow(power);
    any = true;
  }
  if (!any) return set_error(error, "empty unit");
  return true;
}

}  // namespace

std::optional<Unit> parse_unit(std::string_view text, std::string* error) {
  text = trim(text);
  if (text.empty()) {
    set_error(error, "empty unit");
    return std::nullopt;
  }
  std::size_t slash = text.find('/');
  Unit num;
  if (!parse_product(text.substr(0, slash), num, error)) return std::nullopt;
  if (slash == std::string_view::npos) return num;
  std::string_view rest = text.substr(slash + 1);
  if (rest.find('/') != std::string_view::npos) {
    set_error(error, "more than one '/' in unit '" + std::string(text) + "'");
    return std::nullopt;
  }
  // Parentheses around the denominator are allowed: "kg/(m s)".
  rest = trim(rest);
  if (rest.size() >= 2 && rest.front() == '(' && rest.back() == ')') rest = rest.substr(1, rest.size() - 2);
  Unit den;
  if (!parse_product(rest, den, error)) return std::nullopt;
  return Unit{num.factor / den.factor, num.dimension / den.dimension};
}

std::string format_number(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return "?";
  return std::string(buf, p);
}

}  // namespace kosmodyn::scenario
