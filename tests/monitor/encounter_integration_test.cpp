// wellclear-monitor on the paper's converging encounter, as real processes on
// the loopback configuration (issue 8): agent + traffic + tracker + monitor.
// With avoidance the pair goes ADVISORY and back to CLEAR, never CONFLICT;
// with avoidance switched off in the agent the monitor reports CONFLICT
// within 200 ms of the moment the states and tracks on the bus say it
// happened, on wellclear/conflict and on /api/alerts alike. /metrics of the
// run parses as Prometheus text.
#include <algorithm>
#include <csignal>
#include <gtest/gtest.h>
#include <iostream>
#include <set>

#include "monitor_processes.hpp"
#include "prometheus_check.hpp"

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::monitor::testing {
namespace {

bool InvolvesUav1(const nlohmann::json& alert) {
  if (!alert.is_object()) {
    ADD_FAILURE() << "an alert that is not an object: " << alert.dump();
    return false;
  }
  return alert.value("first_id", "") == "uav1" || alert.value("second_id", "") == "uav1";
}

const nlohmann::json* FindVehicle(const nlohmann::json& snapshot, const std::string& id) {
  if (!snapshot.is_object() || !snapshot.contains("vehicles")) return nullptr;
  for (const nlohmann::json& v : snapshot["vehicles"]) {
    if (!v.is_object()) {
      ADD_FAILURE() << "a vehicle that is not an object in " << snapshot.dump();
      return nullptr;
    }
    if (v.value("vehicle_id", "") == id) return &v;
  }
  return nullptr;
}

bool VehicleInMode(int port, const std::string& mode) {
  const nlohmann::json s = GetJson(port, "/api/snapshot");
  const nlohmann::json* v = FindVehicle(s, "uav1");
  return v != nullptr && v->value("mode", "") == mode;
}

// Everything `echo` printed so far (it keeps running until it is stopped).
std::vector<nlohmann::json> EchoLines(Subprocess& echo, std::chrono::milliseconds first_wait) {
  std::vector<nlohmann::json> out;
  auto wait = first_wait;
  while (auto line = echo.ReadLine(wait)) {
    const nlohmann::json j = nlohmann::json::parse(*line, nullptr, false);
    if (!j.is_discarded()) out.push_back(j);
    wait = 200ms;
  }
  return out;
}

// The encounter's processes: agent first (IDLE until it hears the tracker),
// then traffic and tracker, so the encounter starts as in the paper.
class Encounter {
 public:
  Encounter(const TempDir& dir, bool avoidance, int monitor_port)
      : agent_({WELLCLEAR_AGENT_EXE, "--config",
                dir.File("uav1.textproto", AgentConfig(avoidance)).string(), "--domain",
                Domain()}) {
    started_ = PollUntil(20s, [&] { return VehicleInMode(monitor_port, "IDLE"); });
    traffic_ = std::make_unique<Subprocess>(std::vector<std::string>{
        WELLCLEAR_TRAFFIC_EXE, "--config", dir.File("traffic.textproto", TrafficConfig()).string(),
        "--domain", Domain()});
    tracker_ = std::make_unique<Subprocess>(std::vector<std::string>{
        WELLCLEAR_TRACKER_EXE, "--config", TrackerConfig(), "--domain", Domain()});
  }
  [[nodiscard]] bool started() const { return started_; }
  std::string Logs() {
    return testing::Logs(agent_) + testing::Logs(*traffic_) + testing::Logs(*tracker_);
  }
  void Stop() {
    for (Subprocess* p : {&agent_, traffic_.get(), tracker_.get()}) p->Signal(SIGTERM);
    EXPECT_EQ(agent_.Wait(10s), 0) << testing::Logs(agent_);
    EXPECT_EQ(traffic_->Wait(10s), 0) << testing::Logs(*traffic_);
    EXPECT_EQ(tracker_->Wait(10s), 0) << testing::Logs(*tracker_);
  }

 private:
  Subprocess agent_;
  std::unique_ptr<Subprocess> traffic_;
  std::unique_ptr<Subprocess> tracker_;
  bool started_ = false;
};

std::map<std::string, double> SampleValues(const std::vector<PromSample>& samples) {
  std::map<std::string, double> out;
  for (const PromSample& s : samples) {
    std::string key = s.name;
    for (const auto& [k, v] : s.labels) key += "," + k + "=" + v;
    out[key] = s.value;
  }
  return out;
}

TEST(MonitorEncounter, ConvergingGivesAdvisoryThenClearAndNeverConflict) {
  TempDir dir;
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  const int port = monitor->port;
  Subprocess echo(
      {WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "echo", "conflict", "--timeout", "80"});
  Encounter encounter(dir, /*avoidance=*/true, port);
  ASSERT_TRUE(encounter.started()) << encounter.Logs() << Logs(*monitor->process);

  // The agent arrives; the encounter has ended by then (the obstacle is long
  // past) or ends within the hysteresis hold. Meanwhile the smallest
  // filtered distance of uav1's active alerts, as the snapshots show it.
  double min_filtered_m = 1e9;
  ASSERT_TRUE(PollUntil(45s,
                        [&] {
                          const nlohmann::json s = GetJson(port, "/api/snapshot");
                          if (!s.is_object()) return false;
                          for (const nlohmann::json& a : s["alerts"]) {
                            if (InvolvesUav1(a))
                              min_filtered_m =
                                  std::min(min_filtered_m, a["filtered_distance_m"].get<double>());
                          }
                          const nlohmann::json* v = FindVehicle(s, "uav1");
                          return v != nullptr && v->value("mode", "") == "ARRIVED";
                        }))
      << encounter.Logs() << Logs(*monitor->process);
  ASSERT_TRUE(PollUntil(5s, [&] {
    const nlohmann::json s = GetJson(port, "/api/snapshot");
    if (!s.is_object()) return false;
    for (const nlohmann::json& a : s["alerts"]) {
      if (InvolvesUav1(a)) return false;
    }
    return true;
  })) << Logs(*monitor->process);

  const nlohmann::json history = GetJson(port, "/api/alerts");
  ASSERT_TRUE(history.is_object());
  std::vector<std::string> sequence;
  std::set<std::string> levels;
  int begins = 0, ends = 0;
  for (const nlohmann::json& e : history["events"]) {
    if (!InvolvesUav1(e["alert"])) continue;
    const std::string level = e["alert"]["level"];
    sequence.push_back(e["event"].get<std::string>() + " " + level);
    levels.insert(level);
    begins += e["event"] == "BEGIN" ? 1 : 0;
    ends += e["event"] == "END" ? 1 : 0;
  }
  std::cout << "converging with avoidance, uav1's events:";
  for (const std::string& s : sequence) std::cout << " [" << s << "]";
  std::cout << "; smallest filtered distance " << min_filtered_m << " m\n";
  // Avoidance acted: the ADVISORY condition ‖ξ − ξ_k‖ ≤ r_a + r_k = 17.5 m
  // held, and never the CONFLICT one (≤ r_s + r_k = 15 m). The level shown
  // may be WARNING meanwhile (the predicted closest approach), which ranks
  // above ADVISORY, so the sequence is ADVISORY and/or WARNING, then CLEAR.
  EXPECT_LE(min_filtered_m, 17.5);
  EXPECT_GT(min_filtered_m, 15.0);
  EXPECT_EQ(levels.count("ADVISORY") + levels.count("WARNING"), levels.size() - 1)
      << "only ADVISORY, WARNING and the final CLEAR\n"
      << Logs(*monitor->process);
  EXPECT_EQ(levels.count("CONFLICT"), 0U) << Logs(*monitor->process);
  EXPECT_EQ(levels.count("COLLISION"), 0U);
  EXPECT_GE(begins, 1);
  EXPECT_EQ(begins, ends);
  ASSERT_FALSE(sequence.empty());
  EXPECT_EQ(sequence.back(), "END CLEAR");

  // The snapshot of the run: truth known, the true clearance stayed positive.
  const nlohmann::json snapshot = GetJson(port, "/api/snapshot");
  ASSERT_TRUE(snapshot.is_object());
  ASSERT_EQ(snapshot["truth"].size(), 1U);
  EXPECT_EQ(snapshot["truth"][0]["object_id"], "obstacle1");
  const nlohmann::json& sep = snapshot["separation"];
  ASSERT_TRUE(sep["true_min_clearance_run_m"].is_number()) << sep.dump();
  std::cout << "smallest true clearance of the run " << sep["true_min_clearance_run_m"]
            << " m, true losses of separation " << sep["true_losses_of_separation"] << "\n";
  EXPECT_GT(sep["true_min_clearance_run_m"].get<double>(), 0.0);
  std::set<std::string> kinds;
  for (const nlohmann::json& p : snapshot["peers"]) {
    if (p.value("alive", false)) kinds.insert(p.value("kind", ""));
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"agent", "traffic", "tracker"}));

  // (c) /metrics: Prometheus text, line by line, with this run's numbers.
  const HttpReply metrics = Get(port, "/metrics");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.content_type, "text/plain; version=0.0.4");
  std::vector<PromSample> samples;
  const std::vector<std::string> problems = CheckPrometheusText(metrics.body, &samples);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems) << "\n" << metrics.body;
  std::map<std::string, double> value = SampleValues(samples);
  EXPECT_GT(value["wellclear_monitor_pairs_checked_total"], 100);
  EXPECT_GE(value["wellclear_monitor_alerts_begun_total,level=ADVISORY"] +
                value["wellclear_monitor_alerts_begun_total,level=WARNING"],
            1);
  EXPECT_EQ(value["wellclear_monitor_alerts_begun_total,level=CONFLICT"], 0);
  EXPECT_GT(value["wellclear_monitor_cycle_seconds_count"], 100);
  for (const char* topic : {"vehicle_state", "track", "truth", "status"}) {
    EXPECT_GT(value[std::string("wellclear_monitor_samples_received_total,topic=") + topic], 10)
        << topic;
    EXPECT_EQ(value.count(std::string("wellclear_monitor_samples_rejected_total,topic=") + topic),
              1U);
  }
  EXPECT_EQ(value["wellclear_monitor_peers_alive"], 3);

  encounter.Stop();
  monitor->process->Signal(SIGTERM);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
  const std::string& log = monitor->process->err();
  EXPECT_NE(log.find("alert begin "), std::string::npos) << log;
  EXPECT_NE(log.find("alert end "), std::string::npos) << log;

  // wellclear/conflict carried the same levels for uav1.
  echo.Signal(SIGTERM);
  std::set<std::string> echoed;
  for (const nlohmann::json& a : EchoLines(echo, 5s)) {
    if (InvolvesUav1(a)) echoed.insert(a.value("level", ""));
  }
  EXPECT_EQ(echoed, levels);
}

// The moment ‖ξ − ξ_k‖ first reaches r_s + r_k, from uav1's states and the
// obstacle's track as they went over the bus — the track propagated to each
// state's stamp (what the monitor does), the crossing interpolated between
// two states.
std::optional<StampNs> GeometricConflictMoment(const std::vector<VehicleState>& states,
                                               const std::vector<Track>& track, double threshold) {
  std::optional<std::pair<StampNs, double>> previous;
  for (const VehicleState& s : states) {
    const Track* k = nullptr;
    for (const Track& t : track) {
      if (t.stamp_ns <= s.stamp_ns) k = &t;
    }
    if (k == nullptr || s.gain_l <= 0) continue;
    const Vec2 p_k = k->position + k->velocity * NsToSeconds(s.stamp_ns - k->stamp_ns);
    const double fd = (avoidance::FilteredPosition(s.position, s.velocity, s.gain_l) -
                       avoidance::FilteredPosition(p_k, k->velocity, s.gain_l))
                          .norm();
    if (fd <= threshold) {
      if (!previous) return s.stamp_ns;
      const double f = (previous->second - threshold) / (previous->second - fd);
      return previous->first +
             static_cast<StampNs>(f * static_cast<double>(s.stamp_ns - previous->first));
    }
    previous = {s.stamp_ns, fd};
  }
  return std::nullopt;
}

TEST(MonitorEncounter, WithoutAvoidanceConflictWithin200msOfTheGeometricMoment) {
  TempDir dir;
  Observer bus;
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  const int port = monitor->port;
  Subprocess echo(
      {WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "echo", "conflict", "--timeout", "60"});
  Encounter encounter(dir, /*avoidance=*/false, port);
  ASSERT_TRUE(encounter.started()) << encounter.Logs() << Logs(*monitor->process);

  // The first CONFLICT (or worse) of uav1 on /api/alerts.
  std::optional<nlohmann::json> conflict;
  ASSERT_TRUE(PollUntil(30s,
                        [&] {
                          bus.Poll();
                          const nlohmann::json h = GetJson(port, "/api/alerts?since=0");
                          if (!h.is_object()) return false;
                          for (const nlohmann::json& e : h["events"]) {
                            const std::string level = e["alert"]["level"];
                            if (InvolvesUav1(e["alert"]) &&
                                (level == "CONFLICT" || level == "COLLISION")) {
                              conflict = e;
                              return true;
                            }
                          }
                          return false;
                        }))
      << encounter.Logs() << Logs(*monitor->process);
  PollUntil(1s, [&] {
    bus.Poll();
    return false;
  });
  const nlohmann::json& alert = (*conflict)["alert"];
  const std::string other = alert["first_id"] == "uav1" ? alert["second_id"].get<std::string>()
                                                        : alert["first_id"].get<std::string>();
  const StampNs api_ns = alert["stamp_ns"];
  EXPECT_EQ(alert["level"], "CONFLICT") << "a 20 Hz monitor sees CONFLICT before COLLISION";

  // The same pair's first CONFLICT on wellclear/conflict.
  std::optional<StampNs> echo_ns;
  echo.Signal(SIGTERM);
  for (const nlohmann::json& a : EchoLines(echo, 5s)) {
    if (!echo_ns && InvolvesUav1(a) && (a["first_id"] == other || a["second_id"] == other) &&
        (a["level"] == "CONFLICT" || a["level"] == "COLLISION")) {
      echo_ns = a["stamp_ns"].get<StampNs>();
    }
  }
  ASSERT_TRUE(echo_ns) << "no CONFLICT on wellclear/conflict";

  ASSERT_TRUE(bus.tracks.count(other)) << other;
  const std::vector<VehicleState>& states = bus.states["uav1"];
  const double threshold = states.back().safety_radius_m + bus.tracks[other].back().radius_m;
  const std::optional<StampNs> moment =
      GeometricConflictMoment(states, bus.tracks[other], threshold);
  ASSERT_TRUE(moment) << states.size() << " states, " << bus.tracks[other].size()
                      << " track samples";
  const double api_late_s = NsToSeconds(api_ns - *moment);
  const double echo_late_s = NsToSeconds(*echo_ns - *moment);
  std::cout << "avoidance off: CONFLICT uav1/" << other << " on /api/alerts " << api_late_s * 1e3
            << " ms and on wellclear/conflict " << echo_late_s * 1e3
            << " ms after the geometric moment\n";
  RecordProperty("conflict_latency_ms", std::to_string(api_late_s * 1e3));
  EXPECT_LE(std::abs(api_late_s), 0.2);
  EXPECT_LE(std::abs(echo_late_s), 0.2);

  encounter.Stop();
  monitor->process->Signal(SIGTERM);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
  EXPECT_NE(monitor->process->err().find("alert begin "), std::string::npos);
}

}  // namespace
}  // namespace wellclear::monitor::testing
