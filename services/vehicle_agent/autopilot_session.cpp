#include "autopilot_session.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "wellclear/geo/altitude.hpp"

namespace wellclear::agent {
namespace {

constexpr double kHeartbeatPeriodS = 1.0;  // ours (MAVLink: 1 Hz is the convention)
constexpr double kRetryPeriodS = 1.0;      // mode, stream and origin requests
// A stream that came is taken as stopped after this many of its intervals
// without a message (and at least kRetryPeriodS).
constexpr double kStreamMissedIntervals = 5.0;
// GLOBAL_POSITION_INT is compared with a LOCAL_POSITION_NED at most this far
// apart in the autopilot's time (carried over it at its velocity).
constexpr double kPlacementCheckWindowS = 0.5;
// PX4 refuses OFFBOARD before 1 s of setpoints as it counts them (from the
// first one's arrival): 0.2 s more so that link jitter cannot make it early.
constexpr double kPx4SetpointsBeforeOffboardS = 1.2;

}  // namespace

const char* ToString(SessionState state) {
  switch (state) {
    case SessionState::kWaitingForHeartbeat:
      return "WAITING_FOR_HEARTBEAT";
    case SessionState::kConnecting:
      return "CONNECTING";
    case SessionState::kActive:
      return "ACTIVE";
    case SessionState::kPilot:
      return "PILOT";
    case SessionState::kLinkLost:
      return "LINK_LOST";
  }
  return "?";
}

bool InOffboardMode(AutopilotKind kind, const mavlink::Heartbeat& heartbeat) {
  if ((heartbeat.base_mode & mavlink::mav_mode_flag::kCustomModeEnabled) == 0) return false;
  if (kind == AutopilotKind::kPx4) {
    return ((heartbeat.custom_mode >> 16) & 0xFF) == kPx4MainModeOffboard;
  }
  return heartbeat.custom_mode == kArduCopterGuided;
}

AutopilotSession::AutopilotSession(const AutopilotOptions& options)
    : options_(options),
      frame_(options.origin),
      system_(options.target_system),
      local_stream_{mavlink::LocalPositionNed::kId, options.position_rate_hz},
      global_stream_{mavlink::GlobalPositionInt::kId, kGlobalPositionRateHz} {}

bool AutopilotSession::Due(StampNs last_ns, double period_s, StampNs now_ns) const {
  return last_ns == 0 || NsToSeconds(now_ns - last_ns) >= period_s;
}

void AutopilotSession::OnMessage(const mavlink::Received& received, StampNs now_ns) {
  const mavlink::ReceivedHeader& h = received.header;
  if (system_ != 0 && h.system_id != system_) return;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, mavlink::Heartbeat>) {
          // Only the autopilot's own HEARTBEAT (a camera or a GCS on the
          // same system says MAV_AUTOPILOT_INVALID).
          if (m.autopilot == mavlink::mav_autopilot::kInvalid) return;
          if (options_.target_component != 0 && h.component_id != options_.target_component) {
            return;
          }
          if (system_ == 0) system_ = h.system_id;
          OnHeartbeat(m, now_ns);
        } else if constexpr (std::is_same_v<M, mavlink::GpsGlobalOrigin>) {
          OnOrigin(m);
        } else if constexpr (std::is_same_v<M, mavlink::HomePosition>) {
          // Read, never used to place: home can lie far from the EKF origin.
          ++home_positions_;
          home_current_ = true;
          home_offset_ = Place(m.latitude, m.longitude);
        } else if constexpr (std::is_same_v<M, mavlink::LocalPositionNed>) {
          OnLocalPosition(m, now_ns);
        } else if constexpr (std::is_same_v<M, mavlink::GlobalPositionInt>) {
          global_stream_.received_ns = now_ns;
          OnGlobalPosition(m, now_ns);
        } else if constexpr (std::is_same_v<M, mavlink::CommandAck>) {
          OnCommandAck(m);
        }
      },
      received.message);
}

double AutopilotSession::HeightAboveOrigin(std::int32_t msl_mm) const {
  return geo::EllipsoidalHeight(msl_mm * 1e-3, options_.geoid_undulation_m.value_or(0.0)) -
         options_.origin.height_m;
}

Vec2 AutopilotSession::Place(std::int32_t latitude_e7, std::int32_t longitude_e7) const {
  return frame_.ToLocal({latitude_e7 * 1e-7, longitude_e7 * 1e-7, options_.origin.height_m})
      .horizontal();
}

void AutopilotSession::OnOrigin(const mavlink::GpsGlobalOrigin& m) {
  // The EKF origin, not HOME_POSITION (which can differ): LOCAL_POSITION_NED
  // is relative to it.
  ekf_offset_ = Place(m.latitude, m.longitude);
  // Its altitude (mm above MSL) as a height above the airspace origin's
  // (above the ellipsoid): h = H + N.
  ekf_height_m_ = HeightAboveOrigin(m.altitude);
  origin_current_ = true;
}

void AutopilotSession::OnLocalPosition(const mavlink::LocalPositionNed& m, StampNs now_ns) {
  local_stream_.received_ns = now_ns;
  // Not placed through an origin this autopilot may not have any more (one
  // heard again after an outage or a reconnect may have restarted).
  if (!ekf_offset_ || !origin_current_) return;
  // NED (x north, y east) to the airspace's east/north.
  kinematics_ = avoidance::Kinematics{Vec2(*ekf_offset_ + Vec2(m.y, m.x)), Vec2(m.vy, m.vx)};
  altitude_m_ = ekf_height_m_ - m.z;  // NED z is down
  vertical_speed_mps_ = -m.vz;
  kinematics_stamp_ns_ = now_ns;
  local_time_boot_ms_ = m.time_boot_ms;
}

void AutopilotSession::OnGlobalPosition(const mavlink::GlobalPositionInt& m, StampNs now_ns) {
  if (!kinematics_ || !origin_current_) return;
  const double dt_s =
      (static_cast<double>(m.time_boot_ms) - static_cast<double>(local_time_boot_ms_)) * 1e-3;
  if (std::abs(dt_s) > kPlacementCheckWindowS) return;
  const Vec2 global = Place(m.lat, m.lon);
  const Vec2 local = kinematics_->position + kinematics_->velocity * dt_s;
  placement_difference_m_ = (global - local).norm();
  // The EKF origin may have moved (PX4 and ArduPilot can reset it): asked
  // for again, at most once a second; positions stay placed meanwhile.
  if (*placement_difference_m_ > kPlacementCheckM &&
      Due(last_origin_request_ns_, kRetryPeriodS, now_ns)) {
    RequestOrigin(now_ns);
  }
}

void AutopilotSession::OnCommandAck(const mavlink::CommandAck& m) {
  if (m.result == mavlink::mav_result::kAccepted) {
    if (m.command == mavlink::mav_cmd::kComponentArmDisarm &&
        options_.kind == AutopilotKind::kArduPilot && !takeoff_sent_) {
      takeoff_sent_ = true;
      // ArduCopter climbs in GUIDED only after a take-off command.
      SendCommand(mavlink::mav_cmd::kNavTakeoff, 0, 0, 0,
                  static_cast<float>(options_.layer_altitude_m));
    }
  } else if (m.result != mavlink::mav_result::kInProgress) {
    ++refusals_;
    last_refusal_ =
        "MAV_CMD " + std::to_string(m.command) + ": MAV_RESULT " + std::to_string(m.result);
  }
}

std::optional<double> AutopilotSession::home_from_ekf_origin_m() const {
  if (!home_offset_ || !ekf_offset_) return std::nullopt;
  return (*home_offset_ - *ekf_offset_).norm();
}

void AutopilotSession::OnHeartbeat(const mavlink::Heartbeat& heartbeat, StampNs now_ns) {
  last_heartbeat_in_ns_ = now_ns;
  if (relink_ && state_ != SessionState::kWaitingForHeartbeat) {
    relink_ = false;
    OnLinkUp(now_ns);
  }
  if ((heartbeat.base_mode & mavlink::mav_mode_flag::kSafetyArmed) != 0) was_armed_ = true;
  const bool was_in_mode = in_mode_;
  in_mode_ = InOffboardMode(options_.kind, heartbeat);
  switch (state_) {
    case SessionState::kWaitingForHeartbeat:
      OnLinkUp(now_ns);
      state_ = SessionState::kConnecting;
      break;
    case SessionState::kLinkLost:
      // Back: commanding again only if it stayed in the mode; if it left it
      // (PX4 does when setpoints stop) that was not our doing: PILOT.
      // PILOT before the loss stays PILOT whatever the mode now.
      if (!may_request_mode_) {
        state_ = SessionState::kPilot;
      } else if (in_mode_) {
        state_ = SessionState::kActive;
      } else if (was_in_mode) {
        state_ = SessionState::kPilot;
        may_request_mode_ = false;
      } else {
        state_ = SessionState::kConnecting;
      }
      return;
    case SessionState::kActive:
      if (!in_mode_) {
        state_ = SessionState::kPilot;
        may_request_mode_ = false;
        first_setpoint_ns_ = 0;
      }
      return;
    case SessionState::kConnecting:
    case SessionState::kPilot:
      break;
  }
  if (state_ == SessionState::kConnecting && in_mode_) state_ = SessionState::kActive;
}

void AutopilotSession::OnLinkUp(StampNs now_ns) {
  SendHeartbeat(now_ns);
  // Whatever came before this link-up counts for nothing: a restarted
  // autopilot streams at its defaults and may have another EKF origin.
  origin_current_ = false;
  home_current_ = false;
  local_stream_.received_ns = 0;
  global_stream_.received_ns = 0;
  RequestStream(local_stream_, now_ns);
  RequestStream(global_stream_, now_ns);
  RequestOrigin(now_ns);
}

void AutopilotSession::RequestStream(Stream& stream, StampNs now_ns) {
  stream.requested_ns = now_ns;
  ++stream_requests_;
  // MAV_CMD_SET_MESSAGE_INTERVAL: param1 the message id, param2 the interval in µs.
  SendCommand(mavlink::mav_cmd::kSetMessageInterval, static_cast<float>(stream.message_id),
              static_cast<float>(1e6 / stream.rate_hz));
}

void AutopilotSession::RetryStreams(StampNs now_ns) {
  for (Stream* stream : {&local_stream_, &global_stream_}) {
    const double missed_s = std::max(kRetryPeriodS, kStreamMissedIntervals / stream->rate_hz);
    const bool missing = stream->received_ns < stream->requested_ns ||
                         NsToSeconds(now_ns - stream->received_ns) > missed_s;
    if (missing && Due(stream->requested_ns, kRetryPeriodS, now_ns)) RequestStream(*stream, now_ns);
  }
}

void AutopilotSession::OnLinkReopened() {
  if (state_ != SessionState::kWaitingForHeartbeat) relink_ = true;
}

void AutopilotSession::SendHeartbeat(StampNs now_ns) {
  last_heartbeat_out_ns_ = now_ns;
  outgoing_.emplace_back(mavlink::Heartbeat{mavlink::mav_type::kOnboardController,
                                            mavlink::mav_autopilot::kInvalid, 0, 0,
                                            mavlink::mav_state::kActive});
}

void AutopilotSession::RequestOrigin(StampNs now_ns) {
  last_origin_request_ns_ = now_ns;
  ++origin_requests_;
  SendCommand(mavlink::mav_cmd::kRequestMessage, static_cast<float>(mavlink::GpsGlobalOrigin::kId));
  if (!home_current_) {
    ++stream_requests_;
    SendCommand(mavlink::mav_cmd::kRequestMessage, static_cast<float>(mavlink::HomePosition::kId));
  }
}

void AutopilotSession::CheckLink(StampNs now_ns) {
  if (state_ == SessionState::kWaitingForHeartbeat || state_ == SessionState::kLinkLost) return;
  if (NsToSeconds(now_ns - last_heartbeat_in_ns_) > options_.link_timeout_s) {
    state_ = SessionState::kLinkLost;
    first_setpoint_ns_ = 0;
    relink_ = true;  // heard again: streams and origin asked for again
  }
}

void AutopilotSession::Tick(StampNs now_ns) {
  // Ours at 1 Hz from the start: a peer that waits to hear from us first (a
  // UDP endpoint we connect to, a router) learns where we are from it.
  if (Due(last_heartbeat_out_ns_, kHeartbeatPeriodS, now_ns)) SendHeartbeat(now_ns);
  if (state_ == SessionState::kWaitingForHeartbeat) return;
  CheckLink(now_ns);
  if (state_ == SessionState::kLinkLost) return;
  if (!origin_current_ && Due(last_origin_request_ns_, kRetryPeriodS, now_ns))
    RequestOrigin(now_ns);
  RetryStreams(now_ns);
  const bool streamed_enough =
      options_.kind == AutopilotKind::kArduPilot ||
      (first_setpoint_ns_ != 0 &&
       NsToSeconds(now_ns - first_setpoint_ns_) >= kPx4SetpointsBeforeOffboardS);
  if (state_ == SessionState::kConnecting && may_request_mode_ && !in_mode_ && streamed_enough &&
      Due(last_mode_request_ns_, kRetryPeriodS, now_ns)) {
    RequestMode(now_ns);
  }
  // Arming when told, in the mode, until the autopilot has once said it is
  // armed (a refusal — ArduPilot before its EKF is ready — is tried again
  // each second); after that never: a pilot who disarms stays disarmed.
  if (options_.arm && state_ == SessionState::kActive && !was_armed_ &&
      Due(last_arm_request_ns_, kRetryPeriodS, now_ns)) {
    last_arm_request_ns_ = now_ns;
    SendCommand(mavlink::mav_cmd::kComponentArmDisarm, 1.0F);
  }
}

void AutopilotSession::RequestMode(StampNs now_ns) {
  last_mode_request_ns_ = now_ns;
  // MAV_CMD_DO_SET_MODE: param1 MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, param2 the
  // custom (PX4: main) mode, param3 PX4's sub mode (none for OFFBOARD).
  const float mode = options_.kind == AutopilotKind::kPx4 ? static_cast<float>(kPx4MainModeOffboard)
                                                          : static_cast<float>(kArduCopterGuided);
  SendCommand(mavlink::mav_cmd::kDoSetMode,
              static_cast<float>(mavlink::mav_mode_flag::kCustomModeEnabled), mode, 0.0F);
}

void AutopilotSession::SendCommand(std::uint16_t command, float p1, float p2, float p3, float p7) {
  mavlink::CommandLong c;
  c.target_system = system_;
  c.target_component = options_.target_component;
  c.command = command;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  c.param7 = p7;
  outgoing_.emplace_back(c);
}

void AutopilotSession::SetCommand(const Vec2& velocity_command) { command_ = velocity_command; }

std::optional<mavlink::SetPositionTargetLocalNed> AutopilotSession::Setpoint(StampNs now_ns) {
  if (state_ != SessionState::kConnecting && state_ != SessionState::kActive) {
    first_setpoint_ns_ = 0;
    return std::nullopt;
  }
  if (first_setpoint_ns_ == 0) first_setpoint_ns_ = now_ns;
  namespace mask = mavlink::position_target_typemask;
  mavlink::SetPositionTargetLocalNed s;
  s.time_boot_ms = static_cast<std::uint32_t>((now_ns / 1'000'000) & 0xFFFFFFFF);
  s.target_system = system_;
  s.target_component = options_.target_component;
  s.coordinate_frame = mavlink::mav_frame::kLocalNed;
  // Horizontal velocity and the layer's z; x, y, vz, accelerations and yaw ignored.
  s.type_mask = mask::kXIgnore | mask::kYIgnore | mask::kVzIgnore | mask::kAxIgnore |
                mask::kAyIgnore | mask::kAzIgnore | mask::kYawIgnore | mask::kYawRateIgnore;
  s.z = static_cast<float>(-options_.layer_altitude_m);
  s.vx = static_cast<float>(command_.y());  // north
  s.vy = static_cast<float>(command_.x());  // east
  ++setpoints_sent_;
  return s;
}

void AutopilotSession::Resume() {
  may_request_mode_ = true;
  if (state_ == SessionState::kPilot) {
    state_ = SessionState::kConnecting;
    first_setpoint_ns_ = 0;
  }
}

std::vector<mavlink::Message> AutopilotSession::TakeOutgoing() {
  std::vector<mavlink::Message> out;
  out.swap(outgoing_);
  return out;
}

}  // namespace wellclear::agent
