// wellclear-agent as real processes on the loopback configuration, driven
// and observed over DDS by this test process (and by wellclear-topic):
//   1. a static obstacle published with `wellclear-topic pub track`: the
//      agent goes round it and arrives, its published clearance never below r_s;
//   2. the paper's converging encounter, the obstacle published as a moving
//      Track at 10 Hz: the path matches wellclear-sim within 1 m RMS;
//   3. four agents swapping corners: no pair closer than r_s,i + r_s,j;
//   4. a stand-in tracker's heartbeat stops: FAILSAFE within timeout + one
//      control period, EN_ROUTE again when it resumes;
//   5. a Mission published in flight reroutes the agent.
// Every process runs on this binary's own domain (WELLCLEAR_TEST_DOMAIN).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct AgentSpec {
  std::string id;
  Vec2 start;
  std::vector<Vec2> route;
  double max_speed_mps = 6.0;
  std::string extra;  // more config lines
};

std::unique_ptr<Subprocess> StartAgent(const TempDir& dir, const AgentSpec& spec) {
  const fs::path file = dir.path() / (spec.id + ".textproto");
  std::ofstream out(file);
  out << "id: \"" << spec.id << "\"\n"
      << "position { x: " << spec.start.x() << " y: " << spec.start.y() << " }\n";
  for (const Vec2& w : spec.route) out << "route { x: " << w.x() << " y: " << w.y() << " }\n";
  out << "max_speed_mps: " << spec.max_speed_mps << "\ngain_l: 5\nsafety_radius_m: 5\n"
      << "avoidance_radius_m: 7.5\n"
      << spec.extra << "\n";
  out.close();
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_AGENT_EXE, "--config", file.string(), "--domain", Domain()});
}

double Seconds(StampNs ns) { return NsToSeconds(ns); }

// The test's own view of the bus: every VehicleState, in order, per vehicle.
class Observer {
 public:
  Observer()
      : participant_(bus::testing::TestDomain()),
        states_(participant_),
        tracks_(participant_),
        missions_(participant_) {}

  bus::Participant& participant() { return participant_; }
  bus::Writer<Track>& tracks() { return tracks_; }
  bus::Writer<Mission>& missions() { return missions_; }

  /// Takes what arrived; returns the number of states taken.
  std::size_t Poll() {
    std::size_t n = 0;
    while (true) {
      Result<std::vector<VehicleState>> taken = states_.Take();
      if (!taken || taken.value().empty()) return n;
      for (VehicleState& s : taken.value()) {
        history_[s.vehicle_id].push_back(std::move(s));
        ++n;
      }
    }
  }
  /// Polls every 10 ms, calling `each()` (may publish), until `done()` or
  /// the timeout; returns whether `done()` held.
  bool RunUntil(std::chrono::milliseconds timeout, const std::function<bool()>& done,
                const std::function<void()>& each = {}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      Poll();
      if (each) each();
      if (done()) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  const std::vector<VehicleState>& history(const std::string& id) { return history_[id]; }
  [[nodiscard]] std::optional<VehicleState> latest(const std::string& id) const {
    const auto it = history_.find(id);
    if (it == history_.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
  }
  bool InMode(const std::string& id, VehicleMode mode) const {
    const auto s = latest(id);
    return s && s->mode == mode;
  }

 private:
  bus::Participant participant_;
  bus::Reader<VehicleState> states_;
  bus::Writer<Track> tracks_;
  bus::Writer<Mission> missions_;
  std::map<std::string, std::vector<VehicleState>> history_;
};

// 1. A static obstacle on the route, published by wellclear-topic.
TEST(AgentIntegration, GoesRoundAStaticTrackAndArrivesWithClearanceAboveRs) {
  TempDir dir;
  Observer bus;
  auto agent = StartAgent(dir, {"uav1", Vec2(0.0, 0.0), {Vec2(100.0, 0.0)}, 6.0, ""});
  Subprocess pub({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "pub", "track", "--rate", "10",
                  "--count", "0", "--json",
                  R"({"track_id":"rock","source":"RADAR","position":{"x":50,"y":0.5},)"
                  R"("radius_m":10,"status":"CONFIRMED","quality":1})"});
  ASSERT_TRUE(bus.RunUntil(60s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << Logs(*agent) << Logs(pub);
  double min_clearance = 1e9, max_offset = 0.0;
  for (const VehicleState& s : bus.history("uav1")) {
    if (s.nearest_obstacle_id == "rock")
      min_clearance = std::min(min_clearance, s.nearest_clearance_m);
    max_offset = std::max(max_offset, std::abs(s.position.y()));
  }
  EXPECT_GT(min_clearance, 5.0);  // never inside the safety area
  EXPECT_LT(min_clearance, 7.5);  // and it did come close enough to avoid
  EXPECT_GT(max_offset, 10.0);    // it went round, not through
  pub.Signal(SIGTERM);
  agent->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
}

// 2. The paper's converging encounter, against wellclear-sim.
TEST(AgentIntegration, ConvergingEncounterMatchesTheOfflineSimulator) {
  // The offline run at the agent's control rate. 100 Hz rather than the
  // default 20: sliding along the barrier is stiff, and at 20 Hz the phase of
  // the agent's ticks against the obstacle's motion alone moves the path by
  // ~1.5 m (measured); at 100 Hz both are close to the continuous law.
  auto loaded = config::LoadScenarioFile(std::string(WELLCLEAR_SOURCE_DIR) +
                                         "/deploy/scenarios/paper_converging.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  sim::Scenario scenario = loaded.value().scenario;
  scenario.control_period_s = 0.01;
  scenario.output_period_s = 0.01;
  std::vector<std::pair<double, Vec2>> offline;
  sim::Run(scenario,
           [&](const sim::Snapshot& s) { offline.emplace_back(s.time_s, s.vehicles[0].position); });

  TempDir dir;
  Observer bus;
  auto agent =
      StartAgent(dir, {"uav1",
                       Vec2(-30.0, 0.0),
                       {},
                       6.0,
                       "control_rate_hz: 100\nstate_rate_hz: 20"});  // no route: waits, IDLE
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kIdle); }))
      << Logs(*agent);
  ASSERT_TRUE(bus.missions().WaitForReaders(1, 10s));

  const StampNs t0 = WallClockNowNs();
  Mission mission;
  mission.vehicle_id = "uav1";
  mission.stamp_ns = t0;
  mission.waypoints = {Vec2(30.0, 0.0)};
  mission.revision = 1;
  ASSERT_TRUE(bus.missions().Write(mission).ok());
  StampNs next_track = t0;
  auto publish_track = [&] {
    const StampNs now = WallClockNowNs();
    if (now < next_track) return;
    next_track += 100'000'000;  // 10 Hz
    Track t;
    t.track_id = "obstacle1";
    t.stamp_ns = now;
    t.source = TrackSource::kSimulated;
    t.position = Vec2(0.0, 30.0 - 5.0 * Seconds(now - t0));
    t.velocity = Vec2(0.0, -5.0);
    t.radius_m = 10.0;
    t.status = TrackStatus::kConfirmed;
    (void)bus.tracks().Write(t);
  };
  const bool arrived = bus.RunUntil(
      40s,
      [&] {
        const auto s = bus.latest("uav1");
        return s && s->mode == VehicleMode::kArrived && Seconds(s->stamp_ns - t0) > 5.0;
      },
      publish_track);
  ASSERT_TRUE(arrived) << Logs(*agent);

  // RMS of the live path against the offline one at the same times.
  double sum_sq = 0.0, min_clearance = 1e9;
  int n = 0;
  for (const VehicleState& s : bus.history("uav1")) {
    const double t = Seconds(s.stamp_ns - t0);
    if (t < 0.0 || t > scenario.duration_s) continue;
    const std::size_t k = std::min(offline.size() - 2, static_cast<std::size_t>(t / 0.01));
    const double f = std::clamp((t - offline[k].first) / 0.01, 0.0, 1.0);
    const Vec2 expected = offline[k].second * (1.0 - f) + offline[k + 1].second * f;
    sum_sq += (s.position - expected).squaredNorm();
    ++n;
    if (s.nearest_obstacle_id == "obstacle1")
      min_clearance = std::min(min_clearance, s.nearest_clearance_m);
  }
  ASSERT_GT(n, 100);
  const double rms = std::sqrt(sum_sq / n);
  RecordProperty("rms_m", std::to_string(rms));
  std::cout << "converging: live vs offline path RMS " << rms << " m over " << n << " states\n";
  EXPECT_LE(rms, 1.0);
  EXPECT_GT(min_clearance, 5.0);
  agent->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
}

// 3. Four agents swapping corners through the middle.
TEST(AgentIntegration, FourAgentsSwapCornersWithoutConflict) {
  TempDir dir;
  Observer bus;
  const std::vector<AgentSpec> specs = {
      {"a", Vec2(-50, -50), {Vec2(50, 50)}, 5.0, ""},
      {"b", Vec2(50, 50), {Vec2(-50, -50)}, 5.5, ""},
      {"c", Vec2(-50, 50), {Vec2(50, -50)}, 6.0, ""},
      {"d", Vec2(50, -50), {Vec2(-50, 50)}, 6.5, ""},
  };
  std::vector<std::unique_ptr<Subprocess>> agents;
  for (const AgentSpec& s : specs) agents.push_back(StartAgent(dir, s));

  // At each poll, every vehicle's latest state propagated to now: the
  // filtered positions ξ = p + v/l of all pairs.
  double min_margin = 1e9;
  auto check_pairs = [&] {
    const StampNs now = WallClockNowNs();
    std::vector<Vec2> xi;
    for (const AgentSpec& s : specs) {
      const auto st = bus.latest(s.id);
      if (!st) return;
      const Vec2 p = st->position + st->velocity * Seconds(now - st->stamp_ns);
      xi.push_back(p + st->velocity / st->gain_l);
    }
    for (std::size_t i = 0; i < xi.size(); ++i) {
      for (std::size_t j = i + 1; j < xi.size(); ++j) {
        min_margin = std::min(min_margin, (xi[i] - xi[j]).norm() - 10.0);  // r_s,i + r_s,j = 10
      }
    }
  };
  const bool all_arrived = bus.RunUntil(
      90s,
      [&] {
        for (const AgentSpec& s : specs) {
          if (!bus.InMode(s.id, VehicleMode::kArrived)) return false;
        }
        return true;
      },
      check_pairs);
  std::string logs;
  for (auto& a : agents) logs += Logs(*a);
  ASSERT_TRUE(all_arrived) << logs;
  std::cout << "four corners: smallest filtered separation margin over r_s,i + r_s,j: "
            << min_margin << " m\n";
  EXPECT_GT(min_margin, 0.0);
  for (auto& a : agents) a->Signal(SIGTERM);
  for (auto& a : agents) EXPECT_EQ(a->Wait(10s), 0) << Logs(*a);
}

// 4. Surveillance lost and back.
TEST(AgentIntegration, FailsafeWhenTheTrackerHeartbeatStopsThenRecovers) {
  TempDir dir;
  Observer bus;
  bus::StatusPublisher tracker(bus.participant(), "tracker-standin", "tracker");
  auto agent = StartAgent(dir, {"uav1", Vec2(0.0, 0.0), {Vec2(500.0, 0.0)}, 6.0, ""});
  StampNs last_beat = 0;
  bool beating = true;
  auto beat = [&] {
    const StampNs now = WallClockNowNs();
    if (beating && now - last_beat >= 200'000'000) {  // 5 Hz
      (void)tracker.Publish(now);
      last_beat = now;
    }
  };
  ASSERT_TRUE(bus.RunUntil(
      20s, [&] { return bus.InMode("uav1", VehicleMode::kEnRoute); }, beat))
      << Logs(*agent);
  bus.RunUntil(
      2s, [] { return false; }, beat);  // flying with surveillance
  ASSERT_TRUE(bus.InMode("uav1", VehicleMode::kEnRoute));

  beating = false;
  const StampNs stopped_after = last_beat;
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.InMode("uav1", VehicleMode::kFailsafe); }))
      << Logs(*agent);
  const double detected_s = Seconds(bus.latest("uav1")->stamp_ns - stopped_after);
  std::cout << "FAILSAFE " << detected_s
            << " s after the last heartbeat (timeout 1 s, period 0.05 s)\n";
  // Staleness timeout + one control period, seen from outside: plus up to
  // 150 ms for delivery and scheduling when the two cores are busy (measured
  // 1.08 s idle, 1.175 s during a parallel build). The tick-exact rule is
  // checked without a clock in agent_test (FAILSAFE at 1.05 s, not at 0.9 s).
  EXPECT_LE(detected_s, 1.0 + 0.05 + 0.15);
  EXPECT_GE(detected_s, 1.0);
  EXPECT_TRUE(agent->WaitForStderr("FAILSAFE", 2s));

  beating = true;
  const StampNs resumed = WallClockNowNs();
  ASSERT_TRUE(bus.RunUntil(
      5s, [&] { return bus.InMode("uav1", VehicleMode::kEnRoute); }, beat))
      << Logs(*agent);
  EXPECT_LE(Seconds(bus.latest("uav1")->stamp_ns - resumed), 0.5);
  agent->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
}

// 5. A Mission reroutes a flying agent.
TEST(AgentIntegration, MissionInFlightReroutes) {
  TempDir dir;
  Observer bus;
  auto agent = StartAgent(dir, {"uav1", Vec2(0.0, 0.0), {Vec2(200.0, 0.0)}, 6.0, ""});
  ASSERT_TRUE(bus.RunUntil(20s, [&] {
    const auto s = bus.latest("uav1");
    return s && s->position.x() > 10.0;
  })) << Logs(*agent);
  ASSERT_TRUE(bus.missions().WaitForReaders(1, 10s));
  Mission m;
  m.vehicle_id = "uav1";
  m.stamp_ns = WallClockNowNs();
  m.waypoints = {Vec2(20.0, 40.0)};
  m.revision = 7;
  ASSERT_TRUE(bus.missions().Write(m).ok());
  ASSERT_TRUE(bus.RunUntil(40s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << Logs(*agent);
  EXPECT_LT((bus.latest("uav1")->position - Vec2(20.0, 40.0)).norm(), 1.0);
  EXPECT_TRUE(agent->WaitForStderr("mission applied: revision 7", 2s)) << Logs(*agent);
  agent->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
}

// Startup errors: one clear message and a non-zero exit.
TEST(AgentIntegration, BadConfigExitsNonZeroWithOneMessage) {
  TempDir dir;
  const fs::path file = dir.path() / "bad.textproto";
  std::ofstream(file) << "id: \"x\"\nmax_speed_mps: 6\ngain_l: 0\n";
  const Completed run = RunToCompletion({WELLCLEAR_AGENT_EXE, "--config", file.string()}, 10s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bad.textproto:3: gain_l: gain_l = 0"), std::string::npos) << run.err;
  const Completed help = RunToCompletion({WELLCLEAR_AGENT_EXE, "--help"}, 10s);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--route"), std::string::npos);
}

}  // namespace
}  // namespace wellclear::integration
