// Real surveillance feeds into a real wellclear-tracker process (issue 7):
// an SBS-1 capture streamed over a TCP socket by a test server, the same
// capture replayed by the tracker itself, readsb's aircraft.json polled over
// HTTP, and wellclear-traffic's own SBS-1 server. Tracks are observed over
// DDS on the loopback configuration and compared with the positions the
// feeds carried, converted WGS-84 → local with GeographicLib.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../feeds/gdl90_encoder.hpp"
#include "../feeds/mode_s_encoder.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/feeds/beast.hpp"
#include "wellclear/feeds/capture.hpp"
#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/geo/units.hpp"
#include "wellclear/net/tcp.hpp"
#include "wellclear/net/udp.hpp"

// Last: <resolv.h>, which it includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace wellclear::integration {
namespace {

using bus::testing::Domain;

using namespace std::chrono_literals;

const geo::Geodetic kOrigin{48.3538, 11.7861, 453.0};  // EDDM
constexpr const char* kOriginText =
    "origin { latitude_deg: 48.3538 longitude_deg: 11.7861 height_m: 453 }\n";
constexpr const char* kIcao = "3C6DD4";
constexpr const char* kCallsign = "DLH7AB";

// A light aircraft crossing the frame at 40 m/s north-east-ish, 150 m above
// the origin: local position at `t_s` seconds after the capture's start.
Vec2 AircraftAt(double t_s) { return Vec2(-600.0, -200.0) + Vec2(36.0, 17.0) * t_s; }
constexpr double kAltitudeM = 150.0;

// A capture as a receiver would record it: MSG 1 every 5 s, MSG 3 and MSG 4
// every 0.5 s, `seconds` long, starting at `start_ns`.
std::string MakeCapture(StampNs start_ns, double seconds) {
  const geo::LocalFrame frame(kOrigin);
  std::string out = "# wellclear test capture: one aircraft, " + std::to_string(seconds) + " s\n";
  for (double t = 0.0; t <= seconds; t += 0.5) {
    const StampNs at = start_ns + SecondsToNs(t);
    feeds::SbsMessage m;
    m.icao = kIcao;
    if (std::fmod(t, 5.0) == 0.0) {
      m.transmission_type = 1;
      m.callsign = kCallsign;
      out += feeds::FormatCaptureLine(at, feeds::FormatSbsLine(m, at)) + "\n";
      m.callsign.reset();
    }
    const Vec2 p = AircraftAt(t);
    const geo::Geodetic g = frame.ToGeodetic({p.x(), p.y(), kAltitudeM});
    m.transmission_type = 3;
    m.altitude_ft = (kOrigin.height_m + kAltitudeM) / geo::kMetresPerFoot;
    m.latitude_deg = g.latitude_deg;
    m.longitude_deg = g.longitude_deg;
    out += feeds::FormatCaptureLine(at + 1'000'000, feeds::FormatSbsLine(m, at)) + "\n";
    m = {};
    m.icao = kIcao;
    m.transmission_type = 4;
    m.ground_speed_kt = Vec2(36.0, 17.0).norm() / geo::kMpsPerKnot;
    m.track_deg = geo::RadiansToDegrees(std::atan2(36.0, 17.0));
    m.vertical_rate_fpm = 0.0;
    out += feeds::FormatCaptureLine(at + 2'000'000, feeds::FormatSbsLine(m, at)) + "\n";
  }
  return out;
}

// The position an SBS-1 line carries, in the local frame (nothing for lines
// without one).
std::optional<Vec2> LinePosition(std::string_view sbs) {
  auto parsed = feeds::ParseSbsLine(sbs);
  const auto* m = std::get_if<feeds::SbsMessage>(&parsed);
  if (m == nullptr || !m->latitude_deg) return std::nullopt;
  static const geo::LocalFrame frame(kOrigin);
  return frame.ToLocal({*m->latitude_deg, *m->longitude_deg, kOrigin.height_m + kAltitudeM})
      .horizontal();
}

// A dump1090 stand-in on 127.0.0.1: streams a capture at real speed to every
// client, by wall clock from `epoch_ns` (the capture's first line), so a
// restarted server goes on where the capture is now. Remembers when it sent
// each position, and where that position was in the local frame.
class CaptureServer {
 public:
  struct Sent {
    StampNs wall_ns;
    Vec2 position;
  };
  CaptureServer(const std::string& capture, StampNs epoch_ns) : epoch_ns_(epoch_ns) {
    std::string_view rest = capture;
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      auto parsed = feeds::ParseCaptureLine(rest.substr(0, end));
      if (parsed.ok() && parsed.value()) {
        lines_.push_back({parsed.value()->receive_ns, std::string(parsed.value()->sbs)});
      }
      rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    }
  }
  ~CaptureServer() { Stop(); }

  /// Listens on `port` (0: a free one) and streams from now on.
  std::uint16_t Start(std::uint16_t port) {
    Result<net::TcpLineServer> listening = net::TcpLineServer::Listen("127.0.0.1", port);
    if (!listening) throw std::runtime_error(listening.error().message);
    const std::uint16_t bound = listening.value().port();
    stop_ = false;
    thread_ = std::thread([this, server = std::move(listening).value()]() mutable {
      std::size_t next = 0;
      const StampNs first = lines_.front().first;
      while (!stop_ && next < lines_.size()) {
        server.Accept();
        const StampNs now = WallClockNowNs();
        std::string batch;
        while (next < lines_.size() && epoch_ns_ + (lines_[next].first - first) <= now) {
          // Lines due before this start were the old server's: skip them.
          if (now - (epoch_ns_ + (lines_[next].first - first)) < 50'000'000) {
            batch += lines_[next].second + "\r\n";
            if (auto p = LinePosition(lines_[next].second)) {
              std::lock_guard lock(mutex_);
              sent_.push_back({now, *p});
            }
          }
          ++next;
        }
        if (!batch.empty()) server.Broadcast(batch);
        std::this_thread::sleep_for(2ms);
      }
    });
    return bound;
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();  // the server and its clients close
  }
  std::vector<Sent> sent() {
    std::lock_guard lock(mutex_);
    return sent_;
  }

 private:
  StampNs epoch_ns_;
  std::vector<std::pair<StampNs, std::string>> lines_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<Sent> sent_;
};

// Tracks and tracker statuses over DDS.
class Observer : public BusObserver {
 public:
  Observer()
      : participant_(bus::testing::TestDomain()), tracks_(participant_), statuses_(participant_) {}
  void Poll() override {
    (void)tracks_.TakeAll([&](Track&& t) { tracks.push_back(std::move(t)); });
    (void)statuses_.TakeAll([&](ServiceStatus&& s) { status[s.service_id] = std::move(s); });
  }
  /// The newest track sample carrying `icao`, if any, received after `index`.
  [[nodiscard]] std::optional<Track> Latest(const std::string& icao, std::size_t from = 0) const {
    for (std::size_t i = tracks.size(); i > from; --i) {
      if (tracks[i - 1].external_id == icao) return tracks[i - 1];
    }
    return std::nullopt;
  }
  [[nodiscard]] std::int64_t Counter(const std::string& service, const std::string& name) const {
    return integration::Counter(status, service, name);
  }
  std::vector<Track> tracks;
  std::map<std::string, ServiceStatus> status;

 private:
  bus::Participant participant_;
  bus::Reader<Track> tracks_;
  bus::Reader<ServiceStatus> statuses_;
};

// Largest distance between a track sample (CONFIRMED, `skip` samples into
// the run) and the capture's position sent closest before its stamp,
// carried forward with the aircraft's velocity to the stamp.
double WorstError(const std::vector<Track>& tracks, const std::vector<CaptureServer::Sent>& sent,
                  StampNs after_ns, int* compared) {
  double worst = 0.0;
  *compared = 0;
  for (const Track& t : tracks) {
    if (t.external_id != kIcao || t.status != TrackStatus::kConfirmed || t.stamp_ns < after_ns)
      continue;
    const auto it =
        std::upper_bound(sent.begin(), sent.end(), t.stamp_ns,
                         [](StampNs s, const CaptureServer::Sent& x) { return s < x.wall_ns; });
    if (it == sent.begin()) continue;
    const CaptureServer::Sent& s = *(it - 1);
    if (t.stamp_ns - s.wall_ns > 100'000'000) continue;  // not the update of that line
    const Vec2 expected = s.position + Vec2(36.0, 17.0) * NsToSeconds(t.stamp_ns - s.wall_ns);
    worst = std::max(worst, (t.position - expected).norm());
    ++*compared;
  }
  return worst;
}

TEST(FeedsIntegration, SbsOverTcpBecomesIdentifiedTracksAndSurvivesAServerRestart) {
  TempDir dir("wellclear_feeds_it");
  const StampNs epoch = WallClockNowNs() + 2'000'000'000;  // capture starts in 2 s
  CaptureServer server(MakeCapture(0, 60.0), epoch);
  const std::uint16_t port = server.Start(0);
  const std::string config = std::string(kOriginText) + "service_id: \"tracker-sbs\"\n" +
                             "sbs { host: \"127.0.0.1\" port: " + std::to_string(port) +
                             " reconnect_initial_s: 0.25 reconnect_max_s: 1 }\n";
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Observer bus;

  // Identified, with callsign and altitude, CONFIRMED.
  ASSERT_TRUE(bus.RunUntil(20s, [&] {
    const auto t = bus.Latest(kIcao);
    return t && t->status == TrackStatus::kConfirmed && t->callsign == kCallsign &&
           NsToSeconds(t->stamp_ns - epoch) > 8.0;
  })) << Logs(tracker);
  const Track first = *bus.Latest(kIcao);
  EXPECT_EQ(first.source, TrackSource::kAdsb);
  EXPECT_NEAR(first.altitude_m, kAltitudeM, 0.5);  // feet rounding
  int compared = 0;
  const double before = WorstError(bus.tracks, server.sent(), epoch + 5'000'000'000, &compared);
  std::cout << "SBS-1 over TCP: worst track error " << before << " m over " << compared
            << " samples (after 5 s of the capture)\n";
  EXPECT_GT(compared, 10);
  EXPECT_LT(before, 1.0);
  EXPECT_EQ(bus.Counter("tracker-sbs", "feed.sbs-127.0.0.1:" + std::to_string(port) + ".connected"),
            1);

  // The server dies: the tracker reports it, the track coasts.
  server.Stop();
  const std::string feed = "feed.sbs-127.0.0.1:" + std::to_string(port);
  ASSERT_TRUE(bus.RunUntil(10s, [&] {
    const auto it = bus.status.find("tracker-sbs");
    return it != bus.status.end() && it->second.state == ServiceState::kDegraded &&
           it->second.detail.find("DISCONNECTED") != std::string::npos;
  })) << Logs(tracker);
  std::cout << "server down: " << bus.status["tracker-sbs"].detail << "\n";
  ASSERT_TRUE(bus.RunUntil(5s,
                           [&] {
                             const auto t = bus.Latest(kIcao);
                             return t && t->status != TrackStatus::kConfirmed;
                           }))
      << "the track did not coast\n"
      << Logs(tracker);

  // It comes back on the same port: the tracker reconnects and the track of
  // that aircraft resumes, as accurate as before.
  std::this_thread::sleep_for(1s);
  server.Start(port);
  const std::size_t mark = bus.tracks.size();
  const StampNs restarted = WallClockNowNs();
  ASSERT_TRUE(bus.RunUntil(15s, [&] {
    const auto t = bus.Latest(kIcao, mark);
    return t && t->status == TrackStatus::kConfirmed && t->stamp_ns > restarted + 8'000'000'000 &&
           bus.status["tracker-sbs"].state == ServiceState::kRunning;
  })) << Logs(tracker);
  EXPECT_GE(bus.Counter("tracker-sbs", feed + ".connects"), 2);
  const std::vector<Track> resumed(bus.tracks.begin() + static_cast<std::ptrdiff_t>(mark),
                                   bus.tracks.end());
  const double after = WorstError(resumed, server.sent(), restarted + 5'000'000'000, &compared);
  std::cout << "after the restart: worst track error " << after << " m over " << compared
            << " samples\n";
  EXPECT_GT(compared, 5);
  EXPECT_LT(after, 1.0);
  EXPECT_EQ(bus.Counter("tracker-sbs", feed + ".refused"), 0);
}

TEST(FeedsIntegration, ACaptureReplaysFasterAndAnAltitudeLayerFiltersIt) {
  TempDir dir("wellclear_feeds_it");
  const std::string capture = MakeCapture(1'700'000'000'000'000'000, 20.0) +
                              "not a capture line\n1700000030.0 MSG,3,1,1,3C6DD4,1" +
                              std::string(15, ',') + "\n";  // 21 fields
  dir.File("flight.capture", capture);
  const std::string config = std::string(kOriginText) + "service_id: \"tracker-cap\"\n" +
                             "capture { file: \"flight.capture\" speed: 4 name: \"replay\" }\n";
  // A second tracker whose layer (1000 ± 100 m) the aircraft at 150 m is not in.
  const std::string layered = std::string(kOriginText) + "service_id: \"tracker-layer\"\n" +
                              "capture { file: \"flight.capture\" speed: 4 name: \"replay\" }\n" +
                              "altitude_layer { altitude_m: 1000 band_m: 100 }\n";
  const StampNs start = WallClockNowNs();
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Subprocess other({WELLCLEAR_TRACKER_EXE, "--config",
                    dir.File("layer.textproto", layered).string(), "--domain", Domain()});
  Observer bus;
  // 20 s of capture (plus the bad line 10 s later) at 4x: about 7.5 s. The
  // counters are published at 4 Hz: wait for the ones after the last line.
  ASSERT_TRUE(
      bus.RunUntil(20s,
                   [&] {
                     return tracker.err().find("capture finished") != std::string::npos &&
                            bus.Counter("tracker-cap", "feed.replay.lines") == 41 + 41 + 5 + 1 &&
                            bus.Counter("tracker-layer", "feed.replay.lines") == 41 + 41 + 5 + 1;
                   }))
      << Logs(tracker) << Logs(other);
  const double played_s = NsToSeconds(WallClockNowNs() - start);
  const auto t = bus.Latest(kIcao);
  ASSERT_TRUE(t.has_value()) << Logs(tracker);
  EXPECT_EQ(t->callsign, kCallsign);
  EXPECT_LT(played_s, 15.0) << "4x replay of 30 s";
  // 41 positions, 41 velocities, 5 callsigns; 1 bad time, 1 refused line.
  EXPECT_EQ(bus.Counter("tracker-cap", "feed.replay.lines"), 41 + 41 + 5 + 1);
  EXPECT_EQ(bus.Counter("tracker-cap", "feed.replay.refused"), 2);
  EXPECT_EQ(bus.Counter("tracker-cap", "feed.replay.refused.field_count"), 1);
  EXPECT_EQ(bus.Counter("tracker-layer", "feed.replay.plots"), 0);
  EXPECT_EQ(bus.Counter("tracker-layer", "feed.replay.outside_layer"), 41);
}

TEST(FeedsIntegration, AircraftJsonIsPolledOverHttp) {
  TempDir dir("wellclear_feeds_it");
  const geo::LocalFrame frame(kOrigin);
  const StampNs start = WallClockNowNs();
  std::atomic<int> served{0};
  httplib::Server http;
  http.Get("/data/aircraft.json", [&](const httplib::Request&, httplib::Response& res) {
    const int n = ++served;
    if (n % 4 == 3) {  // every fourth document is broken: counted, the feed goes on
      res.set_content("{\"now\": ", "application/json");
      return;
    }
    const StampNs now = WallClockNowNs();
    const double t = NsToSeconds(now - start) - 0.2;  // positions 0.2 s old
    const Vec2 p = AircraftAt(t);
    const geo::Geodetic g = frame.ToGeodetic({p.x(), p.y(), kAltitudeM});
    char doc[512];
    std::snprintf(doc, sizeof doc,
                  R"({"now": %.3f, "messages": 1000, "aircraft": [)"
                  R"({"hex": "3c6dd4", "flight": "DLH7AB  ", "alt_baro": %.0f, "gs": 77.1,)"
                  R"( "track": 64.7, "lat": %.7f, "lon": %.7f, "seen_pos": 0.2, "seen": 0.1,)"
                  R"( "nic": 8, "nac_p": 10}, {"hex": "zzz", "lat": 1, "lon": 2}]})",
                  NsToSeconds(now), (kOrigin.height_m + kAltitudeM) / geo::kMetresPerFoot,
                  g.latitude_deg, g.longitude_deg);
    res.set_content(doc, "application/json");
  });
  const int port = http.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  std::thread serving([&] { http.listen_after_bind(); });

  const std::string config = std::string(kOriginText) + "service_id: \"tracker-json\"\n" +
                             "json { url: \"http://127.0.0.1:" + std::to_string(port) +
                             "/data/aircraft.json\" period_s: 0.25 name: \"readsb\" }\n" +
                             "feed_position_sigma_m: 2\n";
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Observer bus;
  const bool seen = bus.RunUntil(20s, [&] {
    const auto t = bus.Latest(kIcao);
    return t && t->status == TrackStatus::kConfirmed && NsToSeconds(t->stamp_ns - start) > 6.0 &&
           bus.Counter("tracker-json", "feed.readsb.refused") >= 2;
  });
  http.stop();
  serving.join();
  ASSERT_TRUE(seen) << Logs(tracker);
  const Track t = *bus.Latest(kIcao);
  EXPECT_EQ(t.callsign, kCallsign);
  // Position time = now − seen_pos: the track is where the aircraft was then.
  const Vec2 expected = AircraftAt(NsToSeconds(t.stamp_ns - start));
  std::cout << "aircraft.json: track error " << (t.position - expected).norm() << " m\n";
  EXPECT_LT((t.position - expected).norm(), 1.0);
  EXPECT_GT(bus.Counter("tracker-json", "feed.readsb.connects"), 10);
  // The entry "zzz" of every good document is refused for its address, and
  // counted by that reason.
  EXPECT_GE(bus.Counter("tracker-json", "feed.readsb.refused.address"), 1);
}

// dump1090-mutability only writes aircraft.json files, in the old schema
// (`altitude`, `speed`, `vert_rate`): read from the file, with its altitude,
// and with the reported velocity the track has from its first sample.
TEST(FeedsIntegration, Dump1090MutabilitysJsonFileGivesAltitudeAndVelocityAtOnce) {
  TempDir dir("wellclear_feeds_it");
  const geo::LocalFrame frame(kOrigin);
  const StampNs start = WallClockNowNs();
  const std::filesystem::path file = dir.path() / "run" / "aircraft.json";
  std::filesystem::create_directories(file.parent_path());
  const Vec2 velocity(36.0, 17.0);  // AircraftAt's
  const double speed_kt = velocity.norm() / geo::kMpsPerKnot;
  const double track_deg = geo::RadiansToDegrees(std::atan2(velocity.x(), velocity.y()));
  std::atomic<bool> writing{true};
  // As dump1090 does: a new file every 0.25 s, renamed into place.
  std::thread writer([&] {
    while (writing) {
      const StampNs now = WallClockNowNs();
      const Vec2 p = AircraftAt(NsToSeconds(now - start) - 0.2);
      const geo::Geodetic g = frame.ToGeodetic({p.x(), p.y(), kAltitudeM});
      char doc[512];
      std::snprintf(doc, sizeof doc,
                    R"({ "now" : %.1f, "messages" : 1794, "aircraft" : [)"
                    R"({"hex":"3c6dd4","squawk":"1000","flight":"DLH7AB  ","lat":%.6f,)"
                    R"("lon":%.6f,"nucp":7,"seen_pos":0.2,"altitude":%.0f,"vert_rate":"x",)"
                    R"("track":%.0f,"speed":%.0f,"category":"A1","mlat":[],"tisb":[],)"
                    R"("messages":42,"seen":0.2,"rssi":-21.4}]})",
                    NsToSeconds(now), g.latitude_deg, g.longitude_deg,
                    (kOrigin.height_m + kAltitudeM) / geo::kMetresPerFoot, track_deg, speed_kt);
      {
        std::ofstream out(file.string() + ".tmp");
        out << doc;
      }
      std::filesystem::rename(file.string() + ".tmp", file);
      std::this_thread::sleep_for(250ms);
    }
  });
  const std::string config = std::string(kOriginText) + "service_id: \"tracker-file\"\n" +
                             "json { file: \"run/aircraft.json\" period_s: 0.25 name: \"mut\" }\n" +
                             "feed_position_sigma_m: 2\n";
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Observer bus;
  const bool seen = bus.RunUntil(20s, [&] {
    return bus.Latest(kIcao) &&
           bus.Counter("tracker-file", "feed.mut.schema.dump1090-mutability") == 1 &&
           bus.Counter("tracker-file", "feed.mut.unusable.vert_rate") >= 2;
  });
  writing = false;
  writer.join();
  ASSERT_TRUE(seen) << Logs(tracker);
  std::optional<Track> first;
  for (const Track& t : bus.tracks) {
    if (t.external_id == kIcao) {
      first = t;
      break;
    }
  }
  ASSERT_TRUE(first);
  EXPECT_NEAR(first->altitude_m, kAltitudeM, 0.5);  // `altitude`: no longer unknown
  // Speed and track rounded to 1 kt and 1° by the schema: within 1 m/s.
  std::cout << "aircraft.json file: the first track's velocity is off by "
            << (first->velocity - velocity).norm() << " m/s\n";
  EXPECT_LT((first->velocity - velocity).norm(), 1.0);
}

// GDL 90 over UDP as a Stratux sends it: heartbeats and traffic reports,
// encoded from the specification's tables (tests/feeds/gdl90_encoder.hpp),
// to the tracker's port; a corrupted frame is counted, the feed goes on.
TEST(FeedsIntegration, Gdl90OverUdpBecomesAnIdentifiedTrack) {
  TempDir dir("wellclear_feeds_it");
  const geo::LocalFrame frame(kOrigin);
  std::uint16_t port = 0;
  {  // a port free a moment ago, for the tracker to bind
    Result<net::UdpSocket> probe = net::UdpSocket::Listen("127.0.0.1", 0);
    ASSERT_TRUE(probe.ok());
    port = probe.value().port();
  }
  const std::string config = std::string(kOriginText) + "service_id: \"tracker-gdl90\"\n" +
                             "gdl90 { port: " + std::to_string(port) + " name: \"stratux\" }\n";
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Result<net::UdpSocket> stratux = net::UdpSocket::Connect("127.0.0.1", port);
  ASSERT_TRUE(stratux.ok());
  Observer bus;
  const StampNs start = WallClockNowNs();
  int sent = 0;
  const bool seen = bus.RunUntil(15s, [&] {
    const double t = NsToSeconds(WallClockNowNs() - start);
    if (t * 2 < sent) return false;  // 2 Hz
    ++sent;
    const Vec2 p = AircraftAt(t);
    const geo::Geodetic g = frame.ToGeodetic({p.x(), p.y(), kAltitudeM});
    feeds::Gdl90Heartbeat h;
    h.gps_position_valid = true;
    feeds::Gdl90Traffic r;
    r.address = 0x3C6DD4;
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    r.pressure_altitude_ft = (kOrigin.height_m + kAltitudeM) / geo::kMetresPerFoot;
    r.track_type = feeds::Gdl90TrackType::kTrueTrack;
    r.airborne = true;
    r.nic = 8;
    r.nacp = 9;
    r.horizontal_velocity_kt = 77;
    r.track_deg = 64.7;
    r.emitter_category = 1;
    r.callsign = kCallsign;
    std::vector<std::uint8_t> datagram = feeds::gdl90_encoder::Concat(
        {feeds::gdl90_encoder::EncodeHeartbeat(h), feeds::gdl90_encoder::EncodeTrafficReport(r)});
    if (sent == 3) datagram[datagram.size() - 3] ^= 0x01;  // a broken CRC
    (void)stratux.value().Send(datagram);
    const auto t_now = bus.Latest(kIcao);
    return t_now && NsToSeconds(t_now->stamp_ns - start) > 4.0 &&
           bus.Counter("tracker-gdl90", "feed.stratux.refused.gdl90_crc") == 1;
  });
  ASSERT_TRUE(seen) << Logs(tracker);
  const Track t = *bus.Latest(kIcao);
  EXPECT_EQ(t.callsign, kCallsign);
  EXPECT_EQ(t.source, TrackSource::kAdsb);
  EXPECT_NEAR(t.altitude_m, kAltitudeM, 15.0);  // 25 ft steps
  // Semicircles of 2.15e-5° (≈ 2.4 m) and the position's own receive time.
  const Vec2 expected = AircraftAt(NsToSeconds(t.stamp_ns - start));
  std::cout << "GDL 90: track error " << (t.position - expected).norm() << " m\n";
  EXPECT_LT((t.position - expected).norm(), 10.0);
  EXPECT_GT(bus.Counter("tracker-gdl90", "feed.stratux.frames"), 10);
}

// Mode S frames over TCP into the tracker's own decoder, as a receiver
// serves them: raw AVR text ("*HEX;", port 30002) with an aircraft's ADS-B
// and a vehicle's surface positions (allow_surface), one frame with a bad
// CRC and one line that is no hex; Beast binary (30005) with a
// multilaterated aircraft (readsb's MLAT timestamp), a receiver-id frame and
// garbage. Frames encoded from the specification (tests/feeds/mode_s_encoder.hpp).
TEST(FeedsIntegration, ModeSRawAndBeastOverTcpGiveAdsbAndMlatTracksAndTheirCounters) {
  namespace enc = feeds::encoder;
  TempDir dir("wellclear_feeds_it");
  const geo::LocalFrame frame(kOrigin);
  Result<net::TcpLineServer> raw = net::TcpLineServer::Listen("127.0.0.1", 0);
  Result<net::TcpLineServer> beast = net::TcpLineServer::Listen("127.0.0.1", 0);
  ASSERT_TRUE(raw.ok() && beast.ok());
  const std::string config =
      std::string(kOriginText) + "service_id: \"tracker-modes\"\n" +
      "raw { host: \"127.0.0.1\" port: " + std::to_string(raw.value().port()) +
      " name: \"raw\" allow_surface: true reconnect_initial_s: 0.25 }\n" +
      "beast { host: \"127.0.0.1\" port: " + std::to_string(beast.value().port()) +
      " name: \"beast\" reconnect_initial_s: 0.25 }\n" +
      "reorder_window_s: 0.1\n";  // two feeds' receive stamps interleave
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  Observer bus;
  constexpr std::uint32_t kMlatAddress = 0x4CA2D6, kSurfaceAddress = 0xC0FFEE;
  const Vec2 mlat_at(800.0, 300.0), surface_at(-50.0, 20.0);
  auto geodetic = [&](const Vec2& p, double up_m) {
    return frame.ToGeodetic({p.x(), p.y(), up_m});
  };
  const StampNs start = WallClockNowNs();
  int round = 0, bad_round = -1;  // the bad frames 1 s after both feeds connected
  const std::string raw_feed = "feed.raw.", beast_feed = "feed.beast.";
  auto counter = [&](const std::string& name) { return bus.Counter("tracker-modes", name); };
  const bool seen = bus.RunUntil(25s, [&] {
    const double t = NsToSeconds(WallClockNowNs() - start);
    if (t * 4 >= round) {  // 4 rounds per second
      raw.value().Accept();
      beast.value().Accept();
      if (bad_round < 0 && raw.value().clients() > 0 && beast.value().clients() > 0)
        bad_round = round + 4;
      const bool odd = round % 2 == 1;
      const geo::Geodetic a = geodetic(AircraftAt(t), kAltitudeM);
      std::string avr;
      auto line = [&](std::span<const std::uint8_t> f) { avr += enc::ToAvr(f) + "\r\n"; };
      line(enc::EncodeAirbornePosition(0x3C6DD4, a.latitude_deg, a.longitude_deg,
                                       (kOrigin.height_m + kAltitudeM) / geo::kMetresPerFoot, odd));
      line(enc::EncodeAirborneVelocity(0x3C6DD4, 71, 33, 0));  // 36, 17 m/s
      if (round % 4 == 0) line(enc::EncodeIdentification(0x3C6DD4, kCallsign));
      const geo::Geodetic g = geodetic(surface_at, 0.0);
      line(enc::EncodeSurfacePosition(kSurfaceAddress, g.latitude_deg, g.longitude_deg, 0.0, 0.0,
                                      odd));
      if (round == bad_round) {
        enc::LongFrame broken = enc::EncodeIdentification(0x3C6DD4, kCallsign);
        broken[6] ^= 0x10;
        line(broken);
        avr += "*8D3C6DD4ZZ000000000000000000;\r\n";  // 28 digits, two not hex
      }
      raw.value().Broadcast(avr);
      const geo::Geodetic m = geodetic(mlat_at, kAltitudeM);
      std::string wire;
      if (round == bad_round) {
        wire += std::string("\x1a\xe3", 2) + std::string(8, '\x01');  // readsb's receiver id
        wire += "noise";
      }
      wire += enc::ToBeast(
          enc::EncodeAirbornePosition(kMlatAddress, m.latitude_deg, m.longitude_deg, 1500.0, odd),
          feeds::kMlatTimestamp);
      beast.value().Broadcast(wire);
      ++round;
    }
    const auto adsb = bus.Latest(kIcao);
    const auto mlat = bus.Latest("4CA2D6");
    return adsb && adsb->callsign == kCallsign && mlat && bus.Latest("C0FFEE") &&
           counter(raw_feed + "refused.bad_crc") == 1 &&
           counter(raw_feed + "refused.avr_hex_digit") == 1 &&
           counter(beast_feed + "refused.beast_receiver_id") == 1 &&
           counter(beast_feed + "refused.beast_garbage") >= 1 && counter(beast_feed + "mlat") > 4;
  });
  ASSERT_TRUE(seen) << "tracks " << bus.Latest(kIcao).has_value()
                    << bus.Latest("4CA2D6").has_value() << bus.Latest("C0FFEE").has_value()
                    << ", bad_crc " << counter(raw_feed + "refused.bad_crc") << ", hex_digit "
                    << counter(raw_feed + "refused.avr_hex_digit") << ", receiver_id "
                    << counter(beast_feed + "refused.beast_receiver_id") << ", garbage "
                    << counter(beast_feed + "refused.beast_garbage") << ", mlat "
                    << counter(beast_feed + "mlat") << "\n"
                    << Logs(tracker);
  const Track adsb = *bus.Latest(kIcao);
  EXPECT_EQ(adsb.source, TrackSource::kAdsb);
  EXPECT_NEAR(adsb.altitude_m, kAltitudeM, 8.0);  // 25 ft steps
  const double error_m = (adsb.position - AircraftAt(NsToSeconds(adsb.stamp_ns - start))).norm();
  std::cout << "raw AVR feed: track error " << error_m << " m\n";
  EXPECT_LT(error_m, 6.0);  // CPR cells ≈ 5 m; a few ms between sending and the receive stamp
  const Track mlat = *bus.Latest("4CA2D6");
  EXPECT_EQ(mlat.source, TrackSource::kMlat);
  EXPECT_LT((mlat.position - mlat_at).norm(), 6.0);
  EXPECT_LT((bus.Latest("C0FFEE")->position - surface_at).norm(), 3.0);  // surface CPR ≈ 1.3 m
  // The counters, as docs/feeds.md lists them.
  EXPECT_GT(counter(raw_feed + "reports"), 2);  // both aircraft's positions
  EXPECT_GT(counter(raw_feed + "frames"), counter(raw_feed + "reports"));  // and velocities
  EXPECT_EQ(counter(raw_feed + "mlat"), 0);
  EXPECT_EQ(counter(raw_feed + "refused.surface_rejected"), -1);  // allowed: never counted
  EXPECT_EQ(counter(raw_feed + "refused"), 2);
  EXPECT_GT(counter(beast_feed + "frames"), 4);
  EXPECT_EQ(counter(beast_feed + "mlat_frames"), counter(beast_feed + "frames"));
  EXPECT_GE(counter(beast_feed + "garbage_bytes"), 5);
  EXPECT_EQ(counter(beast_feed + "mode_ac"), 0);
  EXPECT_EQ(counter(beast_feed + "connected"), 1);
  tracker.Signal(SIGTERM);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

TEST(FeedsIntegration, TrafficServesItsTransponderObstaclesAsSbs1) {
  TempDir dir("wellclear_feeds_it");
  dir.File("scenario.textproto", OneAircraftScenario(45));
  // Free port for the traffic's server: bind one, release it, hand it over.
  std::uint16_t port = 0;
  {
    Result<net::TcpLineServer> probe = net::TcpLineServer::Listen("127.0.0.1", 0);
    ASSERT_TRUE(probe.ok());
    port = probe.value().port();
  }
  const std::string traffic_config = std::string("scenario: \"scenario.textproto\"\n") +
                                     kOriginText + "sbs_server { port: " + std::to_string(port) +
                                     " }\n";
  const std::string tracker_config =
      std::string(kOriginText) + "service_id: \"tracker-traffic\"\n" + "dds_plots: false\n" +
      "sbs { host: \"127.0.0.1\" port: " + std::to_string(port) + " name: \"traffic\" }\n";
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto", traffic_config).string(), "--domain",
                      Domain()});
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", tracker_config).string(), "--domain",
                      Domain()});
  Observer bus;
  bus::Participant p(bus::testing::TestDomain());
  bus::Reader<TruthState> truth(p);
  std::vector<TruthState> truths;
  ASSERT_TRUE(bus.RunUntil(25s,
                           [&] {
                             (void)truth.TakeAll(
                                 [&](TruthState&& s) { truths.push_back(std::move(s)); });
                             const auto t = bus.Latest("4CA2D6");
                             return t && t->status == TrackStatus::kConfirmed &&
                                    t->callsign == "EIN42" && truths.size() > 50;
                           }))
      << Logs(traffic) << Logs(tracker);
  const Track t = *bus.Latest("4CA2D6");
  // The truth at the track's time, from the straight line of the scenario.
  const TruthState& last = truths.back();
  const Vec2 expected = last.position + last.velocity * NsToSeconds(t.stamp_ns - last.stamp_ns);
  std::cout << "traffic SBS-1 server: track error " << (t.position - expected).norm() << " m\n";
  EXPECT_LT((t.position - expected).norm(), 5.0);
  EXPECT_NEAR(t.altitude_m, 120.0, 0.5);
  EXPECT_EQ(bus.Counter("tracker-traffic", "feed.traffic.refused"), 0);
}

}  // namespace
}  // namespace wellclear::integration
