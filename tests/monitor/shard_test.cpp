// Monitor shards (shard.hpp): four shards of a quadrant of 5 x 5 cells each,
// fed what their DDS partitions would give them, together publish the same lifecycle
// events as one monitor of the whole airspace, each event exactly once —
// over a super conflict whose centre is the corner of the four cells, so
// that first members cross borders while their pairs alert.
#include "wellclear/monitor/shard.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "test_objects.hpp"

namespace wellclear::monitor {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;
constexpr double kSide = 100.0;  // cell side, m
constexpr double kReach = 60.0;  // how far a writer publishes an object, m

struct Mover {
  std::string id;
  Vec2 start;
  Vec2 velocity;
  bool vehicle;
  [[nodiscard]] Vec2 At(double t) const { return start + velocity * t; }
};

// 16 vehicles on a circle of 150 m converging on the origin at 4 m/s
// (staggered by up to 3 s, so they do not all meet at once), and four
// tracks crossing the cell borders.
std::vector<Mover> SuperConflict() {
  std::vector<Mover> m;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * std::numbers::pi * k / 16 + 0.05;
    const Vec2 dir(std::cos(a), std::sin(a));
    const double r = 150.0 + 4.0 * (k % 4);
    m.push_back({"uav" + std::to_string(10 + k), dir * r, -dir * 4.0, true});
  }
  m.push_back({"trk-a", {-120, 3}, {3, 0}, false});
  m.push_back({"trk-b", {2, -130}, {0, 3.5}, false});
  m.push_back({"trk-c", {110, 110}, {-2.5, -2.5}, false});
  m.push_back({"trk-d", {-5, 90}, {0.5, -2}, false});
  return m;
}

// What a reader of `cells` receives: objects written into a cell within
// kReach of them (bus::SectoredWriter).
bool Visible(const SectorGrid& grid, const Vec2& p, const std::set<SectorCell>& cells) {
  for (const SectorCell& c : grid.CellsWithin(p, kReach)) {
    if (cells.count(c) != 0) return true;
  }
  return false;
}

void Feed(Monitor& monitor, const Mover& m, double t) {
  const StampNs stamp = kT0 + SecondsToNs(t);
  if (m.vehicle) {
    VehicleState s = fixtures::MakeVehicleState(m.id, m.At(t), m.velocity, stamp);
    s.max_speed_mps = 4;
    s.mode = VehicleMode::kEnRoute;
    monitor.OnVehicleState(s);
  } else {
    monitor.OnTrack(fixtures::MakeConfirmedTrack(m.id, m.At(t), m.velocity, stamp, 5));
  }
}

using EventRow =
    std::tuple<StampNs, std::string, std::string, int, int, StampNs, StampNs, int, double, double>;

EventRow Row(const AlertEvent& e) {
  const Encounter& n = e.encounter;
  return {n.alert.stamp_ns,
          n.alert.first_id,
          n.alert.second_id,
          static_cast<int>(e.kind),
          static_cast<int>(n.alert.level),
          n.alert.since_ns,
          n.begin_ns,
          static_cast<int>(n.worst_level),
          n.alert.distance_m,
          n.min_distance_m};
}

TEST(MonitorShards, TogetherPublishWhatOneMonitorPublishesEachEventOnce) {
  const SectorGrid grid(kSide);
  const std::vector<Mover> movers = SuperConflict();
  Monitor whole{MonitorConfig{}};
  struct Shard {
    MonitorShard shard;
    Monitor monitor{MonitorConfig{}};
    std::set<SectorCell> reads;
  };
  std::vector<Shard> shards;
  for (const SectorBlock b : {SectorBlock{{-5, -5}, {-1, -1}}, SectorBlock{{-5, 0}, {-1, 4}},
                              SectorBlock{{0, -5}, {4, -1}}, SectorBlock{{0, 0}, {4, 4}}}) {
    Shard s{MonitorShard(grid, b), Monitor{MonitorConfig{}}, {}};
    const std::vector<SectorCell> cells = s.shard.ReadCells();
    s.reads = {cells.begin(), cells.end()};
    EXPECT_EQ(s.reads.size(), 49U);
    shards.push_back(std::move(s));
  }

  std::vector<EventRow> expected;
  std::vector<EventRow> published;
  std::size_t taken_over = 0;
  std::size_t handed_over = 0;
  std::size_t continued = 0;  // takeovers whose begin is the BEGIN another shard published
  std::set<std::tuple<std::string, std::string, StampNs>> begun;  // pair, begin_ns
  for (int step = 0; step <= 1600; ++step) {                      // 80 s at 20 Hz
    const double t = step * 0.05;
    const StampNs now = kT0 + SecondsToNs(t);
    for (const Mover& m : movers) {
      Feed(whole, m, t);
      for (Shard& s : shards) {
        if (Visible(grid, m.At(t), s.reads)) Feed(s.monitor, m, t);
      }
    }
    for (const AlertEvent& e : whole.Evaluate(now).events) expected.push_back(Row(e));
    for (Shard& s : shards) {
      const CycleReport report = s.monitor.Evaluate(now);
      const ShardCycle cycle = s.shard.Sort(s.monitor, report);
      for (const AlertEvent& e : cycle.events) {
        published.push_back(Row(e));
        if (e.kind == AlertEventKind::kBegin) {
          begun.insert(
              {e.encounter.alert.first_id, e.encounter.alert.second_id, e.encounter.begin_ns});
        }
      }
      for (const Encounter& e : cycle.taken_over) {
        ++taken_over;
        continued += begun.count({e.alert.first_id, e.alert.second_id, e.begin_ns});
        EXPECT_TRUE(s.shard.Owns(e.alert));
      }
      handed_over += cycle.handed_over.size();
      for (const ConflictAlert& a : cycle.handed_over) EXPECT_FALSE(s.shard.Owns(a));
    }
  }
  std::sort(expected.begin(), expected.end());
  std::sort(published.begin(), published.end());
  ASSERT_GT(expected.size(), 40U);  // the super conflict alerts
  EXPECT_EQ(published, expected);   // each event once, none missing, none extra
  // Pairs changed owners mid-encounter, and the new owner went on with the
  // lifecycle the old one had begun.
  // (A new owner whose level changed as it took the pair over published an
  // UPDATE instead: a handover without a takeover.)
  EXPECT_GT(taken_over, 0U);
  EXPECT_GE(handed_over, taken_over);
  EXPECT_EQ(continued, taken_over);
}

TEST(MonitorShards, AShardPublishesOnlyThePairsWhoseFirstMemberIsInItsBlock) {
  const SectorGrid grid(kSide);
  Monitor monitor{MonitorConfig{}};
  MonitorShard shard(grid, {{0, 0}, {0, 0}});
  // "trk-1" < "uav1": the track is the first member; the vehicle keeps 8 m
  // from it (one level throughout) wherever it goes.
  const auto step = [&](double t, double track_x, TrackStatus status = TrackStatus::kConfirmed) {
    const StampNs now = kT0 + SecondsToNs(t);
    monitor.OnVehicleState(
        fixtures::MakeVehicleState("uav1", {track_x - 8, 50}, Vec2::Zero(), now));
    Track track = fixtures::MakeConfirmedTrack("trk-1", {track_x, 50}, Vec2::Zero(), now, 5);
    track.status = status;
    monitor.OnTrack(track);
    const CycleReport report = monitor.Evaluate(now);
    return shard.Sort(monitor, report);
  };
  ShardCycle c = step(0, 10);
  ASSERT_EQ(c.events.size(), 1U);  // BEGIN, owned
  EXPECT_EQ(c.events[0].kind, AlertEventKind::kBegin);
  EXPECT_TRUE(shard.Owns(c.events[0].encounter.alert));
  c = step(0.05, -1);  // the first member left the block: handed over
  EXPECT_TRUE(c.events.empty());
  ASSERT_EQ(c.handed_over.size(), 1U);
  EXPECT_EQ(c.handed_over[0].first_id, "trk-1");
  c = step(0.1, 9);  // back: taken over, the same encounter
  EXPECT_TRUE(c.events.empty());
  ASSERT_EQ(c.taken_over.size(), 1U);
  EXPECT_EQ(c.taken_over[0].begin_ns, kT0);
  // The first member is gone: its last owner ends the encounter.
  c = step(0.15, 9, TrackStatus::kDeleted);
  ASSERT_EQ(c.events.size(), 1U);
  EXPECT_EQ(c.events[0].kind, AlertEventKind::kEnd);
  // A pair whose first member is outside from the start is never published.
  c = step(0.2, -50);
  EXPECT_TRUE(c.events.empty());
  EXPECT_TRUE(c.taken_over.empty());
}

}  // namespace
}  // namespace wellclear::monitor
