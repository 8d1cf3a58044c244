// Processes killed with SIGKILL mid-flight (issue 10, faults): real agents,
// traffic, tracker and monitor on the loopback configuration.
//   1. The tracker dies: every agent enters FAILSAFE within the staleness
//      timeout (1 s) + one control period, none crashes, the monitor marks
//      the tracker not alive; a new tracker: the agents fly on and arrive.
//   2. An agent dies and is restarted where its vehicle is: it gets its
//      Mission again (transient local) and arrives, the monitor shows it
//      stale then live, and no alert above ADVISORY involves it.
#include <gtest/gtest.h>
#include <iostream>

#include "fault_env.hpp"

namespace wellclear::faults {
namespace {

std::unique_ptr<Subprocess> StartTracker() {
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TRACKER_EXE, "--config", monitor::testing::TrackerConfig(), "--domain", Domain()});
}

std::unique_ptr<Subprocess> StartTraffic(const TempDir& dir) {
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TRAFFIC_EXE, "--config",
      dir.File("traffic.textproto", FarObstacleTraffic(dir)).string(), "--domain", Domain()});
}

bool StillRunning(Subprocess& p) { return !p.Wait(0ms).has_value(); }

// Both tests start the same way: a work folder, the bus log, the monitor.
class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    monitor = StartMonitor();
    ASSERT_TRUE(monitor) << "the monitor did not start";
    port = monitor->port;
  }

  TempDir dir{"wellclear_faults"};
  BusLog bus;
  std::optional<MonitorProcess> monitor;
  int port = 0;
};

TEST_F(Faults, TrackerKilledAgentsFailsafeThenResumeAndArrive) {
  const std::vector<AgentSpec> specs = {{"uav1", Vec2(-40, 0), {Vec2(40, 0)}},
                                        {"uav2", Vec2(-40, -40), {Vec2(40, -40)}},
                                        {"uav3", Vec2(-40, -80), {Vec2(40, -80)}}};
  std::vector<std::unique_ptr<Subprocess>> agents;
  for (const AgentSpec& s : specs) agents.push_back(StartAgent(dir, s));
  std::unique_ptr<Subprocess> traffic = StartTraffic(dir);
  std::unique_ptr<Subprocess> tracker = StartTracker();
  auto all_in = [&](VehicleMode mode) {
    for (const AgentSpec& s : specs) {
      if (!bus.InMode(s.id, mode)) return false;
    }
    return true;
  };
  ASSERT_TRUE(bus.RunUntil(30s, [&] { return all_in(VehicleMode::kEnRoute); }))
      << Logs(*agents[0]) << Logs(*tracker);
  ASSERT_TRUE(PollUntil(5s, [&] { return PeerAlive(port, "tracker") == true; }))
      << GetJson(port, "/api/snapshot").dump();
  bus.RunUntil(2s, [] { return false; });  // flying under surveillance

  // kill -9: no last status, no dispose.
  tracker->Signal(SIGKILL);
  ASSERT_EQ(tracker->Wait(5s), 128 + SIGKILL);
  bus.Poll();
  const StampNs last_beat = bus.last_heard_ns["tracker"];
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return all_in(VehicleMode::kFailsafe); })) << Logs(*agents[0]);
  for (const AgentSpec& s : specs) {
    const std::optional<VehicleState> f = bus.FirstIn(s.id, VehicleMode::kFailsafe, last_beat);
    ASSERT_TRUE(f);
    const double after_s = SecondsBetween(last_beat, f->stamp_ns);
    std::cout << s.id << " FAILSAFE " << after_s
              << " s after the tracker's last heartbeat (timeout 1 s + period 0.05 s)\n";
    // + up to 200 ms for delivery and scheduling on the loaded 2-core machine.
    EXPECT_GE(after_s, 1.0);
    EXPECT_LE(after_s, 1.0 + 0.05 + 0.2);
  }
  // The monitor marks the tracker not alive (peer_timeout_s 2 s).
  ASSERT_TRUE(PollUntil(6s, [&] { return PeerAlive(port, "tracker") == false; }))
      << GetJson(port, "/api/snapshot").dump();
  const double dead_s = SecondsSince(killed);
  std::cout << "monitor: tracker not alive " << dead_s << " s after the kill (peer_timeout 2 s)\n";
  EXPECT_LE(dead_s, 2.0 + 0.5);
  const HttpReply metrics = Get(port, "/metrics");
  EXPECT_NE(metrics.body.find("wellclear_monitor_peers_alive 4\n"), std::string::npos)
      << metrics.body;  // the three agents and traffic
  // Holding, not advancing: a FAILSAFE agent stays where it was.
  bus.RunUntil(1s, [] { return false; });
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_TRUE(StillRunning(*agents[i])) << Logs(*agents[i]);
    EXPECT_TRUE(bus.InMode(specs[i].id, VehicleMode::kFailsafe));
    EXPECT_TRUE(agents[i]->WaitForStderr("FAILSAFE", 1s)) << Logs(*agents[i]);
  }

  // A new tracker: the heartbeat returns, the agents fly on and arrive.
  tracker = StartTracker();
  const StampNs restarted = WallClockNowNs();
  ASSERT_TRUE(bus.RunUntil(15s,
                           [&] {
                             for (const AgentSpec& s : specs) {
                               if (!bus.FirstIn(s.id, VehicleMode::kEnRoute, restarted))
                                 return false;
                             }
                             return true;
                           }))
      << Logs(*tracker) << Logs(*agents[0]);
  double worst_resume_s = 0.0;
  for (const AgentSpec& s : specs) {
    worst_resume_s = std::max(
        worst_resume_s,
        SecondsBetween(restarted, bus.FirstIn(s.id, VehicleMode::kEnRoute, restarted)->stamp_ns));
  }
  std::cout << "EN_ROUTE again " << worst_resume_s << " s after the new tracker was started\n";
  EXPECT_TRUE(PollUntil(5s, [&] { return PeerAlive(port, "tracker") == true; }));
  ASSERT_TRUE(bus.RunUntil(40s, [&] { return all_in(VehicleMode::kArrived); }))
      << Logs(*agents[0]) << Logs(*tracker);
  for (const AgentSpec& s : specs)
    EXPECT_LT((bus.Latest(s.id)->position - s.route.back()).norm(), 1.5) << s.id;

  std::vector<Subprocess*> all = {monitor->process.get(), traffic.get(), tracker.get()};
  for (auto& a : agents) all.push_back(a.get());
  StopAll(all);
}

TEST_F(Faults, AgentKilledAndRestartedResumesItsMissionWithoutPhantomConflict) {
  // Routes come from Missions only (transient local, this test's writer).
  const AgentSpec uav1{"uav1", Vec2(-40, 0), {}};
  const AgentSpec uav2{"uav2", Vec2(-40, -40), {}};
  std::unique_ptr<Subprocess> agent1 = StartAgent(dir, uav1);
  std::unique_ptr<Subprocess> agent2 = StartAgent(dir, uav2);
  std::unique_ptr<Subprocess> traffic = StartTraffic(dir);
  std::unique_ptr<Subprocess> tracker = StartTracker();
  ASSERT_TRUE(bus.missions().WaitForReaders(3, 20s));  // two agents and the monitor
  for (const auto& [id, goal] :
       {std::pair{"uav1", Vec2(60, 0)}, std::pair{"uav2", Vec2(60, -40)}}) {
    Mission m;
    m.vehicle_id = id;
    m.stamp_ns = WallClockNowNs();
    m.waypoints = {goal};
    m.revision = 4;
    ASSERT_TRUE(bus.missions().Write(m).ok());
  }
  ASSERT_TRUE(bus.RunUntil(30s, [&] {
    const auto s = bus.Latest("uav2");
    return s && s->mode == VehicleMode::kEnRoute && s->position.x() > -20.0;
  })) << Logs(*agent2);
  ASSERT_TRUE(PollUntil(5s, [&] { return VehicleAlive(port, "uav2") == true; }));

  agent2->Signal(SIGKILL);
  ASSERT_EQ(agent2->Wait(5s), 128 + SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  bus.Poll();
  const Vec2 where = bus.Latest("uav2")->position;
  ASSERT_TRUE(PollUntil(6s, [&] { return VehicleAlive(port, "uav2") == false; }))
      << GetJson(port, "/api/snapshot").dump();
  const double stale_s = SecondsSince(killed);
  std::cout << "monitor: uav2 not alive " << stale_s << " s after the kill (staleness 2 s)\n";
  EXPECT_LE(stale_s, 2.0 + 0.5);
  EXPECT_TRUE(StillRunning(*agent1)) << Logs(*agent1);

  // Restarted where the vehicle is (the autopilot would report it): the
  // mission comes again from the writer's history, the vehicle flies on.
  const auto restarted = std::chrono::steady_clock::now();
  agent2 = StartAgent(dir, uav2, where);
  ASSERT_TRUE(agent2->WaitForStderr("mission applied: revision 4", 15s)) << Logs(*agent2);
  ASSERT_TRUE(PollUntil(10s, [&] { return VehicleAlive(port, "uav2") == true; }));
  const double live_s = SecondsSince(restarted);
  std::cout << "monitor: uav2 alive again " << live_s << " s after the restart\n";
  const std::size_t before_restart = bus.states["uav2"].size();
  ASSERT_TRUE(bus.RunUntil(40s, [&] {
    return bus.InMode("uav1", VehicleMode::kArrived) && bus.InMode("uav2", VehicleMode::kArrived);
  })) << Logs(*agent2);
  const std::vector<VehicleState>& after = bus.states["uav2"];
  ASSERT_GT(after.size(), before_restart);
  EXPECT_LT((after[before_restart].position - where).norm(), 0.5)
      << "the restarted agent did not resume from where the vehicle was";
  EXPECT_LT((after.back().position - Vec2(60, -40)).norm(), 1.5);

  // No phantom: the two vehicles stay 40 m apart and 200 m from the
  // balloon, so any alert above ADVISORY would be made up.
  bus.Poll();
  EXPECT_EQ(SevereAlertsOf(port, "uav2"), std::vector<std::string>{});
  for (const ConflictAlert& a : bus.conflicts) {
    if (a.first_id == "uav2" || a.second_id == "uav2") {
      EXPECT_LE(static_cast<int>(a.level), static_cast<int>(AlertLevel::kAdvisory))
          << a.first_id << "/" << a.second_id;
    }
  }
  StopAll({monitor->process.get(), traffic.get(), tracker.get(), agent1.get(), agent2.get()});
}

}  // namespace
}  // namespace wellclear::faults
