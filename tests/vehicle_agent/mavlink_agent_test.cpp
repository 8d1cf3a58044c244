// wellclear-agent with `backend: MAVLINK` as a real process, flying a fake
// autopilot written on others' code (tests/mavlink/fake_autopilot.js on npm's
// node-mavlink) whose velocity loop is not the paper's model: second order,
// ω = 4 rad/s, ζ = 0.7, 80 ms late — so the agent's gain_l = 5 is wrong, as
// on a real vehicle. Everything else is real too: wellclear-traffic and
// wellclear-tracker over DDS on the loopback configuration.
//   1. PX4 over UDP: the paper's converging encounter on radar tracks —
//      clearance kept, arrival; the link cut (the autopilot stopped) is
//      LINK_LOST in time, and back in OFFBOARD it is commanded again; the
//      mode taken away is PILOT, with no setpoint and no mode request after
//      it, until a new Mission revision;
//   2. ArduPilot over TCP: GUIDED, armed and taken off because the config
//      says so; a muted link is LINK_LOST and, GUIDED kept, ACTIVE again;
//      the autopilot's ADS-B receiver's traffic becomes an identified track;
//   3. before the vehicle is placed (no autopilot, then one that never gives
//      its EKF origin, then silent): no state at all — no made-up position —
//      but the mode and why in the agent's status; placed once the fake
//      autopilot answers.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/mavlink/codec.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;
using namespace std::chrono_literals;

// The airspace origin of the fake (its EKF origin is 1 km north and east).
constexpr const char* kOrigin =
    "origin { latitude_deg: 48.3538 longitude_deg: 11.7861 height_m: 453 }\n";

class Observer : public BusObserver {
 public:
  Observer()
      : participant_(bus::testing::TestDomain()),
        states_(participant_),
        truths_(participant_),
        statuses_(participant_),
        tracks_(participant_),
        plots_(participant_),
        missions_(participant_) {}

  void Poll() override {
    (void)states_.TakeAll([&](VehicleState&& s) { states[s.vehicle_id].push_back(std::move(s)); });
    (void)truths_.TakeAll([&](TruthState&& t) { truths[t.object_id].push_back(std::move(t)); });
    (void)statuses_.TakeAll([&](ServiceStatus&& s) { last_status[s.kind] = std::move(s); });
    (void)tracks_.TakeAll([&](Track&& t) { tracks.push_back(std::move(t)); });
    (void)plots_.TakeAll([&](Plot&& p) { plots.push_back(std::move(p)); });
  }
  [[nodiscard]] bool InMode(const std::string& id, VehicleMode mode) const {
    const auto it = states.find(id);
    return it != states.end() && !it->second.empty() && it->second.back().mode == mode;
  }
  /// The stamp of the first state of `id` in `mode` after `after_ns`.
  [[nodiscard]] std::optional<StampNs> FirstIn(const std::string& id, VehicleMode mode,
                                               StampNs after_ns) const {
    const auto it = states.find(id);
    if (it == states.end()) return std::nullopt;
    for (const VehicleState& s : it->second) {
      if (s.stamp_ns > after_ns && s.mode == mode) return s.stamp_ns;
    }
    return std::nullopt;
  }
  bus::Writer<Mission>& missions() { return missions_; }

  std::map<std::string, std::vector<VehicleState>> states;
  std::map<std::string, std::vector<TruthState>> truths;
  std::map<std::string, ServiceStatus> last_status;  // by kind
  std::vector<Track> tracks;
  std::vector<Plot> plots;

 private:
  bus::Participant participant_;
  bus::Reader<VehicleState> states_;
  bus::Reader<TruthState> truths_;
  bus::Reader<ServiceStatus> statuses_;
  bus::Reader<Track> tracks_;
  bus::Reader<Plot> plots_;
  bus::Writer<Mission> missions_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The last line of the fake's --heartbeat-log: when its last HEARTBEAT was
// sent, wall-clock ns; 0 before the first.
StampNs LastHeartbeatNs(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? 0 : static_cast<StampNs>(std::stod(last) * 1e6);
}

// A UDP port free a moment ago (the agent listens there; the fake sends to it).
std::uint16_t FreeUdpPort() {
  Result<net::UdpSocket> s = net::UdpSocket::Listen("127.0.0.1", 0);
  if (!s.ok()) throw std::runtime_error(s.error().message);
  return s.value().port();
}

std::unique_ptr<Subprocess> StartFake(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {WELLCLEAR_NODE_EXE, WELLCLEAR_FAKE_AUTOPILOT_JS,
                                   WELLCLEAR_PEER_DIR};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<Subprocess>(argv);
}

nlohmann::json FakeStats(Subprocess& fake) {
  fake.Signal(SIGUSR2);
  for (int i = 0; i < 5; ++i) {
    const std::optional<std::string> line = fake.ReadLine(2000ms);
    if (!line) return {};
    nlohmann::json j = nlohmann::json::parse(*line, nullptr, false);
    if (j.is_object() && j.contains("mode")) return j;
  }
  return {};
}

std::unique_ptr<Subprocess> StartAgent(const TempDir& dir, const std::string& config) {
  return std::make_unique<Subprocess>(
      std::vector<std::string>{WELLCLEAR_AGENT_EXE, "--config",
                               dir.File("agent.textproto", config).string(), "--domain", Domain()});
}

// The paper's converging encounter flown through a fake PX4 over UDP, the
// agent assuming `gain_l`; the fake logs its velocity loop to `log_path`.
struct Encounter {
  std::unique_ptr<Subprocess> fake, agent, traffic, tracker;
  std::string heartbeat_log;    // the fake's --heartbeat-log
  double min_true_m = 1e9;      // truth of the obstacle against the vehicle
  double min_filtered_m = 1e9;  // what the agent published: ξ with its l against the track
  int compared = 0;
  bool avoided = false;
  double arrived_after_s = 0.0;

  [[nodiscard]] std::string AllLogs() const {
    std::string text;
    for (const auto* p : {&fake, &agent, &traffic, &tracker}) {
      if (*p) text += Logs(**p);
    }
    return text;
  }
  void Stop() {
    for (auto* p : {&agent, &traffic, &tracker}) {
      (*p)->Signal(SIGTERM);
      EXPECT_EQ((*p)->Wait(10s), 0) << Logs(**p);
    }
    fake->Signal(SIGTERM);
    fake->Wait(5s);
  }
};

void FlyConverging(const TempDir& dir, Observer& bus, double gain_l, const std::string& log_path,
                   Encounter& e) {
  const std::uint16_t port = FreeUdpPort();
  e.heartbeat_log = log_path + ".heartbeats";
  // uav1 starts at (-30, 0): 1030 m west and 1000 m south of the fake's EKF
  // origin. PX4 configured to stay in OFFBOARD through an outage of up to
  // 30 s (COM_OF_LOSS_T).
  e.fake =
      StartFake({std::to_string(port), "--start", "-1000,-1030", "--delay-ms", "80", "--omega", "4",
                 "--offboard-loss", "30", "--log", log_path, "--heartbeat-log", e.heartbeat_log});
  std::string config =
      AgentConfigText(ConvergingAgent(), "require_surveillance: true\nbackend: MAVLINK\n") +
      kOrigin + "mavlink { udp_listen { port: " + std::to_string(port) + " } altitude_m: 20 }\n";
  config.replace(config.find("gain_l: 5"), 9, "gain_l: " + std::to_string(gain_l));
  e.agent = StartAgent(dir, config);

  // Heard, placed, OFFBOARD; IDLE until the tracker is heard.
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kIdle); }))
      << e.AllLogs();
  ASSERT_TRUE(e.agent->WaitForStderr("CONNECTING -> ACTIVE", 10s)) << e.AllLogs();
  bus.Poll();
  const Vec2 placed = bus.states["uav1"].back().position;
  EXPECT_NEAR(placed.x(), -30.0, 1.0);
  EXPECT_NEAR(placed.y(), 0.0, 1.0);
  EXPECT_EQ(FakeStats(*e.fake).value("mode", ""), "OFFBOARD");

  const StampNs t0 = WallClockNowNs();
  e.traffic = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TRAFFIC_EXE, "--config",
      dir.File("traffic.textproto", ConvergingTrafficConfig(WELLCLEAR_SOURCE_DIR)).string(),
      "--domain", Domain()});
  e.tracker = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TRACKER_EXE, "--config",
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/tracker.textproto", "--domain",
      Domain()});
  ASSERT_TRUE(bus.RunUntil(60s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << e.AllLogs();

  const std::vector<VehicleState>& own = bus.states["uav1"];
  for (const TruthState& t : bus.truths["obstacle1"]) {
    const auto p = PositionAt(own, t.stamp_ns);
    if (!p) continue;
    ++e.compared;
    e.min_true_m = std::min(e.min_true_m, (*p - t.position).norm() - t.radius_m);
  }
  for (const VehicleState& s : own) {
    e.avoided = e.avoided || s.mode == VehicleMode::kAvoiding;
    if (s.stamp_ns > t0 && !s.nearest_obstacle_id.empty() && s.nearest_obstacle_id != "uav1")
      e.min_filtered_m = std::min(e.min_filtered_m, s.nearest_clearance_m);
  }
  e.arrived_after_s = NsToSeconds(own.back().stamp_ns - t0);
  std::cout << "converging through the fake PX4 (2nd order, w 4 rad/s, 80 ms late), gain_l "
            << gain_l << ": min true clearance " << e.min_true_m << " m, min filtered clearance "
            << e.min_filtered_m << " m, arrived after " << e.arrived_after_s << " s\n";
  EXPECT_GT(e.compared, 50);
  EXPECT_TRUE(e.avoided) << "the encounter did not happen";
}

// 1. The paper's l = 5 is wrong for this vehicle: flown anyway, then l
//    fitted from the flight's log with `wellclear-sim fit-gain`, and the
//    encounter flown again with it; then LINK_LOST, PILOT and a new mission.
TEST(MavlinkAgent, Px4FliesTheConvergingEncounterFitsGainLThenLinkLostPilotAndResume) {
  TempDir dir;
  const std::string log_path = dir.Path("fake_velocity.jsonl");
  {
    Observer bus;
    Encounter wrong;
    FlyConverging(dir, bus, 5.0, log_path, wrong);
    if (HasFatalFailure()) return;
    RecordProperty("paper_l_min_true_clearance_m", std::to_string(wrong.min_true_m));
    RecordProperty("paper_l_min_filtered_clearance_m", std::to_string(wrong.min_filtered_m));
    EXPECT_GE(wrong.min_true_m, 0.0);  // no collision even with the wrong model
    wrong.Stop();
  }

  const Completed fit = RunToCompletion({WELLCLEAR_SIM_EXE, "fit-gain", log_path, "--mode",
                                         "OFFBOARD", "--json", dir.Path("fit.json")},
                                        30s);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  std::cout << fit.out;
  const nlohmann::json fitted = nlohmann::json::parse(ReadFile(dir.Path("fit.json")));
  const double gain_l = fitted.at("gain_l").get<double>();
  // Its step response reaches 63 % after about 0.5 s (l ≈ 2 by that rule);
  // over a whole flight the 80 ms delay makes it look slower still: well
  // below the paper's 5 either way.
  EXPECT_GT(gain_l, 0.8);
  EXPECT_LT(gain_l, 3.0);

  Observer bus;
  Encounter e;
  FlyConverging(dir, bus, gain_l, log_path + ".2", e);
  if (HasFatalFailure()) return;
  RecordProperty("fitted_l", std::to_string(gain_l));
  RecordProperty("fitted_l_min_true_clearance_m", std::to_string(e.min_true_m));
  RecordProperty("fitted_l_min_filtered_clearance_m", std::to_string(e.min_filtered_m));
  // With the fitted l the true clearance is the paper's r_s again, less the
  // radar's noise (the bound of the SIMULATED backend's own test); the
  // filtered one, computed with a first-order model of a vehicle that is
  // not first order, stays above 0.
  EXPECT_GE(e.min_true_m, 5.0 - 1.0);
  EXPECT_GT(e.min_filtered_m, 0.0);

  // The link cut: the autopilot stopped just after a HEARTBEAT went out.
  // LINK_LOST published by the first control step after that HEARTBEAT and
  // the 1 s timeout: never before it, and within a control period (50 ms)
  // and the processes' scheduling after it.
  const StampNs previous = LastHeartbeatNs(e.heartbeat_log);
  ASSERT_TRUE(PollUntil(
      3s, [&] { return LastHeartbeatNs(e.heartbeat_log) > previous; }, 2ms));
  e.fake->Signal(SIGSTOP);
  const StampNs last_heartbeat = LastHeartbeatNs(e.heartbeat_log);
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.InMode("uav1", VehicleMode::kLinkLost); }))
      << e.AllLogs();
  const double lost_after_s =
      NsToSeconds(*bus.FirstIn("uav1", VehicleMode::kLinkLost, last_heartbeat) - last_heartbeat);
  std::cout << "LINK_LOST published " << lost_after_s
            << " s after the autopilot's last HEARTBEAT\n";
  EXPECT_GE(lost_after_s, 1.0 - 0.01);         // not before the timeout
  EXPECT_LE(lost_after_s, 1.0 + 0.05 + 0.25);  // timeout, a control period, scheduling
  // Back, still in OFFBOARD: commanded again.
  e.fake->Signal(SIGCONT);
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << e.AllLogs();
  EXPECT_EQ(FakeStats(*e.fake).value("mode", ""), "OFFBOARD");

  // The pilot takes over: PILOT, no setpoint after it and no mode request.
  e.fake->Signal(SIGHUP);
  const StampNs taken = WallClockNowNs();
  ASSERT_TRUE(bus.RunUntil(3s, [&] { return bus.InMode("uav1", VehicleMode::kPilot); }))
      << e.AllLogs();
  const nlohmann::json before = FakeStats(*e.fake);
  bus.RunUntil(2s, [] { return false; });
  const nlohmann::json after = FakeStats(*e.fake);
  ASSERT_TRUE(after.is_object()) << e.AllLogs();
  EXPECT_EQ(after.value("mode", ""), "POSCTL");
  EXPECT_LE(after.value("setpoints_since_pilot", 99), 1) << after.dump();
  EXPECT_EQ(after.value("mode_requests", -1), before.value("mode_requests", -2)) << after.dump();
  EXPECT_TRUE(bus.InMode("uav1", VehicleMode::kPilot));
  // Seen at the autopilot's next HEARTBEAT (1 Hz), published at the next step.
  EXPECT_LE(NsToSeconds(*bus.FirstIn("uav1", VehicleMode::kPilot, taken) - taken), 1.0 + 0.5);

  // A new mission revision gives the agent the vehicle back: OFFBOARD again.
  Mission m;
  m.vehicle_id = "uav1";
  m.stamp_ns = WallClockNowNs();
  m.waypoints = {Vec2(30, -20)};
  m.revision = 1;
  ASSERT_TRUE(bus.missions().Write(m).ok());
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << e.AllLogs();
  EXPECT_EQ(FakeStats(*e.fake).value("mode", ""), "OFFBOARD");
  EXPECT_NEAR(bus.states["uav1"].back().position.y(), -20.0, 2.0);

  // The setpoint stream's regularity from the agent's own send stamps.
  ASSERT_TRUE(bus.RunUntil(3s, [&] {
    return Counter(bus.last_status["agent"], "mavlink.setpoint_interval_p99_us") > 0;
  }));
  const ServiceStatus status = bus.last_status["agent"];
  std::cout << "setpoint interval p50 " << Counter(status, "mavlink.setpoint_interval_p50_us")
            << " us, p99 " << Counter(status, "mavlink.setpoint_interval_p99_us") << " us over "
            << Counter(status, "mavlink.setpoints_sent") << " setpoints\n";
  EXPECT_EQ(Counter(status, "mavlink.bad_crc"), 0);
  EXPECT_EQ(Counter(status, "mavlink.unknown_id"), 0);
  EXPECT_EQ(Counter(status, "mavlink.signed_skipped"), 0);
  EXPECT_EQ(Counter(status, "mavlink.incompatible"), 0);
  EXPECT_EQ(Counter(status, "mavlink.truncated"), 0);
  EXPECT_GE(Counter(status, "mavlink.link_losses"), 1);
  // Placed through the EKF origin, HOME_POSITION 500 m from it said, and
  // GLOBAL_POSITION_INT agreeing with the placement.
  EXPECT_EQ(Counter(status, "mavlink.home_from_ekf_origin_m"), 500);
  EXPECT_GE(Counter(status, "mavlink.placement_difference_cm"), 0);
  EXPECT_LT(Counter(status, "mavlink.placement_difference_cm"), 100);
  EXPECT_TRUE(e.agent->WaitForStderr("HOME_POSITION is 500 m from the EKF origin", 1s));

  e.Stop();
  EXPECT_TRUE(e.agent->WaitForStderr("interval p50", 1s)) << Logs(*e.agent);
}

TEST(MavlinkAgent, ArduPilotOverTcpArmsTakesOffResumesAfterACutAndForwardsAdsb) {
  TempDir dir;
  Observer bus;
  // On the ground, disarmed; an aircraft heard by its ADS-B receiver 200 m
  // north and 300 m west of the airspace origin, flying east at 20 m/s.
  auto fake = StartFake({"0", "--tcp", "--autopilot", "ardupilot", "--disarmed", "--adsb",
                         "4CA2D6,200,-300,0,20,120"});
  const std::optional<std::string> line = fake->ReadLine(10s);
  ASSERT_TRUE(line) << Logs(*fake);
  const int port = nlohmann::json::parse(*line).value("tcp_port", 0);
  ASSERT_GT(port, 0) << *line;

  auto agent = StartAgent(
      dir, AgentConfigText({"uav1", Vec2::Zero(), {Vec2(1000, 1040)}}, "backend: MAVLINK\n") +
               kOrigin + "mavlink { tcp_connect { port: " + std::to_string(port) +
               " } autopilot: ARDUPILOT arm: true altitude_m: 15 "
               "adsb_from_autopilot: true }\n");
  Subprocess tracker({WELLCLEAR_TRACKER_EXE, "--config",
                      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/tracker.textproto",
                      "--domain", Domain()});
  auto logs = [&] { return Logs(*agent) + Logs(*fake) + Logs(tracker); };

  // GUIDED, armed, off the ground, and flown to its waypoint 40 m north
  // while climbing to the layer (1 m/s).
  ASSERT_TRUE(bus.RunUntil(60s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << logs();
  nlohmann::json flying;
  ASSERT_TRUE(PollUntil(
      20s,
      [&] {
        flying = FakeStats(*fake);
        return flying.value("z", 0.0) < -14.0;
      },
      500ms))
      << flying.dump();
  EXPECT_EQ(flying.value("mode", ""), "GUIDED") << flying.dump();
  EXPECT_TRUE(flying.value("armed", false)) << flying.dump();
  EXPECT_NEAR(bus.states["uav1"].back().position.y(), 1040.0, 2.0);

  // A cut TCP link (muted): LINK_LOST; GUIDED kept through it (ArduPilot
  // only stops after its guided timeout), so it is flown again after.
  fake->Signal(SIGWINCH);
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.InMode("uav1", VehicleMode::kLinkLost); }))
      << logs();
  fake->Signal(SIGWINCH);
  ASSERT_TRUE(bus.RunUntil(5s, [&] { return bus.InMode("uav1", VehicleMode::kArrived); }))
      << logs();

  // The aircraft as plots from uav1's receiver, and as an identified track.
  ASSERT_TRUE(bus.RunUntil(10s, [&] {
    return std::any_of(bus.tracks.begin(), bus.tracks.end(), [](const Track& t) {
      return t.external_id == "4CA2D6" && t.status == TrackStatus::kConfirmed;
    });
  })) << logs();
  ASSERT_FALSE(bus.plots.empty());
  const Plot& p = bus.plots.front();
  EXPECT_EQ(p.sensor_id, "uav1/adsb");
  EXPECT_EQ(p.external_id, "4CA2D6");
  EXPECT_TRUE(p.has_altitude);
  // ADSB_ALTITUDE_TYPE_GEOMETRIC: the GNSS height, above the ellipsoid.
  EXPECT_NEAR(p.altitude_m, 120.0 - 453.0, 1.0);
  EXPECT_EQ(p.category, ObjectCategory::kMannedAircraft);  // ADSB_EMITTER_TYPE_LIGHT
  EXPECT_NEAR(p.position.y(), 200.0, 5.0);
  EXPECT_LT(p.position.x(), 0.0);  // west of the origin, moving east
  const auto track = std::find_if(bus.tracks.rbegin(), bus.tracks.rend(),
                                  [](const Track& t) { return t.external_id == "4CA2D6"; });
  EXPECT_EQ(track->source, TrackSource::kAdsb);
  EXPECT_NEAR(track->velocity.x(), 20.0, 3.0);

  agent->Signal(SIGTERM);
  tracker.Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
  EXPECT_EQ(tracker.Wait(10s), 0) << Logs(tracker);
}

// 3. Not placed yet: the agent has no position to publish, so it publishes no
//    VehicleState (none at the configured `position` either), and says its
//    mode and why in its ServiceStatus (DEGRADED, mavlink.placed 0) and once
//    in its log. First nobody on the link; then an autopilot that sends
//    HEARTBEAT but never answers for its EKF origin; then silence
//    (LINK_LOST); then the fake autopilot on the same port: placed.
TEST(MavlinkAgent, NotPlacedYetIsNoStateButTheModeAndWhyInTheStatus) {
  TempDir dir;
  Observer bus;
  const std::uint16_t port = FreeUdpPort();
  auto agent =
      StartAgent(dir, AgentConfigText(ConvergingAgent(), "backend: MAVLINK\n") + kOrigin +
                          "mavlink { udp_listen { port: " + std::to_string(port) + " } }\n");
  const auto status_says = [&](const std::string& text) {
    const auto it = bus.last_status.find("agent");
    return it != bus.last_status.end() && it->second.detail.find(text) != std::string::npos;
  };
  const auto no_state = [&] { return bus.states.find("uav1") == bus.states.end(); };

  // Nobody there.
  ASSERT_TRUE(bus.RunUntil(15s, [&] {
    return status_says("IDLE, not placed: no HEARTBEAT from the autopilot yet");
  })) << Logs(*agent);
  EXPECT_EQ(bus.last_status["agent"].state, ServiceState::kDegraded);
  EXPECT_EQ(Counter(bus.last_status["agent"], "mavlink.placed"), 0);

  // HEARTBEATs of a PX4 (in POSCTL) that never sends GPS_GLOBAL_ORIGIN.
  Result<net::UdpSocket> autopilot = net::UdpSocket::Connect("127.0.0.1", port);
  ASSERT_TRUE(autopilot.ok()) << autopilot.error().message;
  std::uint8_t sequence = 0;
  const auto heartbeat = [&] {
    std::vector<std::uint8_t> frame;
    mavlink::Encode({sequence++, 1, 1},
                    mavlink::Heartbeat{mavlink::mav_type::kQuadrotor, mavlink::mav_autopilot::kPx4,
                                       mavlink::mav_mode_flag::kCustomModeEnabled, 3u << 16,
                                       mavlink::mav_state::kActive},
                    frame);
    ASSERT_TRUE(autopilot.value().Send(frame).ok());
  };
  std::int64_t next_heartbeat_ns = 0;
  ASSERT_TRUE(bus.RunUntil(10s, [&] {
    if (MonotonicNowNs() >= next_heartbeat_ns) {
      heartbeat();
      next_heartbeat_ns = MonotonicNowNs() + 200'000'000;
    }
    return status_says("IDLE, not placed: no EKF origin (GPS_GLOBAL_ORIGIN)") &&
           Counter(bus.last_status, "agent", "mavlink.origin_requests") >= 2;
  })) << Logs(*agent);
  EXPECT_EQ(bus.last_status["agent"].state, ServiceState::kDegraded);
  EXPECT_EQ(Counter(bus.last_status["agent"], "mavlink.placed"), 0);

  // Silent: LINK_LOST, still not placed, still no state.
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return status_says("LINK_LOST, not placed: no EKF origin (GPS_GLOBAL_ORIGIN)");
  })) << Logs(*agent);
  EXPECT_EQ(bus.last_status["agent"].state, ServiceState::kDegraded);
  EXPECT_EQ(Counter(bus.last_status["agent"], "mavlink.placed"), 0);
  bus.RunUntil(1500ms, [] { return false; });  // status and control steps go on
  EXPECT_TRUE(no_state()) << "a state before the vehicle was placed";
  // Said once in the log, not at every step.
  const std::string lost_line =
      "mode LINK_LOST, not placed: no EKF origin (GPS_GLOBAL_ORIGIN) from the autopilot yet; "
      "no vehicle state published until it is";
  const std::string log = agent->err();
  const std::size_t first = log.find(lost_line);
  ASSERT_NE(first, std::string::npos) << Logs(*agent);
  EXPECT_EQ(log.find(lost_line, first + 1), std::string::npos) << Logs(*agent);

  // The fake autopilot on that port answers for its EKF origin (1 km north
  // and east of ours): placed where it is, published, RUNNING.
  auto fake = StartFake({std::to_string(port), "--start", "-1000,-1030"});
  ASSERT_TRUE(bus.RunUntil(20s, [&] { return !no_state(); })) << Logs(*agent) << Logs(*fake);
  const VehicleState& placed = bus.states["uav1"].front();
  EXPECT_NEAR(placed.position.x(), -30.0, 1.0);
  EXPECT_NEAR(placed.position.y(), 0.0, 1.0);
  EXPECT_NE(placed.mode, VehicleMode::kLinkLost);
  ASSERT_TRUE(bus.RunUntil(5s, [&] {
    return Counter(bus.last_status, "agent", "mavlink.placed") == 1 &&
           bus.last_status["agent"].state == ServiceState::kRunning;
  })) << Logs(*agent);
  EXPECT_EQ(bus.last_status["agent"].detail.find("not placed"), std::string::npos);
  EXPECT_TRUE(agent->WaitForStderr("placed at (", 1s)) << Logs(*agent);

  agent->Signal(SIGTERM);
  EXPECT_EQ(agent->Wait(10s), 0) << Logs(*agent);
  fake->Signal(SIGTERM);
  fake->Wait(5s);
}

TEST(MavlinkAgent, BadLinksAreOneClearMessage) {
  TempDir dir;
  // A UDP port that cannot be bound (taken): exit 1, the link named.
  Result<net::UdpSocket> taken = net::UdpSocket::Listen("127.0.0.1", 0);
  ASSERT_TRUE(taken.ok());
  const std::string config =
      AgentConfigText(ConvergingAgent(), "backend: MAVLINK\n") + kOrigin +
      "mavlink { udp_listen { port: " + std::to_string(taken.value().port()) + " } }\n";
  const Completed c =
      RunToCompletion({WELLCLEAR_AGENT_EXE, "--config", dir.File("a.textproto", config).string(),
                       "--domain", Domain()},
                      10s);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(
      c.err.find("backend MAVLINK: udp listen 127.0.0.1:" + std::to_string(taken.value().port())),
      std::string::npos)
      << c.err;
}

}  // namespace
}  // namespace wellclear::integration
