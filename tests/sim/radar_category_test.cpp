// Issue 22: what a scenario obstacle is (its free-text `kind`) reaches the
// tracks through the traffic service's radar — on primary plots and
// transponder replies alike (wellclear/sim/radar.hpp says why the simulated
// radar classifies) — and through the bus conversion and the tracker to
// Track.category: a drone is a UAS, a bird a bird, a balloon a balloon, an
// aircraft manned, a transponder of unknown kind manned, clutter unknown.
#include <gtest/gtest.h>
#include <map>
#include <string>
#include <vector>

#include "../tracking/test_radar.hpp"

#include "wellclear/bus/domain.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/sim/traffic_world.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::sim {
namespace {

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

// The tracking tests' radar (10 Hz, σ 2 m), detecting every target every scan.
RadarParams PerfectRadar() {
  RadarParams p = Sigma2Radar("radar", Vec2::Zero(), 5000.0);
  p.detection_probability = 1.0;
  return p;
}

TEST(RadarCategory, PrimaryPlotsAndRepliesCarryTheTargetsCategory) {
  // Given a drone without a transponder, a drone with one, a target of
  // unknown kind with one, and clutter.
  RadarParams params = PerfectRadar();
  params.false_plots_per_scan = 3.0;
  RadarModel radar(params, 7);
  const std::vector<RadarTarget> targets = {
      {"drone", Vec2(100, 0), "", "", {}, ObjectCategory::kUas},
      {"adsb_drone", Vec2(0, 300), "A0B1C2", "", 40.0, ObjectCategory::kUas},
      {"kite", Vec2(-200, 0), "3C0001", "", 100.0, ObjectCategory::kUnknown},
      {"heli", Vec2(0, -400), "3C0002", "", 200.0, ObjectCategory::kRotorcraft},
  };
  int primary = 0, replies = 0, clutter = 0;
  for (int k = 0; k < 20; ++k) {
    for (const RadarPlot& p : radar.Scan(radar.ScanStampNs(kT0, k), targets).plots) {
      // Then every plot says what its target is; a reply of unknown kind
      // says manned, as a transponder without an emitter category does;
      // a false plot says nothing.
      if (p.object_id.empty()) {
        EXPECT_EQ(p.category, ObjectCategory::kUnknown);
        ++clutter;
        continue;
      }
      const bool reply = !p.external_id.empty();
      ++(reply ? replies : primary);
      if (p.object_id == "drone" || p.object_id == "adsb_drone") {
        EXPECT_EQ(p.category, ObjectCategory::kUas) << p.object_id << (reply ? " reply" : "");
      } else if (p.object_id == "heli") {
        EXPECT_EQ(p.category, ObjectCategory::kRotorcraft);
      } else if (p.object_id == "kite") {
        EXPECT_EQ(p.category, reply ? ObjectCategory::kMannedAircraft : ObjectCategory::kUnknown);
      }
    }
  }
  EXPECT_EQ(primary, 20 * 4);
  EXPECT_EQ(replies, 20 * 3);
  EXPECT_GT(clutter, 0);
}

TEST(RadarCategory, TheScenariosKindBecomesTheTracksCategory) {
  // Given a scenario's obstacles of each kind, far apart, some with a transponder.
  const auto obstacle = [](std::string id, std::string kind, Vec2 p, std::string transponder) {
    ObstacleSpec o;
    o.id = std::move(id);
    o.kind = std::move(kind);
    o.radius_m = 5.0;
    o.position = p;
    o.velocity = Vec2(1.0, 0.0);
    o.transponder_id = std::move(transponder);
    return o;
  };
  const std::vector<ObstacleSpec> specs = {
      obstacle("drone", "drone", Vec2(0, 0), ""),
      obstacle("bird", "Bird", Vec2(500, 0), ""),
      obstacle("balloon", "balloon", Vec2(0, 500), ""),
      obstacle("heli", "helicopter", Vec2(-500, 0), ""),
      obstacle("cessna", "aircraft", Vec2(0, -500), "3C6DD5"),
      obstacle("kite", "kite", Vec2(1000, 1000), ""),
      obstacle("mystery", "kite", Vec2(-1000, 1000), "3C6DD6"),
  };
  TrafficWorld world(specs, kT0, 0.1);
  RadarModel radar(PerfectRadar(), 11);
  tracking::Tracker tracker;
  const auto no_vehicles = [](const std::string&, StampNs) { return std::optional<Vec2>(); };
  for (int k = 0; k < 30; ++k) {
    const StampNs t = radar.ScanStampNs(kT0, k);
    world.AdvanceTo(t, no_vehicles);
    const RadarScan scan = radar.Scan(t, world.RadarTargets(t));
    // When the plots go over the bus to the tracker, as wellclear-traffic
    // and wellclear-tracker convert them.
    std::vector<tracking::Plot> plots;
    for (const RadarPlot& p : scan.plots) plots.push_back(bus::FromBusPlot(bus::ToBusPlot(p)));
    ASSERT_TRUE(tracker.Update(plots, t).empty());
  }
  // Then each obstacle's track (the one nearest its true position) says what it is.
  const StampNs now = radar.ScanStampNs(kT0, 29);
  const std::map<std::string, ObjectCategory> want = {
      {"drone", ObjectCategory::kUas},
      {"bird", ObjectCategory::kBird},
      {"balloon", ObjectCategory::kBalloon},
      {"heli", ObjectCategory::kRotorcraft},
      {"cessna", ObjectCategory::kMannedAircraft},
      {"kite", ObjectCategory::kUnknown},
      {"mystery", ObjectCategory::kMannedAircraft},  // a transponder of unknown kind
  };
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const Vec2 truth = world.PositionAt(k, now);
    const tracking::Track* nearest = nullptr;
    for (const tracking::Track& track : tracker.Tracks()) {
      if (track.status != TrackStatus::kConfirmed) continue;
      if (nearest == nullptr ||
          (track.position - truth).norm() < (nearest->position - truth).norm()) {
        nearest = &track;
      }
    }
    ASSERT_NE(nearest, nullptr);
    EXPECT_LT((nearest->position - truth).norm(), 10.0) << specs[k].id;
    EXPECT_EQ(nearest->category, want.at(specs[k].id)) << specs[k].id;
  }
}

}  // namespace
}  // namespace wellclear::sim
