// The agent's MAVLink session without a link: messages in, the clock, and
// what it sends and believes (autopilot_session.hpp).
#include "autopilot_session.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace wellclear::agent {
namespace {

namespace mav = wellclear::mavlink;

constexpr StampNs kT0 = 1'800'000'000'000'000'000;
StampNs At(double s) { return kT0 + static_cast<StampNs>(std::llround(s * 1e9)); }

mav::Received From(std::uint8_t system, std::uint8_t component, mav::Message m) {
  mav::Received r{{}, std::move(m)};
  r.header.system_id = system;
  r.header.component_id = component;
  return r;
}

mav::Heartbeat Px4Heartbeat(bool offboard) {
  mav::Heartbeat h;
  h.type = mav::mav_type::kQuadrotor;
  h.autopilot = mav::mav_autopilot::kPx4;
  h.base_mode = mav::mav_mode_flag::kCustomModeEnabled;
  // Main mode in bits 16–23: OFFBOARD 6, POSCTL 3.
  h.custom_mode = (offboard ? kPx4MainModeOffboard : 3U) << 16;
  return h;
}

mav::Heartbeat ArduHeartbeat(std::uint32_t mode) {
  mav::Heartbeat h;
  h.type = mav::mav_type::kQuadrotor;
  h.autopilot = mav::mav_autopilot::kArdupilotmega;
  h.base_mode = mav::mav_mode_flag::kCustomModeEnabled;
  h.custom_mode = mode;
  return h;
}

std::vector<mav::CommandLong> Commands(const std::vector<mav::Message>& out) {
  std::vector<mav::CommandLong> commands;
  for (const mav::Message& m : out) {
    if (const auto* c = std::get_if<mav::CommandLong>(&m)) commands.push_back(*c);
  }
  return commands;
}

int CountCommand(const std::vector<mav::Message>& out, std::uint16_t command) {
  int n = 0;
  for (const mav::CommandLong& c : Commands(out)) n += c.command == command ? 1 : 0;
  return n;
}

// Commands `command` whose param1 (a message id) is `message_id`.
int CountFor(const std::vector<mav::Message>& out, std::uint16_t command,
             std::uint32_t message_id) {
  int n = 0;
  for (const mav::CommandLong& c : Commands(out))
    n += c.command == command && c.param1 == static_cast<float>(message_id) ? 1 : 0;
  return n;
}

AutopilotOptions Options(AutopilotKind kind) {
  AutopilotOptions o;
  o.kind = kind;
  o.layer_altitude_m = 25.0;
  o.origin = {48.3538, 11.7861, 453.0};
  return o;
}

// Streams setpoints and ticks at 20 Hz from `from_s` to `to_s`, heartbeats
// (when given) at 1 Hz; returns everything sent.
std::vector<mav::Message> Fly(AutopilotSession& s, double from_s, double to_s,
                              const mav::Heartbeat* heartbeat, int* setpoints = nullptr) {
  std::vector<mav::Message> sent;
  for (int i = 0;; ++i) {
    const double t = from_s + 0.05 * i;
    if (t >= to_s - 1e-9) break;
    if (heartbeat != nullptr && i % 20 == 0) s.OnMessage(From(1, 1, *heartbeat), At(t));
    s.Tick(At(t));
    if (s.Setpoint(At(t)) && setpoints != nullptr) ++*setpoints;
    for (mav::Message& m : s.TakeOutgoing()) sent.push_back(std::move(m));
  }
  return sent;
}

TEST(AutopilotSession, Px4GetsOffboardOnlyAfterASecondOfSetpointsAndPilotTakesItBack) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  EXPECT_EQ(s.state(), SessionState::kWaitingForHeartbeat);
  EXPECT_FALSE(s.Setpoint(At(0)));  // nothing before the autopilot is heard
  s.Tick(At(-1.0));                 // but our HEARTBEAT, for a peer waiting to hear from us
  const std::vector<mav::Message> waiting = s.TakeOutgoing();
  ASSERT_EQ(waiting.size(), 1U);
  EXPECT_TRUE(std::holds_alternative<mav::Heartbeat>(waiting[0]));

  const mav::Heartbeat posctl = Px4Heartbeat(false);
  s.OnMessage(From(1, 1, posctl), At(0));
  EXPECT_EQ(s.state(), SessionState::kConnecting);
  const std::vector<mav::Message> first = s.TakeOutgoing();
  ASSERT_EQ(Commands(first).size(), 4U);
  EXPECT_EQ(Commands(first)[0].command, mav::mav_cmd::kSetMessageInterval);
  EXPECT_EQ(Commands(first)[0].param1, 32.0F);      // LOCAL_POSITION_NED
  EXPECT_EQ(Commands(first)[0].param2, 20'000.0F);  // µs: 50 Hz
  EXPECT_EQ(Commands(first)[1].command, mav::mav_cmd::kSetMessageInterval);
  EXPECT_EQ(Commands(first)[1].param1, 33.0F);       // GLOBAL_POSITION_INT
  EXPECT_EQ(Commands(first)[1].param2, 500'000.0F);  // µs: 2 Hz
  EXPECT_EQ(Commands(first)[2].command, mav::mav_cmd::kRequestMessage);
  EXPECT_EQ(Commands(first)[2].param1, 49.0F);  // GPS_GLOBAL_ORIGIN
  EXPECT_EQ(Commands(first)[3].command, mav::mav_cmd::kRequestMessage);
  EXPECT_EQ(Commands(first)[3].param1, 242.0F);  // HOME_POSITION
  EXPECT_TRUE(std::holds_alternative<mav::Heartbeat>(first[0]));

  // 1.15 s of setpoints: not yet (1.2 s: PX4's 1 s and a margin).
  std::vector<mav::Message> sent = Fly(s, 0.0, 1.15, &posctl);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 0);
  sent = Fly(s, 1.15, 1.3, &posctl);
  ASSERT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 1);
  for (const mav::CommandLong& c : Commands(sent)) {
    if (c.command != mav::mav_cmd::kDoSetMode) continue;
    EXPECT_EQ(c.param1, 1.0F);  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    EXPECT_EQ(c.param2, 6.0F);  // PX4 OFFBOARD
    EXPECT_EQ(c.target_system, 1);
    EXPECT_EQ(c.target_component, 1);
  }
  // Not granted yet: asked again once a second.
  sent = Fly(s, 1.3, 3.3, &posctl);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 2);

  const mav::Heartbeat offboard = Px4Heartbeat(true);
  s.OnMessage(From(1, 1, offboard), At(3.3));
  EXPECT_EQ(s.state(), SessionState::kActive);
  EXPECT_EQ(CountCommand(s.TakeOutgoing(), mav::mav_cmd::kComponentArmDisarm), 0);  // arm: false

  // The pilot switches to POSCTL: no setpoint, no mode request, ever.
  s.OnMessage(From(1, 1, posctl), At(3.4));
  EXPECT_EQ(s.state(), SessionState::kPilot);
  int setpoints = 0;
  sent = Fly(s, 3.4, 8.0, &posctl, &setpoints);
  EXPECT_EQ(setpoints, 0);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 0);

  // Resume (a new Mission revision): setpoints, then a mode request after 1.2 s.
  s.Resume();
  EXPECT_EQ(s.state(), SessionState::kConnecting);
  sent = Fly(s, 8.0, 9.5, &posctl, &setpoints);
  EXPECT_GT(setpoints, 20);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 1);
}

TEST(AutopilotSession, LinkLostStopsSetpointsAndResumesOnlyIfStillInOffboard) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  const mav::Heartbeat offboard = Px4Heartbeat(true);
  Fly(s, 0.0, 2.0, &offboard);
  s.OnMessage(From(1, 1, offboard), At(2.0));
  ASSERT_EQ(s.state(), SessionState::kActive);

  // Heartbeats stop: LINK_LOST after the 1 s timeout, within a tick.
  int setpoints = 0;
  Fly(s, 2.0, 2.9, nullptr, &setpoints);
  EXPECT_EQ(s.state(), SessionState::kActive);
  Fly(s, 2.9, 3.1, nullptr);
  EXPECT_EQ(s.state(), SessionState::kLinkLost);
  setpoints = 0;
  Fly(s, 3.1, 5.0, nullptr, &setpoints);
  EXPECT_EQ(setpoints, 0);

  // Back, still in OFFBOARD: active again.
  s.OnMessage(From(1, 1, offboard), At(5.0));
  EXPECT_EQ(s.state(), SessionState::kActive);
  EXPECT_TRUE(s.Setpoint(At(5.0)));

  // Lost again, and back out of OFFBOARD (PX4 leaves it without setpoints): PILOT.
  Fly(s, 5.0, 7.0, nullptr);
  ASSERT_EQ(s.state(), SessionState::kLinkLost);
  const mav::Heartbeat posctl = Px4Heartbeat(false);
  s.OnMessage(From(1, 1, posctl), At(7.0));
  EXPECT_EQ(s.state(), SessionState::kPilot);
  EXPECT_FALSE(s.Setpoint(At(7.0)));
}

// A point `north_m`, `east_m` from the airspace origin of Options(), as
// MAVLink degE7 (WGS-84 radii of curvature at 48.3538 N: 0.0089932° of
// latitude and 0.0134928° of longitude per km).
std::int32_t LatitudeE7(double north_m) {
  return static_cast<std::int32_t>(std::lround((48.3538 + north_m * 0.0089932e-3) * 1e7));
}
std::int32_t LongitudeE7(double east_m) {
  return static_cast<std::int32_t>(std::lround((11.7861 + east_m * 0.0134928e-3) * 1e7));
}

mav::GpsGlobalOrigin OriginAt(double north_m, double east_m, double msl_m) {
  mav::GpsGlobalOrigin o;
  o.latitude = LatitudeE7(north_m);
  o.longitude = LongitudeE7(east_m);
  o.altitude = static_cast<std::int32_t>(std::lround(msl_m * 1e3));
  return o;
}

TEST(AutopilotSession, TheEkfOriginPlacesLocalNedInTheAirspaceFrameAndHomeIsIgnored) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  s.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  mav::LocalPositionNed p;
  p.x = 10;  // north
  p.y = 20;  // east
  p.vx = 1;  // north
  p.vy = 2;  // east
  s.OnMessage(From(1, 1, p), At(0.1));
  EXPECT_FALSE(s.kinematics());  // no origin yet: not placed at 0

  // HOME_POSITION (where it armed) 300 m south and 400 m west of the airspace
  // origin: read, and placing nothing.
  mav::HomePosition home;
  home.latitude = LatitudeE7(-300.0);
  home.longitude = LongitudeE7(-400.0);
  home.altitude = 460'000;
  s.OnMessage(From(1, 1, home), At(0.2));
  s.OnMessage(From(1, 1, p), At(0.3));
  EXPECT_FALSE(s.kinematics());
  EXPECT_EQ(s.home_positions(), 1U);
  EXPECT_FALSE(s.home_from_ekf_origin_m());  // the EKF origin not known yet

  // The origin asked for at the link-up and then once a second until it
  // comes; home only at the link-up: it came.
  const mav::Heartbeat posctl = Px4Heartbeat(false);
  const std::vector<mav::Message> waiting = Fly(s, 0.0, 3.0, &posctl);
  EXPECT_EQ(CountFor(waiting, mav::mav_cmd::kRequestMessage, mav::GpsGlobalOrigin::kId), 3);
  EXPECT_EQ(CountFor(waiting, mav::mav_cmd::kRequestMessage, mav::HomePosition::kId), 1);

  // The EKF origin 1 km north of the airspace origin.
  s.OnMessage(From(1, 1, OriginAt(1000.0, 0.0, 453.0)), At(3.0));
  s.OnMessage(From(1, 1, p), At(3.1));
  ASSERT_TRUE(s.kinematics());
  EXPECT_NEAR(s.kinematics()->position.x(), 20.0, 0.5);
  EXPECT_NEAR(s.kinematics()->position.y(), 1010.0, 0.5);
  EXPECT_DOUBLE_EQ(s.kinematics()->velocity.x(), 2.0);
  EXPECT_DOUBLE_EQ(s.kinematics()->velocity.y(), 1.0);
  EXPECT_EQ(s.kinematics_stamp_ns(), At(3.1));
  // Home is 1300 m south and 400 m west of the EKF origin: said, not used.
  ASSERT_TRUE(s.home_from_ekf_origin_m());
  EXPECT_NEAR(*s.home_from_ekf_origin_m(), std::hypot(1300.0, 400.0), 1.0);
  EXPECT_EQ(
      CountFor(Fly(s, 3.0, 6.0, &posctl), mav::mav_cmd::kRequestMessage, mav::GpsGlobalOrigin::kId),
      0);
}

TEST(AutopilotSession, AltitudeIsLocalNedUpFromTheEkfOriginAboveTheOriginsEllipsoidalHeight) {
  // The airspace origin 500 m above the ellipsoid; the EKF origin at 460 m
  // above mean sea level, where the geoid is 47 m above the ellipsoid: the
  // EKF origin is 460 + 47 − 500 = 7 m above the airspace origin.
  AutopilotOptions options = Options(AutopilotKind::kPx4);
  options.origin.height_m = 500.0;
  options.geoid_undulation_m = 47.0;
  AutopilotSession s(options);
  s.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  s.OnMessage(From(1, 1, OriginAt(0.0, 0.0, 460.0)), At(0.05));
  mav::LocalPositionNed p;
  p.z = -20.0F;  // 20 m up (NED z is down)
  p.vz = 1.5F;   // descending at 1.5 m/s
  s.OnMessage(From(1, 1, p), At(0.1));
  ASSERT_TRUE(s.kinematics());
  EXPECT_NEAR(s.altitude_m(), 27.0, 1e-6);
  EXPECT_NEAR(s.vertical_speed_mps(), -1.5, 1e-6);

  // Without N the MSL altitude is taken as ellipsoidal: 47 m lower.
  options.geoid_undulation_m.reset();
  AutopilotSession flat(options);
  flat.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  flat.OnMessage(From(1, 1, OriginAt(0.0, 0.0, 460.0)), At(0.05));
  flat.OnMessage(From(1, 1, p), At(0.1));
  EXPECT_NEAR(flat.altitude_m(), -20.0, 1e-6);
}

TEST(AutopilotSession, GlobalPositionIntChecksThePlacementAndAMovedOriginIsAskedForAgain) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  s.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  (void)s.TakeOutgoing();
  s.OnMessage(From(1, 1, OriginAt(1000.0, 1000.0, 453.0)), At(0.05));
  mav::LocalPositionNed p;
  p.time_boot_ms = 10'000;
  p.x = 100;  // north
  p.vx = 10;  // north, m/s
  s.OnMessage(From(1, 1, p), At(0.1));
  EXPECT_FALSE(s.placement_difference_m());

  // 0.2 s later in the autopilot's time it is 2 m further north.
  mav::GlobalPositionInt g;
  g.time_boot_ms = 10'200;
  g.lat = LatitudeE7(1102.0);
  g.lon = LongitudeE7(1000.0);
  s.OnMessage(From(1, 1, g), At(0.15));
  ASSERT_TRUE(s.placement_difference_m());
  EXPECT_LT(*s.placement_difference_m(), 0.5);
  EXPECT_TRUE(s.TakeOutgoing().empty());
  // The position stays LOCAL_POSITION_NED's.
  EXPECT_NEAR(s.kinematics()->position.y(), 1100.0, 0.5);

  // The autopilot moved its EKF origin 50 m east: the check says so and
  // the origin is asked for again (the last request, at the link-up, is
  // more than a second old).
  g.lon = LongitudeE7(1050.0);
  s.OnMessage(From(1, 1, g), At(1.2));
  EXPECT_NEAR(*s.placement_difference_m(), 50.0, 0.5);
  EXPECT_EQ(CountFor(s.TakeOutgoing(), mav::mav_cmd::kRequestMessage, mav::GpsGlobalOrigin::kId),
            1);
  // At most once a second.
  s.OnMessage(From(1, 1, g), At(1.3));
  EXPECT_TRUE(s.TakeOutgoing().empty());
}

TEST(AutopilotSession, StreamsAreAskedForUntilTheyComeAndAgainWhenTheLinkComesBack) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  const mav::Heartbeat offboard = Px4Heartbeat(true);
  s.OnMessage(From(1, 1, offboard), At(0));
  std::vector<mav::Message> sent = s.TakeOutgoing();
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 1);
  // Nothing streamed (the request lost, or refused): asked again each second.
  sent = Fly(s, 0.0, 3.0, &offboard);
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 2);
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::GlobalPositionInt::kId), 2);

  // Both streams come (GLOBAL_POSITION_INT where LOCAL_POSITION_NED
  // places it): asked no more.
  s.OnMessage(From(1, 1, OriginAt(0.0, 0.0, 453.0)), At(3.0));
  mav::GlobalPositionInt at_origin;
  at_origin.lat = LatitudeE7(0.0);
  at_origin.lon = LongitudeE7(0.0);
  std::vector<mav::Message> streaming;
  for (int i = 0; i < 60; ++i) {
    const double t = 3.0 + 0.05 * i;
    if (i % 20 == 0) s.OnMessage(From(1, 1, offboard), At(t));
    s.OnMessage(From(1, 1, mav::LocalPositionNed{}), At(t));
    if (i % 10 == 0) s.OnMessage(From(1, 1, at_origin), At(t));
    s.Tick(At(t));
    for (mav::Message& m : s.TakeOutgoing()) streaming.push_back(std::move(m));
  }
  EXPECT_EQ(CountCommand(streaming, mav::mav_cmd::kSetMessageInterval), 0);
  EXPECT_EQ(CountCommand(streaming, mav::mav_cmd::kRequestMessage), 0);
  ASSERT_TRUE(s.kinematics());

  // LINK_LOST (no HEARTBEAT), then the autopilot heard again — maybe
  // restarted: the streams and the origin are asked for again, and
  // LOCAL_POSITION_NED is not placed until the origin came again.
  Fly(s, 6.0, 7.5, nullptr);
  ASSERT_EQ(s.state(), SessionState::kLinkLost);
  const std::uint64_t requests = s.stream_requests();
  s.OnMessage(From(1, 1, offboard), At(7.5));
  sent = s.TakeOutgoing();
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 1);
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::GlobalPositionInt::kId), 1);
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kRequestMessage, mav::GpsGlobalOrigin::kId), 1);
  EXPECT_GT(s.stream_requests(), requests);
  mav::LocalPositionNed moved;
  moved.x = 50;
  s.OnMessage(From(1, 1, moved), At(7.55));
  EXPECT_LT(s.kinematics_stamp_ns(), At(7.0));  // the last one before the loss
  s.OnMessage(From(1, 1, OriginAt(0.0, 0.0, 453.0)), At(7.6));
  s.OnMessage(From(1, 1, moved), At(7.65));
  EXPECT_EQ(s.kinematics_stamp_ns(), At(7.65));
  EXPECT_NEAR(s.kinematics()->position.y(), 50.0, 0.5);

  // The backend reopened its TCP or serial link before the timeout ran out:
  // the same again at the next HEARTBEAT.
  s.OnLinkReopened();
  EXPECT_EQ(s.state(), SessionState::kActive);
  s.OnMessage(From(1, 1, offboard), At(7.7));
  sent = s.TakeOutgoing();
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 1);
  EXPECT_EQ(CountFor(sent, mav::mav_cmd::kRequestMessage, mav::GpsGlobalOrigin::kId), 1);
  // A stream that stops while HEARTBEATs go on is asked for again too.
  s.OnMessage(From(1, 1, OriginAt(0.0, 0.0, 453.0)), At(7.7));
  s.OnMessage(From(1, 1, moved), At(7.7));
  s.OnMessage(From(1, 1, offboard), At(8.6));
  s.Tick(At(8.6));
  EXPECT_EQ(
      CountFor(s.TakeOutgoing(), mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 0);
  s.OnMessage(From(1, 1, offboard), At(8.8));
  s.Tick(At(8.8));
  EXPECT_EQ(
      CountFor(s.TakeOutgoing(), mav::mav_cmd::kSetMessageInterval, mav::LocalPositionNed::kId), 1);
}

TEST(AutopilotSession, CheckLinkDeclaresLinkLostAsSoonAsTheTimeoutHasPassed) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  const mav::Heartbeat offboard = Px4Heartbeat(true);
  s.OnMessage(From(1, 1, offboard), At(0));
  ASSERT_EQ(s.state(), SessionState::kActive);
  s.CheckLink(At(1.0));  // exactly the timeout: not yet
  EXPECT_EQ(s.state(), SessionState::kActive);
  s.CheckLink(At(1.001));  // without a Tick
  EXPECT_EQ(s.state(), SessionState::kLinkLost);
  EXPECT_FALSE(s.Setpoint(At(1.001)));
}

TEST(AutopilotSession, SetpointsCarryTheHorizontalVelocityAndTheLayer) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  s.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  s.SetCommand(Vec2(3.0, -4.0));  // east 3, north −4
  const auto sp = s.Setpoint(At(0.05));
  ASSERT_TRUE(sp);
  EXPECT_EQ(sp->coordinate_frame, mav::mav_frame::kLocalNed);
  EXPECT_FLOAT_EQ(sp->vx, -4.0F);  // north
  EXPECT_FLOAT_EQ(sp->vy, 3.0F);   // east
  EXPECT_FLOAT_EQ(sp->z, -25.0F);  // 25 m up
  namespace mask = mav::position_target_typemask;
  EXPECT_EQ(sp->type_mask & (mask::kVxIgnore | mask::kVyIgnore | mask::kZIgnore), 0);
  EXPECT_NE(sp->type_mask & mask::kXIgnore, 0);
  EXPECT_NE(sp->type_mask & mask::kYIgnore, 0);
  EXPECT_NE(sp->type_mask & mask::kVzIgnore, 0);
  EXPECT_NE(sp->type_mask & mask::kYawIgnore, 0);
  EXPECT_EQ(sp->target_system, 1);
}

TEST(AutopilotSession, ArduPilotAsksForGuidedAtOnceAndArmsAndTakesOffOnlyWhenTold) {
  AutopilotOptions options = Options(AutopilotKind::kArduPilot);
  options.arm = true;
  AutopilotSession s(options);
  const mav::Heartbeat loiter = ArduHeartbeat(5);
  std::vector<mav::Message> sent = Fly(s, 0.0, 0.1, &loiter);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kDoSetMode), 1);
  for (const mav::CommandLong& c : Commands(sent)) {
    if (c.command == mav::mav_cmd::kDoSetMode) {
      EXPECT_EQ(c.param2, 4.0F);  // GUIDED
    }
  }
  s.OnMessage(From(1, 1, ArduHeartbeat(kArduCopterGuided)), At(0.2));
  EXPECT_EQ(s.state(), SessionState::kActive);
  s.Tick(At(0.2));
  sent = s.TakeOutgoing();
  ASSERT_EQ(CountCommand(sent, mav::mav_cmd::kComponentArmDisarm), 1);
  EXPECT_EQ(Commands(sent).back().param1, 1.0F);

  // Refused (its EKF not ready yet): asked again a second later, not before.
  mav::CommandAck ack;
  ack.command = mav::mav_cmd::kComponentArmDisarm;
  ack.result = mav::mav_result::kFailed;
  s.OnMessage(From(1, 1, ack), At(0.25));
  s.Tick(At(0.7));
  EXPECT_EQ(CountCommand(s.TakeOutgoing(), mav::mav_cmd::kComponentArmDisarm), 0);
  s.OnMessage(From(1, 1, ArduHeartbeat(kArduCopterGuided)), At(1.2));
  s.Tick(At(1.25));
  EXPECT_EQ(CountCommand(s.TakeOutgoing(), mav::mav_cmd::kComponentArmDisarm), 1);

  ack.result = mav::mav_result::kAccepted;
  s.OnMessage(From(1, 1, ack), At(1.3));
  sent = s.TakeOutgoing();
  ASSERT_EQ(CountCommand(sent, mav::mav_cmd::kNavTakeoff), 1);
  EXPECT_EQ(Commands(sent)[0].param7, 25.0F);
  // Armed; later disarmed by its pilot: never armed again by us.
  mav::Heartbeat armed = ArduHeartbeat(kArduCopterGuided);
  armed.base_mode |= mav::mav_mode_flag::kSafetyArmed;
  s.OnMessage(From(1, 1, armed), At(1.4));
  const mav::Heartbeat disarmed = ArduHeartbeat(kArduCopterGuided);
  sent = Fly(s, 2.4, 6.0, &disarmed);
  EXPECT_EQ(s.state(), SessionState::kActive);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kComponentArmDisarm), 0);

  // Without `arm`, never.
  AutopilotSession quiet(Options(AutopilotKind::kArduPilot));
  sent = Fly(quiet, 0.0, 0.1, &loiter);
  quiet.OnMessage(From(1, 1, ArduHeartbeat(kArduCopterGuided)), At(0.2));
  for (mav::Message& m : quiet.TakeOutgoing()) sent.push_back(std::move(m));
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kComponentArmDisarm), 0);
  EXPECT_EQ(CountCommand(sent, mav::mav_cmd::kNavTakeoff), 0);
}

TEST(AutopilotSession, RefusalsAreCountedAndOthersHeartbeatsIgnored) {
  AutopilotSession s(Options(AutopilotKind::kPx4));
  mav::Heartbeat gcs = Px4Heartbeat(true);
  gcs.autopilot = mav::mav_autopilot::kInvalid;  // a GCS on the same system
  s.OnMessage(From(1, 1, gcs), At(0));
  s.OnMessage(From(2, 1, Px4Heartbeat(true)), At(0));  // another vehicle
  EXPECT_EQ(s.state(), SessionState::kWaitingForHeartbeat);

  s.OnMessage(From(1, 1, Px4Heartbeat(false)), At(0));
  mav::CommandAck denied;
  denied.command = mav::mav_cmd::kDoSetMode;
  denied.result = mav::mav_result::kDenied;
  s.OnMessage(From(1, 1, denied), At(0.1));
  EXPECT_EQ(s.refusals(), 1U);
  EXPECT_EQ(s.last_refusal(), "MAV_CMD 176: MAV_RESULT 2");
}

}  // namespace
}  // namespace wellclear::agent
