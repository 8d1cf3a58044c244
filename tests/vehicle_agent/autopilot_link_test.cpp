// The agent's AutopilotSession over a real UDP socket against a fake PX4
// written by others' code (tests/mavlink/fake_autopilot.js on npm's
// node-mavlink, installed by the mavlink_peer_setup fixture): OFFBOARD after
// a second of setpoints, the vehicle placed through its EKF origin 1 km away
// and flying the command through a response that is not the paper's model,
// LINK_LOST when the autopilot stops or the link is cut, ACTIVE again when
// it is back in OFFBOARD, PILOT when the mode is taken away or was lost.
// Then MavlinkBackend itself (its link thread, driven like the agent's 20 Hz
// control step): an autopilot process killed and a new one started, over
// UDP and TCP, is asked for its streams and its EKF origin again; LINK_LOST
// is timed from the fake's last HEARTBEAT.
#include <signal.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "autopilot_session.hpp"
#include "fixtures.hpp"
#include "mavlink_backend.hpp"
#include "subprocess.hpp"
#include "temp_dir.hpp"

#include "wellclear/mavlink/codec.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::agent {
namespace {

using namespace std::chrono_literals;
using integration::Subprocess;

// The session, the socket and the loop the backend will run: 20 Hz, each
// step taking what arrived, ticking, sending the setpoint and what the
// session queued.
class Harness {
 public:
  Harness() : udp_(Open()), session_(Options()) {}

  [[nodiscard]] std::uint16_t port() const { return udp_.port(); }
  AutopilotSession& session() { return session_; }
  std::uint64_t datagrams_in() const { return datagrams_in_; }

  /// Runs the loop until `done` or `seconds` pass; returns whether `done`.
  bool RunUntil(double seconds, const std::function<bool()>& done) {
    const std::int64_t end = MonotonicNowNs() + SecondsToNs(seconds);
    while (MonotonicNowNs() < end) {
      Step();
      if (done()) return true;
    }
    return false;
  }

 private:
  static net::UdpSocket Open() {
    Result<net::UdpSocket> udp = net::UdpSocket::Listen("127.0.0.1", 0);
    if (!udp.ok()) throw std::runtime_error(udp.error().message);
    return std::move(udp).value();
  }
  static AutopilotOptions Options() {
    AutopilotOptions o;
    o.kind = AutopilotKind::kPx4;
    o.origin = {48.3538, 11.7861, 453.0};
    o.layer_altitude_m = 20.0;
    return o;
  }

  void Step() {
    const std::int64_t next = MonotonicNowNs() + SecondsToNs(0.05);
    std::vector<std::uint8_t> buffer(2048);
    for (std::chrono::milliseconds wait = 50ms;; wait = 0ms) {
      Result<std::size_t> n = udp_.Receive(std::span<std::uint8_t>(buffer), wait);
      if (!n.ok() || n.value() == 0) break;
      ++datagrams_in_;
      parser_.Parse(std::span<const std::uint8_t>(buffer.data(), n.value()),
                    [&](const mavlink::Received& r) { session_.OnMessage(r, WallClockNowNs()); });
      if (MonotonicNowNs() >= next) break;
    }
    const StampNs now = WallClockNowNs();
    session_.Tick(now);
    std::vector<mavlink::Message> out = session_.TakeOutgoing();
    if (auto setpoint = session_.Setpoint(now)) out.emplace_back(*setpoint);
    for (const mavlink::Message& m : out) {
      frame_.clear();
      mavlink::Encode({sequence_++, 1, 191}, m, frame_);
      if (udp_.has_peer()) (void)udp_.Send(frame_);
    }
  }

  net::UdpSocket udp_;
  mavlink::Parser parser_;
  AutopilotSession session_;
  std::vector<std::uint8_t> frame_;
  std::uint8_t sequence_ = 0;
  std::uint64_t datagrams_in_ = 0;
};

std::unique_ptr<Subprocess> StartFake(std::uint16_t port, const std::string& offboard_loss_s) {
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_NODE_EXE, WELLCLEAR_FAKE_AUTOPILOT_JS, WELLCLEAR_PEER_DIR, std::to_string(port),
      "--offboard-loss", offboard_loss_s, "--delay-ms", "80", "--omega", "4"});
}

nlohmann::json Stats(Subprocess& fake) {
  fake.Signal(SIGUSR2);
  const std::optional<std::string> line = fake.ReadLine(2000ms);
  if (!line) return {};
  return nlohmann::json::parse(*line);
}

TEST(AutopilotLink, Px4FliesTheCommandAndTheModeIsTakenAway) {
  Harness h;
  auto fake = StartFake(h.port(), "1");
  AutopilotSession& s = h.session();

  // Heard, streaming, then OFFBOARD once PX4 has had a second of setpoints.
  ASSERT_TRUE(h.RunUntil(10, [&] { return s.state() == SessionState::kActive; }))
      << ToString(s.state()) << "; " << s.last_refusal() << "\n"
      << integration::Logs(*fake);
  // Asked only once PX4 would grant it: no refusal.
  EXPECT_EQ(s.refusals(), 0U) << s.last_refusal();
  // The EKF origin is 1 km north and 1 km east: so is the vehicle.
  ASSERT_TRUE(h.RunUntil(5, [&] { return s.kinematics().has_value(); }));
  EXPECT_NEAR(s.kinematics()->position.x(), 1000.0, 2.0);
  EXPECT_NEAR(s.kinematics()->position.y(), 1000.0, 2.0);

  // 2 m/s east, north 1: the vehicle follows (second order, 80 ms late).
  s.SetCommand(Vec2(2.0, 1.0));
  const Vec2 start = s.kinematics()->position;
  h.RunUntil(3, [] { return false; });
  ASSERT_EQ(s.state(), SessionState::kActive);
  EXPECT_NEAR(s.kinematics()->velocity.x(), 2.0, 0.2);
  EXPECT_NEAR(s.kinematics()->velocity.y(), 1.0, 0.2);
  EXPECT_GT(s.kinematics()->position.x() - start.x(), 3.0);

  // The pilot takes over: PILOT at its next HEARTBEAT, and no setpoint or
  // mode request after it.
  fake->Signal(SIGHUP);
  ASSERT_TRUE(h.RunUntil(3, [&] { return s.state() == SessionState::kPilot; }));
  const nlohmann::json before = Stats(*fake);
  h.RunUntil(2, [] { return false; });
  const nlohmann::json after = Stats(*fake);
  ASSERT_FALSE(after.is_null()) << integration::Logs(*fake);
  EXPECT_EQ(after["mode"], "POSCTL");
  EXPECT_LE(after["setpoints_since_pilot"].get<int>(), 1) << after.dump();
  EXPECT_EQ(after["mode_requests"], before["mode_requests"]) << after.dump();
  EXPECT_EQ(s.state(), SessionState::kPilot);
}

TEST(AutopilotLink, LinkLostWhenTheAutopilotStopsAndBackInOffboardItResumes) {
  Harness h;
  // A long offboard-loss time: PX4 configured to stay in OFFBOARD through
  // a short outage.
  auto fake = StartFake(h.port(), "30");
  AutopilotSession& s = h.session();
  ASSERT_TRUE(h.RunUntil(10, [&] { return s.state() == SessionState::kActive; }))
      << ToString(s.state()) << "\n"
      << integration::Logs(*fake);

  fake->Signal(SIGSTOP);  // the link goes silent
  const std::int64_t stopped = MonotonicNowNs();
  ASSERT_TRUE(h.RunUntil(4, [&] { return s.state() == SessionState::kLinkLost; }));
  const double detected_s = NsToSeconds(MonotonicNowNs() - stopped);
  // The last HEARTBEAT came up to 1 s before the stop; the timeout is 1 s,
  // and the loop ticks at 20 Hz.
  EXPECT_LE(detected_s, 2.2);
  EXPECT_FALSE(s.Setpoint(WallClockNowNs()));

  fake->Signal(SIGCONT);
  ASSERT_TRUE(h.RunUntil(4, [&] { return s.state() == SessionState::kActive; }))
      << ToString(s.state()) << "\n"
      << integration::Logs(*fake);
  const nlohmann::json stats = Stats(*fake);
  EXPECT_EQ(stats["mode"], "OFFBOARD") << stats.dump();
}

TEST(AutopilotLink, BackOutOfOffboardAfterTheOutageItIsPilot) {
  Harness h;
  auto fake = StartFake(h.port(), "1");  // PX4's default: leaves OFFBOARD without setpoints
  AutopilotSession& s = h.session();
  ASSERT_TRUE(h.RunUntil(10, [&] { return s.state() == SessionState::kActive; }));
  // The link is cut (the autopilot runs on, hearing nothing): its failsafe
  // leaves OFFBOARD after 1 s without setpoints.
  fake->Signal(SIGWINCH);
  ASSERT_TRUE(h.RunUntil(4, [&] { return s.state() == SessionState::kLinkLost; }));
  h.RunUntil(1.5, [] { return false; });
  fake->Signal(SIGWINCH);
  ASSERT_TRUE(h.RunUntil(4, [&] { return s.state() != SessionState::kLinkLost; }))
      << integration::Logs(*fake);
  EXPECT_EQ(s.state(), SessionState::kPilot);
  const nlohmann::json before = Stats(*fake);
  h.RunUntil(2, [] { return false; });
  const nlohmann::json after = Stats(*fake);
  EXPECT_EQ(after["mode"], "POSCTL");
  EXPECT_EQ(after["mode_requests"], before["mode_requests"]) << after.dump();
}

// ---- MavlinkBackend against fake autopilot processes -------------------------

std::unique_ptr<Subprocess> StartFakeWith(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {WELLCLEAR_NODE_EXE, WELLCLEAR_FAKE_AUTOPILOT_JS,
                                   WELLCLEAR_PEER_DIR};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<Subprocess>(argv);
}

std::uint16_t FreeUdpPort() {
  Result<net::UdpSocket> s = net::UdpSocket::Listen("127.0.0.1", 0);
  if (!s.ok()) throw std::runtime_error(s.error().message);
  return s.value().port();
}

// The last line of the fake's --heartbeat-log (wall-clock ms), or 0.
double LastHeartbeatMs(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? 0.0 : std::stod(last);
}

// A MavlinkBackend with its log kept, driven like the agent's control step:
// every 50 ms Read, Override and (when the law may fly) Command.
class Driven {
 public:
  explicit Driven(const MavlinkOptions& options)
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(2000)),
        log_(std::make_shared<spdlog::logger>("agent", sink_)) {
    Result<std::unique_ptr<MavlinkBackend>> b = MavlinkBackend::Start(options, log_);
    if (!b.ok()) throw std::runtime_error(b.error().message);
    backend_ = std::move(b).value();
  }

  MavlinkBackend& backend() { return *backend_; }
  [[nodiscard]] const std::optional<avoidance::Kinematics>& own() const { return own_; }
  [[nodiscard]] std::optional<VehicleMode> mode() const { return mode_; }
  /// Wall-clock ms of the first step that saw `mode`, since the last Clear().
  [[nodiscard]] std::optional<double> first_seen_ms(VehicleMode mode) const {
    const auto it = first_seen_ms_.find(mode);
    return it == first_seen_ms_.end() ? std::nullopt : std::optional(it->second);
  }
  void ClearSeen() { first_seen_ms_.clear(); }
  [[nodiscard]] std::string Logs() const {
    std::string text;
    for (const std::string& line : sink_->last_formatted()) text += line;
    return text;
  }
  [[nodiscard]] bool Logged(const std::string& text) const {
    return Logs().find(text) != std::string::npos;
  }

  /// Steps until `done` or `seconds` pass; returns whether `done`.
  bool RunUntil(double seconds, const std::function<bool()>& done) {
    const std::int64_t end = MonotonicNowNs() + SecondsToNs(seconds);
    std::int64_t next = MonotonicNowNs();
    while (MonotonicNowNs() < end) {
      Step();
      if (done()) return true;
      next += SecondsToNs(0.05);
      const std::int64_t wait = next - MonotonicNowNs();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    return false;
  }

 private:
  void Step() {
    const StampNs now = WallClockNowNs();
    own_ = backend_->Read(now);
    mode_ = backend_->Override();
    const VehicleMode shown = mode_.value_or(VehicleMode::kEnRoute);
    first_seen_ms_.emplace(shown, static_cast<double>(now) * 1e-6);
    if (mode_ != VehicleMode::kPilot && mode_ != VehicleMode::kLinkLost)
      backend_->Command(Vec2(0.0, 0.0), now);
  }

  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<MavlinkBackend> backend_;
  std::optional<avoidance::Kinematics> own_;
  std::optional<VehicleMode> mode_;
  std::map<VehicleMode, double> first_seen_ms_;
};

MavlinkOptions BackendOptions(MavlinkLinkOptions::Kind kind, std::uint16_t port,
                              AutopilotKind autopilot) {
  MavlinkOptions o;
  o.link.kind = kind;
  o.link.port = port;
  o.autopilot.kind = autopilot;
  o.autopilot.origin = {48.3538, 11.7861, 453.0};
  o.autopilot.layer_altitude_m = 20.0;
  o.autopilot.geoid_undulation_m = 0.0;
  o.vehicle_id = "uav1";
  return o;
}

// 1. PX4 over UDP: placed through the EKF origin (not HOME_POSITION, 500 m
//    away, which is logged); LINK_LOST timed from its last HEARTBEAT; the
//    process killed and a new one started, with another EKF origin: it is
//    asked for its streams and origin again, and the vehicle placed anew.
TEST(AutopilotLink, BackendPlacesByTheEkfOriginAndAsksANewAutopilotProcessAgain) {
  integration::TempDir dir;
  const std::string heartbeats = dir.Path("heartbeats.log");
  const std::uint16_t port = FreeUdpPort();
  Driven d(BackendOptions(MavlinkLinkOptions::Kind::kUdpListen, port, AutopilotKind::kPx4));
  auto fake = StartFakeWith({std::to_string(port), "--offboard-loss", "30", "--start", "10,20",
                             "--heartbeat-log", heartbeats});
  auto placed_at = [&](double east, double north) {
    return d.own() && std::abs(d.own()->position.x() - east) < 2.0 &&
           std::abs(d.own()->position.y() - north) < 2.0;
  };
  ASSERT_TRUE(d.RunUntil(10, [&] { return !d.mode() && placed_at(1020.0, 1010.0); }))
      << d.Logs() << integration::Logs(*fake);
  // HOME_POSITION read and said, not used.
  ASSERT_TRUE(d.RunUntil(3, [&] { return d.Logged("HOME_POSITION is 500 m from the EKF origin"); }))
      << d.Logs();
  ASSERT_TRUE(d.RunUntil(3, [&] { return d.backend().Altitude().has_value(); }));
  EXPECT_NEAR(d.backend().Altitude()->first, 0.0, 0.1);  // at the EKF origin's height
  const nlohmann::json first = Stats(*fake);
  EXPECT_EQ(first.value("position_rate_hz", 0.0), 50.0) << first.dump();
  EXPECT_EQ(first.value("global_rate_hz", 0.0), 2.0) << first.dump();
  EXPECT_GE(first.value("home_requests", 0), 1) << first.dump();
  EXPECT_FALSE(d.Logged("GLOBAL_POSITION_INT is")) << d.Logs();  // the check agrees

  // Killed just after a HEARTBEAT went out: LINK_LOST seen by the first
  // control step after that HEARTBEAT + the 1 s timeout (+ scheduling).
  const double before_ms = LastHeartbeatMs(heartbeats);
  ASSERT_TRUE(integration::PollUntil(
      3s, [&] { return LastHeartbeatMs(heartbeats) > before_ms; }, 2ms));
  fake->Signal(SIGKILL);
  const double last_heartbeat_ms = LastHeartbeatMs(heartbeats);
  fake->Wait(5s);
  d.ClearSeen();
  ASSERT_TRUE(d.RunUntil(4, [&] { return d.mode() == VehicleMode::kLinkLost; })) << d.Logs();
  const double lost_after_s = (*d.first_seen_ms(VehicleMode::kLinkLost) - last_heartbeat_ms) * 1e-3;
  std::cout << "LINK_LOST seen " << lost_after_s << " s after the last HEARTBEAT was sent\n";
  EXPECT_GE(lost_after_s, 1.0 - 0.01);         // never before the timeout
  EXPECT_LE(lost_after_s, 1.0 + 0.05 + 0.25);  // the timeout, a control period, scheduling

  // A new autopilot process: it knows nothing of the rates asked of the old
  // one, and its EKF origin is elsewhere (500 m north, 200 m west of the
  // old one).
  fake = StartFakeWith({std::to_string(port), "--offboard-loss", "30", "--origin", "1500,800"});
  ASSERT_TRUE(d.RunUntil(10, [&] { return placed_at(800.0, 1500.0); }))
      << d.Logs() << integration::Logs(*fake);
  const nlohmann::json second = Stats(*fake);
  EXPECT_EQ(second.value("position_rate_hz", 0.0), 50.0) << second.dump();
  EXPECT_EQ(second.value("global_rate_hz", 0.0), 2.0) << second.dump();
  EXPECT_GE(second.value("origin_requests", 0), 1) << second.dump();
  // It came up in POSCTL, not in the OFFBOARD it was in: PILOT, until resumed.
  EXPECT_EQ(d.mode(), VehicleMode::kPilot);
  d.backend().Resume();
  ASSERT_TRUE(d.RunUntil(10, [&] { return !d.mode(); })) << d.Logs();
  EXPECT_EQ(Stats(*fake).value("mode", ""), "OFFBOARD");
}

// 2. ArduPilot over TCP: the process killed, the backend reconnecting every
//    second; a new process on the same port is asked for everything again.
TEST(AutopilotLink, BackendReconnectsOverTcpAndAsksTheNewAutopilotForStreamsAndOrigin) {
  auto fake = StartFakeWith({"0", "--tcp", "--autopilot", "ardupilot"});
  const std::optional<std::string> line = fake->ReadLine(10s);
  ASSERT_TRUE(line) << integration::Logs(*fake);
  const int port = nlohmann::json::parse(*line).value("tcp_port", 0);
  ASSERT_GT(port, 0) << *line;
  MavlinkOptions options =
      BackendOptions(MavlinkLinkOptions::Kind::kTcpConnect, static_cast<std::uint16_t>(port),
                     AutopilotKind::kArduPilot);
  options.autopilot.layer_altitude_m = 10.0;  // where it hovers: GUIDED holds it
  Driven d(options);
  ASSERT_TRUE(d.RunUntil(10, [&] { return !d.mode() && d.own().has_value(); }))
      << d.Logs() << integration::Logs(*fake);
  EXPECT_NEAR(d.own()->position.x(), 1000.0, 2.0);
  EXPECT_NEAR(d.backend().Altitude()->first, 10.0, 0.5);  // hovering at 10 m

  fake->Signal(SIGKILL);
  fake->Wait(5s);
  ASSERT_TRUE(d.RunUntil(4, [&] { return d.mode() == VehicleMode::kLinkLost; })) << d.Logs();
  fake = StartFakeWith({std::to_string(port), "--tcp", "--autopilot", "ardupilot", "--origin",
                        "600,900", "--start-alt", "12"});
  ASSERT_TRUE(fake->ReadLine(10s)) << integration::Logs(*fake);
  ASSERT_TRUE(
      d.RunUntil(10, [&] { return d.own() && std::abs(d.own()->position.y() - 600.0) < 2.0; }))
      << d.Logs() << integration::Logs(*fake);
  EXPECT_NEAR(d.own()->position.x(), 900.0, 2.0);
  EXPECT_NEAR(d.backend().Altitude()->first, 12.0, 0.5);
  const nlohmann::json stats = Stats(*fake);
  EXPECT_EQ(stats.value("connections", 0), 1) << stats.dump();
  EXPECT_EQ(stats.value("position_rate_hz", 0.0), 50.0) << stats.dump();
  EXPECT_GE(stats.value("origin_requests", 0), 1) << stats.dump();
  EXPECT_TRUE(d.Logged("open")) << d.Logs();
  // It came up in LOITER, not the GUIDED it was in: PILOT.
  EXPECT_EQ(d.mode(), VehicleMode::kPilot);
}

}  // namespace
}  // namespace wellclear::agent
