// The surveillance chain on ASTERIX and Remote ID, as real processes on the
// loopback configuration (issue 21):
//   - wellclear-traffic sends one radar's CAT048/CAT034 and a ground
//     station's CAT021 over UDP; wellclear-tracker takes ASTERIX only (no
//     DDS plots); one wellclear-agent flies the paper's converging encounter
//     on those tracks: clearance kept, arrival. Then bad datagrams on the
//     tracker's port: counted, the feed goes on.
//   - wellclear-traffic broadcasts a drone's Remote ID; the tracker's track
//     of it carries the UAS ID, the operator's position, and follows the
//     truth within the stated accuracy.
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"
#include "surveillance_observer.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/feeds/asterix_encode.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;
using namespace std::chrono_literals;

const char* const kOrigin =
    "origin { latitude_deg: 48.3538 longitude_deg: 11.7861 height_m: 453 }\n";

// A UDP port free on 127.0.0.1 now (bound, read, closed).
std::uint16_t FreeUdpPort() {
  Result<net::UdpSocket> s = net::UdpSocket::Listen("127.0.0.1", 0);
  return s ? s.value().port() : 0;
}

using Observer = SurveillanceObserver;

// The paper's converging encounter with the obstacle transponder-equipped
// (so that the ground station reports it), under a radar 1 km south.
std::string AsterixTraffic(std::uint16_t port) {
  return std::string("scenario: \"scenario.textproto\"\nseed: 4\n") + kOrigin +
         "radars { sensor_id: \"radar1\" site { x: 0 y: -1000 } range_m: 2000\n"
         "  update_period_s: 0.1 position_sigma_m: 2 detection_probability: 0.9\n"
         "  false_plots_per_scan: 0 latency_s: 0.05 transponder_probability: 0 }\n"
         "asterix { send_to { host: \"127.0.0.1\" port: " +
         std::to_string(port) +
         " }\n"
         "  radars { sensor_id: \"radar1\" sac: 0 sic: 1 }\n"
         "  adsb: true adsb_sac: 0 adsb_sic: 2 adsb_rate_hz: 2 }\n";
}

std::string ConvergingWithTransponder() {
  return "name: \"converging, transponder\"\nduration_s: 60\n"
         "obstacles { id: \"obstacle1\" radius_m: 10 kind: \"aircraft\"\n"
         "  constant_velocity { position { x: 0 y: 30 } velocity { x: 0 y: -5 } }\n"
         "  transponder_id: \"4CA2D6\" callsign: \"OBST1\" }\n";
}

// deploy/configs/tracker_asterix.textproto on another port.
std::string AsterixTracker(std::uint16_t port) {
  std::ifstream in(std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/tracker_asterix.textproto");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "port: 8600";
  text.replace(text.find(from), from.size(), "port: " + std::to_string(port));
  return text;
}

TEST(AsterixIntegration, AgentFliesTheConvergingEncounterOnAsterixTracks) {
  TempDir dir;
  Observer bus;
  const std::uint16_t port = FreeUdpPort();
  ASSERT_NE(port, 0);
  dir.File("scenario.textproto", ConvergingWithTransponder());
  auto agent = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_AGENT_EXE, "--config",
      dir.File("uav1.textproto", AgentConfigText(ConvergingAgent(), "require_surveillance: true\n"))
          .string(),
      "--domain", Domain()});
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kIdle); }))
      << Logs(*agent);
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto", AsterixTracker(port)).string(), "--domain",
                      Domain()});
  ASSERT_TRUE(tracker.WaitForStderr("listening on udp", 10s)) << Logs(tracker);
  const StampNs t0 = WallClockNowNs();
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto", AsterixTraffic(port)).string(), "--domain",
                      Domain()});
  auto all_logs = [&] { return Logs(*agent) + Logs(traffic) + Logs(tracker); };

  ASSERT_TRUE(bus.RunUntil(45s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << all_logs();

  const std::vector<VehicleState>& own = bus.states["uav1"];
  const std::vector<TruthState>& truth = bus.truths["obstacle1"];
  double min_clearance = 1e9;
  int compared = 0;
  for (const TruthState& t : truth) {
    const auto p = PositionAt(own, t.stamp_ns);
    if (!p) continue;
    ++compared;
    min_clearance = std::min(min_clearance, (*p - t.position).norm() - t.radius_m);
  }
  bool avoided = false;
  for (const VehicleState& s : own) avoided = avoided || s.mode == VehicleMode::kAvoiding;
  // The obstacle's track: identified by CAT021 (its address), kept by the
  // radar's CAT048 plots.
  bool identified = false;
  for (const auto& [id, samples] : bus.tracks) {
    for (const Track& t : samples) {
      identified = identified || (t.external_id == "4CA2D6" && t.callsign == "OBST1" &&
                                  t.status == TrackStatus::kConfirmed);
    }
  }
  std::cout << "converging on ASTERIX tracks: min true clearance " << min_clearance << " m ("
            << compared << " truth samples), arrived after "
            << NsToSeconds(own.back().stamp_ns - t0) << " s\n";
  RecordProperty("min_true_clearance_m", std::to_string(min_clearance));
  EXPECT_GT(compared, 50);
  EXPECT_GT(min_clearance, 5.0 - 1.0);  // r_s − 1 m
  EXPECT_TRUE(avoided) << "the encounter did not happen";
  EXPECT_TRUE(identified) << all_logs();

  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.plots") > 100;
  })) << all_logs();
  const std::int64_t radar_plots = bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.plots");
  const std::int64_t adsb = bus.StatusCounter("tracker", "feed.asterix.sensor.adsb1.adsb");
  const std::int64_t markers =
      bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.north_markers");
  std::cout << "tracker: " << radar_plots << " CAT048 plots, " << adsb << " CAT021 reports, "
            << markers << " north markers, scan period "
            << bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.scan_period_ms") << " ms\n";
  EXPECT_GT(adsb, 20);
  EXPECT_GT(markers, 100);
  EXPECT_GE(bus.StatusCounter("tracker", "vehicles_fused"), 1) << "the radar sees uav1 too";
  EXPECT_EQ(bus.StatusCounter("tracker", "feed.asterix.refused"), 0);

  // Bad datagrams: random bytes, a block whose LEN runs past the datagram,
  // an FSPEC running past the data, an unknown category, a record from an
  // unknown SAC/SIC. Each is counted; the feed keeps taking the radar.
  Result<net::UdpSocket> sender = net::UdpSocket::Connect("127.0.0.1", port);
  ASSERT_TRUE(sender.ok()) << sender.error().message;
  const std::vector<std::vector<std::uint8_t>> bad = {
      {0x13, 0x77, 0x00, 0xFF, 0x42},       // CAT 19 of LEN 30464
      {48, 0x00, 0x30, 0xFF},               // LEN 48, 4 bytes
      {48, 0x00, 0x05, 0xFF, 0xFF},         // FSPEC with FX to the end
      {250, 0x00, 0x06, 0x80, 0x01, 0x02},  // unknown category
      {48, 0x00, 0x06, 0x80, 0x09, 0x09},   // I048/010 SAC 9 SIC 9: unknown source
  };
  for (const auto& d : bad) ASSERT_TRUE(sender.value().Send(d).ok());
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return bus.StatusCounter("tracker", "feed.asterix.refused") >= 4;
  })) << all_logs();
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return bus.StatusCounter("tracker", "feed.asterix.unknown_source") >= 1;
  })) << all_logs();
  const std::int64_t before = bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.plots");
  EXPECT_TRUE(bus.RunUntil(
      5s,
      [&] {
        return bus.StatusCounter("tracker", "feed.asterix.sensor.radar1.plots") > before + 10;
      }))
      << "the feed stopped after the bad datagrams\n"
      << all_logs();
  EXPECT_EQ(bus.StatusCounter("tracker", "feed.asterix.connected"), 1);

  for (Subprocess* p : {agent.get(), &traffic, &tracker}) p->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
  EXPECT_EQ(traffic.Wait(10s), 0) << Logs(traffic);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

// An SDPS's CAT062 system track of an aircraft nobody else sees: published
// as a SYSTEM track with its identity, until its last message.
TEST(AsterixIntegration, ASystemTrackIsPublishedUntilItsLastMessage) {
  TempDir dir;
  Observer bus;
  const std::uint16_t port = FreeUdpPort();
  ASSERT_NE(port, 0);
  Subprocess tracker(
      {WELLCLEAR_TRACKER_EXE, "--config",
       dir.File("tracker.textproto",
                std::string("dds_plots: false\n") + kOrigin +
                    "asterix { listen { host: \"127.0.0.1\" port: " + std::to_string(port) +
                    " } name: \"sdps\"\n  sensors { sac: 0 sic: 9 name: \"sdps1\" } }\n")
           .string(),
       "--domain", Domain()});
  ASSERT_TRUE(tracker.WaitForStderr("listening on udp", 10s)) << Logs(tracker);
  Result<net::UdpSocket> sender = net::UdpSocket::Connect("127.0.0.1", port);
  ASSERT_TRUE(sender.ok()) << sender.error().message;
  const geo::LocalFrame frame(geo::Geodetic{48.3538, 11.7861, 453.0});
  const auto send = [&](double east_m, bool last) {
    feeds::AsterixSystemTrack t;
    t.sac = 0;
    t.sic = 9;
    t.track_number = 12;
    const StampNs now = WallClockNowNs();
    t.time_of_track_s = NsToSeconds(now % (86400 * kNsPerSecond));
    const geo::Geodetic at = frame.ToGeodetic({east_m, 700.0, 0.0});
    t.latitude_deg = at.latitude_deg;
    t.longitude_deg = at.longitude_deg;
    t.vx_mps = 40.0;
    t.vy_mps = 0.0;
    t.address = 0x3C4B2A;
    t.callsign = "SDPS1";
    if (last) t.status = feeds::AsterixTrackStatus{.last_message = true};
    const feeds::AsterixSystemTrack records[] = {t};
    auto block = feeds::EncodeAsterixBlock(records);
    ASSERT_TRUE(block.ok()) << block.error().message;
    ASSERT_TRUE(sender.value().Send(block.value()).ok());
  };
  for (int k = 0; k < 8; ++k) {
    send(-400.0 + 20.0 * k, false);
    bus.RunUntil(500ms, [] { return false; });
  }
  ASSERT_TRUE(bus.tracks.count("S0-9-12")) << Logs(tracker);
  const Track& t = bus.tracks["S0-9-12"].back();
  EXPECT_EQ(t.source, TrackSource::kSystem);
  EXPECT_EQ(t.external_id, "3C4B2A");
  EXPECT_EQ(t.callsign, "SDPS1");
  EXPECT_EQ(t.status, TrackStatus::kConfirmed);
  EXPECT_NEAR(t.velocity.x(), 40.0, 0.01);
  EXPECT_NEAR(t.position.y(), 700.0, 1.0);
  send(-400.0 + 20.0 * 8, true);
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return bus.StatusCounter("tracker", "system_tracks.ended") == 1 &&
           bus.StatusCounter("tracker", "system_tracks.live") == 0;
  })) << Logs(tracker);
  EXPECT_GE(bus.StatusCounter("tracker", "feed.sdps.sensor.sdps1.system_tracks"), 9);
  tracker.Signal(SIGTERM);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

// A drone flying a square at 6 m/s, 60 m up, broadcasting at 1 Hz with a
// GNSS error of σ = 1 m per axis (stated: < 3 m at 95 %).
TEST(RemoteIdIntegration, ADronesTrackCarriesItsIdentityAndOperatorAndFollowsTheTruth) {
  TempDir dir;
  Observer bus;
  const std::uint16_t port = FreeUdpPort();
  ASSERT_NE(port, 0);
  dir.File(
      "scenario.textproto",
      "name: \"one drone\"\nduration_s: 120\n"
      "obstacles { id: \"drone1\" radius_m: 1 kind: \"drone\" altitude_m: 60\n"
      "  path { position { x: 0 y: 0 } waypoints { x: 100 y: 0 } waypoints { x: 100 y: 100 }\n"
      "         waypoints { x: 0 y: 100 } waypoints { x: 0 y: 0 } speed_mps: 6 loop: true } }\n");
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      dir.File("tracker.textproto",
                               std::string("dds_plots: false\nremote_id_radius_m: 3\n") + kOrigin +
                                   "remote_id { listen { host: \"127.0.0.1\" port: " +
                                   std::to_string(port) + " } name: \"rid\" }\n")
                          .string(),
                      "--domain", Domain()});
  ASSERT_TRUE(tracker.WaitForStderr("listening on udp", 10s)) << Logs(tracker);
  Subprocess traffic({WELLCLEAR_TRAFFIC_EXE, "--config",
                      dir.File("traffic.textproto",
                               std::string("scenario: \"scenario.textproto\"\nseed: 2\n") +
                                   kOrigin + "remote_id { send_to { host: \"127.0.0.1\" port: " +
                                   std::to_string(port) + " } rate_hz: 1 position_sigma_m: 1 }\n")
                          .string(),
                      "--domain", Domain()});
  auto all_logs = [&] { return Logs(traffic) + Logs(tracker); };
  // 40 s: most of the square, its corners included.
  bus.RunUntil(40s, [] { return false; });

  ASSERT_EQ(bus.tracks.size(), 1U) << all_logs();
  const std::vector<Track>& track = bus.tracks.begin()->second;
  const std::vector<TruthState>& truth = bus.truths["drone1"];
  ASSERT_GT(truth.size(), 100U) << all_logs();
  const Track& last = track.back();
  EXPECT_EQ(last.source, TrackSource::kRemoteId);
  EXPECT_EQ(last.external_id, "WCdrone1");
  EXPECT_DOUBLE_EQ(last.radius_m, 3.0);
  EXPECT_NEAR(last.altitude_m, 60.0, 0.5);
  ASSERT_TRUE(last.operator_known);
  EXPECT_LT(last.operator_position.norm(), 5.0) << "the take-off point, (0, 0)";
  // The track against the truth at the track's stamps (the truth is
  // published at 10 Hz: the nearest sample, moved to the stamp).
  double sum_squares = 0.0, worst = 0.0;
  int compared = 0;
  for (const Track& t : track) {
    if (t.status != TrackStatus::kConfirmed) continue;
    const TruthState* nearest = nullptr;
    for (const TruthState& s : truth) {
      if (nearest == nullptr ||
          std::abs(s.stamp_ns - t.stamp_ns) < std::abs(nearest->stamp_ns - t.stamp_ns))
        nearest = &s;
    }
    if (nearest == nullptr || std::abs(nearest->stamp_ns - t.stamp_ns) > 100'000'000) continue;
    const Vec2 at =
        nearest->position + nearest->velocity * NsToSeconds(t.stamp_ns - nearest->stamp_ns);
    const double e = (t.position - at).norm();
    sum_squares += e * e;
    worst = std::max(worst, e);
    ++compared;
  }
  ASSERT_GT(compared, 100) << all_logs();
  const double rms = std::sqrt(sum_squares / compared);
  std::cout << "Remote ID track vs truth: RMS " << rms << " m, worst " << worst << " m over "
            << compared << " track samples\n";
  RecordProperty("remote_id_track_rms_m", std::to_string(rms));
  // The reports' own error is √2 × 1 m RMS; the filtered track is no worse,
  // and its worst (the corners, where the constant-velocity model lags)
  // stays inside the stated 3 m bound plus the turn.
  EXPECT_LT(rms, 1.5);
  EXPECT_LT(worst, 6.0);
  EXPECT_GE(bus.StatusCounter("tracker", "feed.rid.drones"), 1);
  EXPECT_EQ(bus.StatusCounter("tracker", "feed.rid.refused"), 0);

  for (Subprocess* p : {&traffic, &tracker}) p->Signal(SIGTERM);
  EXPECT_EQ(traffic.Wait(10s), 0) << Logs(traffic);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

}  // namespace
}  // namespace wellclear::integration
