// Our Mode S path against a decoder we did not write: Debian's
// dump1090-mutability (a test peer, installed by deploy/install-deps.sh).
// The test encodes DF17 frames for two aircraft from the specification
// (tests/feeds/mode_s_encoder.hpp: CRC-24, CPR), sends them to dump1090's
// raw input as AVR text, and reads everything dump1090 makes of them:
//   (a) its Beast output with our BeastSplitter + ModeSDecoder,
//   (b) its SBS-1 output with our SbsDecoder (dump1090's own decoding),
//   (c) the aircraft.json file it writes, with our ParseAircraftJson,
//   (d) its raw AVR output with our AvrSplitter + ModeSDecoder;
// each gives a position within 1 m of one dump1090 reported (a held aircraft
// decodes to an even and an odd place up to a CPR cell apart), the altitude
// and vertical rate dump1090 gives, its speed within 1 kt, and callsigns; all
// within the CPR resolution (≈ 5 m) and the fields' steps of the truth. And
// end to end: a wellclear-tracker on dump1090's Beast output with an altitude
// layer tracks the low aircraft within 15 m of the truth and drops the one at
// FL350, its Beast feed's counters saying what it decoded.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../feeds/mode_s_encoder.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/feeds/aircraft_json.hpp"
#include "wellclear/feeds/beast.hpp"
#include "wellclear/feeds/mode_s.hpp"
#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/geo/units.hpp"
#include "wellclear/net/tcp.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;
using namespace std::chrono_literals;
namespace enc = feeds::encoder;

const geo::Geodetic kOrigin{48.3538, 11.7861, 453.0};  // EDDM
constexpr const char* kOriginText =
    "origin { latitude_deg: 48.3538 longitude_deg: 11.7861 height_m: 453 }\n";

struct Aircraft {
  std::uint32_t address;
  std::string icao;
  std::string callsign;
  Vec2 position;  // m, local east/north (held: every decoder sees one place)
  double altitude_ft;
  int east_kt, north_kt, vrate_fpm;
};
// A light aircraft 60 m above the origin's height, and an airliner at FL350.
const Aircraft kLow{0x3C6DD4, "3C6DD4", "DLH7AB", Vec2(-1200, 800), (453.0 + 60.0) / 0.3048,
                    90,       40,       -512};
const Aircraft kHigh{0x4CA2D6, "4CA2D6", "EIN123", Vec2(5000, -3000), 35000, -300, 250, 0};
// For the tracker: a low aircraft that moves as its velocity says (the two
// above hold still, so that every reader sees one place).
const Aircraft kMover{0xA1B2C3, "A1B2C3", "N123AB", Vec2(-2000, -1000), (453.0 + 80.0) / 0.3048,
                      78,       39,       0};
Vec2 VelocityOf(const Aircraft& a) { return Vec2(a.east_kt, a.north_kt) * geo::kMpsPerKnot; }

std::uint16_t FreeTcpPort() {
  Result<net::TcpLineServer> s = net::TcpLineServer::Listen("127.0.0.1", 0);
  if (!s.ok()) throw std::runtime_error(s.error().message);
  return s.value().port();
}

geo::Geodetic Where(const Vec2& p) {
  return geo::LocalFrame(kOrigin).ToGeodetic({p.x(), p.y(), 0.0});
}

// The AVR lines of one round of an aircraft's transmissions, at `p`.
std::string Round(const Aircraft& a, int k, const Vec2& p) {
  const geo::Geodetic g = Where(p);
  std::string out;
  auto add = [&](const enc::LongFrame& f) { out += enc::ToAvr(f) + "\n"; };
  add(enc::EncodeAirbornePosition(a.address, g.latitude_deg, g.longitude_deg, a.altitude_ft,
                                  k % 2 == 1));
  add(enc::EncodeAirborneVelocity(a.address, a.east_kt, a.north_kt, a.vrate_fpm, true));
  if (k % 4 == 0) add(enc::EncodeIdentification(a.address, a.callsign));
  return out;
}

// One TCP output of dump1090, read and decoded by `take`.
class Output {
 public:
  Output(std::uint16_t port, std::function<void(std::string_view, StampNs)> take)
      : port_(port), take_(std::move(take)) {}
  void Poll() {
    if (!connection_) {
      Result<net::TcpConnection> c = net::TcpConnection::Connect("127.0.0.1", port_, 200ms);
      if (!c.ok()) return;
      connection_ = std::make_unique<net::TcpConnection>(std::move(c).value());
    }
    std::string bytes;
    if (Result<std::size_t> n = connection_->Receive(bytes, 0ms); n.ok() && n.value() > 0)
      take_(bytes, WallClockNowNs());
  }

 private:
  std::uint16_t port_;
  std::function<void(std::string_view, StampNs)> take_;
  std::unique_ptr<net::TcpConnection> connection_;
};

std::map<std::string, feeds::AircraftReport> AsMap(const std::vector<feeds::AircraftReport>& v) {
  std::map<std::string, feeds::AircraftReport> m;
  for (const auto& r : v) m[r.icao] = r;
  return m;
}

double Metres(const feeds::AircraftReport& a, const geo::Geodetic& b) {
  const geo::LocalFrame frame(b);
  return frame.ToLocal({a.latitude_deg, a.longitude_deg, b.height_m}).horizontal().norm();
}

class TrackObserver : public BusObserver {
 public:
  TrackObserver()
      : participant_(bus::testing::TestDomain()), tracks_(participant_), statuses_(participant_) {}
  void Poll() override {
    (void)tracks_.TakeAll([&](Track&& t) { tracks[t.external_id] = std::move(t); });
    (void)statuses_.TakeAll([&](ServiceStatus&& s) { status[s.service_id] = std::move(s); });
  }
  [[nodiscard]] std::int64_t Counter(const std::string& name) const {
    return integration::Counter(status, "tracker-beast", name);
  }
  std::map<std::string, Track> tracks;  // the newest per identity
  std::map<std::string, ServiceStatus> status;

 private:
  bus::Participant participant_;
  bus::Reader<Track> tracks_;
  bus::Reader<ServiceStatus> statuses_;
};

TEST(Dump1090Peer, OurFourReadersAndTheTrackerAgreeWithDump1090) {
  TempDir dir("wellclear_dump1090");
  const std::uint16_t ri = FreeTcpPort(), ro = FreeTcpPort(), sbs = FreeTcpPort(),
                      bi = FreeTcpPort(), bo = FreeTcpPort();
  const std::string json_dir = (dir.path() / "json").string();
  std::filesystem::create_directories(json_dir);
  Subprocess dump1090({WELLCLEAR_DUMP1090_EXE,
                       "--net-only",
                       "--net-bind-address",
                       "127.0.0.1",
                       "--net-ri-port",
                       std::to_string(ri),
                       "--net-ro-port",
                       std::to_string(ro),
                       "--net-sbs-port",
                       std::to_string(sbs),
                       "--net-bi-port",
                       std::to_string(bi),
                       "--net-bo-port",
                       std::to_string(bo),
                       "--write-json",
                       json_dir,
                       "--write-json-every",
                       "1",
                       "--lat",
                       "48.3538",
                       "--lon",
                       "11.7861",
                       "--net-heartbeat",
                       "0",
                       "--quiet"});
  std::unique_ptr<net::TcpConnection> input;
  ASSERT_TRUE(PollUntil(10s, [&] {
    Result<net::TcpConnection> c = net::TcpConnection::Connect("127.0.0.1", ri, 200ms);
    if (c.ok()) input = std::make_unique<net::TcpConnection>(std::move(c).value());
    return input != nullptr;
  })) << Logs(dump1090);

  // The tracker on dump1090's Beast output, vehicles flying 120 m up ± 300 m.
  const std::string config = std::string(kOriginText) + "service_id: \"tracker-beast\"\n" +
                             "beast { host: \"127.0.0.1\" port: " + std::to_string(bo) +
                             " name: \"dump1090\" }\n" +
                             "altitude_layer { altitude_m: 120 band_m: 300 }\n";
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", config).string(), "--domain", Domain()});
  TrackObserver bus;

  feeds::ModeSConfig modes;
  modes.reference = feeds::LatLon{kOrigin.latitude_deg, kOrigin.longitude_deg};
  std::map<std::string, std::map<std::string, feeds::AircraftReport>> seen;  // reader → icao
  // Every position dump1090 itself reported (SBS): the even and odd frames of
  // a held aircraft decode to places up to a CPR cell apart, and a reader that
  // samples at another moment (the JSON file, written once a second) may hold
  // the other one; each reader must agree with one of dump1090's.
  std::map<std::string, std::vector<feeds::LatLon>> dump1090_positions;
  auto keep = [&](const char* reader) {
    return [&seen, &dump1090_positions, reader](const feeds::AircraftReport& r) {
      seen[reader][r.icao] = r;
      if (std::string_view(reader) == "sbs")
        dump1090_positions[r.icao].push_back({r.latitude_deg, r.longitude_deg});
    };
  };
  const auto ignore_modes = [](const feeds::ModeSError&, std::int64_t) {};
  feeds::ModeSDecoder beast_decoder(modes, keep("beast"), ignore_modes);
  feeds::ModeSDecoder raw_decoder(modes, keep("raw"), ignore_modes);
  feeds::SbsDecoder sbs_decoder(keep("sbs"), [](const feeds::SbsError&, std::int64_t) {});
  feeds::BeastSplitter beast_splitter;
  feeds::AvrSplitter avr_splitter;
  std::vector<Output> outputs;
  outputs.emplace_back(bo, [&](std::string_view b, StampNs now) {
    beast_splitter.Feed(b, [&](const feeds::RawFrame& f) {
      if (f.type != '1') beast_decoder.Decode(f.payload(), now, f.mlat);
    });
  });
  outputs.emplace_back(ro, [&](std::string_view b, StampNs now) {
    avr_splitter.Feed(b, [&](const feeds::RawFrame& f) { raw_decoder.Decode(f.payload(), now); });
  });
  outputs.emplace_back(sbs, [&](std::string_view b, StampNs now) { sbs_decoder.Feed(b, now); });

  // 12 s of transmissions at 4 rounds per second per aircraft.
  const auto end = std::chrono::steady_clock::now() + 12s;
  const StampNs t0 = WallClockNowNs();
  auto mover_at = [&](StampNs t) {
    return Vec2(kMover.position + VelocityOf(kMover) * NsToSeconds(t - t0));
  };
  for (int k = 0; std::chrono::steady_clock::now() < end; ++k) {
    const std::string lines = Round(kLow, k, kLow.position) + Round(kHigh, k, kHigh.position) +
                              Round(kMover, k, mover_at(WallClockNowNs()));
    ASSERT_TRUE(input
                    ->Send(std::span<const std::uint8_t>(
                               reinterpret_cast<const std::uint8_t*>(lines.data()), lines.size()),
                           1000ms)
                    .ok());
    for (int i = 0; i < 25; ++i) {
      for (Output& o : outputs) o.Poll();
      bus.Poll();
      std::this_thread::sleep_for(10ms);
    }
  }
  std::ifstream json_file(json_dir + "/aircraft.json");
  const std::string json_text{std::istreambuf_iterator<char>(json_file),
                              std::istreambuf_iterator<char>()};
  Result<feeds::AircraftJson> json = feeds::ParseAircraftJson(json_text);
  ASSERT_TRUE(json.ok()) << json.error().message << "\n" << json_text;
  EXPECT_EQ(json.value().schema, feeds::JsonSchema::kDump1090);
  seen["json"] = AsMap(json.value().reports);

  for (const Aircraft* a : {&kLow, &kHigh}) {
    const geo::Geodetic truth = Where(a->position);
    ASSERT_TRUE(seen["sbs"].count(a->icao)) << Logs(dump1090);
    const feeds::AircraftReport dump1090_says = seen["sbs"][a->icao];  // its own decoding
    for (const char* reader : {"sbs", "beast", "raw", "json"}) {
      SCOPED_TRACE(std::string(reader) + " " + a->icao);
      ASSERT_TRUE(seen[reader].count(a->icao)) << Logs(dump1090);
      const feeds::AircraftReport& r = seen[reader][a->icao];
      double from_dump1090 = INFINITY;  // the nearest of dump1090's own positions
      for (const feeds::LatLon& p : dump1090_positions[a->icao])
        from_dump1090 = std::min(from_dump1090, Metres(r, {p.latitude_deg, p.longitude_deg, 0}));
      std::cout << reader << " " << a->icao << ": " << Metres(r, truth) << " m from the truth, "
                << from_dump1090 << " m from dump1090's nearest\n";
      EXPECT_LT(Metres(r, truth), 5.0);  // CPR: 17 bits, ≈ 5 m cells
      EXPECT_LT(from_dump1090, 1.0);
      ASSERT_TRUE(r.altitude_ft && dump1090_says.altitude_ft);
      EXPECT_NEAR(*r.altitude_ft, a->altitude_ft, 12.5);  // 25 ft steps
      EXPECT_EQ(*r.altitude_ft, *dump1090_says.altitude_ft);
      ASSERT_TRUE(r.ground_speed_kt && r.track_deg && dump1090_says.ground_speed_kt);
      const double speed = std::hypot(a->east_kt, a->north_kt);
      EXPECT_NEAR(*r.ground_speed_kt, speed, 1.0);
      EXPECT_NEAR(*r.ground_speed_kt, *dump1090_says.ground_speed_kt, 1.0);  // it rounds to 1 kt
      ASSERT_TRUE(r.vertical_rate_fpm && dump1090_says.vertical_rate_fpm);
      EXPECT_NEAR(*r.vertical_rate_fpm, a->vrate_fpm, 32.0);  // 64 ft/min steps
      EXPECT_EQ(*r.vertical_rate_fpm, *dump1090_says.vertical_rate_fpm);
      std::cout << reader << " " << a->icao << ": " << *r.altitude_ft << " ft, "
                << *r.ground_speed_kt << " kt, " << *r.vertical_rate_fpm
                << " ft/min (dump1090: " << *dump1090_says.altitude_ft << ", "
                << *dump1090_says.ground_speed_kt << ", " << *dump1090_says.vertical_rate_fpm
                << ")\n";
      EXPECT_NEAR(*r.track_deg,
                  geo::RadiansToDegrees(std::atan2(a->east_kt, a->north_kt)) +
                      (a->east_kt < 0 ? 360.0 : 0.0),
                  1.5);  // dump1090-mutability says 311° for 4CA2D6's 309.8°
      EXPECT_EQ(r.callsign, a->callsign);
    }
  }

  // The tracker: the low mover within 15 m of where it was at the track's
  // time, the one at FL350 dropped.
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.tracks.count(kMover.icao) > 0; })) << Logs(tracker);
  const Track& low = bus.tracks[kMover.icao];
  const double error_m = (low.position - mover_at(low.stamp_ns)).norm();
  std::cout << "tracker on dump1090's Beast: " << error_m << " m from the truth, velocity "
            << (low.velocity - VelocityOf(kMover)).norm() << " m/s off\n";
  EXPECT_LT(error_m, 15.0);
  EXPECT_EQ(low.source, TrackSource::kAdsb);
  EXPECT_EQ(low.callsign, kMover.callsign);
  EXPECT_EQ(bus.tracks.count(kHigh.icao), 0u);
  // Its Beast feed's counters (published at 4 Hz): dump1090 passes on good
  // frames only, none multilaterated; both aircraft's positions reported,
  // the FL350 one's dropped by the layer.
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return bus.Counter("feed.dump1090.frames") > 0 &&
           bus.Counter("feed.dump1090.outside_layer") > 0;
  })) << Logs(tracker);
  const std::int64_t frames = bus.Counter("feed.dump1090.frames"),
                     reports = bus.Counter("feed.dump1090.reports");
  std::cout << "tracker's Beast feed: " << frames << " frames, " << reports << " reports, "
            << bus.Counter("feed.dump1090.plots") << " plots, "
            << bus.Counter("feed.dump1090.outside_layer") << " outside the layer\n";
  EXPECT_EQ(bus.Counter("feed.dump1090.connected"), 1);
  EXPECT_GT(reports, 10);
  EXPECT_GT(frames, reports);  // velocities and identifications besides the positions
  EXPECT_EQ(bus.Counter("feed.dump1090.plots") + bus.Counter("feed.dump1090.outside_layer"),
            reports);
  EXPECT_EQ(bus.Counter("feed.dump1090.mlat"), 0);
  EXPECT_EQ(bus.Counter("feed.dump1090.mlat_frames"), 0);
  EXPECT_EQ(bus.Counter("feed.dump1090.refused.bad_crc"), -1);  // never counted
  EXPECT_EQ(bus.Counter("feed.dump1090.refused.beast_broken"), -1);
  tracker.Signal(SIGTERM);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
  dump1090.Signal(SIGTERM);
  dump1090.Wait(5s);
}

}  // namespace
}  // namespace wellclear::integration
