// The operator's console in a real browser (issue 25). A real
// wellclear-monitor with its history, a real wellclear-record, and this
// test's DDS writers: uav1 flies past track T1 (an alert that begins and
// ends), uav2 hovers beside T2 (an alert that stays). Then headless Chromium:
//   - the history panel lists the BEGIN and END the monitor wrote, the
//     operator acknowledges T2/uav2 from the page (the ACK is in the history
//     and the snapshot), and a click on an entry frames its pair on the map;
//   - the page on its Server-Sent Event stream (not the polling fallback)
//     is live, by the stream;
//   - wellclear-monitor --replay on the recording, seeked from the page to
//     an instant, shows uav1 where `wellclear-replay --print` says the
//     recording had it then.
// Screenshots of the live console and of the replay land in the build
// folder (console-live.png, console-replay.png); tests/browser/
// update_images.sh copies them to docs/images/.
//
// The page runs behind the same-origin proxy of browser_support.hpp with a
// script of this test's in front of the page's own; the script writes what
// it saw into a <pre> that --dump-dom shows.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "../integration/fixtures.hpp"
#include "browser_support.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/writer.hpp"

namespace wellclear::integration {
namespace {

using browser::FindChromium;
using browser::InjectingProxy;
using browser::RunChromium;
using bus::testing::Domain;
using nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// uav1 from x = -30 m along +x at 5 m/s past T1 (0, 4); uav2 at (100, 0)
/// beside T2 (103, 0). 10 Hz until Stop().
class Traffic {
 public:
  Traffic()
      : participant_(bus::testing::TestDomain()), states_(participant_), tracks_(participant_) {}
  ~Traffic() { Stop(); }
  bool WaitForMonitor() { return states_.WaitForReaders(2, 10s) && tracks_.WaitForReaders(2, 10s); }
  void Start() {
    thread_ = std::thread([this] {
      const auto start = std::chrono::steady_clock::now();
      while (!stop_) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const StampNs now = WallClockNowNs();
        (void)states_.Write(Vehicle("uav1", Vec2(-30 + 5 * t, 0), Vec2(5, 0), now));
        (void)states_.Write(Vehicle("uav2", Vec2(100, 0), Vec2(0, 0), now));
        (void)tracks_.Write(Obstacle("T1", Vec2(0, 4), now));
        (void)tracks_.Write(Obstacle("T2", Vec2(103, 0), now));
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  static VehicleState Vehicle(const std::string& id, Vec2 p, Vec2 v, StampNs now) {
    VehicleState s;
    s.vehicle_id = id;
    s.stamp_ns = now;
    s.position = p;
    s.velocity = v;
    s.mode = VehicleMode::kEnRoute;
    s.max_speed_mps = 5;
    s.gain_l = 1;
    s.safety_radius_m = 5;
    s.avoidance_radius_m = 15;
    return s;
  }
  static Track Obstacle(const std::string& id, Vec2 p, StampNs now) {
    Track t;
    t.track_id = id;
    t.stamp_ns = now;
    t.position = p;
    t.radius_m = 2;
    t.status = TrackStatus::kConfirmed;
    t.quality = 1;
    return t;
  }
  bus::Participant participant_;
  bus::Writer<VehicleState> states_;
  bus::Writer<Track> tracks_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::set<std::string> HistoryKinds(httplib::Client& http, const std::string& pair_member) {
  std::set<std::string> kinds;
  const httplib::Result r = http.Get("/api/history?id=" + pair_member);
  if (!r || r->status != 200) return kinds;
  const json j = json::parse(r->body, nullptr, false);
  if (!j.contains("events")) return kinds;
  for (const json& e : j["events"]) {
    kinds.insert(
        e["event"].get<std::string>() +
        (e.contains("acknowledged_by") ? ":" + e["acknowledged_by"].get<std::string>() : ""));
  }
  return kinds;
}

void ExpectPng(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  std::ifstream image(png, std::ios::binary);
  std::string signature(8, '\0');
  image.read(signature.data(), 8);
  EXPECT_EQ(signature, std::string("\x89PNG\r\n\x1a\n", 8)) << png << " is not a PNG";
  EXPECT_GT(fs::file_size(png), 20'000U) << png << " is suspiciously small";
}

// The page at `port` shot into the build folder as `name`, checked a PNG.
void Screenshot(const fs::path& chromium, const TempDir& dir, const std::string& name, int port) {
  const fs::path png = fs::path(WELLCLEAR_BROWSER_OUTPUT_DIR) / name;
  fs::remove(png);
  const Completed shot =
      RunChromium(chromium, dir, "profile-" + name, {"--screenshot=" + png.string()},
                  "http://127.0.0.1:" + std::to_string(port) + "/?transport=poll");
  EXPECT_EQ(shot.exit_code, 0) << shot.err;
  ExpectPng(png);
}

// The history panel's rows and the acknowledgement of T2/uav2 by
// "browser-op", from the page.
constexpr const char* kHistoryScript = R"(<script>
window.addEventListener('wellclear-snapshot', (e) => { window.lastSnapshot = e.detail; });
window.addEventListener('load', () => {
  const out = { rows: [], clicked: false };
  const timer = setInterval(() => {
    const rows = Array.from(document.querySelectorAll('#history-rows tr')).map((tr) => tr.textContent);
    const button = document.querySelector('#history-active button.ack[data-first="T2"]');
    if (rows.length >= 2 && button && !out.clicked) {
      const who = document.getElementById('history-operator');
      who.value = 'browser-op';
      who.dispatchEvent(new Event('change'));
      button.click();
      out.clicked = true;
      out.rows = rows;
    }
    if (out.clicked && !out.focused &&
        document.getElementById('history-status').textContent.includes('acknowledged')) {
      out.status = document.getElementById('history-status').textContent;
      // An entry clicked: the map frames its pair.
      out.before = window.wellclearView();
      const row = Array.from(document.querySelectorAll('#history-rows tr'))
        .find((tr) => tr.textContent.includes('BEGINT1 / uav1'));
      row.click();
      out.focused = true;
      return;
    }
    if (out.focused) {
      clearInterval(timer);
      out.after = window.wellclearView();
      const s = window.lastSnapshot;
      out.uav1 = s.vehicles.find((v) => v.vehicle_id === 'uav1').position;
      out.t1 = s.tracks.find((t) => t.track_id === 'T1').position;
      out.selected = document.querySelectorAll('#history-rows tr.selected').length;
      const pre = document.createElement('pre');
      pre.id = 'console-result';
      pre.textContent = JSON.stringify(out);
      document.body.appendChild(pre);
    }
  }, 100);
});
</script>)";

// Seeks the replay to SEEK_NS, paused, and records uav1 at that instant.
std::string ReplayScript(StampNs seek_ns) {
  return R"(<script>
window.addEventListener('wellclear-snapshot', (e) => {
  const s = e.detail;
  if (!s.replay || window.seekAsked) {
    if (s.replay && s.replay.position_ns === )" +
         std::to_string(seek_ns) + R"( && !s.replay.playing && !window.recorded) {
      window.recorded = true;
      const pre = document.createElement('pre');
      pre.id = 'replay-result';
      pre.textContent = JSON.stringify({ replay: s.replay, vehicles: s.vehicles.map((v) => ({ id: v.vehicle_id, position: v.position, stamp_ns: v.stamp_ns })), alerts: s.alerts.length });
      document.body.appendChild(pre);
    }
    return;
  }
  window.seekAsked = true;
  window.wellclearReplay.control({ play: '0', seek: ')" +
         std::to_string(seek_ns) + R"(' });
});
</script>)";
}

TEST(Console, HistoryAcknowledgementStreamAndReplay) {
  const std::optional<fs::path> chromium = FindChromium();
  ASSERT_TRUE(chromium) << "chromium not on PATH (deploy/install-deps.sh installs it)";
  const TempDir dir("console_browser");
  const std::string db = dir.Path("alerts.sqlite");
  const std::string recording = dir.Path("console.wcr");
  Subprocess monitor({WELLCLEAR_MONITOR_EXE, "--config",
                      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/monitor.textproto",
                      "--domain", Domain(), "--http-port", "0", "--history", db});
  const std::optional<int> port = browser::DashboardPort(monitor);
  ASSERT_TRUE(port) << Logs(monitor);
  Subprocess recorder({WELLCLEAR_RECORD_EXE, "--out", recording, "--domain", Domain()});
  Traffic traffic;
  ASSERT_TRUE(traffic.WaitForMonitor()) << "monitor and recorder did not match";
  traffic.Start();

  httplib::Client http("127.0.0.1", *port);
  http.set_read_timeout(5, 0);
  // uav1 passes T1 within 12 s: its alert begins and ends.
  ASSERT_TRUE(PollUntil(30s, [&] {
    const std::set<std::string> k = HistoryKinds(http, "T1");
    return k.count("BEGIN") == 1 && k.count("END") == 1;
  })) << Logs(monitor);

  {
    const InjectingProxy proxy(*port, kHistoryScript);
    const Completed dom = RunChromium(*chromium, dir, "profile-history", {"--dump-dom"},
                                      proxy.Url("?transport=poll"), 8000);
    ASSERT_EQ(dom.exit_code, 0) << dom.err;
    const json result = browser::PreJson(dom.out, "console-result");
    ASSERT_TRUE(result.is_object()) << "no result; DOM:\n" << dom.out.substr(0, 4000);
    std::string rows;
    for (const json& r : result["rows"]) rows += r.get<std::string>() + "\n";
    EXPECT_NE(rows.find("BEGINT1 / uav1"), std::string::npos) << rows;
    EXPECT_NE(rows.find("ENDT1 / uav1"), std::string::npos) << rows;
    EXPECT_NE(result["status"].get<std::string>().find("acknowledged T2 / uav2 by browser-op"),
              std::string::npos)
        << result.dump();
    // The entry clicked: selected, and the map framed on T1 and uav1 (away
    // from uav2 and T2 at 100 m, which the whole view held).
    EXPECT_EQ(result["selected"], 1) << result.dump();
    const double x = result["after"]["x"].get<double>();
    const double t1 = result["t1"]["x"].get<double>();
    const double uav1 = result["uav1"]["x"].get<double>();
    EXPECT_GE(x, std::min(t1, uav1) - 1) << result.dump();
    EXPECT_LE(x, std::max(t1, uav1) + 1) << result.dump();
    EXPECT_GT(result["after"]["scale"].get<double>(), result["before"]["scale"].get<double>())
        << result.dump();
  }
  EXPECT_TRUE(PollUntil(5s, [&] { return HistoryKinds(http, "T2").count("ACK:browser-op") == 1; }));
  const json snapshot = browser::Snapshot(http);
  bool acknowledged = false;
  for (const json& a : snapshot["alerts"]) {
    acknowledged |= a["first_id"] == "T2" && a.value("acknowledged_by", "") == "browser-op";
  }
  EXPECT_TRUE(acknowledged) << snapshot["alerts"].dump();

  {
    // The stream: no ?transport=poll and no virtual time (an open stream
    // would hold it), straight from the monitor (a proxy would buffer the
    // stream); Chromium stops the page after 15 s (5 s flaked once under a loaded full run: still
    // connecting). "live" on the stream needs an event less than 2 s old delivered by the
    // EventSource.
    const Completed dom =
        RunChromium(*chromium, dir, "profile-stream", {"--timeout=15000", "--dump-dom"},
                    "http://127.0.0.1:" + std::to_string(*port) + "/", 0);
    ASSERT_EQ(dom.exit_code, 0) << dom.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        dom.out, m,
        std::regex(
            R"re(<div class="connection" id="connection" data-state="([a-z]+)" title="([^"]*)")re")))
        << dom.out.substr(0, 4000);
    EXPECT_EQ(m[1].str(), "live") << m[0].str();
    EXPECT_EQ(m[2].str().rfind("Server-Sent Events, last event ", 0), 0U) << m[0].str();
    EXPECT_NE(dom.out.find("uav1"), std::string::npos);
  }

  Screenshot(*chromium, dir, "console-live.png", *port);

  traffic.Stop();
  recorder.Signal(SIGINT);
  ASSERT_EQ(recorder.Wait(10s), 0) << Logs(recorder);
  monitor.Signal(SIGINT);
  EXPECT_EQ(monitor.Wait(10s), 0) << Logs(monitor);

  // The replay: seek to 7 s into the recording from the page.
  Subprocess replay({WELLCLEAR_MONITOR_EXE, "--config",
                     std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/monitor.textproto",
                     "--http-port", "0", "--history", "", "--replay", recording});
  const std::optional<int> replay_port = browser::DashboardPort(replay);
  ASSERT_TRUE(replay_port) << Logs(replay);
  httplib::Client replay_http("127.0.0.1", *replay_port);
  const json state = json::parse(replay_http.Get("/api/replay")->body);
  const StampNs seek_ns = state["start_ns"].get<StampNs>() + 7'000'000'000;
  {
    const InjectingProxy proxy(*replay_port, ReplayScript(seek_ns));
    const Completed dom = RunChromium(*chromium, dir, "profile-replay", {"--dump-dom"},
                                      proxy.Url("?transport=poll"), 6000);
    ASSERT_EQ(dom.exit_code, 0) << dom.err;
    const json result = browser::PreJson(dom.out, "replay-result");
    ASSERT_TRUE(result.is_object()) << "no result; DOM:\n" << dom.out.substr(0, 4000);
    // What the recording had: uav1's last state received by the instant.
    const Completed print = RunToCompletion(
        {WELLCLEAR_REPLAY_EXE, "--print", "--topics", "vehicle_state", recording}, 30s);
    ASSERT_EQ(print.exit_code, 0) << print.err;
    json expected;
    std::istringstream lines(print.out);
    for (std::string line; std::getline(lines, line);) {
      const json e = json::parse(line);
      if (e["receive_time_ns"].get<StampNs>() > seek_ns) break;
      if (e["sample"]["vehicle_id"] == "uav1") expected = e["sample"];
    }
    ASSERT_TRUE(expected.is_object()) << "uav1 not in the recording before the instant";
    json shown;
    for (const json& v : result["vehicles"]) {
      if (v["id"] == "uav1") shown = v;
    }
    ASSERT_TRUE(shown.is_object()) << result.dump();
    // The page's numbers are doubles: a stamp of 1.8e18 ns to 256 ns.
    EXPECT_NEAR(shown["stamp_ns"].get<double>(), expected["stamp_ns"].get<double>(), 1024)
        << result.dump();
    EXPECT_DOUBLE_EQ(shown["position"]["x"].get<double>(), expected["position"]["x"].get<double>());
    EXPECT_DOUBLE_EQ(shown["position"]["y"].get<double>(), expected["position"]["y"].get<double>());
    // 7 s in, uav1 is near x = 5 m: still in its alert with T1.
    EXPECT_GE(result["alerts"].get<int>(), 1) << result.dump();
  }
  Screenshot(*chromium, dir, "console-replay.png", *replay_port);
  replay.Signal(SIGINT);
  EXPECT_EQ(replay.Wait(10s), 0) << Logs(replay);
}

}  // namespace
}  // namespace wellclear::integration
