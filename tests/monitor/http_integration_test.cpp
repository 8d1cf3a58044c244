// wellclear-monitor's HTTP API as a real process (issue 8): bad queries get
// 400 and the server keeps serving, unknown paths 404, the stream sends
// snapshots at its rate, the dashboard files are served, a monitor started
// after everything else has the full picture within 1 s, and the command
// line and config errors exit as documented.
#include <csignal>
#include <gtest/gtest.h>
#include <iostream>
#include <set>

#include "monitor_processes.hpp"

namespace wellclear::monitor::testing {
namespace {

TEST(MonitorHttp, BadQueriesGet400AndTheServerKeepsServing) {
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  const int port = monitor->port;

  const HttpReply abc = Get(port, "/api/alerts?since=abc");
  EXPECT_EQ(abc.status, 400);
  EXPECT_EQ(abc.content_type, "application/json");
  EXPECT_EQ(
      nlohmann::json::parse(abc.body, nullptr, false),
      nlohmann::json({{"error", "since: expected an integer number of nanoseconds, got \"abc\""}}));
  int bad = 1;
  for (const char* path : {"/api/alerts?since=-5", "/api/alerts?until=5", "/api/alerts?since=",
                           "/api/alerts?since=1&since=2", "/api/alerts?since=1e9"}) {
    const HttpReply r = Get(port, path);
    EXPECT_EQ(r.status, 400) << path;
    EXPECT_TRUE(nlohmann::json::parse(r.body, nullptr, false).contains("error")) << path << r.body;
    ++bad;
  }
  for (const char* path : {"/nope", "/api", "/api/snapshot/x", "/web/app.js"}) {
    const HttpReply r = Get(port, path);
    EXPECT_EQ(r.status, 404) << path;
    EXPECT_TRUE(nlohmann::json::parse(r.body, nullptr, false).contains("error")) << path << r.body;
  }
  httplib::Client client("127.0.0.1", port);
  const httplib::Result post = client.Post("/api/snapshot", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 404);

  // Still serving, and it counted the bad requests.
  const HttpReply snapshot = Get(port, "/api/snapshot");
  ASSERT_EQ(snapshot.status, 200);
  EXPECT_EQ(snapshot.content_type, "application/json");
  const nlohmann::json s = nlohmann::json::parse(snapshot.body, nullptr, false);
  ASSERT_TRUE(s.is_object()) << snapshot.body;
  EXPECT_GT(s.value("stamp_ns", std::int64_t{0}), 0);
  const nlohmann::json alerts = GetJson(port, "/api/alerts?since=0");
  EXPECT_TRUE(alerts.contains("events") && alerts["events"].is_array()) << alerts.dump();
  EXPECT_NE(
      Get(port, "/metrics")
          .body.find("wellclear_monitor_http_bad_requests_total " + std::to_string(bad) + "\n"),
      std::string::npos);

  // The dashboard's files, embedded in the binary.
  const HttpReply index = Get(port, "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("<html"), std::string::npos);
  EXPECT_EQ(Get(port, "/index.html").body, index.body);
  const HttpReply js = Get(port, "/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(Get(port, "/style.css").content_type, "text/css; charset=utf-8");

  monitor->process->Signal(SIGINT);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
}

TEST(MonitorHttp, StreamSendsSnapshotsAtTheStreamRate) {
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  httplib::Client client("127.0.0.1", monitor->port);
  client.set_read_timeout(5, 0);
  std::string received;
  const auto start = std::chrono::steady_clock::now();
  std::string content_type;
  const httplib::Result r = client.Get(
      "/api/stream",
      [&](const httplib::Response& response) {
        content_type = response.get_header_value("Content-Type");
        return true;
      },
      [&](const char* data, std::size_t length) {
        received.append(data, length);
        return std::chrono::steady_clock::now() - start < 2s;
      });
  EXPECT_EQ(content_type, "text/event-stream");
  int events = 0;
  for (std::size_t at = received.find("data: "); at != std::string::npos;
       at = received.find("data: ", at + 1)) {
    const std::size_t end = received.find("\n\n", at);
    if (end == std::string::npos) break;  // cut by the client
    const nlohmann::json j =
        nlohmann::json::parse(received.substr(at + 6, end - at - 6), nullptr, false);
    EXPECT_TRUE(j.is_object() && j.contains("vehicles") && j.contains("alerts"));
    ++events;
  }
  std::cout << events << " stream events in 2 s\n";
  EXPECT_GE(events, 9);  // 5 Hz, the first at once
  EXPECT_LE(events, 12);
  // Closing the stream does not stop the server.
  EXPECT_EQ(Get(monitor->port, "/api/snapshot").status, 200);
  monitor->process->Signal(SIGTERM);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
}

TEST(MonitorHttp, LateStartShowsTheFullPictureWithinOneSecond) {
  TempDir dir;
  Observer bus;
  Subprocess mission({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "pub", "mission", "--linger", "-1",
                      "--wait-match", "0", "--json",
                      R"({"vehicle_id":"uav1","waypoints":[{"x":30,"y":0}],"revision":1})"});
  Subprocess agent({WELLCLEAR_AGENT_EXE, "--config",
                    dir.File("uav1.textproto", AgentConfig(true)).string(), "--domain", Domain()});
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto", TrafficConfig()).string(), "--domain",
                      Domain()});
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config", TrackerConfig(), "--domain", Domain()});
  // Everything is flowing: uav1's states and the obstacle's track.
  ASSERT_TRUE(PollUntil(20s,
                        [&] {
                          bus.Poll();
                          bool obstacle = false;
                          for (const auto& [id, samples] : bus.tracks)
                            obstacle = obstacle || samples.back().external_id.empty();
                          return obstacle && bus.states.count("uav1") != 0;
                        }))
      << Logs(agent) << Logs(traffic) << Logs(tracker);

  const auto spawned = std::chrono::steady_clock::now();
  std::optional<MonitorProcess> monitor = StartMonitor();
  ASSERT_TRUE(monitor) << "the monitor did not start";
  const auto serving = std::chrono::steady_clock::now();
  auto full_picture = [&] {
    const nlohmann::json s = GetJson(monitor->port, "/api/snapshot");
    if (!s.is_object()) return false;
    bool vehicle = false, route = false, track = false, truth = false;
    for (const auto& v : s["vehicles"])
      vehicle = vehicle || (v["vehicle_id"] == "uav1" && v["alive"] == true);
    for (const auto& m : s["missions"]) route = route || m["vehicle_id"] == "uav1";
    track = !s["tracks"].empty();
    for (const auto& t : s["truth"]) truth = truth || t["object_id"] == "obstacle1";
    std::set<std::string> kinds;
    for (const auto& p : s["peers"]) {
      if (p["alive"] == true) kinds.insert(p["kind"].get<std::string>());
    }
    return vehicle && route && track && truth && kinds.count("tracker") && kinds.count("traffic") &&
           kinds.count("agent");
  };
  ASSERT_TRUE(PollUntil(5s, full_picture))
      << GetJson(monitor->port, "/api/snapshot").dump() << Logs(*monitor->process);
  const auto seen = std::chrono::steady_clock::now();
  const double from_start_s = std::chrono::duration<double>(seen - spawned).count();
  const double from_http_s = std::chrono::duration<double>(seen - serving).count();
  std::cout << "late start: full picture " << from_start_s << " s after the monitor was started ("
            << from_http_s << " s after its HTTP server was up)\n";
  RecordProperty("late_start_s", std::to_string(from_start_s));
  EXPECT_LE(from_start_s, 1.0);

  for (Subprocess* p : {monitor->process.get(), &agent, &traffic, &tracker, &mission})
    p->Signal(SIGTERM);
  EXPECT_EQ(monitor->process->Wait(10s), 0) << Logs(*monitor->process);
  for (Subprocess* p : {&agent, &traffic, &tracker, &mission})
    EXPECT_EQ(p->Wait(10s), 0) << Logs(*p);
}

TEST(MonitorHttp, UsageAndConfigErrors) {
  const integration::Completed help =
      integration::RunToCompletion({WELLCLEAR_MONITOR_EXE, "--help"}, 10s);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--http-port"), std::string::npos) << help.out;
  const integration::Completed usage =
      integration::RunToCompletion({WELLCLEAR_MONITOR_EXE, "--config", "x", "--bogus"}, 10s);
  EXPECT_EQ(usage.exit_code, 2) << usage.err;
  TempDir dir;
  const fs::path bad = dir.File("bad.textproto", "cycle_rate_hz: 20\nlook_ahead_s: -1\n");
  const integration::Completed config =
      integration::RunToCompletion({WELLCLEAR_MONITOR_EXE, "--config", bad.string()}, 10s);
  EXPECT_EQ(config.exit_code, 1);
  EXPECT_NE(config.err.find("bad.textproto:2: look_ahead_s: "), std::string::npos) << config.err;
  // A shard (--sectors) with a block that does not parse, or without the
  // config's sectors block.
  const integration::Completed block = integration::RunToCompletion(
      {WELLCLEAR_MONITOR_EXE, "--config", bad.string(), "--sectors", "0:1"}, 10s);
  EXPECT_EQ(block.exit_code, 2) << block.err;
  EXPECT_NE(block.err.find("--sectors: sectors '0:1': missing ','"), std::string::npos)
      << block.err;
  const fs::path plain = dir.File("plain.textproto", "cycle_rate_hz: 20\n");
  const integration::Completed unsectored = integration::RunToCompletion(
      {WELLCLEAR_MONITOR_EXE, "--config", plain.string(), "--sectors", "0:1,0:1"}, 10s);
  EXPECT_EQ(unsectored.exit_code, 1) << unsectored.err;
  EXPECT_NE(unsectored.err.find("plain.textproto: --sectors needs a sectors { side_m: ... } block"),
            std::string::npos)
      << unsectored.err;

  // A port in use: a clear message, exit 1.
  std::optional<MonitorProcess> first = StartMonitor();
  ASSERT_TRUE(first);
  const integration::Completed taken = integration::RunToCompletion(
      {WELLCLEAR_MONITOR_EXE, "--config",
       std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/monitor.textproto", "--domain",
       Domain(), "--http-port", std::to_string(first->port)},
      20s);
  EXPECT_EQ(taken.exit_code, 1);
  EXPECT_NE(taken.err.find("cannot bind 127.0.0.1:" + std::to_string(first->port)),
            std::string::npos)
      << taken.err;
  first->process->Signal(SIGTERM);
  EXPECT_EQ(first->process->Wait(10s), 0);
}

}  // namespace
}  // namespace wellclear::monitor::testing
