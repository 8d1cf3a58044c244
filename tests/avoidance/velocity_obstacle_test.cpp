// The velocity-obstacle reference law (Fiorini & Shiller 1998; van den Berg,
// Lin & Manocha 2008).
#include "wellclear/avoidance/velocity_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "wellclear/avoidance/vehicle_model.hpp"

namespace wellclear::avoidance {
namespace {

// The paper's head-on vehicle (§V-A): v_m = 6 m/s, l = 5, r_s = 5 m, r_a = 7.5 m.
const VehicleParams kVehicle{6.0, 5.0, 5.0, 7.5};
const LawParams kLaw{};
const VelocityObstacleParams kParams{};
constexpr double kObstacleRadius = 10.0;
constexpr double kCombinedRadius = 15.0;  // r_s + r_k

// The smallest time to collision of `velocity` over the obstacles, as the law
// defines it (admissible when above the horizon).
double SmallestTimeToCollision(const Vec2& position, const Vec2& velocity,
                               const std::vector<MovingObstacle>& obstacles) {
  double t_min = std::numeric_limits<double>::infinity();
  for (const MovingObstacle& o : obstacles) {
    t_min = std::min(t_min, TimeToCollision(position - o.position, velocity - o.velocity,
                                            kVehicle.safety_radius_m + o.radius_m));
  }
  return t_min;
}

struct Flight {
  bool reached = false;          ///< within 0.5 m of the waypoint
  double time_s = 0.0;           ///< when it got there
  double min_clearance_m = 1e9;  ///< min over the flight of ‖p − p_k‖ − r_k
  double max_command_mps = 0.0;  ///< max ‖v_c‖
};

// The vehicle of eq. (1) flown with the VO command at 100 Hz (StepExact), the
// obstacles moving at constant velocity, until it reaches the waypoint.
Flight Fly(const Vec2& start, const Vec2& start_velocity, const Vec2& waypoint,
           std::vector<MovingObstacle> obstacles, double limit_s = 120.0) {
  constexpr double kStep = 0.01;
  Flight flight;
  Kinematics state{start, start_velocity};
  CommandResult out;
  for (int n = 0; n * kStep < limit_s; ++n) {
    for (const MovingObstacle& o : obstacles) {
      flight.min_clearance_m =
          std::min(flight.min_clearance_m, (state.position - o.position).norm() - o.radius_m);
    }
    if ((state.position - waypoint).norm() < 0.5) {
      flight.reached = true;
      flight.time_s = n * kStep;
      return flight;
    }
    ComputeVelocityObstacleCommand(state.position, state.velocity, waypoint, obstacles, kVehicle,
                                   kLaw, kParams, out);
    flight.max_command_mps = std::max(flight.max_command_mps, out.command.norm());
    state = StepExact(state, out.command, kVehicle.gain_l, kStep);
    for (MovingObstacle& o : obstacles) o.position += o.velocity * kStep;
  }
  return flight;
}

TEST(TimeToCollision, IsTheFirstTimeTheRelativePathTouchesTheCombinedDisc) {
  // Given 30 m apart, closing at 6 m/s: the 15 m disc is touched after 2.5 s.
  EXPECT_DOUBLE_EQ(TimeToCollision(Vec2(-30.0, 0.0), Vec2(6.0, 0.0), kCombinedRadius), 2.5);
  // Offset 9 m sideways: touched where the x gap is √(15² − 9²) = 12 m.
  EXPECT_NEAR(TimeToCollision(Vec2(-30.0, 9.0), Vec2(6.0, 0.0), kCombinedRadius), 3.0, 1e-12);
  // Inside: 0; a miss (offset 16 m), moving away or at rest: +∞.
  EXPECT_EQ(TimeToCollision(Vec2(-10.0, 0.0), Vec2(-6.0, 0.0), kCombinedRadius), 0.0);
  EXPECT_EQ(TimeToCollision(Vec2(-30.0, 16.0), Vec2(6.0, 0.0), kCombinedRadius),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(TimeToCollision(Vec2(-30.0, 0.0), Vec2(-6.0, 0.0), kCombinedRadius),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(TimeToCollision(Vec2(-30.0, 0.0), Vec2::Zero(), kCombinedRadius),
            std::numeric_limits<double>::infinity());
}

TEST(TimeToCollision, AgreesWithAScanOfTheRelativePath) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-60.0, 60.0), speed(-12.0, 12.0);
  int hits = 0;
  for (int n = 0; n < 300; ++n) {
    const Vec2 dp(coordinate(rng), coordinate(rng));
    const Vec2 dv(speed(rng), speed(rng));
    if (dp.norm() <= kCombinedRadius) continue;
    // The first 1 ms step at which ‖Δp + Δv t‖ ≤ R, up to 30 s.
    double scanned = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 30000; ++i) {
      if ((dp + dv * (i * 1e-3)).norm() <= kCombinedRadius) {
        scanned = i * 1e-3;
        break;
      }
    }
    const double t = TimeToCollision(dp, dv, kCombinedRadius);
    if (std::isinf(scanned)) {
      EXPECT_GT(t, 30.0 - 1e-3) << "dp = " << dp.transpose() << ", dv = " << dv.transpose();
    } else {
      ++hits;
      EXPECT_LE(t, scanned + 1e-9) << "dp = " << dp.transpose() << ", dv = " << dv.transpose();
      EXPECT_GT(t, scanned - 1e-3 - 1e-9) << "dp = " << dp.transpose();
    }
  }
  EXPECT_GT(hits, 30);  // the scan met the disc often enough to test the root
}

TEST(ComputeVelocityObstacleCommand, ReturnsThePreferredVelocityWhenNothingIsInTheWay) {
  // Given an obstacle 90 m off to the side, standing still.
  const std::vector<MovingObstacle> far{{Vec2(0.0, 100.0), Vec2::Zero(), kObstacleRadius}};
  CommandResult out;
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(3.0, 4.0), far, kVehicle, kLaw,
                                 kParams, out);
  EXPECT_EQ(out.command, Vec2(3.0, 4.0));  // v_pref = k1 (p_wp − p), below v_m
  EXPECT_EQ(out.attraction, Vec2(-3.0, -4.0));
  EXPECT_EQ(out.repulsion, Vec2::Zero());
  EXPECT_EQ(out.active_count, 0);
  ASSERT_EQ(out.terms.size(), 1U);
  EXPECT_DOUBLE_EQ(out.terms[0].distance_m, 100.0);
  EXPECT_DOUBLE_EQ(out.terms[0].clearance_m, 90.0);
  EXPECT_EQ(out.nearest_index, 0);
  EXPECT_DOUBLE_EQ(out.nearest_clearance_m, 90.0);

  // A far waypoint: v_pref is saturated at v_m; no obstacle at all.
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(0.0, -500.0), {}, kVehicle, kLaw,
                                 kParams, out);
  EXPECT_NEAR(out.command.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.command.y(), -kVehicle.max_speed_mps, 1e-12);
  EXPECT_TRUE(out.terms.empty());
  EXPECT_EQ(out.nearest_index, -1);
}

TEST(ComputeVelocityObstacleCommand, LeavesAHeadOnObstaclesVelocityObstacle) {
  // Given an obstacle 40 m ahead coming at 6 m/s: v_pref = (6, 0) meets the
  // combined disc after (40 − 15)/12 ≈ 2.1 s, inside the 10 s horizon.
  const Vec2 waypoint(100.0, 0.0);
  const std::vector<MovingObstacle> obstacles{{Vec2(40.0, 0.0), Vec2(-6.0, 0.0), kObstacleRadius}};
  const Vec2 preferred(6.0, 0.0);
  ASSERT_LE(SmallestTimeToCollision(Vec2::Zero(), preferred, obstacles), kParams.time_horizon_s);
  CommandResult out;
  ComputeVelocityObstacleCommand(Vec2::Zero(), preferred, waypoint, obstacles, kVehicle, kLaw,
                                 kParams, out);
  // Then the command is admissible, is not v_pref, and keeps within v_m.
  EXPECT_GT(SmallestTimeToCollision(Vec2::Zero(), out.command, obstacles), kParams.time_horizon_s);
  EXPECT_GT((out.command - preferred).norm(), 0.1);
  EXPECT_LE(out.command.norm(), kVehicle.max_speed_mps * (1.0 + 1e-12));
  EXPECT_EQ(out.repulsion, out.command - preferred);
  EXPECT_EQ(out.active_count, 1);
  EXPECT_TRUE(out.terms[0].active);
  EXPECT_EQ(out.terms[0].gain, 0.0);
}

TEST(ComputeVelocityObstacleCommand, PassesAnOffsetObstacleOnItsFarSide) {
  // The admissible velocity nearest v_pref leaves the cone on the side of the
  // way away from the obstacle's centre, mirrored with the obstacle.
  const Vec2 waypoint(100.0, 0.0);
  for (double side : {-1.0, 1.0}) {
    const std::vector<MovingObstacle> obstacles{
        {Vec2(40.0, 3.0 * side), Vec2(-3.0, 0.0), kObstacleRadius}};
    CommandResult out;
    ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), waypoint, obstacles, kVehicle, kLaw,
                                   kParams, out);
    EXPECT_LT(out.command.y() * side, 0.0) << "obstacle at y = " << 3.0 * side;
    EXPECT_GT(SmallestTimeToCollision(Vec2::Zero(), out.command, obstacles),
              kParams.time_horizon_s);
  }
}

TEST(ComputeVelocityObstacleCommand, TurnsRightForAnObstacleExactlyHeadOn) {
  // Given the symmetric head-on case, where mirrored samples tie: the
  // clockwise one comes first, so the vehicle turns right, whichever way the
  // route points.
  for (double angle : {0.0, 1.0, 2.5, -2.0}) {
    const Vec2 way(std::cos(angle), std::sin(angle));
    const std::vector<MovingObstacle> obstacles{{40.0 * way, -6.0 * way, kObstacleRadius}};
    CommandResult out;
    ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), 100.0 * way, obstacles, kVehicle,
                                   kLaw, kParams, out);
    const double left = way.x() * out.command.y() - way.y() * out.command.x();  // way × v_c
    EXPECT_LT(left, -0.1) << "route angle " << angle;
  }
}

TEST(ComputeVelocityObstacleCommand, MinimisesThePenaltyWhenNothingIsAdmissible) {
  // Given four obstacles closing from all sides at 12 m/s, twice v_m: every
  // candidate meets one of them within the horizon.
  const std::vector<MovingObstacle> obstacles{{Vec2(30.0, 0.0), Vec2(-12.0, 0.0), 14.0},
                                              {Vec2(-30.0, 0.0), Vec2(12.0, 0.0), 14.0},
                                              {Vec2(0.0, 30.0), Vec2(0.0, -12.0), 14.0},
                                              {Vec2(0.0, -30.0), Vec2(0.0, 12.0), 14.0}};
  CommandResult out;
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(100.0, 0.0), obstacles, kVehicle,
                                 kLaw, kParams, out);
  // Then the command is still within v_m, collides no earlier than v_pref does,
  // and every obstacle is active.
  const double chosen = SmallestTimeToCollision(Vec2::Zero(), out.command, obstacles);
  EXPECT_LE(chosen, kParams.time_horizon_s);
  EXPECT_GE(chosen, SmallestTimeToCollision(Vec2::Zero(), Vec2(6.0, 0.0), obstacles));
  EXPECT_LE(out.command.norm(), kVehicle.max_speed_mps * (1.0 + 1e-12));
  EXPECT_EQ(out.active_count, 4);
}

TEST(ComputeVelocityObstacleCommand, EscapesRadiallyFromInsideTheCombinedDisc) {
  // Given the vehicle 10 m from the centre of a 10 m obstacle (clearance 0 <
  // r_s), with a second, farther obstacle whose disc it is also inside.
  const std::vector<MovingObstacle> obstacles{{Vec2(-12.0, 0.0), Vec2::Zero(), kObstacleRadius},
                                              {Vec2(8.0, 6.0), Vec2(1.0, 0.0), kObstacleRadius}};
  CommandResult out;
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(100.0, 100.0), obstacles,
                                 kVehicle, kLaw, kParams, out);
  // Then it flies at v_m straight away from the nearest one's centre.
  EXPECT_EQ(out.nearest_index, 1);
  EXPECT_NEAR(out.command.x(), -0.8 * kVehicle.max_speed_mps, 1e-12);
  EXPECT_NEAR(out.command.y(), -0.6 * kVehicle.max_speed_mps, 1e-12);
  EXPECT_EQ(out.active_count, 2);
}

// Met in time (from rest, or τ v_m away), the VO keeps r_s: it would exactly
// if the velocity were the command; with the lag its commands change little
// from step to step and the lag costs nothing measurable. 1 % covers a
// sample flipping to its neighbour somewhere on the way.
TEST(ComputeVelocityObstacleCommand, FliesRoundAStationaryObstacleToTheWaypoint) {
  // Given a 10 m obstacle standing on the way, halfway to a waypoint 120 m off.
  const std::vector<MovingObstacle> obstacles{{Vec2(60.0, 0.0), Vec2::Zero(), kObstacleRadius}};
  const Flight flight = Fly(Vec2::Zero(), Vec2::Zero(), Vec2(120.0, 0.0), obstacles);
  RecordProperty("min_clearance_m", std::to_string(flight.min_clearance_m));  // 5.0149
  EXPECT_TRUE(flight.reached);
  EXPECT_LT(flight.time_s, 30.0);  // 120 m at 6 m/s is 20 s; measured 22.2 s
  EXPECT_GT(flight.min_clearance_m, 0.99 * kVehicle.safety_radius_m);
  EXPECT_LE(flight.max_command_mps, kVehicle.max_speed_mps * (1.0 + 1e-12));
}

TEST(ComputeVelocityObstacleCommand, FliesRoundAHeadOnObstacleToTheWaypoint) {
  // Given a 10 m obstacle 150 m ahead flying at the vehicle at 6 m/s.
  const std::vector<MovingObstacle> obstacles{{Vec2(150.0, 0.0), Vec2(-6.0, 0.0), kObstacleRadius}};
  const Flight flight = Fly(Vec2::Zero(), Vec2::Zero(), Vec2(200.0, 0.0), obstacles);
  RecordProperty("min_clearance_m", std::to_string(flight.min_clearance_m));  // 5.0049
  EXPECT_TRUE(flight.reached);
  EXPECT_GT(flight.min_clearance_m, 0.99 * kVehicle.safety_radius_m);
}

TEST(ComputeVelocityObstacleCommand, LosesAtMostTheLagDistanceToALateObstacle) {
  // Given the vehicle flying at v_m straight at a standing obstacle whose
  // combined disc is 0.5 m ahead. The VO commands an admissible velocity at
  // once, but the true velocity follows it with time constant 1/l: the
  // vehicle runs on up to about ‖v − v_c‖_radial / l ≤ v_m / l = 1.2 m.
  const std::vector<MovingObstacle> obstacles{
      {Vec2(kCombinedRadius + 0.5, 0.0), Vec2::Zero(), kObstacleRadius}};
  const Flight flight =
      Fly(Vec2::Zero(), Vec2(kVehicle.max_speed_mps, 0.0), Vec2(120.0, 0.0), obstacles);
  RecordProperty("min_clearance_m", std::to_string(flight.min_clearance_m));  // 4.8410
  EXPECT_TRUE(flight.reached);
  EXPECT_GT(flight.min_clearance_m,
            kVehicle.safety_radius_m - kVehicle.max_speed_mps / kVehicle.gain_l);
}

TEST(ComputeVelocityObstacleCommand, KeepsTheCommandWithinTheSpeedBoundOnRandomInputs) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> coordinate(-80.0, 80.0), speed(-10.0, 10.0),
      radius(0.5, 20.0);
  std::uniform_int_distribution<int> count(0, 5);
  CommandResult out;
  std::vector<MovingObstacle> obstacles;
  for (int n = 0; n < 500; ++n) {
    obstacles.clear();
    for (int k = count(rng); k > 0; --k) {
      obstacles.push_back(
          {Vec2(coordinate(rng), coordinate(rng)), Vec2(speed(rng), speed(rng)), radius(rng)});
    }
    const Vec2 position(coordinate(rng), coordinate(rng));
    ComputeVelocityObstacleCommand(position, Vec2(speed(rng), speed(rng)),
                                   Vec2(coordinate(rng), coordinate(rng)), obstacles, kVehicle,
                                   kLaw, kParams, out);
    ASSERT_TRUE(out.command.allFinite()) << "draw " << n;
    ASSERT_LE(out.command.norm(), kVehicle.max_speed_mps * (1.0 + 1e-12)) << "draw " << n;
    ASSERT_EQ(out.terms.size(), obstacles.size());
  }
}

TEST(Validate, NamesEachInvalidVelocityObstacleParameter) {
  EXPECT_TRUE(Validate(VelocityObstacleParams{}).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VelocityObstacleParams bad;
  bad.time_horizon_s = 0.0;
  bad.headings = 0;
  bad.speed_rings = -2;
  bad.penalty_weight_m = nan;
  const Validation result = Validate(bad);
  ASSERT_EQ(result.errors.size(), 4U);
  EXPECT_EQ(result.errors[0].message, "time_horizon_s = 0: must be > 0");
  EXPECT_EQ(result.errors[1].message, "headings = 0: must be > 0");
  EXPECT_EQ(result.errors[2].message, "speed_rings = -2: must be > 0");
  EXPECT_EQ(result.errors[3].field, "penalty_weight_m");
  VelocityObstacleParams infinite;
  infinite.time_horizon_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Validate(infinite).errors.at(0).message, "time_horizon_s = inf: must be > 0");
}

TEST(ComputeVelocityObstacleCommand, ThrowsNamingTheInvalidField) {
  CommandResult out;
  auto message_of = [&](const VehicleParams& vehicle, const LawParams& law,
                        const VelocityObstacleParams& params) -> std::string {
    try {
      ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2::UnitX(), {}, vehicle, law,
                                     params, out);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  VehicleParams slow = kVehicle;
  slow.max_speed_mps = 0.0;
  EXPECT_EQ(message_of(slow, kLaw, kParams),
            "ComputeVelocityObstacleCommand: max_speed_mps = 0: must be > 0");
  VehicleParams no_radius = kVehicle;
  no_radius.safety_radius_m = -1.0;
  EXPECT_NE(message_of(no_radius, kLaw, kParams).find("safety_radius_m"), std::string::npos);
  LawParams no_attraction;
  no_attraction.k1 = 0.0;
  EXPECT_NE(message_of(kVehicle, no_attraction, kParams).find("k1"), std::string::npos);
  VelocityObstacleParams coarse;
  coarse.headings = 0;
  EXPECT_EQ(message_of(kVehicle, kLaw, coarse),
            "ComputeVelocityObstacleCommand: headings = 0: must be > 0");
  // The fields the VO does not use are not its preconditions.
  VehicleParams no_lag = kVehicle;
  no_lag.gain_l = 0.0;
  EXPECT_EQ(message_of(no_lag, kLaw, kParams), "no exception");
}

TEST(ComputeVelocityObstacleCommand, ReusesTheResultsBufferForTheSameObstacleCount) {
  const std::vector<MovingObstacle> obstacles{{Vec2(40.0, 0.0), Vec2(-6.0, 0.0), kObstacleRadius},
                                              {Vec2(0.0, 40.0), Vec2::Zero(), kObstacleRadius}};
  CommandResult out;
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(100.0, 0.0), obstacles, kVehicle,
                                 kLaw, kParams, out);
  const ObstacleTerm* buffer = out.terms.data();
  const std::size_t capacity = out.terms.capacity();
  const Vec2 first = out.command;
  ComputeVelocityObstacleCommand(Vec2::Zero(), Vec2::Zero(), Vec2(100.0, 0.0), obstacles, kVehicle,
                                 kLaw, kParams, out);
  EXPECT_EQ(out.terms.data(), buffer);
  EXPECT_EQ(out.terms.capacity(), capacity);
  EXPECT_EQ(out.command, first);  // deterministic
}

}  // namespace
}  // namespace wellclear::avoidance
