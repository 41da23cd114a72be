// The book's array-tracking logics (control/solar_array_pointing.hpp; book §7.5, digest
// reference/book_ch6_8.md §2.9-§2.12, §3.2 rows 7-8, 7-12..7-18) stepped in small closed-loop runs
// written here: the Sun moves uniformly, the arrays move at the commanded rate (zero-order hold of
// period dt). Where the logic switches is compared with the book's thresholds to within one
// sample's motion; averages with the closed forms derived in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "kosmodyn/control/solar_array_pointing.hpp"

namespace {

using namespace kosmodyn::control;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

double rate_of(DriveCommand c, double slew) {
  return c == DriveCommand::Forward ? slew : (c == DriveCommand::Back ? -slew : 0.0);
}

TEST(SolarArrayStartStop, ThreeFieldSensorLightsOneOrTwoFields) {
  // §3.2 row 7-8: three fields Н, В, ЗН (one bit each: the 3-bit output); the Sun in one or two
  // fields depending on alpha (§7.5). Layout: docs/solar_arrays.md.
  const ThreeFieldSunSensor s{deg(2.0), deg(4.0), deg(30.0)};
  auto f = three_field_sun_sensor(s, 0.0);
  EXPECT_TRUE(f.dead_zone && !f.forward && !f.back);
  f = three_field_sun_sensor(s, deg(3.0));  // В and ЗН
  EXPECT_TRUE(f.dead_zone && f.forward && !f.back);
  f = three_field_sun_sensor(s, deg(5.0));  // В alone
  EXPECT_TRUE(!f.dead_zone && f.forward && !f.back);
  f = three_field_sun_sensor(s, deg(-3.0));  // Н and ЗН
  EXPECT_TRUE(f.dead_zone && !f.forward && f.back);
  f = three_field_sun_sensor(s, deg(-29.0));  // Н alone
  EXPECT_TRUE(!f.dead_zone && !f.forward && f.back);
  f = three_field_sun_sensor(s, deg(31.0));  // outside the field of view
  EXPECT_TRUE(!f.dead_zone && !f.forward && !f.back);
  // Sun lost: stop
  EXPECT_EQ(step_start_stop(Hysteresis::Large, {DriveCommand::Forward}, f).command, DriveCommand::Stop);
}

struct CycleStats {
  std::vector<double> start_alpha, stop_alpha, start_t;
  double mean_alpha = 0.0, mean_cos = 0.0, moving_over_stopped = 0.0;
};

// One closed loop: alpha = theta_sun - theta, theta_sun = w_s t; the logic sees alpha at each sample.
template <class Step>
CycleStats run_cycles(Step step, double ws, double wa, double dt, double t_end) {
  CycleStats c;
  StartStopState st;
  double theta = 0.0, sum_a = 0.0, sum_c = 0.0, t_move = 0.0, t_stop = 0.0;
  bool counting = false;
  for (double t = 0.0; t < t_end; t += dt) {
    const double alpha = ws * t - theta;
    const StartStopState next = step(st, alpha);
    if (st.command == DriveCommand::Stop && next.command == DriveCommand::Forward) {
      c.start_alpha.push_back(alpha);
      c.start_t.push_back(t);
      counting = true;
      if (c.start_t.size() >= 2) {  // average over whole cycles only: from the first start to the last
        c.mean_alpha = sum_a / (t_move + t_stop);
        c.mean_cos = sum_c / (t_move + t_stop);
        c.moving_over_stopped = t_move / t_stop;
      }
    }
    if (st.command == DriveCommand::Forward && next.command == DriveCommand::Stop) c.stop_alpha.push_back(alpha);
    st = next;
    if (counting) {
      sum_a += alpha * dt;
      sum_c += std::cos(alpha) * dt;
      (st.command == DriveCommand::Stop ? t_stop : t_move) += dt;
    }
    theta += rate_of(st.command, wa) * dt;
  }
  return c;
}

TEST(SolarArrayStartStop, SmallHysteresisStartsAtSigma2StopsAtSigma1AndAveragesTheirMean) {
  // §7.5, digest §2.9: small hysteresis Δ1 = sigma2 - sigma1; GEO rates 0.0042 and 0.6 deg/s (rows
  // 7-12, 7-13). alpha sweeps linearly between sigma1 and sigma2 both while stopped and while moving,
  // so its time average is exactly (sigma1 + sigma2)/2 [derived], the book's σ*.
  const ThreeFieldSunSensor s{deg(2.0), deg(4.0), deg(30.0)};
  const double ws = deg(0.0042), wa = deg(0.6), dt = 0.01;
  const CycleStats c = run_cycles(
      [&](const StartStopState& st, double a) { return step_start_stop(Hysteresis::Small, st, three_field_sun_sensor(s, a)); }, ws,
      wa, dt, 12000.0);
  ASSERT_GE(c.start_alpha.size(), 20u);
  for (double a : c.start_alpha) {  // starts when В alone is lit: alpha >= sigma2, within one sample
    EXPECT_GE(a, s.sigma2_rad);
    EXPECT_LE(a, s.sigma2_rad + ws * dt + 1e-12);
  }
  for (double a : c.stop_alpha) {  // stops when В goes dark: alpha < sigma1, within one sample's motion
    EXPECT_LT(a, s.sigma1_rad);
    EXPECT_GE(a, s.sigma1_rad - (wa - ws) * dt - 1e-12);
  }
  EXPECT_NEAR(c.mean_alpha, mean_error_small_hysteresis(s.sigma1_rad, s.sigma2_rad), (wa - ws) * dt);
  std::printf("[ measured ] small hysteresis: mean alpha %.5f deg (expected 3), %zu starts\n", c.mean_alpha * 180.0 / kPi, c.start_alpha.size());
}

TEST(SolarArrayStartStop, LargeHysteresisOvertakesTheSunToMinusSigma1AndAveragesHalfTheDifference) {
  // large hysteresis: stop when Н lights, alpha = -sigma1; alpha sweeps [-sigma1, sigma2] in both
  // phases, mean (sigma2 - sigma1)/2 [derived], the book's σ*; fewer starts than with Δ1 (§7.5)
  const ThreeFieldSunSensor s{deg(2.0), deg(4.0), deg(30.0)};
  const double ws = deg(0.0042), wa = deg(0.6), dt = 0.01;
  const CycleStats c = run_cycles(
      [&](const StartStopState& st, double a) { return step_start_stop(Hysteresis::Large, st, three_field_sun_sensor(s, a)); }, ws,
      wa, dt, 12000.0);
  ASSERT_GE(c.start_alpha.size(), 5u);
  for (double a : c.start_alpha) EXPECT_NEAR(a, s.sigma2_rad + 0.5 * ws * dt, 0.5 * ws * dt + 1e-12);
  for (double a : c.stop_alpha) {
    EXPECT_LE(a, -s.sigma1_rad);
    EXPECT_GE(a, -s.sigma1_rad - (wa - ws) * dt - 1e-12);
  }
  EXPECT_NEAR(c.mean_alpha, mean_error_large_hysteresis(s.sigma1_rad, s.sigma2_rad), (wa - ws) * dt);
  std::printf("[ measured ] large hysteresis: mean alpha %.5f deg (expected 1), %zu starts\n", c.mean_alpha * 180.0 / kPi, c.start_alpha.size());
  // starts per unit time: period (sigma1 + sigma2)/ws vs (sigma2 - sigma1)/ws for Δ1: 3x fewer here
  const CycleStats small = run_cycles(
      [&](const StartStopState& st, double a) { return step_start_stop(Hysteresis::Small, st, three_field_sun_sensor(s, a)); }, ws,
      wa, dt, 12000.0);
  EXPECT_GT(small.start_alpha.size(), 2 * c.start_alpha.size());
}

TEST(SolarArrayStartStop, BackCommandAndItsStop) {
  const ThreeFieldSunSensor s{deg(2.0), deg(4.0), deg(30.0)};
  StartStopState st;
  st = step_start_stop(Hysteresis::Small, st, three_field_sun_sensor(s, deg(-5.0)));
  EXPECT_EQ(st.command, DriveCommand::Back);
  st = step_start_stop(Hysteresis::Small, st, three_field_sun_sensor(s, deg(-2.5)));
  EXPECT_EQ(st.command, DriveCommand::Back);
  st = step_start_stop(Hysteresis::Small, st, three_field_sun_sensor(s, deg(-1.9)));
  EXPECT_EQ(st.command, DriveCommand::Stop);
  st = step_start_stop(Hysteresis::Large, {DriveCommand::Back}, three_field_sun_sensor(s, deg(1.9)));
  EXPECT_EQ(st.command, DriveCommand::Back);
  st = step_start_stop(Hysteresis::Large, st, three_field_sun_sensor(s, deg(2.0)));
  EXPECT_EQ(st.command, DriveCommand::Stop);
  // inside the dead zone nothing starts
  EXPECT_EQ(step_start_stop(Hysteresis::Large, {}, three_field_sun_sensor(s, deg(3.9))).command, DriveCommand::Stop);
}

TEST(SolarArrayStartStop, CommandedCycleOfFigure712GivesTheClosedFormEfficiencyAndTimeShare) {
  // Fig. 7.12 [3]: start at +alpha_max, overtake, stop at -alpha_max. alpha sweeps [-a, a] linearly,
  // so E = sin a / a [derived] (rows 7-14: 0.998173 for 6 deg) and t_d/t_n = ws/(wa - ws) = 0.0070494
  // (GEO data, digest §3.2).
  const double a = deg(6.0), ws = deg(0.0042), wa = deg(0.6), dt = 0.01;
  const CycleStats c =
      run_cycles([&](const StartStopState& st, double al) { return step_commanded_start_stop({a, 2.0 * a}, st, al); }, ws, wa, dt, 30000.0);
  ASSERT_GE(c.start_alpha.size(), 8u);
  for (double x : c.start_alpha) EXPECT_NEAR(x, a, ws * dt + 1e-12);
  for (double x : c.stop_alpha) EXPECT_NEAR(x, -a, (wa - ws) * dt + 1e-12);
  EXPECT_NEAR(c.mean_cos, start_stop_efficiency(a), 1e-5);  // one sample's overshoot eps ~ 1e-4 rad shifts E by ~ a eps / 3
  EXPECT_NEAR(c.moving_over_stopped, ws / (wa - ws), 5e-5);  // one sample per move in ~20 s
  std::printf("[ measured ] commanded 6 deg: E %.7f (closed form %.7f), t_d/t_n %.6f (0.0070494)\n", c.mean_cos, start_stop_efficiency(a),
              c.moving_over_stopped);
  const double period = c.start_t.back() - c.start_t.front();
  // plus the stop's overshoot eps <= (wa - ws) dt, which the Sun takes eps / ws (<= 1.43 s) to make up
  EXPECT_NEAR(period / (c.start_t.size() - 1), start_stop_duty(a, ws, wa).period_s, (wa - ws) * dt / ws + 2.0 * dt);
}

TEST(SolarArrayStartStop, CommandedBackOnlyForASunFarBehind) {
  const CommandedStartStop p{deg(6.0), deg(12.0)};
  StartStopState st{DriveCommand::Forward};
  st = step_commanded_start_stop(p, st, deg(-6.001));  // overtaken: stop
  EXPECT_EQ(st.command, DriveCommand::Stop);
  st = step_commanded_start_stop(p, st, deg(-6.002));  // not a Back start
  EXPECT_EQ(st.command, DriveCommand::Stop);
  st = step_commanded_start_stop(p, st, deg(-12.0));
  EXPECT_EQ(st.command, DriveCommand::Back);
  st = step_commanded_start_stop(p, st, deg(-6.5));
  EXPECT_EQ(st.command, DriveCommand::Back);
  st = step_commanded_start_stop(p, st, deg(-6.0));
  EXPECT_EQ(st.command, DriveCommand::Stop);
  st = step_commanded_start_stop(p, st, deg(6.0));
  EXPECT_EQ(st.command, DriveCommand::Forward);
}

// ---- Mir 16 sectors --------------------------------------------------------------------------

TEST(SolarArrayMirSectors, SixteenSectorsOfTwentyTwoAndAHalfDegrees) {
  // §3.2 row 7-17: 360 deg, 16 sectors of 22.5 deg, numbered 1..16
  const MirSectorLogic l;
  EXPECT_EQ(l.sectors, 16);
  EXPECT_NEAR(2.0 * kPi / l.sectors, deg(22.5), 1e-15);
  EXPECT_EQ(mir_sector(l, 0.0), 1);
  EXPECT_EQ(mir_sector(l, deg(22.4)), 1);
  EXPECT_EQ(mir_sector(l, deg(22.6)), 2);
  EXPECT_EQ(mir_sector(l, deg(359.9)), 16);
  EXPECT_EQ(mir_sector(l, deg(-0.1)), 16);
  EXPECT_EQ(mir_sector(l, deg(360.1)), 1);
  EXPECT_NEAR(mir_sector_middle(l, 1), deg(11.25), 1e-15);
  EXPECT_NEAR(mir_sector_middle(l, 16), deg(348.75), 1e-13);
}

TEST(SolarArrayMirSectors, DriveStartsOnEachNewSectorSlewsAboutThirtySecondsAndStopsMidSector) {
  // §2.10 / rows 7-18: slew at 0.8 deg/s to the middle of the sector the Sun entered (22.5/0.8 =
  // 28.1 s, "about 30 s"), overtaking the Sun; next start T/16 later, 345 s for a 92-min orbit
  // ("6 min"; the period is our assumption, digest §3.2).
  const MirSectorLogic l;
  const double T = 92.0 * 60.0, ws = 2.0 * kPi / T, dt = 0.05;
  MirSectorState st{1, false};
  double theta = mir_sector_middle(l, 1);
  std::vector<double> starts, stops;
  bool moving = false;
  for (int k = 0; k * dt < T; ++k) {
    const double t = k * dt;
    const double psi = ws * t + 1e-9;  // the Sun's azimuth, sector 1 at t = 0
    const MirSectorOutput out = step_mir_sector(l, st, mir_sector(l, psi), theta, dt);
    if (!moving && out.state.moving) starts.push_back(t);
    if (moving && !out.state.moving) {
      stops.push_back(t);
      EXPECT_NEAR(std::remainder(theta - mir_sector_middle(l, out.state.tracked_sector), 2.0 * kPi), 0.0, 1e-9);
      EXPECT_GT(std::remainder(theta - psi, 2.0 * kPi), 0.0);  // the arrays are ahead of the Sun
    }
    moving = out.state.moving;
    st = out.state;
    theta += out.rate_command_rad_s * dt;
  }
  ASSERT_EQ(starts.size(), 15u);  // sectors 2..16 entered during one orbit
  ASSERT_EQ(stops.size(), 15u);
  for (size_t k = 0; k < starts.size(); ++k) {
    EXPECT_NEAR(starts[k], (k + 1) * T / 16.0, dt);  // at the sector boundary
    const double slew = stops[k] - starts[k];
    EXPECT_NEAR(slew, 22.5 / 0.8, 2.0 * dt);
    EXPECT_NEAR(slew, 30.0, 2.5);  // the book's "about 30 s"
  }
  std::printf("[ measured ] Mir: first slew %.3f s, interval %.3f s\n", stops[0] - starts[0], starts[1] - starts[0]);
  EXPECT_NEAR((starts[1] - starts[0]) / 60.0, 6.0, 0.5);  // the book's "6 min"
  EXPECT_NEAR(starts[1] - starts[0], T / 16.0, dt);
}

// ---- Elektro ---------------------------------------------------------------------------------

TEST(SolarArrayElektro, TwoPositionsSwitchAtFortyFiveDegreesPlusHysteresis) {
  // §2.11 / row 7-16: positions 0 and 90 deg; our rule (Fig. 7.13 is missing): the nearer normal line
  EXPECT_DOUBLE_EQ(elektro_position_angle(0), 0.0);
  EXPECT_DOUBLE_EQ(elektro_position_angle(1), kPi / 2.0);
  const ElektroLogic l{deg(5.0)};
  const double T = 86164.0905, ws = 2.0 * kPi / T, dt = 1.0;
  int pos = 0, switches = 0;
  std::vector<double> at;
  double sum = 0.0, n = 0.0;
  for (double t = 0.0; t < T; t += dt) {
    const double psi = ws * t;
    const int next = step_elektro(l, pos, psi);
    if (next != pos) ++switches, at.push_back(std::remainder(psi - elektro_position_angle(pos), kPi));
    pos = next;
    sum += std::abs(std::cos(psi - elektro_position_angle(pos)));
    n += 1.0;
  }
  EXPECT_EQ(switches, 4);  // 4 re-positionings a day
  for (double a : at) EXPECT_NEAR(std::abs(a), deg(50.0), ws * dt + 1e-12);
  // mean power factor of the two-sided array with h = 5 deg: 2/pi int_{-40}^{50} |cos| / ... [derived]
  // (1/(pi/2)) [sin 50 + sin 40] deg = 0.8970
  EXPECT_NEAR(sum / n, (std::sin(deg(50.0)) + std::sin(deg(40.0))) / (kPi / 2.0), 1e-4);
  std::printf("[ measured ] Elektro h = 5 deg: mean |cos| %.6f (closed form %.6f)\n", sum / n, (std::sin(deg(50.0)) + std::sin(deg(40.0))) / (kPi / 2.0));
  // with no hysteresis the mean is the start-stop formula at 45 deg: 0.9003
  EXPECT_NEAR(elektro_efficiency(), std::sin(kPi / 4.0) / (kPi / 4.0), 1e-15);
  EXPECT_NEAR(elektro_efficiency(), 0.9003, 5e-5);
  // the book's "at most one hour of motion a day": these turns of 90 deg at 0.1 deg/s take <= 1 h
  EXPECT_LE(switches * 90.0 / 0.1, 3600.0);
}

// ---- speed profile -------------------------------------------------------------------------------

TEST(SolarArraySpeedProfile, CreepAccelerateCruiseCoastTurnsTheCommandedAngle) {
  // Fig. 7.14 (§2.12): creep until the backlash (4.5', [4]) is taken up, ramp, cruise at 0.6 deg/s, coast
  SpeedProfileParams p;
  p.creep_rate_rad_s = deg(0.01);
  p.backlash_rad = deg(4.5 / 60.0);
  p.acceleration_rad_s2 = deg(0.01);
  p.working_rate_rad_s = deg(0.6);
  p.coast_deceleration_rad_s2 = deg(0.02);
  const SpeedProfilePlan plan = plan_speed_profile(p, deg(-60.0));
  EXPECT_EQ(plan.direction, -1.0);
  EXPECT_NEAR(plan.t_creep_s, 7.5, 1e-12);    // 0.075 deg / 0.01 deg/s
  EXPECT_NEAR(plan.t_accel_s, 59.0, 1e-12);   // (0.6 - 0.01)/0.01
  EXPECT_NEAR(plan.t_coast_s, 30.0, 1e-12);   // 0.6/0.02
  // cruise: 60 - (0.36 - 1e-4)/0.02 - 0.36/0.04 = 33.005 deg at 0.6 deg/s
  EXPECT_NEAR(plan.t_cruise_s, 33.005 / 0.6, 1e-10);
  // integrate the sampled rate (trapezoid, independent of the sampled angle) and follow the phases
  const double dt = 1e-3;
  double integral = 0.0, prev_rate = sample_speed_profile(plan, 0.0).rate_rad_s, t_creep_end = -1.0;
  ProfilePhase last = ProfilePhase::Creep;
  for (double t = dt; t <= plan.total_s() + 1.0; t += dt) {
    const SpeedProfileSample s = sample_speed_profile(plan, t);
    if (last == ProfilePhase::Creep && s.phase != ProfilePhase::Creep) t_creep_end = t;
    EXPECT_GE(static_cast<int>(s.phase), static_cast<int>(last));  // phases in order
    if (s.phase != ProfilePhase::Creep && last != ProfilePhase::Creep) integral += 0.5 * (s.rate_rad_s + prev_rate) * dt;
    EXPECT_LE(std::abs(s.rate_rad_s - prev_rate), deg(0.02) * dt + 1e-12);  // no rate jump (accelerations bounded)
    prev_rate = s.rate_rad_s;
    last = s.phase;
  }
  EXPECT_EQ(last, ProfilePhase::Done);
  EXPECT_NEAR(t_creep_end, 7.5, dt);
  EXPECT_NEAR(sample_speed_profile(plan, 1e9).output_angle_rad, deg(-60.0), 1e-13);
  EXPECT_NEAR(integral, deg(-60.0), 1e-6);  // trapezoid error plus the first partial step
  // creep: the output does not move
  EXPECT_DOUBLE_EQ(sample_speed_profile(plan, 3.0).output_angle_rad, 0.0);
  EXPECT_NEAR(sample_speed_profile(plan, 3.0).rate_rad_s, -deg(0.01), 1e-18);
}

TEST(SolarArraySpeedProfile, SteppedProfileVisitsThePhasesAtThePlannedTimes) {
  SpeedProfileParams p{deg(0.01), deg(0.05), deg(0.02), deg(0.6), deg(0.02)};
  const SpeedProfilePlan plan = plan_speed_profile(p, deg(30.0));
  SpeedProfileState st;
  const double dt = 0.01;
  std::vector<double> switch_t;
  while (st.phase != ProfilePhase::Done) {
    const SpeedProfileStep s = step_speed_profile(plan, st, dt);
    if (s.state.phase != st.phase) switch_t.push_back(s.state.t_s);
    st = s.state;
    ASSERT_LT(st.t_s, 1e4);
  }
  ASSERT_EQ(switch_t.size(), 4u);  // creep -> accelerate -> cruise -> coast -> done
  const double ends[4] = {plan.t_creep_s, plan.t_creep_s + plan.t_accel_s, plan.t_creep_s + plan.t_accel_s + plan.t_cruise_s,
                          plan.total_s()};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(switch_t[k], ends[k], dt + 1e-9) << k;
  EXPECT_NEAR(plan.t_creep_s, 5.0, 1e-12);  // 0.05 deg of play at 0.01 deg/s
  EXPECT_THROW(step_speed_profile(plan, st, 0.0), std::invalid_argument);
}

TEST(SolarArraySpeedProfile, ShortTurnHasNoCruiseAndAReducedPeak) {
  SpeedProfileParams p{deg(0.01), 0.0, deg(0.01), deg(0.6), deg(0.02)};
  const SpeedProfilePlan plan = plan_speed_profile(p, deg(12.0));
  EXPECT_DOUBLE_EQ(plan.t_cruise_s, 0.0);
  EXPECT_LT(plan.peak_rate_rad_s, deg(0.6));
  // (v^2 - c^2)/(2a) + v^2/(2d) = 12 deg [derived]
  const double v = plan.peak_rate_rad_s, c = deg(0.01);
  EXPECT_NEAR((v * v - c * c) / (2.0 * deg(0.01)) + v * v / (2.0 * deg(0.02)), deg(12.0), 1e-14);
  EXPECT_NEAR(sample_speed_profile(plan, plan.total_s() + 1.0).output_angle_rad, deg(12.0), 1e-13);
  EXPECT_THROW(plan_speed_profile(p, deg(1e-4)), std::invalid_argument);  // below c^2/(2d) = 0.0025 deg
}

TEST(SolarArrayLogic, BadInputsAreRefused) {
  EXPECT_THROW(validate(ThreeFieldSunSensor{deg(4.0), deg(2.0), deg(30.0)}), std::invalid_argument);
  EXPECT_THROW(three_field_sun_sensor({deg(2.0), deg(4.0), deg(3.0)}, 0.0), std::invalid_argument);
  EXPECT_THROW(three_field_sun_sensor({deg(2.0), deg(4.0), deg(30.0)}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(step_commanded_start_stop({0.0, 0.1}, {}, 0.1), std::invalid_argument);
  EXPECT_THROW(step_commanded_start_stop({0.1, 0.1}, {}, 0.1), std::invalid_argument);  // back threshold not beyond
  const MirSectorLogic l;
  EXPECT_THROW(step_mir_sector(l, {}, 17, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(step_mir_sector(l, {}, 0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(step_mir_sector(l, {}, 3, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(mir_sector_middle(l, 0), std::invalid_argument);
  MirSectorLogic bad;
  bad.sectors = 1;
  EXPECT_THROW(mir_sector(bad, 0.0), std::invalid_argument);
  EXPECT_THROW(step_elektro({deg(50.0)}, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(step_elektro({0.0}, 2, 0.0), std::invalid_argument);
  SpeedProfileParams p{deg(0.1), 0.0, deg(0.01), deg(0.05), deg(0.02)};  // working < creep
  EXPECT_THROW(plan_speed_profile(p, 1.0), std::invalid_argument);
  p.working_rate_rad_s = deg(0.6);
  p.backlash_rad = -1.0;
  EXPECT_THROW(plan_speed_profile(p, 1.0), std::invalid_argument);
  p.backlash_rad = 0.0;
  EXPECT_THROW(sample_speed_profile(plan_speed_profile(p, 1.0), -1.0), std::invalid_argument);
}

}  // namespace
