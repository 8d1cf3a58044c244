// The dashboard in a real browser: a small demo (two wellclear-agents with
// avoidance switched off, flying to hover points 5.7 m apart — a forced
// conflict that lasts — a radar track from wellclear-topic, the missions
// published as the operator would) and wellclear-monitor on the loopback
// configuration, then Debian's headless Chromium opens the dashboard and the
// test asserts on the DOM it rendered: every vehicle present, the CONFLICT
// row of the pair while the conflict is on, the connection live. A
// screenshot lands in the build folder (dashboard.png).
//
// The map is a canvas, whose labels and fading are in no DOM: a third run
// opens the dashboard through a small same-origin proxy of this test's
// (every request passed on to the monitor as it is) that puts one script in
// front of the page's own. That script sets an altitude band in
// localStorage, as the band's inputs save it, and records each text the
// canvas fills with the globalAlpha it is filled at into a <pre>, which
// --dump-dom then shows: the tracks' altitude labels ("alt ?" for the radar
// track without one, "alt ↓ 500 m" for a descending manned aircraft) and the
// band's fading (out-of-band objects faded, a track of unknown altitude never).
//
// Chromium runs on virtual time (--virtual-time-budget), which does not
// advance while a fetch is pending — an open event stream would hold it
// for ever — so the page is opened with ?transport=poll, the fallback it
// uses when EventSource fails. Every process runs on this binary's own
// domain (WELLCLEAR_TEST_DOMAIN).
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "browser_support.hpp"

namespace wellclear::integration {
namespace {

using browser::DashboardPort;
using browser::FindChromium;
using browser::Publish;
using browser::RunChromium;
using browser::Snapshot;
using bus::testing::Domain;

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

/// An agent that waits (IDLE) for its mission, avoidance switched off.
std::unique_ptr<Subprocess> StartAgent(const TempDir& dir, const std::string& id, double x,
                                       double y, double altitude_m) {
  const fs::path file = dir.path() / (id + ".textproto");
  std::ofstream(file) << "id: \"" << id << "\"\nposition { x: " << x << " y: " << y << " }\n"
                      << "max_speed_mps: 6\ngain_l: 5\nsafety_radius_m: 5\n"
                      << "avoidance_radius_m: 7.5\navoidance_enabled: false\n"
                      << "altitude_m: " << altitude_m
                      << "\nsafety_half_height_m: 10\navoidance_half_height_m: 20\n";
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_AGENT_EXE, "--config", file.string(), "--domain", Domain()});
}

/// Whether the active alerts of `snapshot` hold the pair uav1–uav2 at `level`.
bool HasPairAt(const json& snapshot, const std::string& level) {
  if (!snapshot.is_object() || !snapshot.contains("alerts")) return false;
  for (const json& a : snapshot.at("alerts")) {
    const std::string first = a.value("first_id", "");
    const std::string second = a.value("second_id", "");
    const bool pair =
        (first == "uav1" && second == "uav2") || (first == "uav2" && second == "uav1");
    if (pair && a.value("level", "") == level) return true;
  }
  return false;
}

// Put in front of the dashboard's scripts by the proxy below: the band
// 32–100 m (uav1 at 30 m and the aircraft at 500 m outside it, uav2 at 35 m
// inside), and each canvas text with its globalAlpha, newest draw last.
constexpr const char* kCanvasRecorder = R"(<script>
localStorage.setItem('wellclear.dashboard.altitude-band', JSON.stringify({min: '32', max: '100'}));
(() => {
  const drawn = {};
  const fill = CanvasRenderingContext2D.prototype.fillText;
  CanvasRenderingContext2D.prototype.fillText = function (text, ...rest) {
    drawn[String(text)] = this.globalAlpha;
    return fill.call(this, text, ...rest);
  };
  setInterval(() => {
    let pre = document.getElementById('canvas-texts');
    if (!pre) {
      pre = document.createElement('pre');
      pre.id = 'canvas-texts';
      document.body.appendChild(pre);
    }
    pre.textContent = JSON.stringify(drawn);
  }, 200);
})();
</script>)";

/// The start tag of every element with attribute `name`, e.g. data-vehicle-id.
std::vector<std::string> TagsWith(const std::string& dom, const std::string& name) {
  std::vector<std::string> tags;
  const std::regex tag("<[a-z]+ [^>]*" + name + "=\"[^\"]*\"[^>]*>");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), tag); it != std::sregex_iterator();
       ++it) {
    tags.push_back(it->str());
  }
  return tags;
}

/// Whether one of `tags` carries every one of `attributes` (name="value").
bool AnyTagHas(const std::vector<std::string>& tags, const std::vector<std::string>& attributes) {
  for (const std::string& t : tags) {
    bool all = true;
    for (const std::string& a : attributes) all = all && t.find(a) != std::string::npos;
    if (all) return true;
  }
  return false;
}

TEST(DashboardBrowser, ShowsEveryVehicleAndTheConflictRowDuringAForcedConflict) {
  const std::optional<fs::path> chromium = FindChromium();
  ASSERT_TRUE(chromium.has_value())
      << "chromium is not on PATH: the browser test needs Debian's chromium package "
         "(deploy/install-deps.sh installs it)";

  TempDir dir;
  const fs::path monitor_config = dir.path() / "monitor.textproto";
  // The defaults otherwise.
  std::ofstream(monitor_config) << "service_id: \"monitor\"\nmanned_profile: DO365B\n";
  Subprocess monitor({WELLCLEAR_MONITOR_EXE, "--config", monitor_config.string(), "--domain",
                      Domain(), "--http-port", "0"});
  const std::optional<int> port = DashboardPort(monitor);
  ASSERT_TRUE(port.has_value()) << "no dashboard line in the monitor's log\n" << Logs(monitor);

  // Perpendicular routes that end 5.7 m apart: inside r_s + r_s = 10 m
  // (CONFLICT), clear of the bodies (COLLISION at 1 m); with avoidance off
  // they fly there and hover, so the conflict lasts.
  // On layers 5 m apart (inside h_s + h_s = 20 m: still a conflict).
  auto uav1 = StartAgent(dir, "uav1", -30.0, 0.0, 30.0);
  auto uav2 = StartAgent(dir, "uav2", 0.0, -30.0, 35.0);
  auto mission1 = Publish(
      "mission", R"({"vehicle_id":"uav1","waypoints":[{"x":-4,"y":0}],"revision":1})", "1", "1");
  auto mission2 = Publish(
      "mission", R"({"vehicle_id":"uav2","waypoints":[{"x":0,"y":4}],"revision":1})", "1", "1");
  auto track = Publish("track",
                       R"({"track_id":"radar-7","source":"RADAR","callsign":"BALLOON",)"
                       R"("position":{"x":22,"y":24},"radius_m":6,"status":"CONFIRMED",)"
                       R"("quality":0.9})",
                       "10", "0");
  // A manned aircraft 500 m up, descending: under DO-365B far outside every
  // volume (700 ft at most), so it adds no alert.
  auto aircraft = Publish("track",
                          R"({"track_id":"adsb-9","source":"ADSB","callsign":"N123AB",)"
                          R"("position":{"x":60,"y":40},"radius_m":30,"status":"CONFIRMED",)"
                          R"("quality":1,"has_altitude":true,"altitude_m":500,)"
                          R"("vertical_speed_mps":-2,"altitude_source":"PRESSURE",)"
                          R"("category":"MANNED_AIRCRAFT"})",
                          "10", "0");
  auto logs = [&] {
    return Logs(monitor) + Logs(*uav1) + Logs(*uav2) + Logs(*mission1) + Logs(*mission2) +
           Logs(*track) + Logs(*aircraft);
  };

  // The monitor reports the conflict (the agents take about 5 s to get there).
  httplib::Client http("127.0.0.1", *port);
  http.set_connection_timeout(2s);
  http.set_read_timeout(5s);
  json snapshot;
  const auto deadline = std::chrono::steady_clock::now() + 40s;
  bool conflict = false;
  while (!conflict && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(100ms);
    snapshot = Snapshot(http);
    conflict = HasPairAt(snapshot, "CONFLICT");
  }
  ASSERT_TRUE(conflict) << "no CONFLICT of uav1-uav2 from /api/snapshot within 40 s; last: "
                        << snapshot.dump() << "\n"
                        << logs();

  const std::string url = "http://127.0.0.1:" + std::to_string(*port) + "/?transport=poll";
  const Completed dom = RunChromium(*chromium, dir, "profile-dom", {"--dump-dom"}, url);
  ASSERT_EQ(dom.exit_code, 0) << "chromium --dump-dom failed; stderr:\n" << dom.err;
  const bool still_on = HasPairAt(Snapshot(http), "CONFLICT");

  const std::vector<std::string> vehicles = TagsWith(dom.out, "data-vehicle-id");
  const std::vector<std::string> rows = TagsWith(dom.out, "data-pair");
  for (const std::string id : {"uav1", "uav2"}) {
    EXPECT_TRUE(AnyTagHas(vehicles, {"data-vehicle-id=\"" + id + "\""}))
        << id << " missing from the vehicle list; chromium stderr:\n"
        << dom.err << "\nDOM:\n"
        << dom.out;
  }
  const bool row =
      AnyTagHas(rows,
                {"data-pair=\"uav1|uav2\"", "data-level=\"CONFLICT\"", "data-state=\"active\""}) ||
      AnyTagHas(rows,
                {"data-pair=\"uav2|uav1\"", "data-level=\"CONFLICT\"", "data-state=\"active\""});
  EXPECT_TRUE(still_on) << "the conflict ended while chromium ran\n" << logs();
  EXPECT_TRUE(row) << "no active CONFLICT row for uav1|uav2; chromium stderr:\n"
                   << dom.err << "\nDOM:\n"
                   << dom.out;
  // The third dimension: each vehicle's altitude, the alert's vertical
  // distance and profile, the profile in use against manned traffic.
  EXPECT_NE(dom.out.find("alt 30 m"), std::string::npos) << "no altitude of uav1; DOM:\n"
                                                         << dom.out;
  EXPECT_NE(dom.out.find("alt 35 m"), std::string::npos) << "no altitude of uav2";
  EXPECT_NE(dom.out.find("5.0 m"), std::string::npos) << "no vertical distance of the pair";
  EXPECT_NE(dom.out.find("well clear vs manned: DO-365B"), std::string::npos)
      << "no profile in the header; DOM:\n"
      << dom.out;
  EXPECT_NE(dom.out.find(R"(id="altitude-min")"), std::string::npos) << "no altitude band";
  EXPECT_NE(dom.out.find(R"(id="connection" data-state="live")"), std::string::npos)
      << "the connection indicator is not live; DOM:\n"
      << dom.out;

  // The canvas, through the proxy with the recorder: the track labels' altitude
  // and category, and what the band 32–100 m fades.
  {
    browser::InjectingProxy proxy(*port, kCanvasRecorder);
    ASSERT_GT(proxy.port(), 0) << "the recording proxy could not bind 127.0.0.1";
    const std::string recorded_url =
        "http://127.0.0.1:" + std::to_string(proxy.port()) + "/?transport=poll";
    const Completed canvas =
        RunChromium(*chromium, dir, "profile-canvas", {"--dump-dom"}, recorded_url);
    ASSERT_EQ(canvas.exit_code, 0) << "chromium --dump-dom failed; stderr:\n" << canvas.err;
    const json drawn = browser::PreJson(canvas.out, "canvas-texts");
    ASSERT_TRUE(drawn.is_object()) << "no canvas record; DOM:\n" << canvas.out;
    const auto alpha_of = [&](const std::string& label) -> std::optional<double> {
      if (!drawn.contains(label) || !drawn.at(label).is_number()) return std::nullopt;
      return drawn.at(label).get<double>();
    };
    const auto expect_alpha = [&](const std::string& label, double want) {
      const std::optional<double> got = alpha_of(label);
      ASSERT_TRUE(got.has_value())
          << "\"" << label << "\" not drawn on the map; drawn: " << drawn.dump();
      EXPECT_NEAR(*got, want, 1e-6) << "\"" << label << "\"";
    };
    // Track labels: name, category tag and source, altitude ("alt ?" unknown).
    expect_alpha("BALLOON (radar-7)", 1.0);  // unknown altitude: never faded
    expect_alpha("alt ?", 1.0);
    expect_alpha("N123AB (adsb-9)", 0.3);  // 500 m: outside the band, faded (not hidden)
    expect_alpha("MANNED · ADSB", 0.3);
    expect_alpha("alt ↓ 500 m", 0.3);  // descending faster than 0.5 m/s: the arrow
    // Vehicle labels: uav1 at 30 m below the band, uav2 at 35 m in it.
    expect_alpha("uav1", 0.3);
    expect_alpha("alt 30 m", 0.3);
    expect_alpha("uav2", 1.0);
    expect_alpha("alt 35 m", 1.0);
    // The band says it is on.
    EXPECT_TRUE(std::regex_search(
        canvas.out, std::regex(R"(<form class="altitude-band active" id="altitude-band")")))
        << "the band form is not active; DOM:\n"
        << canvas.out;
    EXPECT_EQ(canvas.out.find(R"(<span id="altitude-band-note" hidden)"), std::string::npos)
        << "the band's note is hidden while a band is set";
  }

  // The screenshot, for people to look at (and for the README).
  const fs::path png = fs::path(WELLCLEAR_BROWSER_OUTPUT_DIR) / "dashboard.png";
  fs::remove(png);
  const Completed shot =
      RunChromium(*chromium, dir, "profile-shot", {"--screenshot=" + png.string()}, url);
  ASSERT_EQ(shot.exit_code, 0) << "chromium --screenshot failed; stderr:\n" << shot.err;
  std::ifstream image(png, std::ios::binary);
  std::string signature(8, '\0');
  image.read(signature.data(), 8);
  EXPECT_EQ(signature, std::string("\x89PNG\r\n\x1a\n", 8)) << png << " is not a PNG";
  EXPECT_GT(fs::file_size(png), 20'000u) << png << " is suspiciously small";
  std::cout << "dashboard screenshot: " << png.string() << "\n";

  for (Subprocess* p :
       {uav1.get(), uav2.get(), mission1.get(), mission2.get(), track.get(), aircraft.get()}) {
    p->Signal(SIGTERM);
  }
  monitor.Signal(SIGTERM);
  EXPECT_EQ(monitor.Wait(10s), 0) << Logs(monitor);
  for (Subprocess* p : {uav1.get(), uav2.get()}) EXPECT_EQ(p->Wait(10s), 0) << Logs(*p);
}

}  // namespace
}  // namespace wellclear::integration
