// The surveillance chain as real processes on the loopback configuration
// (issue 6): wellclear-traffic runs the paper's converging scenario with a
// σ = 2 m radar that also sees the vehicle, wellclear-tracker turns the plots
// into tracks, one wellclear-agent flies uav1 through the encounter on those
// tracks only. This test observes truth and vehicle states over DDS;
// `wellclear-topic echo track` (a real process) shows the tracks.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"
#include "surveillance_observer.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The agent of the paper's converging scenario. It waits (IDLE) until it
// hears the tracker, so that it starts with the obstacle as in the paper.
std::string AgentConfig() {
  return AgentConfigText(ConvergingAgent(), "require_surveillance: true\n");
}

std::string TrafficConfig() { return ConvergingTrafficConfig(WELLCLEAR_SOURCE_DIR); }

using Observer = SurveillanceObserver;

// "alert begin PAIR ..." and "alert end PAIR worst LEVEL after X s" lines of
// monitor logs: per pair of an encounter that lasted at least 1 s, how many
// began and ended (shorter ones, clutter brushing the vehicle, depend on the
// instants each monitor happens to evaluate at).
std::map<std::string, std::pair<int, int>> LastingEncounters(const std::string& logs) {
  std::map<std::string, int> begins;
  std::map<std::string, int> lasting_ends;
  std::istringstream in(logs);
  std::string line;
  const auto pair_after = [&](std::size_t from) {
    return line.substr(from, line.find(' ', from) - from);
  };
  while (std::getline(in, line)) {
    if (const std::size_t at = line.find("alert begin "); at != std::string::npos) {
      ++begins[pair_after(at + 12)];
    } else if (const std::size_t end = line.find("alert end "); end != std::string::npos) {
      const std::size_t after = line.find(" after ");
      if (after != std::string::npos && std::stod(line.substr(after + 7)) >= 1.0)
        ++lasting_ends[pair_after(end + 10)];
    }
  }
  std::map<std::string, std::pair<int, int>> out;
  for (const auto& [pair, ends] : lasting_ends) out[pair] = {begins[pair], ends};
  return out;
}

// uav1's smallest true clearance from obstacle1: each truth sample of the
// obstacle against the vehicle's position at that time; when (s after t0),
// and over how many samples.
std::tuple<double, double, int> TrueClearance(SurveillanceObserver& bus, StampNs t0) {
  const std::vector<VehicleState>& own = bus.states["uav1"];
  double min_clearance = 1e9, when_s = 0.0;
  int compared = 0;
  for (const TruthState& t : bus.truths["obstacle1"]) {
    const auto p = PositionAt(own, t.stamp_ns);
    if (!p) continue;
    ++compared;
    const double clearance = (*p - t.position).norm() - t.radius_m;
    if (clearance < min_clearance) {
      min_clearance = clearance;
      when_s = NsToSeconds(t.stamp_ns - t0);
    }
  }
  return {min_clearance, when_s, compared};
}

// The converging encounter on radar tracks; `sectors` (a `sectors { }`
// block, or nothing) goes into every service's config.
void FlyTheConvergingEncounterOnRadarTracks(const std::string& sectors) {
  TempDir dir;
  Observer bus;
  // With sectors: four monitor shards, a quadrant of 5 x 5 cells each around
  // the encounter's corner, and one monitor of the whole airspace.
  std::vector<std::unique_ptr<Subprocess>> monitors;
  if (!sectors.empty()) {
    for (const std::string block : {"", "-5:-1,-5:-1", "0:4,-5:-1", "-5:-1,0:4", "0:4,0:4"}) {
      const std::string id = "monitor" + std::to_string(monitors.size());
      // A short look-ahead keeps every pair that alerts within what a shard
      // reads (its block, a ring of 40 m cells, and 30 m of reach).
      const fs::path config =
          dir.File(id + ".textproto", "service_id: \"" + id + "\"\nlook_ahead_s: 3\n" + sectors);
      std::vector<std::string> argv = {
          WELLCLEAR_MONITOR_EXE, "--config", config.string(), "--domain", Domain(),
          "--http-port",         "0"};
      if (!block.empty()) argv.insert(argv.end(), {"--sectors", block});
      monitors.push_back(std::make_unique<Subprocess>(argv));
    }
  }
  std::vector<std::string> echo_argv = {
      WELLCLEAR_TOPIC_EXE, "--domain", Domain(),    "echo", "track",
      "--count",           "150",      "--timeout", "40"};
  if (!sectors.empty()) echo_argv.emplace_back("--sectors");
  Subprocess echo(echo_argv);
  auto agent = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_AGENT_EXE, "--config", dir.File("uav1.textproto", AgentConfig() + sectors).string(),
      "--domain", Domain()});
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kIdle); }))
      << Logs(*agent);
  const StampNs t0 = WallClockNowNs();
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto", TrafficConfig() + sectors).string(), "--domain",
                      Domain()});
  std::ifstream shipped(std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/tracker.textproto");
  const std::string tracker_config((std::istreambuf_iterator<char>(shipped)),
                                   std::istreambuf_iterator<char>());
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", tracker_config + sectors).string(), "--domain",
                      Domain()});
  auto all_logs = [&] { return Logs(*agent) + Logs(traffic) + Logs(tracker) + Logs(echo); };

  const bool arrived = bus.RunUntil(45s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); });
  ASSERT_TRUE(arrived) << all_logs();

  const std::vector<VehicleState>& own = bus.states["uav1"];
  ASSERT_GT(bus.truths["obstacle1"].size(), 50U) << all_logs();
  const auto [min_clearance, when_s, compared] = TrueClearance(bus, t0);
  bool avoided = false;
  double min_filtered = 1e9;  // what the agent published: ‖ξ − ξ_k‖ − r_k on the track
  for (const VehicleState& s : own) {
    avoided = avoided || s.mode == VehicleMode::kAvoiding;
    if (s.stamp_ns > t0 && !s.nearest_obstacle_id.empty() && s.nearest_obstacle_id != "uav1")
      min_filtered = std::min(min_filtered, s.nearest_clearance_m);
  }
  std::cout << "converging on radar tracks: min true clearance " << min_clearance << " m at "
            << when_s << " s (" << compared << " truth samples), min filtered clearance "
            << min_filtered << " m, arrived after " << NsToSeconds(own.back().stamp_ns - t0)
            << " s\n";
  ::testing::Test::RecordProperty("min_true_clearance_m", std::to_string(min_clearance));
  EXPECT_GT(compared, 50);
  EXPECT_GT(min_clearance, 5.0 - 1.0);  // r_s − 1 m
  EXPECT_TRUE(avoided) << "the encounter did not happen";

  // What wellclear-topic printed: the obstacle CONFIRMED, uav1's own track FUSED.
  std::optional<double> confirmed_s, fused_s;
  std::string line;
  int lines = 0;
  while (auto l = echo.ReadLine(10s)) {
    ++lines;
    const nlohmann::json j = nlohmann::json::parse(*l, nullptr, false);
    if (j.is_discarded()) continue;
    const double at_s = NsToSeconds(j.value("stamp_ns", std::int64_t{0}) - t0);
    if (j.value("status", "") == "CONFIRMED" && j.value("external_id", "").empty() &&
        j.value("source", "") == "RADAR" && !confirmed_s) {
      confirmed_s = at_s;
    }
    if (j.value("source", "") == "FUSED" && j.value("external_id", "") == "uav1" && !fused_s) {
      fused_s = at_s;
    }
    if (confirmed_s && fused_s) break;
  }
  ASSERT_TRUE(confirmed_s) << lines << " line(s)\n" << all_logs();
  ASSERT_TRUE(fused_s) << lines << " line(s)\n" << all_logs();
  std::cout << "obstacle track CONFIRMED at " << *confirmed_s << " s, uav1's track FUSED at "
            << *fused_s << " s after the traffic started\n";
  EXPECT_LT(*confirmed_s, 5.0);
  EXPECT_LT(*fused_s, 5.0);

  // Both services report their counters.
  ASSERT_TRUE(bus.last_status.count("tracker") && bus.last_status.count("traffic"));
  EXPECT_GE(Counter(bus.last_status["tracker"], "tracks_confirmed"), 2);
  EXPECT_GT(Counter(bus.last_status["tracker"], "plots_used"), 100);
  EXPECT_GE(Counter(bus.last_status["tracker"], "vehicles_fused"), 1);
  EXPECT_GT(Counter(bus.last_status["traffic"], "plots"), 100);
  if (!sectors.empty()) {
    // The agent read its cells, the tracker wrote into several.
    ASSERT_TRUE(bus.last_status.count("agent"));
    EXPECT_GE(Counter(bus.last_status["agent"], "track.sectors_open"), 1);
    EXPECT_GT(Counter(bus.last_status["agent"], "track.received"), 50);
    EXPECT_GE(Counter(bus.last_status["tracker"], "track.sector_writers"), 2);
  }

  if (!monitors.empty()) {
    std::this_thread::sleep_for(3s);  // the last encounter's END (hold 1 s)
    for (auto& m : monitors) m->Signal(SIGTERM);
    std::string shard_logs;
    for (std::size_t k = 0; k < monitors.size(); ++k) {
      EXPECT_EQ(monitors[k]->Wait(10s), 0) << Logs(*monitors[k]);
      if (k > 0) shard_logs += monitors[k]->err();
    }
    // The shards together: each lasting encounter of the whole monitor,
    // begun and ended once, by one shard.
    const auto whole = LastingEncounters(monitors[0]->err());
    const auto sharded = LastingEncounters(shard_logs);
    std::size_t taken_over = 0;
    for (std::size_t at = 0; (at = shard_logs.find("alert taken over", at)) != std::string::npos;
         ++at) {
      ++taken_over;
    }
    std::cout << whole.size() << " lasting encounter(s); " << taken_over
              << " alert(s) taken over by another shard\n";
    EXPECT_FALSE(whole.empty()) << Logs(*monitors[0]);
    EXPECT_EQ(sharded, whole) << Logs(*monitors[0]) << shard_logs;
    EXPECT_NE(Logs(*monitors[1]).find("shard: owns cells -5..-1 x -5..-1 of 40 m, reads 49 cells"),
              std::string::npos)
        << Logs(*monitors[1]);
  }

  for (Subprocess* p : {agent.get(), &traffic, &tracker}) p->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
  EXPECT_EQ(traffic.Wait(10s), 0) << Logs(traffic);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

TEST(SurveillanceIntegration, AgentFliesTheConvergingEncounterOnRadarTracks) {
  FlyTheConvergingEncounterOnRadarTracks("");
}

// Sectors of 40 m: the vehicle flies along the border y = 0 of two rows of
// cells and crosses the border x = 0, down which the obstacle comes — the
// encounter is at a corner of four cells. Each service writes into and
// reads from its cells only (the tracker and the traffic read every cell),
// and the encounter is flown as without sectors.
TEST(SurveillanceIntegration, WithSectorsTheEncounterAtACornerOfFourCellsIsFlownTheSame) {
  FlyTheConvergingEncounterOnRadarTracks("sectors { side_m: 40 reach_m: 30 }\n");
}

// Two tracker shards, each with its own radar covering the whole scene: the
// south one owns the cells j ≤ 0 of 15 m (y < 15), the north one j ≥ 1. The
// obstacle comes down from y = 30 across their border, the vehicle flies on
// their tracks. On the bus: every track id names its shard, each shard
// publishes within its block and ring only, and the obstacle has a track
// throughout — one, but for the moments of a handover.
TEST(SurveillanceIntegration, TwoTrackerShardsGiveTheObstacleOneTrackAcrossTheirBorder) {
  const std::string sectors = "sectors { side_m: 15 reach_m: 30 }\n";
  TempDir dir;
  Observer bus;
  auto agent = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_AGENT_EXE, "--config", dir.File("uav1.textproto", AgentConfig() + sectors).string(),
      "--domain", Domain()});
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kIdle); }))
      << Logs(*agent);
  std::vector<std::unique_ptr<Subprocess>> trackers;
  for (const auto& [id, radar, block] : {std::tuple{"south", "radar1", "-20:19,-20:0"},
                                         std::tuple{"north", "radar2", "-20:19,1:20"}}) {
    const fs::path config = dir.File(
        std::string(id) + ".textproto",
        std::string("service_id: \"") + id + "\"\nplot_sensors: \"" + radar + "\"\n" + sectors);
    trackers.push_back(std::make_unique<Subprocess>(
        std::vector<std::string>{WELLCLEAR_TRACKER_EXE, "--config", config.string(), "--domain",
                                 Domain(), "--sectors", block}));
  }
  const StampNs t0 = WallClockNowNs();
  Subprocess traffic(
      {WELLCLEAR_TRAFFIC_EXE, "--config",
       dir.File("traffic.textproto",
                TrafficConfig() + sectors +
                    "radars { sensor_id: \"radar2\" site { x: 20 y: 40 } range_m: 2000\n"
                    "  update_period_s: 0.1 position_sigma_m: 2 detection_probability: 0.9\n"
                    "  false_plots_per_scan: 3 latency_s: 0.05 }\n")
           .string(),
       "--domain", Domain()});
  auto all_logs = [&] {
    return Logs(*agent) + Logs(traffic) + Logs(*trackers[0]) + Logs(*trackers[1]);
  };
  ASSERT_TRUE(bus.RunUntil(45s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << all_logs();

  // Each shard's tracks: its prefix, and within its block and ring.
  std::size_t samples = 0;
  for (const auto& [id, history] : bus.tracks) {
    const bool south = id.starts_with("south/");
    ASSERT_TRUE(south || id.starts_with("north/")) << id;
    for (const Track& t : history) {
      if (t.status == TrackStatus::kDeleted) continue;
      ++samples;
      if (south) {
        EXPECT_LT(t.position.y(), 30.0) << id;  // cells j ≤ 1
      } else {
        EXPECT_GE(t.position.y(), 0.0) << id;  // cells j ≥ 0
      }
    }
  }
  EXPECT_GT(samples, 100U);

  // At each truth instant of the obstacle after its first confirmed track:
  // its tracks on the bus (a sample within 0.3 s before, not deleted since,
  // within 8 m of the truth).
  const std::vector<TruthState>& truth = bus.truths["obstacle1"];
  ASSERT_GT(truth.size(), 50U) << all_logs();
  const auto tracks_at = [&](const TruthState& at, bool& south, bool& north) {
    int n = 0;
    for (const auto& [id, history] : bus.tracks) {
      const Track* last = nullptr;
      for (const Track& t : history) {
        if (t.stamp_ns <= at.stamp_ns && (last == nullptr || t.stamp_ns >= last->stamp_ns))
          last = &t;
      }
      if (last == nullptr || last->status == TrackStatus::kDeleted ||
          last->status == TrackStatus::kTentative ||
          NsToSeconds(at.stamp_ns - last->stamp_ns) > 0.3) {
        continue;
      }
      const Vec2 p = last->position + last->velocity * NsToSeconds(at.stamp_ns - last->stamp_ns);
      if ((p - at.position).norm() > 8.0) continue;
      ++n;
      (id.starts_with("south/") ? south : north) = true;
    }
    return n;
  };
  int instants = 0, none = 0, one = 0;
  bool by_south = false, by_north = false;
  for (const TruthState& at : truth) {
    if (at.position.y() < -60.0) break;  // far beyond the border and the vehicle
    bool south = false, north = false;
    const int n = tracks_at(at, south, north);
    if (instants == 0 && n == 0) continue;  // not yet confirmed
    ++instants;
    none += n == 0 ? 1 : 0;
    one += n == 1 ? 1 : 0;
    by_south = by_south || south;
    by_north = by_north || north;
  }
  std::cout << "tracker shards: over " << instants << " truth instants of the obstacle, " << one
            << " with one track, " << none << " with none, " << instants - one - none
            << " with two\n";
  EXPECT_GT(instants, 50);
  EXPECT_TRUE(by_south && by_north) << "the obstacle's track did not change shards";
  EXPECT_LE(none, instants / 50) << all_logs();  // no gap but a radar's misses
  EXPECT_GE(one, instants * 8 / 10);
  // And the vehicle kept clear on these tracks.
  const auto [min_clearance, when_s, compared] = TrueClearance(bus, t0);
  std::cout << "min true clearance " << min_clearance << " m at " << when_s << " s\n";
  EXPECT_GT(compared, 50);
  EXPECT_GT(min_clearance, 5.0 - 1.0);  // r_s − 1 m

  traffic.Signal(SIGTERM);
  agent->Signal(SIGTERM);
  for (auto& t : trackers) t->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
  EXPECT_EQ(traffic.Wait(10s), 0) << Logs(traffic);
  for (auto& t : trackers) EXPECT_EQ(t->Wait(10s), 0) << Logs(*t);
}

TEST(SurveillanceIntegration, BadConfigsExitNonZeroWithOneMessage) {
  TempDir dir;
  const fs::path traffic = dir.File(
      "bad_traffic.textproto", TrafficConfig() + "radars { sensor_id: \"r2\"\n  range_m: 0 }\n");
  const Completed t = RunToCompletion({WELLCLEAR_TRAFFIC_EXE, "--config", traffic.string()}, 10s);
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.err.find("bad_traffic.textproto:7: radars[1].range_m: "), std::string::npos) << t.err;
  const fs::path tracker =
      dir.File("bad_tracker.textproto", "publish_rate_hz: 10\nconfirm_hits: 9\n");
  const Completed k = RunToCompletion({WELLCLEAR_TRACKER_EXE, "--config", tracker.string()}, 10s);
  EXPECT_EQ(k.exit_code, 1);
  EXPECT_NE(k.err.find("bad_tracker.textproto:2: confirm_hits: "), std::string::npos) << k.err;
}

}  // namespace
}  // namespace wellclear::integration
