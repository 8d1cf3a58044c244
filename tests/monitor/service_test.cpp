// wellclear-monitor's pieces without DDS: its configuration file, the
// /api/alerts query, the /metrics text (checked by the same line-by-line
// Prometheus check the integration test uses, which is itself checked on
// broken texts here), and the snapshot document.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dashboard_server.hpp"
#include "dashboard_state.hpp"
#include "metrics.hpp"
#include "monitor_config.hpp"
#include "prometheus_check.hpp"
#include "snapshot.hpp"
#include "verdict.hpp"

namespace wellclear::conflict_monitor {
namespace {

using monitor::testing::CheckPrometheusText;

TEST(MonitorConfigFile, TheShippedFileIsTheDefaults) {
  const Result<MonitorOptions> o =
      LoadMonitorConfig(std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/monitor.textproto");
  ASSERT_TRUE(o) << o.error().message;
  const MonitorOptions d;
  EXPECT_EQ(o.value().service_id, d.service_id);
  EXPECT_EQ(o.value().cycle_rate_hz, d.cycle_rate_hz);
  EXPECT_EQ(o.value().monitor.look_ahead_s, d.monitor.look_ahead_s);
  EXPECT_EQ(o.value().monitor.hysteresis_margin_m, d.monitor.hysteresis_margin_m);
  EXPECT_EQ(o.value().http_host, "127.0.0.1");
  EXPECT_EQ(o.value().http_port, 8080U);
  EXPECT_EQ(o.value().stream_rate_hz, d.stream_rate_hz);
}

TEST(MonitorConfigFile, ErrorsNameFileLineAndField) {
  const Result<MonitorOptions> o = ParseMonitorConfig(
      "cycle_rate_hz: 20\nlook_ahead_s: 0\nhttp {\n  port: 70000\n}\nstream_rate_hz: -1\n",
      "m.textproto");
  ASSERT_FALSE(o);
  const std::string& e = o.error().message;
  EXPECT_NE(e.find("m.textproto:2: look_ahead_s: look_ahead_s = 0: must be > 0"), std::string::npos)
      << e;
  EXPECT_NE(e.find("m.textproto:4: http.port: "), std::string::npos) << e;
  EXPECT_NE(e.find("m.textproto:6: stream_rate_hz: "), std::string::npos) << e;
  const Result<MonitorOptions> unknown = ParseMonitorConfig("lookahead: 3\n", "u.textproto");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("u.textproto:1:"), std::string::npos);
}

TEST(AlertsQuery, SinceIsANonNegativeInteger) {
  EXPECT_EQ(ParseAlertsQuery({}).value(), 0);
  EXPECT_EQ(ParseAlertsQuery({{"since", "1765000000000000000"}}).value(), 1765000000000000000);
  const Result<StampNs> abc = ParseAlertsQuery({{"since", "abc"}});
  ASSERT_FALSE(abc);
  EXPECT_EQ(abc.error().message, "since: expected an integer number of nanoseconds, got \"abc\"");
  for (const char* bad : {"-5", "", "12x", "1.5", "99999999999999999999"}) {
    EXPECT_FALSE(ParseAlertsQuery({{"since", bad}})) << bad;
  }
  const Result<StampNs> unknown = ParseAlertsQuery({{"until", "5"}});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().message, "unknown parameter 'until' (allowed: since)");
  EXPECT_FALSE(ParseAlertsQuery({{"since", "1"}, {"since", "2"}}));
}

TEST(AlertsHistory, EventsAfterSinceOldestFirstAndBounded) {
  DashboardState state(3);
  state.Publish(10, "{}", {{1, "{\"n\":1}"}, {2, "{\"n\":2}"}}, MonitorMetrics{});
  state.Publish(20, "{}", {{3, "{\"n\":3}"}, {4, "{\"n\":4}"}}, MonitorMetrics{});
  const nlohmann::json all = nlohmann::json::parse(state.AlertsSince(0));
  EXPECT_EQ(all["stamp_ns"], 20);
  ASSERT_EQ(all["events"].size(), 3U);  // the oldest fell out
  EXPECT_EQ(all["events"][0]["n"], 2);
  const nlohmann::json later = nlohmann::json::parse(state.AlertsSince(3));
  ASSERT_EQ(later["events"].size(), 1U);
  EXPECT_EQ(later["events"][0]["n"], 4);
}

TEST(Metrics, TheRenderedTextIsValidPrometheus) {
  MonitorMetrics m;
  m.active_by_level[3] = 2;
  m.reached_by_level[1] = 5;
  m.cycles = 7;
  m.pairs_checked = 70;
  for (double t : {0.00005, 0.0003, 0.002, 0.2}) m.cycle_seconds.Observe(t);
  m.samples = {{"vehicle_state", 10, 1}, {"track", 20, 0}};
  const std::string text = RenderMetrics(m);
  std::vector<monitor::testing::PromSample> samples;
  const std::vector<std::string> problems = CheckPrometheusText(text, &samples);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems) << "\n" << text;
  std::map<std::string, double> by_key;
  for (const auto& s : samples) {
    std::string key = s.name;
    for (const auto& [k, v] : s.labels) key += "," + k + "=" + v;
    by_key[key] = s.value;
  }
  EXPECT_EQ(by_key["wellclear_monitor_alerts_active,level=CONFLICT"], 2);
  EXPECT_EQ(by_key["wellclear_monitor_alerts_begun_total,level=ADVISORY"], 5);
  EXPECT_EQ(by_key["wellclear_monitor_cycle_seconds_bucket,le=0.0001"], 1);
  EXPECT_EQ(by_key["wellclear_monitor_cycle_seconds_bucket,le=0.0025"], 3);
  EXPECT_EQ(by_key["wellclear_monitor_cycle_seconds_bucket,le=+Inf"], 4);
  EXPECT_EQ(by_key["wellclear_monitor_cycle_seconds_count"], 4);
  EXPECT_EQ(by_key["wellclear_monitor_samples_rejected_total,topic=vehicle_state"], 1);
  EXPECT_EQ(by_key["wellclear_monitor_pairs_checked_total"], 70);
}

TEST(Metrics, TheCheckFindsBrokenTexts) {
  const std::string good =
      "# HELP x_total X.\n# TYPE x_total counter\nx_total{a=\"b\"} 3\n"
      "# TYPE h histogram\nh_bucket{le=\"1\"} 1\nh_bucket{le=\"+Inf\"} 2\nh_sum 3\nh_count 2\n";
  EXPECT_TRUE(CheckPrometheusText(good).empty())
      << ::testing::PrintToString(CheckPrometheusText(good));
  for (const std::string& bad : {
           std::string("x_total 3\n"),                               // no TYPE
           std::string("# TYPE x_total counter\nx_total{a=b} 3\n"),  // unquoted label
           std::string("# TYPE x_total counter\nx_total 3 4 5\n"),   // junk after value
           std::string("# TYPE x_total counter\nx_total -1\n"),      // negative counter
           std::string("# TYPE x gauge\nx 1"),                       // no final newline
           std::string("# TYPE x gauge\n# TYPE x gauge\nx 1\n"),     // second TYPE
           std::string("# TYPE h histogram\nh_bucket{le=\"1\"} 2\nh_bucket{le=\"+Inf\"} 1\n"
                       "h_count 1\n"),                                               // decreasing
           std::string("# TYPE h histogram\nh_bucket{le=\"1\"} 1\nh_count 1\n"),     // no +Inf
           std::string("# TYPE h histogram\nh_bucket{le=\"+Inf\"} 2\nh_count 3\n"),  // ≠ count
           std::string("# TYPE x gauge\n# TYPE y gauge\nx 1\ny 1\nx 2\n"),  // not contiguous
       }) {
    EXPECT_FALSE(CheckPrometheusText(bad).empty()) << bad;
  }
}

TEST(Snapshot, HasTheContractFields) {
  monitor::Monitor m{monitor::MonitorConfig{}};
  VehicleState v;
  v.vehicle_id = "uav1";
  v.stamp_ns = 1000;
  v.gain_l = 5;
  v.safety_radius_m = 5;
  v.avoidance_radius_m = 7.5;
  m.OnVehicleState(v);
  Track t;
  t.track_id = "trk-1";
  t.stamp_ns = 1000;
  t.position = {12, 0};
  t.radius_m = 10;
  t.status = TrackStatus::kConfirmed;
  m.OnTrack(t);
  const monitor::CycleReport r = m.Evaluate(1000);
  const std::map<std::string, Mission> missions;
  const std::vector<monitor::Encounter> recent;
  SnapshotInputs in;
  in.stamp_ns = 1000;
  in.monitor = &m;
  in.missions = &missions;
  in.recent = &recent;
  in.min_distance_m = r.min_distance_m;
  in.peers = {{"tracker", "tracker", ServiceState::kRunning, true}};
  const nlohmann::json j = nlohmann::json::parse(SnapshotJson(in).dump());
  for (const char* key : {"stamp_ns", "vehicles", "missions", "tracks", "truth", "alerts", "recent",
                          "separation", "peers"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["vehicles"][0]["vehicle_id"], "uav1");
  EXPECT_EQ(j["vehicles"][0]["alive"], true);
  EXPECT_EQ(j["vehicles"][0]["mode"], "IDLE");
  EXPECT_EQ(j["tracks"][0]["track_id"], "trk-1");
  ASSERT_EQ(j["alerts"].size(), 1U);
  EXPECT_EQ(j["alerts"][0]["level"], "CONFLICT");
  EXPECT_EQ(j["alerts"][0]["worst_level"], "CONFLICT");
  EXPECT_EQ(j["alerts"][0]["first_id"], "trk-1");
  EXPECT_EQ(j["alerts"][0]["begin_ns"], 1000);
  EXPECT_DOUBLE_EQ(j["separation"]["min_distance_m"].get<double>(), 12.0);
  EXPECT_TRUE(j["separation"]["min_clearance_m"].is_null());  // not given here
  EXPECT_EQ(j["peers"][0]["state"], "RUNNING");
}

TEST(Verdict, PendingUntilEveryVehicleArrivedFailOnAConflictSample) {
  VerdictCounts counts;
  EXPECT_EQ(Judge({}, counts), Verdict::kPending);  // nothing heard yet
  VehicleModes modes{
      {"uav1", VehicleMode::kArrived}, {"uav2", VehicleMode::kEnRoute}, {"uav3", std::nullopt}};
  EXPECT_EQ(Judge(modes, counts), Verdict::kPending);
  modes["uav2"] = VehicleMode::kArrived;
  modes["uav3"] = VehicleMode::kArrived;
  EXPECT_EQ(Judge(modes, counts), Verdict::kPass);
  counts.CountSample(AlertLevel::kWarning);
  counts.CountSample(AlertLevel::kAdvisory);
  EXPECT_EQ(Judge(modes, counts), Verdict::kPass);
  for (const AlertLevel bad : {AlertLevel::kConflict, AlertLevel::kCollision}) {
    VerdictCounts c;
    c.CountSample(bad);
    EXPECT_EQ(Judge(modes, c), Verdict::kFail);
    EXPECT_EQ(Judge({{"uav1", VehicleMode::kEnRoute}}, c), Verdict::kFail);  // final at once
  }
}

TEST(Verdict, TheDocumentAndDemoShLine) {
  VerdictCounts counts;
  counts.encounters_began = 5;
  for (const AlertLevel l : {AlertLevel::kAdvisory, AlertLevel::kAdvisory, AlertLevel::kAdvisory,
                             AlertLevel::kWarning}) {
    counts.CountEnd(l);
  }
  counts.CountSample(AlertLevel::kWarning);
  const VehicleModes modes{
      {"uav1", VehicleMode::kArrived}, {"uav2", VehicleMode::kAvoiding}, {"uav3", std::nullopt}};
  const nlohmann::ordered_json j = VerdictJson(modes, counts, 94.6);
  EXPECT_EQ(j["verdict"], "PENDING");
  EXPECT_EQ(j["line"],
            "PENDING after 95 s: 1/3 vehicles arrived (not: uav2 uav3), encounters ended "
            "ADVISORY 3, WARNING 1; CONFLICT samples 0, COLLISION samples 0");
  EXPECT_EQ(j["vehicles"], 3);
  EXPECT_EQ(j["arrived"], 1);
  EXPECT_EQ(j["not_arrived"], nlohmann::json::array({"uav2", "uav3"}));
  EXPECT_EQ(j["encounters_began"], 5);
  EXPECT_EQ(j["encounters_ended"].dump(),
            R"({"ADVISORY":3,"WARNING":1,"CONFLICT":0,"COLLISION":0})");
  EXPECT_EQ(j["conflict_samples"], 0);
  counts.CountSample(AlertLevel::kCollision);
  counts.CountSample(AlertLevel::kCollision);
  const nlohmann::ordered_json failed =
      VerdictJson({{"uav1", VehicleMode::kArrived}}, counts, 10.2);
  EXPECT_EQ(failed["verdict"], "FAIL");
  EXPECT_EQ(failed["collision_samples"], 2);
  EXPECT_EQ(failed["line"],
            "FAIL after 10 s: 1/1 vehicles arrived, encounters ended ADVISORY 3, WARNING 1; "
            "CONFLICT samples 0, COLLISION samples 2");
}

}  // namespace
}  // namespace wellclear::conflict_monitor
