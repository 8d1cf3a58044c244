// The agent's AutopilotSession over a real UDP socket against a fake PX4
// written by others' code (tests/mavlink/fake_autopilot.js on npm's
// node-mavlink, installed by the mavlink_peer_setup fixture): OFFBOARD after
// a second of setpoints, the vehicle placed through its EKF origin 1 km away
// and flying the command through a response that is not the paper's model,
// LINK_LOST when the autopilot stops or the link is cut, ACTIVE again when
// it is back in OFFBOARD, PILOT when the mode is taken away or was lost.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "autopilot_session.hpp"
#include "subprocess.hpp"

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

}  // namespace
}  // namespace wellclear::agent
