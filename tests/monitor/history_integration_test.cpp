// The alert history of a real wellclear-monitor (issue 25): killed with
// SIGKILL it loses at most the last second of lifecycle events; the bearer
// token guards /api/history and /api/ack and nothing else; an operator's
// acknowledgement reaches the snapshot and the history; a history file that
// is not a database leaves the monitor DEGRADED with the reason, its alerts
// still on DDS.
#include <sqlite3.h>

#include <csignal>
#include <gtest/gtest.h>
#include <set>
#include <thread>

#include "monitor_processes.hpp"

#include "wellclear/bus/writer.hpp"

namespace wellclear::monitor::testing {
namespace {

/// Publishes uav-1 at the origin and, every `period`, a new track 5 m from
/// it for `period`: each track begins an alert and, once stale, ends it.
class AlertMaker {
 public:
  AlertMaker()
      : participant_(bus::testing::TestDomain()), states_(participant_), tracks_(participant_) {}

  /// Publishes for `duration` (10 Hz); tracks t-<n> from `first`.
  void Run(std::chrono::milliseconds duration, std::chrono::milliseconds period, int first = 0) {
    VehicleState v;
    v.vehicle_id = "uav-1";
    v.mode = VehicleMode::kEnRoute;
    v.max_speed_mps = 5;
    v.gain_l = 1;
    v.safety_radius_m = 5;
    v.avoidance_radius_m = 15;
    const auto start = std::chrono::steady_clock::now();
    for (auto now = start; now - start < duration; now = std::chrono::steady_clock::now()) {
      const auto n = static_cast<int>((now - start) / period) + first;
      v.stamp_ns = WallClockNowNs();
      (void)states_.Write(v);
      Track t;
      t.track_id = "t-" + std::to_string(n);
      t.stamp_ns = v.stamp_ns;
      t.position = Vec2(5, 0);
      t.radius_m = 3;
      t.status = TrackStatus::kConfirmed;
      t.quality = 1;
      (void)tracks_.Write(t);
      std::this_thread::sleep_for(100ms);
    }
  }
  bool WaitForMonitor() { return states_.WaitForReaders(1, 10s) && tracks_.WaitForReaders(1, 10s); }

 private:
  bus::Participant participant_;
  bus::Writer<VehicleState> states_;
  bus::Writer<Track> tracks_;
};

/// (stamp_ns, event, first, second) of every row of the database.
std::set<std::tuple<std::int64_t, std::string, std::string, std::string>> DatabaseRows(
    const std::string& path) {
  std::set<std::tuple<std::int64_t, std::string, std::string, std::string>> rows;
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT stamp_ns, event, first_id, second_id FROM events", -1,
                               &s, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db);
  while (s != nullptr && sqlite3_step(s) == SQLITE_ROW) {
    auto text = [s](int c) {
      return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, c)));
    };
    rows.emplace(sqlite3_column_int64(s, 0), text(1), text(2), text(3));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

TEST(MonitorHistory, AKilledMonitorLosesAtMostTheLastSecond) {
  const TempDir dir("history_it");
  const std::string db = dir.Path("alerts.sqlite");
  std::optional<MonitorProcess> monitor = StartMonitor({"--history", db});
  ASSERT_TRUE(monitor) << "the monitor did not start";
  AlertMaker maker;
  ASSERT_TRUE(maker.WaitForMonitor());
  // Alerts begin and end all along, up to the kill.
  maker.Run(8s, 400ms);
  const nlohmann::json events = GetJson(monitor->port, "/api/alerts?since=0");
  const StampNs killed_ns = WallClockNowNs();
  monitor->process->Signal(SIGKILL);
  (void)monitor->process->Wait(10s);

  ASSERT_TRUE(events.contains("events")) << events.dump();
  const auto rows = DatabaseRows(db);
  int older = 0;
  int missing_older = 0;
  int last_second = 0;
  for (const nlohmann::json& e : events["events"]) {
    const auto key = std::make_tuple(
        e["stamp_ns"].get<std::int64_t>(), e["event"].get<std::string>(),
        e["alert"]["first_id"].get<std::string>(), e["alert"]["second_id"].get<std::string>());
    if (std::get<0>(key) > killed_ns - 1'000'000'000) {
      ++last_second;
      continue;
    }
    ++older;
    if (rows.count(key) == 0) {
      ++missing_older;
      ADD_FAILURE() << "lost: " << e.dump();
    }
  }
  std::cout << "events " << events["events"].size() << ", older than 1 s before the kill " << older
            << " (missing " << missing_older << "), in the last second " << last_second
            << ", rows in the database " << rows.size() << "\n";
  EXPECT_GE(older, 20) << "too few alert events to judge";
  EXPECT_EQ(missing_older, 0);
}

TEST(MonitorHistory, TheTokenGuardsHistoryAndAcknowledgementOnly) {
  const TempDir dir("history_it");
  const fs::path token = dir.File("token", "s3cret-token\n");
  const fs::path config = dir.File("monitor.textproto", "http { token_file: \"" + token.string() +
                                                            "\" }\nhistory { path: \"" +
                                                            dir.Path("alerts.sqlite") + "\" }\n");
  std::optional<MonitorProcess> monitor = StartMonitor({}, config.string());
  ASSERT_TRUE(monitor) << "the monitor did not start";
  httplib::Client client("127.0.0.1", monitor->port);
  client.set_read_timeout(5, 0);
  const httplib::Headers good = {{"Authorization", "Bearer s3cret-token"}};
  const httplib::Headers bad = {{"Authorization", "Bearer s3cret-tokeN"}};

  EXPECT_EQ(client.Get("/api/history")->status, 401);
  EXPECT_EQ(client.Get("/api/history", bad)->status, 401);
  EXPECT_EQ(client.Get("/api/history.csv")->status, 401);
  EXPECT_EQ(client.Post("/api/ack?first=a&second=b&by=x", "", "text/plain")->status, 401);
  EXPECT_EQ(client.Get("/api/snapshot")->status, 200);  // the rest stays open
  EXPECT_EQ(client.Get("/api/config")->status, 200);
  EXPECT_EQ(nlohmann::json::parse(client.Get("/api/config")->body)["token_required"], true);

  // An alert, acknowledged with the token: in the snapshot, then the history.
  AlertMaker maker;
  ASSERT_TRUE(maker.WaitForMonitor());
  std::thread publish([&] { maker.Run(5s, 10s); });
  ASSERT_TRUE(PollUntil(5s, [&] {
    const nlohmann::json s = GetJson(monitor->port, "/api/snapshot");
    return s.contains("alerts") && !s["alerts"].empty();
  }));
  const httplib::Result ack =
      client.Post("/api/ack?first=uav-1&second=t-0&by=ops%201", good, "", "text/plain");
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->status, 200) << ack->body;
  EXPECT_EQ(client.Post("/api/ack?first=uav-1&second=t-9&by=x", good, "", "text/plain")->status,
            404);
  EXPECT_TRUE(PollUntil(3s, [&] {
    const nlohmann::json s = GetJson(monitor->port, "/api/snapshot");
    return s.contains("alerts") && !s["alerts"].empty() &&
           s["alerts"][0].value("acknowledged_by", "") == "ops 1";
  }));
  publish.join();
  ASSERT_TRUE(PollUntil(5s, [&] {
    const httplib::Result h = client.Get("/api/history?id=uav-1", good);
    if (!h || h->status != 200) return false;
    const nlohmann::json j = nlohmann::json::parse(h->body);
    std::set<std::string> kinds;
    for (const nlohmann::json& e : j["events"]) kinds.insert(e["event"].get<std::string>());
    return kinds == std::set<std::string>{"BEGIN", "ACK", "END"};
  })) << client.Get("/api/history", good)->body;
  const httplib::Result csv = client.Get("/api/history.csv?level=WARNING", good);
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_NE(csv->body.find(",ACK,t-0,uav-1,"), std::string::npos) << csv->body;
  EXPECT_NE(csv->body.find(",ops 1\n"), std::string::npos) << csv->body;
  const std::string metrics = Get(monitor->port, "/metrics").body;
  EXPECT_NE(metrics.find("wellclear_monitor_history_ok 1\n"), std::string::npos) << metrics;
  EXPECT_EQ(metrics.find("wellclear_monitor_history_events_written_total 0\n"), std::string::npos)
      << metrics;
  const httplib::Result bad_query = client.Get("/api/history?limit=0", good);
  EXPECT_EQ(bad_query->status, 400);
  EXPECT_NE(bad_query->body.find("limit"), std::string::npos);

  monitor->process->Signal(SIGINT);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
}

TEST(MonitorHistory, ADamagedDatabaseIsDegradedWithTheReasonAndAlertsGoOn) {
  const TempDir dir("history_it");
  const fs::path damaged = dir.File("alerts.sqlite", std::string(8192, '#'));
  std::optional<MonitorProcess> monitor = StartMonitor({"--history", damaged.string()});
  ASSERT_TRUE(monitor) << "the monitor did not start";
  bus::Participant participant(bus::testing::TestDomain());
  bus::Reader<ServiceStatus> statuses(participant);
  bus::Reader<ConflictAlert> alerts(participant);
  AlertMaker maker;
  ASSERT_TRUE(maker.WaitForMonitor());
  std::thread publish([&] { maker.Run(3s, 10s); });
  std::string detail;
  int alert_samples = 0;
  const bool seen = PollUntil(10s, [&] {
    (void)statuses.TakeAll([&](ServiceStatus&& s) {
      if (s.service_id == "monitor" && s.state == ServiceState::kDegraded) detail = s.detail;
    });
    (void)alerts.TakeAll([&](ConflictAlert&&) { ++alert_samples; });
    return !detail.empty() && alert_samples > 0;
  });
  publish.join();
  EXPECT_TRUE(seen) << "detail '" << detail << "', alert samples " << alert_samples
                    << Logs(*monitor->process);
  EXPECT_NE(detail.find("not a database"), std::string::npos) << detail;
  EXPECT_NE(monitor->process->err().find("not a database"), std::string::npos);
  EXPECT_EQ(fs::file_size(damaged), 8192U);  // left as it was
  const std::string metrics = Get(monitor->port, "/metrics").body;
  EXPECT_NE(metrics.find("wellclear_monitor_history_ok 0\n"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("wellclear_monitor_history_events_written_total 0\n"), std::string::npos)
      << metrics;
  monitor->process->Signal(SIGINT);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
}

}  // namespace
}  // namespace wellclear::monitor::testing
