#pragma once

// What the agent says to, and believes about, one MAVLink autopilot (PX4 or
// ArduPilot), without any I/O: messages in (OnMessage), the clock (Tick),
// the law's command (SetCommand); messages out (TakeOutgoing), the vehicle's
// state in the airspace frame and the session's state. The link (UDP, TCP,
// serial) and the timers belong to the backend that owns the session.
//
// The sequence (the issue "Fly real vehicles"):
//   1. wait for the autopilot's HEARTBEAT; then send our own at 1 Hz, ask
//      for LOCAL_POSITION_NED at the position rate and GLOBAL_POSITION_INT at
//      2 Hz (MAV_CMD_SET_MESSAGE_INTERVAL) — again each second while a
//      stream has not come since the request or has stopped — and for
//      GPS_GLOBAL_ORIGIN and HOME_POSITION (MAV_CMD_REQUEST_MESSAGE) each
//      second until they come. All of it again when the link comes back: the
//      autopilot heard after LINK_LOST, or after the backend reopened a TCP
//      or serial link (OnLinkReopened) — a rebooted autopilot has forgotten
//      the rates and may have another EKF origin, so LOCAL_POSITION_NED is
//      not placed until GPS_GLOBAL_ORIGIN has come again;
//   2. stream setpoints (SET_POSITION_TARGET_LOCAL_NED: horizontal velocity
//      and the layer altitude as a z position) at every Setpoint() call;
//   3. ask for the autopilot's offboard mode — PX4 OFFBOARD only after 1.2 s
//      of setpoints (PX4 refuses it before 1 s; the rest is margin for the
//      link's jitter), ArduPilot GUIDED at once — again every second until
//      it is in it;
//   4. ACTIVE while the autopilot's HEARTBEAT shows that mode. It leaving the
//      mode by itself (its pilot, its failsafe) is PILOT: no more setpoints,
//      no more mode requests until Resume() (a new Mission revision, or the
//      config's `resume`). No HEARTBEAT within the link timeout is LINK_LOST;
//      when HEARTBEATs come back the session is ACTIVE again only if the
//      autopilot is still in the mode (PX4 leaves OFFBOARD when setpoints stop:
//      then it is PILOT).
// Arming (and ArduPilot's take-off) only when the options say so: asked each
// second while in the mode until a HEARTBEAT says armed, never after that.
//
// Where the vehicle is: LOCAL_POSITION_NED placed through the EKF origin
// (GPS_GLOBAL_ORIGIN), never through HOME_POSITION, which can lie elsewhere
// (home is where it armed; the EKF origin where its estimator started):
// HOME_POSITION is only read to say how far it is from the EKF origin.
// GLOBAL_POSITION_INT is read as a check of that placement: its position,
// placed through the airspace origin, against LOCAL_POSITION_NED's carried to
// its time; beyond kPlacementCheckM the EKF origin is asked for again (an
// autopilot may move its origin, e.g. when its GNSS comes back).
// Heights: GPS_GLOBAL_ORIGIN's altitude is above mean sea level, the
// airspace origin's height above the WGS-84 ellipsoid (geo::LocalFrame); the
// geoid undulation N there joins them (h = H + N, geo/altitude.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/mavlink/codec.hpp"

namespace wellclear::agent {

enum class AutopilotKind { kPx4, kArduPilot };

struct AutopilotOptions {
  AutopilotKind kind = AutopilotKind::kPx4;
  std::uint8_t target_system = 1;     ///< the autopilot's system id (0: the first heard)
  std::uint8_t target_component = 1;  ///< MAV_COMP_ID_AUTOPILOT1
  std::uint8_t own_system = 1;        ///< ours; GCS/companion convention: same system,
  std::uint8_t own_component = 191;   ///< MAV_COMP_ID_ONBOARD_COMPUTER
  double setpoint_rate_hz = 20.0;
  /// LOCAL_POSITION_NED asked for at this rate: the law's p and v are at
  /// most one report old (the backend carries p to the step's time).
  double position_rate_hz = 50.0;
  double link_timeout_s = 1.0;
  /// Layer altitude, m above the autopilot's EKF origin: the z of every
  /// setpoint, so that altitude does not drift (2D control, paper §II).
  double layer_altitude_m = 10.0;
  /// Arm (and, ArduPilot, take off to the layer) once in the mode, again each
  /// second until it is armed, never after it once was.
  bool arm = false;
  /// The airspace's geodetic origin; the autopilot's EKF origin is placed in
  /// the airspace frame through it.
  geo::Geodetic origin;
  /// N at the origin, m (|N| ≤ geo::kMaxGeoidUndulationM): the autopilot's
  /// altitudes (above mean sea level) onto the origin's ellipsoidal height.
  /// Unset: 0 (the backend warns).
  std::optional<double> geoid_undulation_m;
};

/// GLOBAL_POSITION_INT asked for at this rate: a check of the placement, not
/// a source of it.
inline constexpr double kGlobalPositionRateHz = 2.0;
/// GLOBAL_POSITION_INT this far (m, horizontal) from LOCAL_POSITION_NED
/// placed through the EKF origin: the origin is asked for again.
inline constexpr double kPlacementCheckM = 10.0;

enum class SessionState {
  kWaitingForHeartbeat,  ///< never heard the autopilot
  kConnecting,           ///< heard; streaming setpoints, asking for the mode
  kActive,               ///< in OFFBOARD/GUIDED: our setpoints fly it
  kPilot,                ///< it left the mode: we stop until Resume()
  kLinkLost,             ///< no HEARTBEAT within the link timeout
};
const char* ToString(SessionState state);

/// PX4's OFFBOARD and ArduCopter's GUIDED as custom modes (HEARTBEAT
/// custom_mode, MAV_CMD_DO_SET_MODE param2/param3). PX4: px4_custom_mode.h,
/// main mode in bits 16–23, PX4_CUSTOM_MAIN_MODE_OFFBOARD = 6. ArduCopter:
/// ArduCopter/mode.h, Mode::Number::GUIDED = 4.
inline constexpr std::uint32_t kPx4MainModeOffboard = 6;
inline constexpr std::uint32_t kArduCopterGuided = 4;
bool InOffboardMode(AutopilotKind kind, const mavlink::Heartbeat& heartbeat);

class AutopilotSession {
 public:
  explicit AutopilotSession(const AutopilotOptions& options);

  /// A message from the link (any system: others are ignored).
  void OnMessage(const mavlink::Received& received, StampNs now_ns);
  /// Advances timers: link timeout, our HEARTBEAT, stream, mode and origin
  /// requests.
  void Tick(StampNs now_ns);
  /// The link timeout alone (also done by Tick), for a caller that must see
  /// LINK_LOST as soon as it is due rather than at the next Tick.
  void CheckLink(StampNs now_ns);
  /// The backend opened the link again (TCP, serial): the autopilot at the
  /// other end may have restarted. At its next HEARTBEAT the streams and the
  /// origin are asked for again, as after LINK_LOST.
  void OnLinkReopened();
  /// The law's command v_c (east, north, m/s), held until the next one.
  void SetCommand(const Vec2& velocity_command);
  /// The setpoint to send now (at the setpoint rate), or nothing when the
  /// session must not command (waiting, PILOT, LINK_LOST).
  std::optional<mavlink::SetPositionTargetLocalNed> Setpoint(StampNs now_ns);
  /// Lets the session ask for the mode again after PILOT.
  void Resume();

  /// The messages to send, oldest first; the caller encodes and sends them.
  std::vector<mavlink::Message> TakeOutgoing();

  [[nodiscard]] SessionState state() const { return state_; }
  /// Position and velocity in the airspace frame, once the EKF origin and a
  /// LOCAL_POSITION_NED are known.
  [[nodiscard]] std::optional<avoidance::Kinematics> kinematics() const { return kinematics_; }
  [[nodiscard]] StampNs kinematics_stamp_ns() const { return kinematics_stamp_ns_; }
  /// Altitude above the airspace origin's height and vertical speed (up),
  /// with kinematics().
  [[nodiscard]] double altitude_m() const { return altitude_m_; }
  [[nodiscard]] double vertical_speed_mps() const { return vertical_speed_mps_; }
  /// Where the autopilot's EKF origin lies in the airspace frame.
  [[nodiscard]] std::optional<Vec2> ekf_origin_offset() const { return ekf_offset_; }
  /// How far (m, horizontal) HOME_POSITION is from the EKF origin, once both
  /// came; placement never uses it.
  [[nodiscard]] std::optional<double> home_from_ekf_origin_m() const;
  [[nodiscard]] std::uint64_t home_positions() const { return home_positions_; }
  /// The last GLOBAL_POSITION_INT check: its position less LOCAL_POSITION_NED's
  /// placed through the EKF origin (m, horizontal); nothing before one.
  [[nodiscard]] std::optional<double> placement_difference_m() const {
    return placement_difference_m_;
  }
  /// Requests sent so far: for streams (SET_MESSAGE_INTERVAL, and
  /// REQUEST_MESSAGE for HOME_POSITION) and for GPS_GLOBAL_ORIGIN.
  [[nodiscard]] std::uint64_t stream_requests() const { return stream_requests_; }
  [[nodiscard]] std::uint64_t origin_requests() const { return origin_requests_; }
  /// The last COMMAND_ACK that refused something: "MAV_CMD n: result r".
  [[nodiscard]] const std::string& last_refusal() const { return last_refusal_; }
  [[nodiscard]] std::uint64_t refusals() const { return refusals_; }
  [[nodiscard]] std::uint64_t setpoints_sent() const { return setpoints_sent_; }

 private:
  // A stream asked for with SET_MESSAGE_INTERVAL, and what came of it.
  struct Stream {
    std::uint32_t message_id;
    double rate_hz;
    StampNs requested_ns = 0;  ///< the last request
    StampNs received_ns = 0;   ///< the last message
  };

  void OnHeartbeat(const mavlink::Heartbeat& heartbeat, StampNs now_ns);
  void OnOrigin(const mavlink::GpsGlobalOrigin& origin);
  void OnLocalPosition(const mavlink::LocalPositionNed& position, StampNs now_ns);
  void OnGlobalPosition(const mavlink::GlobalPositionInt& position, StampNs now_ns);
  void OnCommandAck(const mavlink::CommandAck& ack);
  void OnLinkUp(StampNs now_ns);
  void SendHeartbeat(StampNs now_ns);  // ours, 1 Hz
  void RequestStream(Stream& stream, StampNs now_ns);
  // Each second while a stream has not come since its request, or stopped.
  void RetryStreams(StampNs now_ns);
  void RequestOrigin(StampNs now_ns);  // GPS_GLOBAL_ORIGIN (and HOME_POSITION), until they come
  // MSL altitude (mm) of the autopilot's to m above the airspace origin's height.
  [[nodiscard]] double HeightAboveOrigin(std::int32_t msl_mm) const;
  // A MAVLink latitude and longitude (degE7) in the airspace frame, east/north.
  [[nodiscard]] Vec2 Place(std::int32_t latitude_e7, std::int32_t longitude_e7) const;
  void RequestMode(StampNs now_ns);
  void SendCommand(std::uint16_t command, float p1 = 0, float p2 = 0, float p3 = 0, float p7 = 0);
  [[nodiscard]] bool Due(StampNs last_ns, double period_s, StampNs now_ns) const;

  AutopilotOptions options_;
  geo::LocalFrame frame_;
  SessionState state_ = SessionState::kWaitingForHeartbeat;
  std::uint8_t system_ = 0;  ///< the autopilot's, once heard
  bool may_request_mode_ = true;
  bool in_mode_ = false;         ///< as its last HEARTBEAT says
  bool was_armed_ = false;       ///< a HEARTBEAT said armed, once
  bool takeoff_sent_ = false;    ///< ArduPilot: after the first accepted arm
  bool relink_ = false;          ///< ask for streams and origin at the next HEARTBEAT
  bool origin_current_ = false;  ///< GPS_GLOBAL_ORIGIN came since the last link-up
  StampNs last_heartbeat_in_ns_ = 0;
  StampNs last_heartbeat_out_ns_ = 0;
  StampNs last_mode_request_ns_ = 0;
  StampNs last_origin_request_ns_ = 0;
  StampNs last_arm_request_ns_ = 0;
  StampNs first_setpoint_ns_ = 0;  ///< of the current stream, 0 when not streaming
  Stream local_stream_;
  Stream global_stream_;
  Vec2 command_ = Vec2::Zero();
  std::optional<Vec2> ekf_offset_;
  std::optional<Vec2> home_offset_;  ///< HOME_POSITION in the airspace frame
  std::uint64_t home_positions_ = 0;
  bool home_current_ = false;             ///< HOME_POSITION came since the last link-up
  std::uint32_t local_time_boot_ms_ = 0;  ///< of the last LOCAL_POSITION_NED
  std::optional<double> placement_difference_m_;
  std::uint64_t stream_requests_ = 0;
  std::uint64_t origin_requests_ = 0;
  double ekf_height_m_ = 0.0;
  double altitude_m_ = 0.0;
  double vertical_speed_mps_ = 0.0;
  std::optional<avoidance::Kinematics> kinematics_;
  StampNs kinematics_stamp_ns_ = 0;
  std::vector<mavlink::Message> outgoing_;
  std::string last_refusal_;
  std::uint64_t refusals_ = 0;
  std::uint64_t setpoints_sent_ = 0;
};

}  // namespace wellclear::agent
