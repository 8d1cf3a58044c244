// The dashboard's map in a real browser (issue 25: a readable map, track
// provenance, attention): 20 vehicles published by wellclear-topic in a
// 50 m square, two of them 3 m apart (a CONFLICT that lasts: they do not
// move), a flock of five radar tracks packed within 6 m, an ADS-B aircraft,
// and wellclear-monitor configured with an origin and a tile template that
// points at a tile server of this test's (127.0.0.1, a generated PNG, every
// request recorded). Headless Chromium opens the dashboard through a proxy
// that puts a driver script in front of the page's own; the driver reads
// window.wellclearLabels(), clicks the aircraft, moves, wheels and drags the
// mouse on the canvas and double-clicks it, reading the cursor readout after
// each, and writes what it saw into a <pre> of the dumped DOM:
//   - the label boxes do not overlap (pairwise), the alert pair's are there;
//   - the flock is one cluster "×5", a click on it zooms in and it falls apart;
//   - the details panel shows the aircraft's source, identity and ages;
//   - the cursor's x/y follow the wheel (the point under it stays put) and
//     the drag (the view moves by the pixels dragged), its latitude/longitude
//     match GeographicLib's local tangent plane (libs/geo) within 0.3 m;
//   - a double click fits all again; the tab title counts the alerts; the
//     sound switch starts muted;
//   - the tiles requested are the ones under the map.
// Then one screenshot per view into the build folder (map-*.png;
// tests/browser/update_images.sh copies them to docs/images/).
#include <array>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <gtest/gtest.h>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "browser_support.hpp"
// httplib's <resolv.h> defines _res, a name Eigen (under libs/geo) uses.
#undef _res
#include "wellclear/geo/local_frame.hpp"

namespace wellclear::integration {
namespace {

using namespace std::chrono_literals;
using browser::DashboardPort;
using browser::FindChromium;
using browser::InjectingProxy;
using browser::Publish;
using browser::RunChromium;
using browser::Snapshot;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kOriginLat = 47.3977;
constexpr double kOriginLon = 8.5456;

// ------------------------------------------------------------ a PNG tile

std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (const unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void PutU32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((v >> shift) & 0xff));
}

void Chunk(std::string& png, const std::string& type, const std::string& data) {
  PutU32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  png += body;
  PutU32(png, Crc32(body));
}

/// A 256 × 256 RGBA PNG: a pale green tile with a darker border, in stored
/// (uncompressed) deflate blocks, so that the test needs no zlib.
std::string TilePng() {
  constexpr int kSide = 256;
  std::string raw;
  for (int y = 0; y < kSide; ++y) {
    raw.push_back('\0');  // filter: none
    for (int x = 0; x < kSide; ++x) {
      const bool border = x < 2 || y < 2 || x >= kSide - 2 || y >= kSide - 2;
      raw += border ? std::string("\x8a\xa8\x8a\xff", 4) : std::string("\xdf\xee\xd9\xff", 4);
    }
  }
  std::string z = "\x78\x01";
  std::uint32_t a = 1, b = 0;
  for (const unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (std::size_t at = 0; at < raw.size(); at += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    z.push_back(at + n == raw.size() ? '\x01' : '\x00');
    z.push_back(static_cast<char>(n & 0xff));
    z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff));
    z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z += raw.substr(at, n);
  }
  PutU32(z, (b << 16) | a);
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  PutU32(header, kSide);
  PutU32(header, kSide);
  header += std::string("\x08\x06\x00\x00\x00", 5);  // 8 bit, RGBA
  Chunk(png, "IHDR", header);
  Chunk(png, "IDAT", z);
  Chunk(png, "IEND", "");
  return png;
}

/// Serves TilePng() at /Z/X/Y.png on 127.0.0.1 and records each path asked.
class TileServer {
 public:
  TileServer() : png_(TilePng()) {
    http_.server().Get(R"(/(\d+)/(\d+)/(\d+)\.png)",
                       [this](const httplib::Request& req, httplib::Response& res) {
                         {
                           const std::lock_guard lock(mutex_);
                           paths_.push_back(req.path);
                         }
                         res.set_content(png_, "image/png");
                       });
    http_.Start();
  }
  [[nodiscard]] int port() const { return http_.port(); }
  std::vector<std::string> paths() {
    const std::lock_guard lock(mutex_);
    return paths_;
  }

 private:
  std::string png_;
  std::mutex mutex_;
  std::vector<std::string> paths_;
  browser::LocalServer http_;  // last: stopped before the rest goes
};

// ------------------------------------------------------------ the driver

// Put in front of the page by the proxy. ?scenario=check runs every step and
// records it in <pre id="map-test">; labels, details and cluster set up the
// view of a screenshot.
constexpr const char* kDriver = R"(<script>
(() => {
  const scenario = new URLSearchParams(location.search).get('scenario') || 'check';
  const out = { scenario, steps: [] };
  const write = () => {
    let pre = document.getElementById('map-test');
    if (!pre) {
      pre = document.createElement('pre');
      pre.id = 'map-test';
      pre.style.display = 'none';
      document.body.appendChild(pre);
    }
    pre.textContent = JSON.stringify(out);
  };
  const canvas = () => document.getElementById('map');
  const fire = (type, sx, sy, extra) => {
    const r = canvas().getBoundingClientRect();
    const init = Object.assign({ bubbles: true, cancelable: true, pointerId: 1, button: 0,
                                 clientX: r.left + sx, clientY: r.top + sy }, extra || {});
    const e = type === 'wheel' ? new WheelEvent(type, init)
      : type === 'dblclick' ? new MouseEvent(type, init) : new PointerEvent(type, init);
    canvas().dispatchEvent(e);
  };
  const cursor = (sx, sy) => { fire('pointermove', sx, sy); return document.getElementById('cursor').textContent; };
  const click = (sx, sy) => { fire('pointerdown', sx, sy); fire('pointerup', sx, sy); };
  const wait = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
  const ready = () => window.wellclearLabels &&
    document.querySelectorAll('[data-vehicle-id]').length >= 20 &&
    document.querySelector('tr.alert.active[data-level="CONFLICT"]') &&
    window.wellclearLabels().some((l) => l.kind === 'cluster');
  const clusterCentre = () => {
    const c = window.wellclearLabels().find((l) => l.kind === 'cluster');
    return c ? [c.x + c.w / 2, c.y + c.h / 2] : null;
  };
  const clickAircraft = async () => {
    const [sx, sy] = window.wellclearToScreen(60, -40);
    click(sx, sy);
    await wait(300);
  };
  async function run() {
    write();
    for (let tries = 0; !ready(); ++tries) {
      if (tries > 40) {
        out.error = 'not ready: ' + document.querySelectorAll('[data-vehicle-id]').length +
          ' vehicles, labels ' + JSON.stringify(window.wellclearLabels && window.wellclearLabels());
        write();
        return;
      }
      await wait(100);
    }
    out.labels = window.wellclearLabels();
    out.view0 = window.wellclearView();
    out.title = document.title;
    write();
    if (scenario !== 'check') {
      // Headless Chromium composites a frame only when one is asked for:
      // ask for every one, so that the screenshot shows the canvas as it is.
      const tick = () => requestAnimationFrame(tick);
      tick();
    }
    if (scenario !== 'check') {
      cursor(out.view0.width / 2 + 40, out.view0.height / 2 + 60);
      if (scenario === 'details') await clickAircraft();
      if (scenario === 'cluster') click(...clusterCentre());
      // Virtual time waits for fetches, not for images: until every tile
      // asked for has come, fetch (real round trips), then let the next
      // snapshot draw them.
      for (let tries = 0; tries < 50; ++tries) {
        const t = window.wellclearTiles();
        if (t.requested > 0 && t.loaded + t.failed >= t.requested) break;
        await fetch('api/config', { cache: 'no-store' });
      }
      await wait(1200);
      return;
    }
    await wait(1200);
    out.tiles0 = window.wellclearTiles();
    // Provenance.
    await clickAircraft();
    const panel = document.getElementById('details');
    const field = (name) => {
      const td = document.querySelector('#details-body tr[data-field="' + name + '"] td');
      return td ? td.textContent : null;
    };
    out.details = { hidden: panel.hidden, kind: panel.dataset.kind, id: panel.dataset.id,
                    source: field('source'), external_id: field('external id'),
                    callsign: field('callsign'), quality: field('quality'), age: field('age'),
                    last_plot: field('last plot') };
    // The wheel, 100 px right of the centre.
    const v = window.wellclearView();
    const cx = v.width / 2;
    const cy = v.height / 2;
    out.zoom = { before: cursor(cx + 100, cy) };
    fire('wheel', cx + 100, cy, { deltaY: -400, deltaMode: 0 });
    await wait(200);
    out.zoom.after = cursor(cx + 100, cy);
    out.zoom.view = window.wellclearView();
    // A drag of 120 px right and 60 px down from the centre.
    out.pan = { before: cursor(cx, cy) };
    fire('pointerdown', cx, cy);
    fire('pointermove', cx + 120, cy + 60);
    fire('pointerup', cx + 120, cy + 60);
    await wait(200);
    out.pan.after = cursor(cx, cy);
    out.pan.view = window.wellclearView();
    write();
    // Fit all again.
    fire('dblclick', cx, cy);
    await wait(1200);
    out.refit = window.wellclearView();
    // Sound: muted until switched on.
    out.sound0 = window.wellclearAttention();
    document.getElementById('sound-toggle').click();
    out.sound1 = window.wellclearAttention();
    out.sound1.pressed = document.getElementById('sound-toggle').getAttribute('aria-pressed');
    // The cluster: a click zooms in on it.
    await wait(300);
    out.cluster_centre = clusterCentre();
    click(...out.cluster_centre);
    // (headless Chromium may skip animation frames: the next snapshot, 1 s, redraws)
    await wait(1200);
    out.after_cluster = window.wellclearLabels();
    out.tiles = window.wellclearTiles();
    out.cluster_view = window.wellclearView();
    write();
  }
  window.addEventListener('DOMContentLoaded', () => { run().catch((e) => { out.error = String(e); write(); }); });
})();
</script>)";

// ------------------------------------------------------------ helpers

struct Box {
  std::string id, kind;
  double x, y, w, h;
};

std::vector<Box> Boxes(const json& labels) {
  std::vector<Box> boxes;
  for (const json& l : labels) {
    boxes.push_back({l.value("id", ""), l.value("kind", ""), l.value("x", 0.0), l.value("y", 0.0),
                     l.value("w", 0.0), l.value("h", 0.0)});
  }
  return boxes;
}

bool Overlap(const Box& a, const Box& b) {
  constexpr double kEps = 0.01;
  return std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x) > kEps &&
         std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y) > kEps;
}

bool HasLabel(const std::vector<Box>& boxes, const std::string& id) {
  return std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) { return b.id == id; });
}

int CountKind(const std::vector<Box>& boxes, const std::string& kind) {
  return static_cast<int>(
      std::count_if(boxes.begin(), boxes.end(), [&](const Box& b) { return b.kind == kind; }));
}

/// The cursor readout "x 1.2 m, y -3.4 m · 47.397700° N, 8.545600° E".
struct Cursor {
  double x = NAN, y = NAN, lat = NAN, lon = NAN;
};

Cursor ParseCursor(const std::string& text) {
  std::smatch m;
  Cursor c;
  if (!std::regex_search(text, m,
                         std::regex(R"(x (-?[0-9.]+) m, y (-?[0-9.]+) m · ([0-9.]+)° ([NS]), )"
                                    R"(([0-9.]+)° ([EW]))"))) {
    return c;
  }
  c.x = std::stod(m[1].str());
  c.y = std::stod(m[2].str());
  c.lat = std::stod(m[3].str()) * (m[4].str() == "S" ? -1 : 1);
  c.lon = std::stod(m[5].str()) * (m[6].str() == "W" ? -1 : 1);
  return c;
}

bool HasConflict(const json& snapshot) {
  if (!snapshot.is_object() || !snapshot.contains("alerts")) return false;
  for (const json& a : snapshot.at("alerts")) {
    if (a.value("first_id", "") == "uav-a" && a.value("second_id", "") == "uav-b" &&
        a.value("level", "") == "CONFLICT") {
      return true;
    }
  }
  return false;
}

std::string VehicleSample(const std::string& id, double x, double y) {
  return json{{"vehicle_id", id},     {"position", {{"x", x}, {"y", y}}},
              {"max_speed_mps", 5},   {"gain_l", 2},
              {"safety_radius_m", 2}, {"avoidance_radius_m", 3},
              {"mode", "ARRIVED"}}
      .dump();
}

std::string TrackSample(const std::string& id, double x, double y, const std::string& extra) {
  return R"({"track_id":")" + id + R"(","position":{"x":)" + std::to_string(x) + R"(,"y":)" +
         std::to_string(y) + R"(},"radius_m":1.5,"status":"CONFIRMED")" + extra + "}";
}

TEST(DashboardMapBrowser, PlacesLabelsClearOfEachOtherAndShowsProvenance) {
  const std::optional<fs::path> chromium = FindChromium();
  ASSERT_TRUE(chromium.has_value()) << "chromium is not on PATH (deploy/install-deps.sh)";

  TileServer tiles;
  ASSERT_GT(tiles.port(), 0);
  TempDir dir;
  const fs::path monitor_config = dir.path() / "monitor.textproto";
  std::ofstream(monitor_config) << "service_id: \"monitor\"\n"
                                << "dashboard { origin { latitude_deg: " << kOriginLat
                                << " longitude_deg: " << kOriginLon << " height_m: 400 }\n"
                                << "  tiles_url: \"http://127.0.0.1:" << tiles.port()
                                << "/{z}/{x}/{y}.png\" }\n";
  Subprocess monitor({WELLCLEAR_MONITOR_EXE, "--config", monitor_config.string(), "--domain",
                      bus::testing::Domain(), "--http-port", "0"});
  const std::optional<int> port = DashboardPort(monitor);
  ASSERT_TRUE(port.has_value()) << "no dashboard line in the monitor's log\n" << Logs(monitor);

  // 18 vehicles on a 5 × 4 grid over the 50 m square (12.5 m by 16.7 m:
  // clear, r_s 2 m and r_a 3 m), and uav-a and uav-b 3 m apart (CONFLICT).
  std::vector<std::unique_ptr<Subprocess>> publishers;
  int n = 0;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 5; ++i) {
      if (j == 1 && i == 2) continue;
      if (j == 2 && i == 2) continue;
      const std::string id = "uav" + std::to_string(++n);
      publishers.push_back(Publish(
          "vehicle_state", VehicleSample(id, -25 + 12.5 * i, -25 + 50.0 / 3 * j), "5", "0"));
    }
  }
  publishers.push_back(
      Publish("vehicle_state", VehicleSample("uav-a", 0, -25 + 50.0 / 3), "5", "0"));
  publishers.push_back(
      Publish("vehicle_state", VehicleSample("uav-b", 3, -25 + 50.0 / 3), "5", "0"));
  // A flock of five radar tracks within 6 m, and an aircraft over ADS-B.
  for (int k = 0; k < 5; ++k) {
    publishers.push_back(
        Publish("track",
                TrackSample("T" + std::to_string(k + 1), 80 + 1.5 * k, 60 + (k % 2) * 1.5,
                            R"(,"source":"RADAR","quality":0.7)"),
                "5", "0"));
  }
  publishers.push_back(Publish(
      "track",
      TrackSample("A1", 60, -40,
                  R"(,"source":"ADSB","external_id":"4b1805","callsign":"SWR12","quality":0.95,)"
                  R"("category":"MANNED_AIRCRAFT","has_altitude":true,"altitude_m":300,)"
                  R"("altitude_source":"PRESSURE")"),
      "5", "0"));
  auto logs = [&] {
    std::string all = Logs(monitor);
    for (const auto& p : publishers) all += Logs(*p);
    return all;
  };

  httplib::Client http("127.0.0.1", *port);
  http.set_connection_timeout(2s);
  http.set_read_timeout(5s);
  json snapshot;
  bool ready = false;
  const auto deadline = std::chrono::steady_clock::now() + 40s;
  while (!ready && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(200ms);
    snapshot = Snapshot(http);
    ready = HasConflict(snapshot) && snapshot.at("vehicles").size() == 20 &&
            snapshot.at("tracks").size() == 6;
  }
  ASSERT_TRUE(ready) << "no 20 vehicles, 6 tracks and the CONFLICT uav-a/uav-b within 40 s; last: "
                     << snapshot.dump() << "\n"
                     << logs();
  const std::size_t alerts = snapshot.at("alerts").size();

  InjectingProxy proxy(*port, kDriver);
  ASSERT_GT(proxy.port(), 0);
  const Completed run = RunChromium(*chromium, dir, "profile-check", {"--dump-dom"},
                                    proxy.Url("?transport=poll&scenario=check"), 9000);
  ASSERT_EQ(run.exit_code, 0) << "chromium failed; stderr:\n" << run.err;
  const json out = browser::PreJson(run.out, "map-test");
  ASSERT_TRUE(out.is_object()) << "no driver record; DOM:\n" << run.out;
  ASSERT_FALSE(out.contains("error")) << out.dump() << "\nDOM:\n" << run.out;

  // Labels: none overlaps another; both of the alert pair are there.
  const std::vector<Box> boxes = Boxes(out.at("labels"));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t k = i + 1; k < boxes.size(); ++k) {
      EXPECT_FALSE(Overlap(boxes[i], boxes[k]))
          << boxes[i].id << " and " << boxes[k].id << " overlap: " << out.at("labels").dump();
    }
  }
  EXPECT_TRUE(HasLabel(boxes, "uav-a")) << out.at("labels").dump();
  EXPECT_TRUE(HasLabel(boxes, "uav-b")) << out.at("labels").dump();
  const int vehicle_labels = CountKind(boxes, "vehicle");
  EXPECT_GE(vehicle_labels, 10) << "most vehicles should keep a label: " << out.at("labels").dump();
  std::cout << "vehicle labels placed: " << vehicle_labels << " of 20, boxes " << boxes.size()
            << "\n";
  // The flock: one cluster of five, no label of its own tracks.
  EXPECT_EQ(CountKind(boxes, "cluster"), 1) << out.at("labels").dump();
  for (const std::string id : {"T1", "T2", "T3", "T4", "T5"}) EXPECT_FALSE(HasLabel(boxes, id));
  EXPECT_TRUE(HasLabel(boxes, "A1")) << out.at("labels").dump();

  // Attention: the title counts the alerts; sound muted until switched on.
  EXPECT_EQ(out.value("title", ""), "(" + std::to_string(alerts) + ") wellclear — live conflicts");
  EXPECT_NE(run.out.find("<title>(" + std::to_string(alerts) + ") wellclear"), std::string::npos);
  EXPECT_EQ(out.at("sound0").value("sound", true), false);
  EXPECT_EQ(out.at("sound1").value("sound", false), true);
  EXPECT_EQ(out.at("sound1").value("pressed", ""), "true");

  // Provenance of the aircraft.
  const json& details = out.at("details");
  EXPECT_EQ(details.value("hidden", true), false) << details.dump();
  EXPECT_EQ(details.value("kind", ""), "track");
  EXPECT_EQ(details.value("id", ""), "A1");
  EXPECT_EQ(details.value("source", ""), "ADSB");
  EXPECT_EQ(details.value("external_id", ""), "4b1805");
  EXPECT_EQ(details.value("callsign", ""), "SWR12");
  EXPECT_EQ(details.value("quality", ""), "95 %");
  EXPECT_TRUE(std::regex_match(details.value("age", ""), std::regex(R"([0-9.]+ s ago)")))
      << details.dump();
  EXPECT_EQ(details.value("last_plot", ""), "none") << "wellclear-topic's track has no plot";
  EXPECT_NE(run.out.find(R"(<tr data-field="source")"), std::string::npos);

  // The wheel: the point under the cursor stays put, the scale grows by e^(400·0.0015).
  const geo::LocalFrame frame({kOriginLat, kOriginLon, 400});
  const auto expect_geo = [&](const Cursor& c, const std::string& what) {
    const geo::Geodetic g = frame.ToGeodetic({c.x, c.y, 0});
    EXPECT_NEAR(c.lat, g.latitude_deg, 3e-6) << what;
    EXPECT_NEAR(c.lon, g.longitude_deg, 4e-6) << what;
  };
  const Cursor z0 = ParseCursor(out.at("zoom").value("before", ""));
  const Cursor z1 = ParseCursor(out.at("zoom").value("after", ""));
  ASSERT_FALSE(std::isnan(z0.x)) << out.at("zoom").dump();
  ASSERT_FALSE(std::isnan(z1.x)) << out.at("zoom").dump();
  EXPECT_NEAR(z1.x, z0.x, 0.11);
  EXPECT_NEAR(z1.y, z0.y, 0.11);
  const double scale0 = out.at("view0").value("scale", 0.0);
  const double scale1 = out.at("zoom").at("view").value("scale", 0.0);
  EXPECT_NEAR(scale1 / scale0, std::exp(0.6), 1e-6);
  expect_geo(z0, "cursor before the wheel");
  // The drag: the point at the centre moved by the pixels dragged.
  const Cursor p0 = ParseCursor(out.at("pan").value("before", ""));
  const Cursor p1 = ParseCursor(out.at("pan").value("after", ""));
  ASSERT_FALSE(std::isnan(p0.x)) << out.at("pan").dump();
  ASSERT_FALSE(std::isnan(p1.x)) << out.at("pan").dump();
  EXPECT_NEAR(p1.x - p0.x, -120 / scale1, 0.11);
  EXPECT_NEAR(p1.y - p0.y, 60 / scale1, 0.11);
  EXPECT_GT(std::abs(p1.x - p0.x), 1.0) << "the drag did not move the view";
  expect_geo(p1, "cursor after the drag");
  EXPECT_EQ(out.at("pan").at("view").value("auto_fit", true), false);
  // A double click fits all again.
  EXPECT_EQ(out.at("refit").value("auto_fit", false), true);
  EXPECT_NEAR(out.at("refit").value("scale", 0.0), scale0, scale0 * 0.05);
  // A click on the cluster zooms in: no cluster, the flock's labels.
  const std::vector<Box> after = Boxes(out.at("after_cluster"));
  EXPECT_EQ(CountKind(after, "cluster"), 0) << out.at("after_cluster").dump();
  EXPECT_GT(out.at("cluster_view").value("scale", 0.0), 2 * scale0);
  EXPECT_GE(CountKind(after, "track"), 3) << out.at("after_cluster").dump();

  // Tiles: requested at the zoom of the view, the origin's tile among them.
  const std::vector<std::string> paths = tiles.paths();
  ASSERT_FALSE(paths.empty()) << "no tile requested";
  std::set<std::string> asked(paths.begin(), paths.end());
  std::smatch m;
  ASSERT_TRUE(std::regex_match(paths.front(), m, std::regex(R"(/(\d+)/(\d+)/(\d+)\.png)")));
  const int z = std::stoi(m[1].str());
  EXPECT_GE(z, 16) << "a zoom for a view of about 150 m";
  EXPECT_LE(z, 19);
  const double tiles_across = std::pow(2.0, z);
  const double lat = kOriginLat * M_PI / 180;
  const int ox = static_cast<int>(std::floor((kOriginLon + 180) / 360 * tiles_across));
  const int oy = static_cast<int>(
      std::floor((1 - std::log(std::tan(lat) + 1 / std::cos(lat)) / M_PI) / 2 * tiles_across));
  const std::string origin_tile =
      "/" + std::to_string(z) + "/" + std::to_string(ox) + "/" + std::to_string(oy) + ".png";
  EXPECT_TRUE(asked.count(origin_tile))
      << "the origin's tile " << origin_tile << " not among " << json(paths).dump();
  EXPECT_LE(asked.size(), 80u);
  // ... decoded (the PNG is valid) and drawn, in the first view and after.
  EXPECT_GT(out.at("tiles0").value("drawn", 0), 0) << out.at("tiles0").dump();
  EXPECT_GT(out.at("tiles").value("loaded", 0), 0) << out.at("tiles").dump();
  EXPECT_GT(out.at("tiles").value("drawn", 0), 0) << out.at("tiles").dump();
  EXPECT_EQ(out.at("tiles").value("failed", -1), 0) << out.at("tiles").dump();

  if (HasFailure()) std::cout << "driver record: " << out.dump() << "\n";

  // Screenshots of each view, for people and for docs/images/.
  for (const std::string view : {"labels", "details", "cluster"}) {
    const fs::path png = fs::path(WELLCLEAR_BROWSER_OUTPUT_DIR) / ("map-" + view + ".png");
    fs::remove(png);
    const Completed shot =
        RunChromium(*chromium, dir, "profile-" + view, {"--screenshot=" + png.string()},
                    proxy.Url("?transport=poll&scenario=" + view), 6000);
    ASSERT_EQ(shot.exit_code, 0) << "chromium --screenshot failed; stderr:\n" << shot.err;
    EXPECT_GT(fs::exists(png) ? fs::file_size(png) : 0, 20'000u) << png;
    std::cout << "screenshot: " << png.string() << " (" << tiles.paths().size()
              << " tile requests so far)\n";
  }

  for (const auto& p : publishers) p->Signal(SIGTERM);
  monitor.Signal(SIGTERM);
  EXPECT_EQ(monitor.Wait(10s), 0) << Logs(monitor);
}

}  // namespace
}  // namespace wellclear::integration
