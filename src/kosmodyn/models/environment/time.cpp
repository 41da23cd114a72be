#include "kosmodyn/models/environment/time.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace kosmodyn::models::environment {
namespace {

Mat3 from_erfa(double m[3][3]) {
  Mat3 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C(i, j) = m[i][j];
  return C;
}

}  // namespace

Epoch epoch_from_utc(int year, int month, int day, int hour, int minute, double second, double dut1_s) {
  std::ostringstream where;
  where << year << "-" << month << "-" << day << " " << hour << ":" << minute << ":" << second << " UTC";
  if (year < 1960 || year > 2100)
    throw std::invalid_argument("epoch " + where.str() + ": year must be in 1960..2100 (leap-second table)");
  if (!(std::abs(dut1_s) < 1.0)) throw std::invalid_argument("dut1 = UT1 - UTC must be within +-0.9 s");
  Epoch ep;
  int status = eraDtf2d("UTC", year, month, day, hour, minute, second, &ep.utc_jd1, &ep.utc_jd2);
  if (status < 0) throw std::invalid_argument("epoch " + where.str() + ": invalid calendar date or time of day");
  double tai1, tai2;
  status = eraUtctai(ep.utc_jd1, ep.utc_jd2, &tai1, &tai2);
  if (status < 0) throw std::invalid_argument("epoch " + where.str() + ": UTC -> TAI failed");
  eraTaitt(tai1, tai2, &ep.tt_jd1, &ep.tt_jd2);
  status = eraUtcut1(ep.utc_jd1, ep.utc_jd2, dut1_s, &ep.ut1_jd1, &ep.ut1_jd2);
  if (status < 0) throw std::invalid_argument("epoch " + where.str() + ": UTC -> UT1 failed");
  return ep;
}

Epoch epoch_from_iso8601_utc(const std::string& text, double dut1_s) {
  int y, mo, d, h, mi;
  double s;
  char z = 0;
  int consumed = 0;
  const int n = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c%n", &y, &mo, &d, &h, &mi, &s, &z, &consumed);
  if (n != 7 || z != 'Z' || static_cast<std::size_t>(consumed) != text.size())
    throw std::invalid_argument("epoch '" + text + "': expected UTC as YYYY-MM-DDTHH:MM:SSZ (e.g. 2026-03-20T12:00:00Z)");
  return epoch_from_utc(y, mo, d, h, mi, s, dut1_s);
}

Epoch epoch_j2000() {
  Epoch ep;
  ep.tt_jd1 = ERFA_DJ00;
  ep.tt_jd2 = 0.0;
  double tai1, tai2;
  eraTttai(ep.tt_jd1, ep.tt_jd2, &tai1, &tai2);
  eraTaiutc(tai1, tai2, &ep.utc_jd1, &ep.utc_jd2);
  ep.ut1_jd1 = ep.utc_jd1;
  ep.ut1_jd2 = ep.utc_jd2;
  return ep;
}

double tt_centuries_since_j2000(const Epoch& ep, double t_s) {
  return ((ep.tt_jd1 - ERFA_DJ00) + ep.tt_jd2 + t_s / ERFA_DAYSEC) / ERFA_DJC;
}

double decimal_year_utc(const Epoch& ep, double t_s) {
  // Calendar date of the UTC quasi-JD (a leap second inside the run shifts this by 1 s: far
  // below what a field model's secular variation resolves).
  int y = 0, mo = 0, d = 0;
  double fd = 0.0;
  if (eraJd2cal(ep.utc_jd1, ep.utc_jd2 + t_s / ERFA_DAYSEC, &y, &mo, &d, &fd) != 0)
    throw std::invalid_argument("decimal_year_utc: date outside ERFA's calendar");
  double jan1_a = 0.0, jan1_b = 0.0, day_a = 0.0, day_b = 0.0;
  eraCal2jd(y, 1, 1, &jan1_a, &jan1_b);
  eraCal2jd(y, mo, d, &day_a, &day_b);
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return y + ((day_a - jan1_a) + (day_b - jan1_b) + fd) / (leap ? 366.0 : 365.0);
}

double earth_rotation_angle(const Epoch& ep, double t_s) { return eraEra00(ep.ut1_jd1, ep.ut1_jd2 + t_s / ERFA_DAYSEC); }

double greenwich_mean_sidereal_time(const Epoch& ep, double t_s) {
  const double dt = t_s / ERFA_DAYSEC;
  return eraGmst06(ep.ut1_jd1, ep.ut1_jd2 + dt, ep.tt_jd1, ep.tt_jd2 + dt);
}

EarthOrientation make_earth_orientation(const Epoch& epoch) {
  EarthOrientation eo;
  eo.epoch = epoch;
  double c2i[3][3];
  eraC2i06a(epoch.tt_jd1, epoch.tt_jd2, c2i);
  eo.C_CI = from_erfa(c2i);
  eo.pole_I = eo.C_CI.row(2).transpose();
  return eo;
}

Mat3 earth_fixed_from_inertial(const EarthOrientation& eo, double t_s) {
  const double era = earth_rotation_angle(eo.epoch, t_s);
  const double c = std::cos(era), s = std::sin(era);
  Mat3 R3;  // passive rotation about z by ERA
  R3 << c, s, 0, -s, c, 0, 0, 0, 1;
  return R3 * eo.C_CI;
}

Vec3 earth_angular_velocity_I(const EarthOrientation& eo, double rate) { return rate * eo.pole_I; }

}  // namespace kosmodyn::models::environment
