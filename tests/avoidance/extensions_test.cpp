// The law's extensions beyond the paper (law.hpp LawParams
// closing_speed_tau_s and overtaking_gain, docs/safety.md): each one's
// defining property, and the paper's command, bit for bit, when they are off.
#include <bit>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <numbers>
#include <random>
#include <vector>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/velocity_obstacle.hpp"

namespace wellclear::avoidance {
namespace {

const VehicleParams kVehicle{6.0, 5.0, 5.0, 12.0};  // v_m, l, r_s, r_a

bool SameBits(const Vec2& a, const Vec2& b) {
  return std::bit_cast<std::uint64_t>(a.x()) == std::bit_cast<std::uint64_t>(b.x()) &&
         std::bit_cast<std::uint64_t>(a.y()) == std::bit_cast<std::uint64_t>(b.y());
}

struct Case {
  Vec2 xi;
  Vec2 waypoint;
  Vec2 own_velocity;
  std::vector<FilteredObstacle> obstacles;
  std::vector<Vec2> velocities;
};

// Random cases with obstacles around ξ, many of them inside the areas.
std::vector<Case> RandomCases(int count) {
  struct {
    std::mt19937_64 engine{7};
    double Uniform(double lo = 0.0, double hi = 1.0) {
      return std::uniform_real_distribution<double>(lo, hi)(engine);
    }
  } random;
  std::vector<Case> cases;
  for (int i = 0; i < count; ++i) {
    Case c;
    c.xi = Vec2(random.Uniform(-50.0, 50.0), random.Uniform(-50.0, 50.0));
    c.waypoint = Vec2(random.Uniform(-200.0, 200.0), random.Uniform(-200.0, 200.0));
    c.own_velocity = Vec2(random.Uniform(-6.0, 6.0), random.Uniform(-6.0, 6.0));
    const int n = 1 + static_cast<int>(random.Uniform() * 4.0);
    for (int k = 0; k < n; ++k) {
      const double angle = random.Uniform(0.0, 2.0 * std::numbers::pi);
      const double r_k = random.Uniform(0.5, 15.0);
      const double d = r_k + random.Uniform(0.5, 30.0);
      c.obstacles.push_back({c.xi + d * Vec2(std::cos(angle), std::sin(angle)), r_k});
      c.velocities.emplace_back(random.Uniform(-9.0, 9.0), random.Uniform(-9.0, 9.0));
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

// With every extension off the command is the paper's, bit for bit, whether
// or not velocities are given.
TEST(Extensions, OffIsThePaperLawBitForBit) {
  const LawParams law;
  ASSERT_FALSE(law.extended());
  for (const Case& c : RandomCases(500)) {
    const CommandResult paper = ComputeCommand(c.xi, c.waypoint, c.obstacles, kVehicle, law);
    const Motion motion{c.own_velocity, c.velocities};
    const CommandResult with =
        ComputeCommand(c.xi, c.waypoint, c.obstacles, kVehicle, law, &motion);
    EXPECT_TRUE(SameBits(paper.command, with.command));
    EXPECT_EQ(with.overtaking_index, -1);
    EXPECT_TRUE(SameBits(with.tangential, Vec2::Zero()));
  }
}

TEST(Extensions, NeedVelocities) {
  LawParams law;
  law.closing_speed_tau_s = 2.0;
  const FilteredObstacle obstacle{Vec2(20.0, 0.0), 3.0};
  EXPECT_THROW(
      ComputeCommand(Vec2::Zero(), Vec2(100.0, 0.0), std::span(&obstacle, 1), kVehicle, law),
      std::invalid_argument);
}

TEST(Extensions, ValidationNamesTheField) {
  LawParams law;
  law.closing_speed_tau_s = -1.0;
  law.overtaking_gain = 1.5;
  const Validation v = Validate(law, kVehicle);
  ASSERT_EQ(v.errors.size(), 2u);
  EXPECT_EQ(v.errors[0].field, "closing_speed_tau_s");
  EXPECT_EQ(v.errors[1].field, "overtaking_gain");
  EXPECT_TRUE(IsLawParameter("closing_speed_tau_s"));
  EXPECT_TRUE(IsLawParameter("overtaking_gain"));
}

// Fast intruders: the area grows by τ_c × closing speed; at zero closing
// speed (and when the obstacle recedes) it is r_a: the paper's command.
TEST(ClosingSpeedArea, IsThePapersAreaWithoutClosure) {
  LawParams grown;
  grown.closing_speed_tau_s = 3.0;
  const LawParams paper;
  for (const Case& c : RandomCases(300)) {
    // Velocities that make every obstacle hold its distance or recede.
    std::vector<Vec2> velocities;
    for (const FilteredObstacle& o : c.obstacles) {
      const Vec2 away = (o.filtered_position - c.xi).normalized();
      velocities.push_back(c.own_velocity + 2.0 * away);
    }
    const Motion receding{c.own_velocity, velocities};
    const CommandResult a = ComputeCommand(c.xi, c.waypoint, c.obstacles, kVehicle, paper);
    const CommandResult b =
        ComputeCommand(c.xi, c.waypoint, c.obstacles, kVehicle, grown, &receding);
    EXPECT_TRUE(SameBits(a.command, b.command));
    for (const ObstacleTerm& t : b.terms) EXPECT_EQ(t.growth_m, 0.0);
    // The same velocity as the vehicle: no closure.
    const std::vector<Vec2> same(c.obstacles.size(), c.own_velocity);
    const Motion still{c.own_velocity, same};
    const CommandResult s = ComputeCommand(c.xi, c.waypoint, c.obstacles, kVehicle, grown, &still);
    EXPECT_TRUE(SameBits(a.command, s.command));
  }
}

TEST(ClosingSpeedArea, GrowsWithTheClosingSpeed) {
  const LawParams paper;
  LawParams grown;
  grown.closing_speed_tau_s = 2.0;
  // Obstacle 5 m beyond the paper's area edge, straight ahead.
  const double r_k = 4.0;
  const double d = kVehicle.avoidance_radius_m + r_k + 5.0;
  const FilteredObstacle obstacle{Vec2(d, 0.0), r_k};
  for (double closing : {1.0, 2.0, 3.0, 6.0, 12.0}) {
    const Vec2 v_k(-closing, 0.0);  // vehicle still, obstacle coming at `closing`
    const Motion motion{Vec2::Zero(), std::span(&v_k, 1)};
    const CommandResult r = ComputeCommand(Vec2::Zero(), Vec2(0.0, 100.0), std::span(&obstacle, 1),
                                           kVehicle, grown, &motion);
    EXPECT_NEAR(r.terms[0].growth_m, 2.0 * closing, 1e-12);
    EXPECT_EQ(r.terms[0].active, 2.0 * closing > 5.0) << closing;
    // Once inside the grown area: a repulsion, away from the obstacle (−x).
    EXPECT_EQ(r.terms[0].gain > 0.0, r.terms[0].active);
    if (r.terms[0].active) {
      EXPECT_LT(r.command.x(), 0.0);
    }
  }
  const CommandResult p =
      ComputeCommand(Vec2::Zero(), Vec2(0.0, 100.0), std::span(&obstacle, 1), kVehicle, paper);
  EXPECT_EQ(p.active_count, 0);
}

TEST(OvertakingWeight, ZeroInTheSafetyAreaOneBeyondTheBarrierStart) {
  const LawParams law;
  const double r_s = kVehicle.safety_radius_m, r_k = 3.0;
  EXPECT_EQ(OvertakingWeight(0.0, r_s, r_k, law), 0.0);
  EXPECT_EQ(OvertakingWeight(r_s + r_k, r_s, r_k, law), 0.0);
  EXPECT_EQ(OvertakingWeight(law.gamma * r_s + r_k, r_s, r_k, law), 1.0);
  EXPECT_EQ(OvertakingWeight(100.0, r_s, r_k, law), 1.0);
  double last = 0.0;
  for (double d = r_s + r_k; d <= law.gamma * r_s + r_k; d += 0.01) {
    const double w = OvertakingWeight(d, r_s, r_k, law);
    EXPECT_GE(w, last);
    last = w;
  }
}

// A slower obstacle ahead on the way, moving the same way.
struct Ahead {
  LawParams law;
  Vec2 waypoint{0.0, 300.0};  // north
  Vec2 velocity{0.0, 2.0};    // the obstacle: north at 2 m/s (v_m = 6)
  Vec2 own_velocity{0.0, 6.0};
  double r_k = 3.0;
  Ahead() { law.overtaking_gain = 0.5; }
  CommandResult At(const Vec2& xi, const Vec2& obstacle, const Vec2& v_k) const {
    const FilteredObstacle o{obstacle, r_k};
    const Motion motion{own_velocity, std::span(&v_k, 1)};
    return ComputeCommand(xi, waypoint, std::span(&o, 1), kVehicle, law, &motion);
  }
};

TEST(Overtaking, PassesASlowerObstacleAheadOnItsRight) {
  const Ahead a;
  // Behind the obstacle, 2 m outside the barrier's start: full weight.
  const double d = a.law.gamma * kVehicle.safety_radius_m + a.r_k + 2.0;
  const CommandResult r = a.At(Vec2::Zero(), Vec2(0.0, d), a.velocity);
  EXPECT_EQ(r.overtaking_index, 0);
  EXPECT_NEAR(r.tangential.norm(), a.law.overtaking_gain * kVehicle.max_speed_mps, 1e-12);
  EXPECT_GT(r.tangential.x(), 0.0);  // east: the right of a northbound way
  EXPECT_NEAR(r.tangential.y(), 0.0, 1e-12);
  // Perpendicular to ξ − ξ_k wherever the obstacle is ahead.
  for (double angle = 0.1; angle < std::numbers::pi - 0.1; angle += 0.1) {
    const Vec2 obstacle = d * Vec2(std::cos(angle), std::sin(angle));
    const CommandResult s = a.At(Vec2::Zero(), obstacle, a.velocity);
    ASSERT_EQ(s.overtaking_index, 0) << angle;
    EXPECT_NEAR(s.tangential.dot(obstacle), 0.0, 1e-9);
    EXPECT_LE(s.tangential.norm(), a.law.overtaking_gain * kVehicle.max_speed_mps + 1e-12);
  }
}

// Off the obstacle's line, the shorter way round: the side the vehicle is on.
TEST(Overtaking, PassesOnTheSideItIsAlreadyOn) {
  const Ahead a;
  const double d = a.law.gamma * kVehicle.safety_radius_m + a.r_k + 2.0;
  for (const double side : {-1.0, 1.0}) {
    // The obstacle 3 m to one side of the way, ahead: the vehicle on the other.
    const CommandResult r = a.At(Vec2::Zero(), Vec2(side * 3.0, d), a.velocity);
    ASSERT_EQ(r.overtaking_index, 0);
    EXPECT_LT(side * r.tangential.x(), 0.0) << side;
  }
}

TEST(Overtaking, ZeroInsideTheSafetyArea) {
  const Ahead a;
  LawParams paper = a.law;
  paper.overtaking_gain = 0.0;
  for (double clearance : {-1.0, 0.0, 2.0, kVehicle.safety_radius_m}) {
    // Ahead, a little to the right of the way, at this clearance.
    const Vec2 obstacle = (a.r_k + clearance) * Vec2(std::sin(0.1), std::cos(0.1));
    const CommandResult r = a.At(Vec2::Zero(), obstacle, a.velocity);
    EXPECT_EQ(r.overtaking_index, 0);
    EXPECT_EQ(r.tangential.norm(), 0.0) << clearance;
    const FilteredObstacle o{obstacle, a.r_k};
    const CommandResult p =
        ComputeCommand(Vec2::Zero(), a.waypoint, std::span(&o, 1), kVehicle, paper);
    EXPECT_TRUE(SameBits(r.command, p.command)) << clearance;
  }
}

TEST(Overtaking, ZeroWhenNothingIsAhead) {
  const Ahead a;
  const double d = kVehicle.avoidance_radius_m + a.r_k - 1.0;  // active
  // Behind the vehicle.
  EXPECT_EQ(a.At(Vec2::Zero(), Vec2(0.0, -d), a.velocity).overtaking_index, -1);
  // Ahead but not slower than v_m.
  EXPECT_EQ(a.At(Vec2::Zero(), Vec2(0.0, d), Vec2(0.0, 6.5)).overtaking_index, -1);
  // Ahead and slower but coming back along the way (head on).
  EXPECT_EQ(a.At(Vec2::Zero(), Vec2(0.0, d), Vec2(0.0, -1.0)).overtaking_index, -1);
  // Ahead but outside the avoidance area.
  const CommandResult far = a.At(Vec2::Zero(), Vec2(0.0, d + 5.0), a.velocity);
  EXPECT_EQ(far.overtaking_index, -1);
  EXPECT_EQ(far.tangential.norm(), 0.0);
}

// The velocity-obstacle filter keeps the law's command when it is safe over
// the horizon, and otherwise gives one that is (a head-on obstacle closing
// faster than the vehicle could flee).
TEST(VelocityObstacleFilter, KeepsASafeCommandAndReplacesAnUnsafeOne) {
  LawParams law;
  law.vo_filter_horizon_s = 10.0;
  const VehicleParams vehicle = kVehicle;
  const double l = vehicle.gain_l;
  // Far to the side, moving away: the command is the paper's, bit for bit.
  const Vec2 away_v(0.0, 3.0);
  const FilteredObstacle aside{Vec2(0.0, 80.0) + away_v / l, 4.0};
  const Motion calm{Vec2(6.0, 0.0), std::span(&away_v, 1)};
  const CommandResult kept = ComputeCommand(Vec2(6.0 / l, 0.0), Vec2(300.0, 0.0),
                                            std::span(&aside, 1), vehicle, law, &calm);
  const LawParams paper;
  const CommandResult p =
      ComputeCommand(Vec2(6.0 / l, 0.0), Vec2(300.0, 0.0), std::span(&aside, 1), vehicle, paper);
  EXPECT_TRUE(SameBits(kept.command, p.command));
  EXPECT_EQ(kept.vo_filter.norm(), 0.0);
  // Head on at 12 m/s, 150 m ahead, 1 m off the way: the paper's command
  // (still outside the avoidance area: straight on) would collide in time.
  const Vec2 v_k(-12.0, 0.0);
  const Vec2 p_k(150.0, 1.0);
  const FilteredObstacle coming{p_k + v_k / l, 4.0};
  const Motion head_on{Vec2(6.0, 0.0), std::span(&v_k, 1)};
  const Vec2 xi(6.0 / l, 0.0);
  const CommandResult filtered =
      ComputeCommand(xi, Vec2(300.0, 0.0), std::span(&coming, 1), vehicle, law, &head_on);
  const CommandResult straight =
      ComputeCommand(xi, Vec2(300.0, 0.0), std::span(&coming, 1), vehicle, paper);
  const double combined = vehicle.safety_radius_m + 4.0;
  EXPECT_LE(TimeToCollision(Vec2::Zero() - p_k, straight.command - v_k, combined), 10.0);
  EXPECT_GT(TimeToCollision(Vec2::Zero() - p_k, filtered.command - v_k, combined), 10.0);
  EXPECT_GT(filtered.vo_filter.norm(), 0.0);
  EXPECT_LE(filtered.command.norm(), vehicle.max_speed_mps * (1.0 + 1e-12));
}

}  // namespace
}  // namespace wellclear::avoidance
