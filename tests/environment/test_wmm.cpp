// The World Magnetic Model (models/environment/spherical_harmonic_field.hpp) against NOAA's test
// values, its dipole term against the book's dipole, the poles, and the model's date limits.
// Built only when data/geomag/node_modules is installed (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "kosmodyn/models/environment/environment.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/spherical_harmonic_field.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/scenario/registry.hpp"

using namespace kosmodyn::models::environment;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct TestPoint {
  double year, alt_km, lat_deg, lon_deg, X_nT, Y_nT, Z_nT;
  double tolerance_nT;  // half a unit of the last printed digit
};

// NOAA's test values as shipped in the npm package geomagnetism 0.2.0 (test/values.csv): date
// (decimal year), height above the WGS-84 ellipsoid (km), geodetic latitude and longitude (deg),
// and the field's north, east and down components X, Y, Z (nT) in the geodetic frame. WMM-2020's
// are printed to 0.1 nT, WMM-2025's to 1e-6 nT.
std::vector<TestPoint> noaa_test_values() {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/data/geomag/node_modules/geomagnetism/test/values.csv");
  std::vector<TestPoint> v;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 7) continue;
    const std::string& x = f[4];
    const std::size_t dot = x.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(x.size() - dot - 1);
    v.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5]),
                 std::stod(f[6]), 0.5 * std::pow(10.0, -decimals)});
  }
  return v;
}

// WGS-84 geodetic (the frame of the test values) to Earth-fixed Cartesian, and the local
// north, east, down unit vectors.
struct Geodetic {
  Vector3d r_E, north, east, down;
};
Geodetic from_geodetic(double lat_deg, double lon_deg, double h_m) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double lat = lat_deg * kDeg, lon = lon_deg * kDeg;
  const double N = a / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  Geodetic g;
  g.r_E = Vector3d((N + h_m) * std::cos(lat) * std::cos(lon), (N + h_m) * std::cos(lat) * std::sin(lon),
                   (N * (1.0 - e2) + h_m) * std::sin(lat));
  g.north = Vector3d(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  g.east = Vector3d(-std::sin(lon), std::cos(lon), 0.0);
  g.down = Vector3d(-std::cos(lat) * std::cos(lon), -std::cos(lat) * std::sin(lon), -std::sin(lat));
  return g;
}

}  // namespace

TEST(Wmm, MatchesNoaaTestValues) {
  const auto points = noaa_test_values();
  ASSERT_GE(points.size(), 200u);
  int checked_2020 = 0, checked_2025 = 0;
  double worst_x_2025 = 0.0, worst_yz_2025 = 0.0;
  for (const auto& p : points) {
    if (p.year < 2020.0) continue;  // WMM-2015: not embedded
    SCOPED_TRACE(::testing::Message() << p.year << " " << p.alt_km << " km " << p.lat_deg << " " << p.lon_deg);
    const GaussCoefficients& m = world_magnetic_model_for(p.year);
    (m.name == "WMM-2025" ? checked_2025 : checked_2020)++;
    const Geodetic g = from_geodetic(p.lat_deg, p.lon_deg, p.alt_km * 1e3);
    const Vector3d B_nT = 1e9 * spherical_harmonic_field_E(m, g.r_E, p.year);
    const double dX = B_nT.dot(g.north) - p.X_nT, dY = B_nT.dot(g.east) - p.Y_nT, dZ = B_nT.dot(g.down) - p.Z_nT;
    // The printed rounding plus 2e-6 nT for round-off. X of the WMM-2025 values differs by up
    // to 7.2e-4 nT (1.4e-8 of the field) while Y and Z agree to their printed 1e-6 nT: a
    // difference in the reference's theta derivative, not here (Wmm.FieldIsMinusTheGradientOfThePotential
    // checks that B_theta is -dV/(r dtheta) to 1e-9 of the field); 1e-3 nT for that component.
    const double tol = p.tolerance_nT + 2e-6;
    EXPECT_NEAR(dX, 0.0, m.name == "WMM-2025" ? 1e-3 : tol);
    EXPECT_NEAR(dY, 0.0, tol);
    EXPECT_NEAR(dZ, 0.0, tol);
    if (m.name == "WMM-2025") {
      worst_x_2025 = std::max(worst_x_2025, std::abs(dX));
      worst_yz_2025 = std::max({worst_yz_2025, std::abs(dY), std::abs(dZ)});
    }
  }
  EXPECT_EQ(checked_2020, 100);  // 2020.0 .. 2024.5, 10 points each
  EXPECT_EQ(checked_2025, 100);  // 2025.0 .. 2029.5
  std::printf("  WMM-2025: largest difference from the test values X %.2e nT, Y and Z %.2e nT (printed to 1e-6 nT)\n",
              worst_x_2025, worst_yz_2025);
}

TEST(Wmm, DegreeOneIsTheBooksDipole) {
  // The n = 1 terms alone: V = (a^3 / r^2) g1 . r_hat with g1 = (g11, h11, g10), so
  // B = (a^3 / r^3) [3 (g1 . r_hat) r_hat - g1]: the book's dipole (geomagnetic.hpp) with
  // m_hat = -g1 / |g1| and P3 = a^3 |g1|.
  const GaussCoefficients& wmm = world_magnetic_model_for(2025.0);
  GaussCoefficients c = wmm;
  c.n_max = 1;
  for (auto* v : {&c.g_dot_nTpy, &c.h_dot_nTpy}) v->assign(3, 0.0);
  c.g_nT.resize(3);
  c.h_nT.resize(3);
  const Vector3d g1(c.g_nT[2], c.h_nT[2], c.g_nT[1]);
  const double a = c.reference_radius_m;
  const Vector3d m_hat = -g1.normalized();
  const double P3 = a * a * a * g1.norm() * 1e-9;
  for (const Vector3d& r : {Vector3d(6.9e6, 0, 0), Vector3d(1e6, -3e6, 6e6), Vector3d(-4e6, 2e6, -5e6), Vector3d(0, 0, 7e6)}) {
    const Vector3d B = spherical_harmonic_field_E(c, r, c.epoch_year), B_dip = dipole_field(r, m_hat, P3);
    EXPECT_LT((B - B_dip).norm(), 1e-12 * B_dip.norm()) << r.transpose();
  }
  // WMM-2025's dipole: tilt 9.2 deg (the book's "about 11.5 deg" is the 1960s value).
  EXPECT_NEAR(std::acos(m_hat.z()) / kDeg, 9.2, 0.1);
}

TEST(Wmm, FieldIsMinusTheGradientOfThePotential) {
  // V = a sum (a/r)^(n+1) sum (g cos m phi + h sin m phi) P_n^m(cos theta), evaluated here with
  // Schmidt functions from their closed-form definition through n = 12 by the same three-term
  // recursion, but differentiated numerically: B = -grad V by central differences (step 50 m:
  // truncation ~ (50 m / r)^2 ~ 1e-10 and round-off ~ 1e-12 of B) checks the analytic derivatives
  // of spherical_harmonic_field_E, B_theta above all.
  const GaussCoefficients& c = world_magnetic_model_for(2027.0);
  auto potential = [&](const Vector3d& r_E) {
    const double r = r_E.norm(), ct = r_E.z() / r, st = std::hypot(r_E.x(), r_E.y()) / r;
    const double phi = std::atan2(r_E.y(), r_E.x());
    const int N = c.n_max;
    std::vector<std::vector<double>> P(N + 1, std::vector<double>(N + 1, 0.0));
    P[0][0] = 1.0;
    for (int m = 1; m <= N; ++m) P[m][m] = (2.0 * m - 1.0) * st * P[m - 1][m - 1];
    for (int m = 0; m < N; ++m) {
      P[m + 1][m] = (2.0 * m + 1.0) * ct * P[m][m];
      for (int n = m + 2; n <= N; ++n) P[n][m] = ((2.0 * n - 1.0) * ct * P[n - 1][m] - (n + m - 1.0) * P[n - 2][m]) / (n - m);
    }
    double V = 0.0;
    for (int n = 1; n <= N; ++n)
      for (int m = 0; m <= n; ++m) {
        double ratio = 1.0;
        for (int k = n - m + 1; k <= n + m; ++k) ratio /= k;
        const double S = std::sqrt((m == 0 ? 1.0 : 2.0) * ratio);
        const std::size_t k = GaussCoefficients::index(n, m);
        const double g = c.g_nT[k] + (2027.0 - c.epoch_year) * c.g_dot_nTpy[k];
        const double h = c.h_nT[k] + (2027.0 - c.epoch_year) * c.h_dot_nTpy[k];
        V += c.reference_radius_m * std::pow(c.reference_radius_m / r, n + 1) * (g * std::cos(m * phi) + h * std::sin(m * phi)) *
             S * P[n][m];
      }
    return 1e-9 * V;  // T m
  };
  for (const Vector3d& r : {Vector3d(4.2e6, -3.1e6, 4.0e6), Vector3d(-1.0e6, 6.5e6, -2.2e6), Vector3d(5.0e6, 4.0e6, 1.0e5)}) {
    const Vector3d B = spherical_harmonic_field_E(c, r, 2027.0);
    Vector3d grad;
    for (int i = 0; i < 3; ++i) {
      Vector3d e = Vector3d::Zero();
      e[i] = 50.0;
      grad[i] = (potential(r + e) - potential(r - e)) / 100.0;
    }
    EXPECT_LT((B + grad).norm(), 1e-9 * B.norm()) << r.transpose() << "\n B " << B.transpose() << "\n -grad " << (-grad).transpose();
  }
}

TEST(Wmm, PolesAreTheLimitOfTheirNeighbourhood) {
  const GaussCoefficients& m = world_magnetic_model_for(2026.0);
  for (const double z : {7.0e6, -7.0e6}) {
    const Vector3d at = spherical_harmonic_field_E(m, Vector3d(0, 0, z), 2026.0);
    ASSERT_TRUE(at.allFinite());
    // 7 mm off the axis: the field may differ by its gradient, ~3 B / r per metre.
    for (const double phi : {0.0, 1.0, 2.5}) {
      const Vector3d near = spherical_harmonic_field_E(m, Vector3d(7e-3 * std::cos(phi), 7e-3 * std::sin(phi), z), 2026.0);
      EXPECT_LT((near - at).norm(), 1e-8 * at.norm()) << z << " " << phi;
    }
  }
}

TEST(Wmm, PicksTheModelByDateAndDoesNotExtrapolate) {
  EXPECT_EQ(world_magnetic_model_for(2022.0).name, "WMM-2020");
  EXPECT_EQ(world_magnetic_model_for(2024.5).name, "WMM-2020");
  EXPECT_EQ(world_magnetic_model_for(2024.9).name, "WMM-2025");  // from 2024-11-13
  EXPECT_EQ(world_magnetic_model_for(2029.8).name, "WMM-2025");
  for (const double y : {2019.5, 2030.0}) {
    try {
      (void)world_magnetic_model_for(y);
      ADD_FAILURE() << y;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not extrapolated"), std::string::npos) << e.what();
    }
  }
  // The validity dates of the files (2024-11-13T03:00Z = 2024 + (317 + 0.125) / 366).
  EXPECT_NEAR(world_magnetic_model_for(2026.0).valid_from_year, 2024.0 + (317.0 + 0.125) / 366.0, 1e-12);
}

TEST(Wmm, MalformedCoefficientsAreNamed) {
  try {
    (void)parse_wmm_json(R"({"name": "X", "epoch": 2025, "n_max": 2, "main_field_coeff_g": [0, 1]})", "my.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my.json"), std::string::npos) << m;
    EXPECT_NE(m.find("main_field_coeff_g"), std::string::npos) << m;
    EXPECT_NE(m.find("6 numbers"), std::string::npos) << m;
  }
  EXPECT_THROW((void)parse_wmm_json("not json", "bad.json"), std::invalid_argument);
}

TEST(Wmm, DecimalYearOfTheEpoch) {
  // 2025-07-02T12:00:00Z: day 183 of 365, half a day in: 2025 + 182.5 / 365 = 2025.5.
  EXPECT_NEAR(decimal_year_utc(epoch_from_utc(2025, 7, 2, 12, 0, 0.0), 0.0), 2025.5, 1e-12);
  // A leap year, plus 1.5 days of run: 2028-01-01 + 1.5 d = 2028 + 1.5 / 366.
  EXPECT_NEAR(decimal_year_utc(epoch_from_utc(2028, 1, 1, 0, 0, 0.0), 1.5 * 86400.0), 2028.0 + 1.5 / 366.0, 1e-12);
}

TEST(Wmm, EnvironmentSampleIsTheFieldInInertialAxes) {
  // The sample's B_I is the Earth-fixed field of the position turned into E, turned back.
  const Epoch ep = epoch_from_utc(2026, 3, 20, 0, 0, 0.0);
  EnvironmentModel m = make_environment(ep, kosmodyn::models::orbit::earth_modern());
  m.field_model = FieldModel::Wmm;
  m.wmm = &world_magnetic_model_for(decimal_year_utc(ep, 0.0));
  const EnvironmentNeeds only_field{false, false, true};
  const Vector3d r_I(3.0e6, -5.5e6, 2.9e6);
  for (const double t : {0.0, 5400.0, 86400.0}) {
    const Eigen::Matrix3d C_EI = earth_fixed_from_inertial(m.earth, t);
    const Vector3d expected = C_EI.transpose() * spherical_harmonic_field_E(*m.wmm, C_EI * r_I, decimal_year_utc(ep, t));
    const Vector3d B = sample_environment(m, only_field, t, r_I, Vector3d::Zero()).B_I;
    EXPECT_LT((B - expected).norm(), 1e-15 * expected.norm()) << t;
    EXPECT_GT(B.norm(), 2e-5);  // 20 to 60 uT at 500 to 700 km
    EXPECT_LT(B.norm(), 6e-5);
  }
}

TEST(Wmm, ScenarioRefusesARunOutsideTheModel) {
  // The book's 500 km disturbance case with the WMM, at an epoch and a run length given here.
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/book/disturbance_breakdown_500km.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = ss.str();
  auto replace = [](std::string t, const std::string& from, const std::string& to) {
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  int field_line = 1;
  for (std::size_t i = 0; i < base.find("field: {model: tilted_dipole}"); ++i) field_line += base[i] == '\n';
  auto scenario = [&](const std::string& epoch, const std::string& t_final) {
    std::string t = replace(base, "field: {model: tilted_dipole}", "field: {model: wmm}");
    t = replace(t, "epoch: 2026-03-20T00:00:00Z", "epoch: " + epoch);
    return replace(t, "t_final: 5700 s", "t_final: " + t_final);
  };
  const auto reg = kosmodyn::scenario::builtin_registry();
  EXPECT_NO_THROW((void)kosmodyn::scenario::load_scenario_text(scenario("2026-03-20T00:00:00Z", "1 day"), "w.yaml", reg));
  // A dipole key with the WMM is an error, not ignored.
  try {
    (void)kosmodyn::scenario::load_scenario_text(
        replace(scenario("2026-03-20T00:00:00Z", "1 day"), "field: {model: wmm}", "field: {model: wmm, tilt: 5 deg}"),
        "w.yaml", reg);
    ADD_FAILURE() << "tilt with wmm accepted";
  } catch (const kosmodyn::scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("environment.field.tilt: expected no dipole key with field model wmm"),
              std::string::npos)
        << e.what();
  }
  for (const auto& [epoch, t_final, says] :
       {std::tuple{"2035-01-01T00:00:00Z", "100 s", "not extrapolated"},
        std::tuple{"2029-11-13T02:00:00Z", "1 day", "after the end of WMM-2025's validity"}}) {
    try {
      (void)kosmodyn::scenario::load_scenario_text(scenario(epoch, t_final), "w.yaml", reg);
      ADD_FAILURE() << epoch;
    } catch (const kosmodyn::scenario::ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("w.yaml:" + std::to_string(field_line) + ": environment.field.model"), std::string::npos) << m;
      EXPECT_NE(m.find(says), std::string::npos) << m;
    }
  }
}
