// FitGain: l of the first-order model from a log of command and velocity.
#include "wellclear/avoidance/gain_fit.hpp"

#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "wellclear/avoidance/vehicle_model.hpp"

namespace wellclear::avoidance {
namespace {

// A hover, a step to 6 m/s east, then a random command every 0.5 s; the
// model with `gain_l` seeing each command `delay_s` late, sampled at 50 Hz.
std::vector<VelocitySample> FirstOrderLog(double gain_l, double delay_s) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-4.0, 4.0);
  std::vector<VelocitySample> log;
  Kinematics k;
  const double h = 0.02;
  Vec2 command = Vec2::Zero();
  for (int i = 0; i < 500; ++i) {
    const double t = i * h;
    if (i == 50) command = Vec2(6.0, 0.0);
    if (i > 150 && i % 25 == 0) command = Vec2(unit(rng), unit(rng));
    log.push_back({t, command, k.velocity});
    // The command acting over [t, t + h): the one logged delay_s earlier.
    const double seen = t - delay_s;
    Vec2 acting = Vec2::Zero();
    for (const VelocitySample& s : log) {
      if (s.time_s <= seen + 1e-9) acting = s.command;
    }
    k = StepExact(k, acting, gain_l, h);
  }
  return log;
}

TEST(GainFit, RecoversTheGainOfAFirstOrderVehicle) {
  const std::vector<VelocitySample> log = FirstOrderLog(3.7, 0.0);
  Result<GainFit> fit = FitGain(log);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_NEAR(fit.value().gain_l, 3.7, 1e-6);
  EXPECT_LT(fit.value().rms_mps, 1e-9);
  EXPECT_EQ(fit.value().pairs, log.size() - 1);
}

TEST(GainFit, FindsTheDelayAndTheGainBehindIt) {
  const std::vector<VelocitySample> log = FirstOrderLog(5.0, 0.08);
  Result<GainFit> without = FitGain(log);
  Result<GainFit> with = FitGainAndDelay(log, 0.3);
  ASSERT_TRUE(without.ok() && with.ok());
  // Resolved to the log's 20 ms sampling: any d in (60, 80] ms picks the same commands.
  EXPECT_GT(with.value().delay_s, 0.06);
  EXPECT_LE(with.value().delay_s, 0.08 + 1e-9);
  EXPECT_NEAR(with.value().gain_l, 5.0, 1e-6);
  // Without the delay the fit is worse and slower: the lag looks like a lower l.
  EXPECT_GT(without.value().rms_mps, 10 * with.value().rms_mps);
  EXPECT_LT(without.value().gain_l, 5.0);
}

TEST(GainFit, ASecondOrderLoopGetsTheGainOfItsRiseTime) {
  // ω = 4 rad/s, ζ = 0.7, integrated finely, sampled at 50 Hz: its step
  // response reaches 63 % after 0.44 s, as a first-order l ≈ 2.3 would.
  std::vector<VelocitySample> log;
  Vec2 v = Vec2::Zero(), a = Vec2::Zero();
  const double omega = 4.0, zeta = 0.7, dt = 1e-4;
  for (int i = 0; i <= 200'000; ++i) {
    const double t = i * dt;
    const Vec2 command = t < 1.0 ? Vec2::Zero() : (t < 10.0 ? Vec2(6.0, 0.0) : Vec2(0.0, -3.0));
    if (i % 200 == 0) log.push_back({t, command, v});
    a += (omega * omega * (command - v) - 2 * zeta * omega * a) * dt;
    v += a * dt;
  }
  Result<GainFit> fit = FitGain(log);
  ASSERT_TRUE(fit.ok());
  EXPECT_GT(fit.value().gain_l, 1.5);
  EXPECT_LT(fit.value().gain_l, 3.5);
  EXPECT_GT(fit.value().rms_mps, 0.0);
}

TEST(GainFit, SaysWhyALogCannotBeFitted) {
  std::vector<VelocitySample> few = FirstOrderLog(2.0, 0.0);
  few.resize(5);
  Result<GainFit> short_log = FitGain(few);
  ASSERT_FALSE(short_log.ok());
  EXPECT_NE(short_log.error().message.find("need 10 or more"), std::string::npos);

  std::vector<VelocitySample> still;
  for (int i = 0; i < 100; ++i) still.push_back({i * 0.02, Vec2(1.0, 0.0), Vec2(1.0, 0.0)});
  Result<GainFit> flat = FitGain(still);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.error().message.find("fly a step"), std::string::npos);
}

}  // namespace
}  // namespace wellclear::avoidance
