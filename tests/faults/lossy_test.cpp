// A lossy network (issue 10, faults): every process of this binary, the test
// included, runs on deploy/cyclonedds/loopback-lossy.xml, which drops 20 %
// of the UDP packets each participant sends (Internal/Test/XmitLossiness
// 200 per mille). On the paper's converging encounter (agent + traffic +
// tracker + monitor):
//   - no Mission is lost: 31 missions published by the test, every one in
//     the monitor's snapshot, the agent's own applied;
//   - no ConflictAlert state is lost: every lifecycle event of the
//     monitor's /api/alerts reached the test's reader but one that its
//     pair's next event followed within the repair time (keep last 1: the
//     newer state replaced it), and every pair's last state; all samples
//     written (alerts_published_total, refreshes included) against all
//     received is printed;
//   - the encounter stays clear: never CONFLICT or COLLISION, the true
//     clearance stays positive, the agent arrives.
// Discovery under 20 % loss takes up to seconds (a lost SPDP waits for the
// next one): measured 0-2.7 s from the traffic's start to the first
// confirmed track. What is tested is the data during the encounter, so the
// encounter starts once the chain is up: the obstacle starts kLeadS earlier
// on its path (the paper's position + kLeadS x its velocity) and the agent's
// mission is written kLeadS after the traffic started, after a confirmed
// track has reached this test.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "fault_env.hpp"

#include "wellclear/bus/json.hpp"

namespace wellclear::faults {
namespace {

TEST(Faults, TwentyPercentPacketLossLosesNoMissionOrAlertAndTheEncounterStaysClear) {
  // Before any participant: this process and every child it starts.
  ASSERT_EQ(setenv("CYCLONEDDS_URI", "file://" WELLCLEAR_LOSSY_XML, 1), 0);
  TempDir dir("wellclear_faults");
  BusLog bus;
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  const int port = monitor->port;

  // The agent: IDLE until it hears the tracker and has its mission (no
  // route of its own), κ = 1 as in monitor::testing::AgentConfig.
  integration::AgentSpec uav1 = integration::ConvergingAgent();
  uav1.route.clear();
  Subprocess agent(
      {WELLCLEAR_AGENT_EXE, "--config",
       dir.File("uav1.textproto", integration::AgentConfigText(
                                      uav1, "require_surveillance: true\nuncertainty_kappa: 1\n"))
           .string(),
       "--domain", Domain()});
  ASSERT_TRUE(bus.missions().WaitForReaders(2, 20s)) << Logs(agent);
  // This test's conflict reader and the monitor's writer, matched at both
  // ends before an alert can begin: an alert begun before would reach this
  // reader only as its pair's newest state (transient local, keep last 1).
  // Under 20 % loss that discovery took up to seconds (a run lost a BEGIN
  // whose pair's first sample here was its END, 1.85 s later).
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.ConflictsMatched(); })) << Logs(*monitor->process);

  // The world, the obstacle kLeadS back on its path (0, 30) - (0, -5) t.
  constexpr double kLeadS = 6.0;
  std::ifstream paper(std::string(WELLCLEAR_SOURCE_DIR) +
                      "/deploy/scenarios/paper_converging.textproto");
  std::string scenario((std::istreambuf_iterator<char>(paper)), std::istreambuf_iterator<char>());
  const std::string start = "position { x: 0 y: 30 }";
  ASSERT_NE(scenario.find(start), std::string::npos);
  scenario.replace(scenario.find(start), start.size(),
                   "position { x: 0 y: " + std::to_string(30 + 5 * kLeadS) + " }");
  std::string traffic_config = monitor::testing::TrafficConfig();
  traffic_config.replace(traffic_config.find("latency_s: 0.05 }"), 17,
                         "latency_s: 0.05 sees_vehicles: false }");
  const std::size_t path_begin = traffic_config.find("scenario: \"") + 11;
  traffic_config.replace(path_begin, traffic_config.find('"', path_begin) - path_begin,
                         dir.File("converging.textproto", scenario).string());
  const auto traffic_start = std::chrono::steady_clock::now();
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto", traffic_config).string(), "--domain",
                      Domain()});
  Subprocess tracker(
      {WELLCLEAR_TRACKER_EXE, "--config", monitor::testing::TrackerConfig(), "--domain", Domain()});
  const auto lead = std::chrono::duration<double>(kLeadS);
  ASSERT_TRUE(bus.RunUntil(std::chrono::duration_cast<std::chrono::milliseconds>(lead - 1s),
                           [&] {
                             return std::any_of(bus.tracks.begin(), bus.tracks.end(),
                                                [](const Track& t) {
                                                  return t.status == TrackStatus::kConfirmed;
                                                });
                           }))
      << "no confirmed track within " << kLeadS - 1 << " s of the traffic's start\n"
      << Logs(tracker) << Logs(traffic);
  std::cout
      << "chain up (a confirmed track here) "
      << std::chrono::duration<double>(std::chrono::steady_clock::now() - traffic_start).count()
      << " s after the traffic started\n";
  std::this_thread::sleep_until(traffic_start + lead);

  // The missions: the encounter starts as in the paper.
  std::map<std::string, Mission> published;
  for (int i = 0; i <= 30; ++i) {
    Mission m;
    m.vehicle_id = i == 0 ? std::string("uav1") : "ghost" + std::to_string(i);
    m.stamp_ns = WallClockNowNs();
    m.waypoints = {i == 0 ? Vec2(30, 0) : Vec2(i, -500)};
    m.revision = 10 + i;
    ASSERT_TRUE(bus.missions().Write(m).ok());
    published[m.vehicle_id] = m;
  }
  ASSERT_TRUE(agent.WaitForStderr("mission applied: revision 10", 20s)) << Logs(agent);

  ASSERT_TRUE(bus.RunUntil(60s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << Logs(agent) << Logs(tracker) << Logs(*monitor->process);
  // The encounter is over (or ends within the hysteresis hold).
  ASSERT_TRUE(PollUntil(8s, [&] {
    const nlohmann::json s = GetJson(port, "/api/snapshot");
    return s.is_object() && s["alerts"].empty();
  })) << GetJson(port, "/api/snapshot").dump();

  // Missions: every one reached the monitor, field for field.
  const nlohmann::json snapshot = GetJson(port, "/api/snapshot");
  ASSERT_TRUE(snapshot.is_object());
  std::set<std::string> arrived;
  for (const nlohmann::json& m : snapshot["missions"]) {
    const std::string id = m.value("vehicle_id", "");
    ASSERT_TRUE(published.count(id)) << m.dump();
    EXPECT_EQ(m, bus::ToJson(published[id])) << id;
    arrived.insert(id);
  }
  EXPECT_EQ(arrived.size(), published.size());

  // Alerts: every lifecycle event of /api/alerts arrived on the bus.
  const auto written = static_cast<long>(Metric(port, "wellclear_monitor_alerts_published_total"));
  // Every sample written, lifecycle events and refreshes, normally arrives.
  // A refresh written while an older sample of the same pair is still being
  // repaired may replace it (keep last 1 per pair): what must arrive is
  // every lifecycle event, and the pair's latest state.
  bus.RunUntil(5s, [&] { return static_cast<long>(bus.conflicts.size()) >= written; });
  std::set<std::tuple<std::string, std::string, std::string, StampNs>> received;
  for (const ConflictAlert& a : bus.conflicts) {
    received.insert({a.first_id, a.second_id,
                     std::string(kAlertLevelNames[static_cast<std::size_t>(a.level)]), a.since_ns});
  }
  // A lifecycle event may be missing only where the same pair's next event
  // followed it within the time a lost sample can take to be repaired at
  // 20 % loss: with keep last 1 the next state replaced it in the writer's
  // history first. Seen: the short first WARNING of a pair (its BEGIN, and
  // its refresh, lost; its END 1.3 and 1.85 s later was the first sample
  // this reader had of the pair, in 2 runs of 10). Every state that lasted
  // longer, and every pair's last state, must arrive.
  constexpr StampNs kRepairWindowNs = 3'000'000'000;
  const nlohmann::json history = GetJson(port, "/api/alerts?since=0");
  std::map<std::pair<std::string, std::string>, std::vector<nlohmann::json>> by_pair;
  std::vector<std::string> sequence;
  std::set<std::string> levels;
  for (const nlohmann::json& e : history["events"]) {
    const nlohmann::json& a = e["alert"];
    sequence.push_back(e["event"].get<std::string>() + " " + a["level"].get<std::string>());
    levels.insert(a["level"].get<std::string>());
    by_pair[{a["first_id"], a["second_id"]}].push_back(e);
  }
  int superseded = 0;
  for (const auto& [pair, events] : by_pair) {
    for (std::size_t k = 0; k < events.size(); ++k) {
      const nlohmann::json& a = events[k]["alert"];
      if (received.count({pair.first, pair.second, a["level"], a["since_ns"]})) continue;
      const bool replaced_in_time =
          k + 1 < events.size() &&
          events[k + 1]["stamp_ns"].get<StampNs>() - events[k]["stamp_ns"].get<StampNs>() <
              kRepairWindowNs;
      if (replaced_in_time) {
        ++superseded;
      } else {
        std::string got;  // what the reader had of this pair
        for (const ConflictAlert& c : bus.conflicts) {
          if (c.first_id == pair.first && c.second_id == pair.second)
            got += " " + std::string(kAlertLevelNames[static_cast<std::size_t>(c.level)]) + "@" +
                   std::to_string(c.stamp_ns);
        }
        ADD_FAILURE() << "lost: " << events[k].dump()
                      << "\nnext event: " << (k + 1 < events.size() ? events[k + 1].dump() : "none")
                      << "\nreceived of the pair:" << got;
      }
    }
  }
  std::cout << "20 % loss: " << published.size() << " missions published, " << arrived.size()
            << " at the monitor; " << written << " alerts written, " << bus.conflicts.size()
            << " received; events:";
  for (const std::string& s : sequence) std::cout << " [" << s << "]";
  std::cout << "; " << superseded << " replaced by its pair's next event within 3 s\n";
  EXPECT_GE(written, 2);  // the encounter happened: a begin and an end at least
  ASSERT_FALSE(bus.conflicts.empty());
  EXPECT_EQ(bus.conflicts.back().level, AlertLevel::kClear) << "the pair's last state: ended";
  EXPECT_EQ(levels.count("CONFLICT"), 0U) << Logs(*monitor->process);
  EXPECT_EQ(levels.count("COLLISION"), 0U);
  const nlohmann::json& sep = snapshot["separation"];
  ASSERT_TRUE(sep["true_min_clearance_run_m"].is_number()) << sep.dump();
  std::cout << "smallest true clearance " << sep["true_min_clearance_run_m"] << " m\n";
  EXPECT_GT(sep["true_min_clearance_run_m"].get<double>(), 0.0);  // no contact
  // Inside the safety radius (a loss of separation) is not excluded at 20 %
  // loss: the paper's law assumes a true picture (1 run in 17 measured,
  // 4.16 m true clearance; the margins for a degraded picture are issue 24's).
  std::cout << "true losses of separation " << sep["true_losses_of_separation"] << "\n";

  // The loss is real: of the agent's best-effort states, about 20 % never
  // arrived (its own count of what it wrote against what this test got).
  const double written_states = static_cast<double>(bus.Counter("uav1", "vehicle_state.written"));
  const double delivered = static_cast<double>(bus.states["uav1"].size()) / written_states;
  std::cout << "best-effort vehicle_state delivered: " << delivered * 100 << " % of "
            << written_states << "\n";
  EXPECT_LT(delivered, 0.9);

  StopAll({monitor->process.get(), &agent, &traffic, &tracker});
}

}  // namespace
}  // namespace wellclear::faults
