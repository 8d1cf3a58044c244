// The Monte Carlo pieces: intervals, encounters, one encounter flown both
// ways, and a batch that does not depend on its thread count.
#include "wellclear/sim/batch.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/sim/encounter.hpp"
#include "wellclear/sim/statistics.hpp"

namespace wellclear::sim {
namespace {

TEST(WilsonInterval, MatchesPublishedValues) {
  // Brown, Cai, DasGupta (2001) / any table: 5 of 10 → [0.2366, 0.7634].
  const RateEstimate half = WilsonInterval(5, 10);
  EXPECT_DOUBLE_EQ(half.rate, 0.5);
  EXPECT_NEAR(half.low, 0.2366, 1e-4);
  EXPECT_NEAR(half.high, 0.7634, 1e-4);
  // No event in 10: the interval is [0, z²/(n + z²)] = [0, 0.2775].
  const RateEstimate none = WilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, kZ95 * kZ95 / (10.0 + kZ95 * kZ95), 1e-12);
  const RateEstimate all = WilsonInterval(10, 10);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 1.0 - none.high, 1e-12);
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);
}

TEST(StudentT975, MatchesTheTable) {
  const std::vector<std::pair<std::uint64_t, double>> table{
      {1, 12.7062}, {2, 4.3027},  {3, 3.1824},  {5, 2.5706},
      {10, 2.2281}, {30, 2.0423}, {100, 1.9840}};
  for (const auto& [nu, t] : table) EXPECT_NEAR(StudentT975(nu), t, 4e-3) << "nu = " << nu;
  EXPECT_NEAR(StudentT975(10), 2.228139, 1e-5);
  EXPECT_NEAR(StudentT975(1000000), kZ95, 1e-5);
}

TEST(MeanInterval, IsTheTIntervalOfTheSample) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};  // mean 2.5, s = sqrt(5/3)
  const MeanEstimate m = MeanInterval(x);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std_dev, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(m.high - m.mean, 3.1824 * std::sqrt(5.0 / 3.0) / 2.0, 5e-3);
  EXPECT_NEAR(m.mean - m.low, m.high - m.mean, 1e-12);
  EXPECT_EQ(MeanInterval({}).samples, 0U);
}

TEST(GenerateEncounter, DependsOnlyOnSeedAndIndexAndStartsOutsideTheAvoidanceArea) {
  int faster = 0;
  for (std::uint64_t i = 0; i < 200; ++i) {
    const Encounter e = GenerateEncounter(7, i);
    const Encounter again = GenerateEncounter(7, i);
    ASSERT_EQ(e.obstacles.size(), again.obstacles.size());
    EXPECT_EQ(e.obstacles[0].position, again.obstacles[0].position);
    EXPECT_EQ(e.noise_seed, again.noise_seed);
    ASSERT_GE(e.obstacles.size(), 1U);
    ASSERT_LE(e.obstacles.size(), 4U);
    EXPECT_TRUE(avoidance::Validate({}, e.vehicle).ok()) << "encounter " << i;
    const double l = e.vehicle.gain_l;
    const Vec2 xi = avoidance::FilteredPosition(e.start.position, e.start.velocity, l);
    for (const avoidance::MovingObstacle& o : e.obstacles) {
      const Vec2 xi_k = avoidance::FilteredPosition(o.position, o.velocity, l);
      EXPECT_GT((xi - xi_k).norm(), e.vehicle.avoidance_radius_m + o.radius_m) << "encounter " << i;
      EXPECT_EQ(o.velocity.norm() >= e.vehicle.max_speed_mps, e.obstacles_faster);
    }
    faster += e.obstacles_faster ? 1 : 0;
  }
  EXPECT_GT(faster, 60);  // about half of 200
  EXPECT_LT(faster, 140);
  EXPECT_NE(GenerateEncounter(7, 1).obstacles[0].position,
            GenerateEncounter(8, 1).obstacles[0].position);
}

// The paper's head-on conflict (§V-A: v_m = 6 m/s, l = 5, r_s = 5 m,
// r_a = 7.5 m, an obstacle of r = 10 m at 5 m/s straight at the vehicle),
// with the vehicle cruising to a waypoint beyond it and 0.5 m of offset.
Encounter HeadOn() {
  Encounter e;
  e.vehicle = {6.0, 5.0, 5.0, 7.5};
  e.start = {Vec2::Zero(), Vec2(6.0, 0.0)};
  e.waypoint = Vec2(200.0, 0.0);
  e.time_limit_s = 80.0;
  e.obstacles = {{Vec2(150.0, 0.5), Vec2(-5.0, 0.0), 10.0}};
  return e;
}

TEST(RunEncounter, HeadOnThePaperLawStaysClearAndTheTraditionalBarrierFliesThrough) {
  const Encounter e = HeadOn();
  const EncounterOutcome paper = RunEncounter(e, LawKind::kPaper, {});
  EXPECT_FALSE(paper.loss_of_separation);
  EXPECT_FALSE(paper.collision);
  EXPECT_GT(paper.min_filtered_clearance_m, e.vehicle.safety_radius_m);
  EXPECT_TRUE(paper.arrived);
  EXPECT_GT(paper.path_length_m, 1.1 * paper.straight_distance_m);  // it went round

  // The traditional barrier lets the obstacle in (inertia ignored), then its
  // push inside R falls off and the attraction carries the vehicle through.
  const EncounterOutcome traditional = RunEncounter(e, LawKind::kTraditional, {});
  EXPECT_TRUE(traditional.loss_of_separation);
  EXPECT_TRUE(traditional.collision);
  EXPECT_LT(traditional.min_true_clearance_m, -0.5 * e.obstacles[0].radius_m);
  EXPECT_TRUE(traditional.arrived);
  EXPECT_LT(traditional.path_length_m, 1.01 * traditional.straight_distance_m);
}

TEST(RunEncounter, LatencyCompensationUndoesLatencyForConstantVelocityObstacles) {
  const Encounter e = GenerateEncounter(3, 11);
  EncounterSettings delayed;
  delayed.perception.latency_s = 0.5;
  EncounterSettings compensated = delayed;
  compensated.perception.compensate_latency = true;
  for (LawKind law : {LawKind::kPaper, LawKind::kTraditional}) {
    const EncounterOutcome exact = RunEncounter(e, law, {});
    const EncounterOutcome comp = RunEncounter(e, law, compensated);
    EXPECT_NEAR(comp.min_filtered_clearance_m, exact.min_filtered_clearance_m, 1e-6);
    EXPECT_NEAR(comp.path_length_m, exact.path_length_m, 1e-6);
    const EncounterOutcome late = RunEncounter(e, law, delayed);
    EXPECT_GT(std::abs(late.min_filtered_clearance_m - exact.min_filtered_clearance_m), 1e-3);
  }
}

void ExpectInside(const RateEstimate& r) {
  EXPECT_LE(r.low, r.rate);
  EXPECT_GE(r.high, r.rate);
  EXPECT_GE(r.low, 0.0);
  EXPECT_LE(r.high, 1.0);
}

TEST(RunBatch, GivesTheSameResultsOnOneAndOnThreeThreadsAndIntervalsHoldTheirEstimates) {
  BatchSettings settings;
  settings.encounters = 10;
  settings.seed = 5;
  settings.encounter.perception.noise_sigma_m = 1.0;
  settings.threads = 1;
  std::uint64_t last_done = 0;
  const std::vector<EncounterResult> one =
      RunBatch(settings, [&](std::uint64_t done) { last_done = done; });
  EXPECT_EQ(last_done, 10U);
  settings.threads = 3;
  const std::vector<EncounterResult> three = RunBatch(settings);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].index, i);
    EXPECT_EQ(three[i].index, i);
    for (const LawKind law : kLawKinds) {
      const EncounterOutcome& a = one[i].of(law);
      const EncounterOutcome& b = three[i].of(law);
      EXPECT_EQ(a.min_filtered_clearance_m, b.min_filtered_clearance_m) << "encounter " << i;
      EXPECT_EQ(a.min_true_clearance_m, b.min_true_clearance_m);
      EXPECT_EQ(a.path_length_m, b.path_length_m);
      EXPECT_EQ(a.arrived, b.arrived);
      EXPECT_EQ(a.loss_of_separation, b.loss_of_separation);
    }
  }

  const std::vector<GroupFigures> groups = Summarise(one, settings.laws);
  ASSERT_EQ(groups.size(), 4U);
  EXPECT_EQ(groups[0].encounters, 10U);
  EXPECT_EQ(groups[1].encounters + groups[2].encounters, 10U);
  EXPECT_LE(groups[3].encounters, groups[1].encounters);
  for (const GroupFigures& g : groups) {
    ASSERT_EQ(g.laws.size(), kLawKinds.size());
    for (const auto& [law, figures] : g.laws) {
      const LawFigures* f = &figures;
      ExpectInside(f->loss_of_separation);
      ExpectInside(f->collision);
      ExpectInside(f->arrival);
      ExpectInside(f->timely_arrival);
      EXPECT_LE(f->timely_arrival.events, f->arrival.events);
      if (f->path_lengthening.samples > 1) {
        EXPECT_LE(f->path_lengthening.low, f->path_lengthening.mean);
        EXPECT_GE(f->path_lengthening.high, f->path_lengthening.mean);
      }
    }
  }
}

}  // namespace
}  // namespace wellclear::sim
