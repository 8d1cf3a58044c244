#include "mavlink_backend.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>

#include "wellclear/core/format.hpp"
#include "wellclear/core/stop_sleep.hpp"
#include "wellclear/geo/altitude.hpp"

namespace wellclear::agent {
namespace {

using std::chrono::milliseconds;

constexpr double kReopenPeriodS = 1.0;
constexpr std::size_t kMaxQueuedPlots = 1000;  // ~ 100 aircraft for 5 s at 2 Hz
// HOME_POSITION's distance from the EKF origin is logged again when it moved
// by more than this, m (an autopilot may stream HOME_POSITION).
constexpr double kHomeLogStepM = 1.0;

std::string Icao(std::uint32_t address) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out(6, '0');
  for (int i = 5; i >= 0; --i, address >>= 4)
    out[static_cast<std::size_t>(i)] = kHex[address & 0xF];
  return out;
}

}  // namespace

void IntervalHistogram::Add(std::int64_t interval_ns) {
  const auto bin = static_cast<std::size_t>(std::max<std::int64_t>(interval_ns, 0) / 100'000);
  ++bins_[std::min(bin, kBins)];
  ++count_;
  max_ns_ = std::max(max_ns_, interval_ns);
}

double IntervalHistogram::QuantileMs(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i <= kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return static_cast<double>(i + 1) * 0.1;
  }
  return max_ms();
}

ObjectCategory CategoryOfAdsbEmitter(std::uint8_t emitter_type) {
  // ADSB_EMITTER_TYPE 0..19 is DO-260B's set A (0..7), B (8..15), C (16..19).
  switch (emitter_type) {
    case 0:   // NO_INFO (A0)
    case 1:   // LIGHT
    case 2:   // SMALL
    case 3:   // LARGE
    case 4:   // HIGH_VORTEX_LARGE
    case 5:   // HEAVY
    case 6:   // HIGHLY_MANUV
    case 8:   // UNASSIGNED (B0: no information)
    case 9:   // GLIDER
    case 12:  // ULTRA_LIGHT
      return ObjectCategory::kMannedAircraft;
    case 7:  // ROTOCRAFT (sic)
      return ObjectCategory::kRotorcraft;
    case 10:  // LIGHTER_AIR
      return ObjectCategory::kBalloon;
    case 14:  // UAV
      return ObjectCategory::kUas;
    default:  // PARACHUTE, UNASSIGNED2, SPACE, surface vehicles, POINT_OBSTACLE, beyond
      return ObjectCategory::kUnknown;
  }
}

std::optional<Plot> AdsbToPlot(const mavlink::AdsbVehicle& report, const geo::LocalFrame& frame,
                               const AdsbDatums& datums, const std::string& sensor_id,
                               double sigma_m, StampNs stamp_ns) {
  namespace flag = mavlink::adsb_flags;
  namespace altitude_type = mavlink::adsb_altitude_type;
  if ((report.flags & flag::kValidCoords) == 0) return std::nullopt;
  const double latitude = report.lat * 1e-7, longitude = report.lon * 1e-7;
  if (std::abs(latitude) > 90.0 || std::abs(longitude) > 180.0) return std::nullopt;
  Plot plot;
  plot.sensor_id = sensor_id;
  plot.stamp_ns = stamp_ns - static_cast<StampNs>(report.tslc) * kNsPerSecond;
  plot.external_id = Icao(report.ICAO_address);
  plot.category = CategoryOfAdsbEmitter(report.emitter_type);
  const double origin_height_m = frame.origin().height_m;
  const double reported_m = report.altitude * 1e-3;
  if ((report.flags & flag::kValidAltitude) != 0) {
    if (report.altitude_type == altitude_type::kGeometric) {
      plot.has_altitude = true;
      plot.altitude_m = reported_m - origin_height_m;
    } else if (report.altitude_type == altitude_type::kPressureQnh &&
               reported_m >= geo::kMinPressureAltitudeM &&
               reported_m <= geo::kMaxPressureAltitudeM) {
      plot.has_altitude = true;
      plot.altitude_m = geo::EllipsoidalHeight(geo::QnhAltitude(reported_m, datums.qnh_hpa),
                                               datums.geoid_undulation_m) -
                        origin_height_m;
    }
  }
  plot.position =
      frame.ToLocal({latitude, longitude, origin_height_m + plot.altitude_m}).horizontal();
  plot.covariance = Mat2::Identity() * (sigma_m * sigma_m);
  return plot;
}

Result<std::unique_ptr<MavlinkBackend>> MavlinkBackend::Start(const MavlinkOptions& options,
                                                              std::shared_ptr<spdlog::logger> log) {
  Result<std::unique_ptr<MavlinkLink>> link = OpenMavlinkLink(options.link);
  if (!link) {
    if (!options.link.reopens()) return link.error();
    log->warn("{}; trying again every {} s", link.error().message, kReopenPeriodS);
  }
  const std::optional<double>& n = options.autopilot.geoid_undulation_m;
  log->info(
      "mavlink: altitudes above mean sea level onto the origin's ellipsoidal height with "
      "geoid undulation {}; ADS-B barometric altitudes through QNH {} hPa",
      n ? FormatNumber(*n) + " m" : std::string("unset (0 m)"), FormatNumber(options.qnh_hpa));
  if (!n) {
    log->warn(
        "mavlink: geoid_undulation_m unset: the autopilot's altitudes (above mean sea "
        "level) are taken as heights above the ellipsoid, the origin's datum, and are off "
        "by the geoid undulation there");
  }
  std::unique_ptr<MavlinkLink> opened = link ? std::move(link).value() : nullptr;
  return std::unique_ptr<MavlinkBackend>(
      new MavlinkBackend(options, std::move(log), std::move(opened)));
}

MavlinkBackend::MavlinkBackend(const MavlinkOptions& options, std::shared_ptr<spdlog::logger> log,
                               std::unique_ptr<MavlinkLink> link)
    : options_(options),
      log_(std::move(log)),
      frame_(options.autopilot.origin),
      adsb_datums_{options.qnh_hpa, options.autopilot.geoid_undulation_m.value_or(0.0)},
      link_(std::move(link)),
      period_ns_(SecondsToNs(1.0 / options.autopilot.setpoint_rate_hz)),
      min_gap_ns_(period_ns_ / 2),
      session_(options.autopilot) {
  thread_ = std::jthread([this](const std::stop_token& stop) { Run(stop); });
}

MavlinkBackend::~MavlinkBackend() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  log_->info("mavlink: {}", IntervalSummary());
}

void MavlinkBackend::Run(const std::stop_token& stop) {
  std::int64_t next_tick_ns = MonotonicNowNs();
  while (!stop.stop_requested()) {
    if (!link_ || link_failed_.exchange(false)) {
      if (link_) DropLink("send failed");
      if (!link_ && !Reopen(stop)) continue;
    }
    const std::int64_t now_ns = MonotonicNowNs();
    if (now_ns >= next_tick_ns) {
      TickSession();
      next_tick_ns += period_ns_;
      if (next_tick_ns <= now_ns) next_tick_ns = now_ns + period_ns_;  // fell behind
    }
    if (now_ns >= SetpointDueNs()) SendSetpoint(now_ns);
    // Until the next deadline, rounded up to the millisecond of poll(2).
    const std::int64_t until = std::min(next_tick_ns, SetpointDueNs()) - MonotonicNowNs();
    const auto wait = milliseconds((std::max<std::int64_t>(until, 0) + 999'999) / 1'000'000);
    if (!ReceiveFor(wait)) DropLink("receive failed");
  }
}

bool MavlinkBackend::Reopen(const std::stop_token& stop) {
  Result<std::unique_ptr<MavlinkLink>> link = OpenMavlinkLink(options_.link);
  if (!link) {
    {
      std::lock_guard lock(mutex_);
      ++link_failures_;
    }
    TickSession();  // the link timeout runs on
    SleepFor(stop, kReopenPeriodS);
    return false;
  }
  {
    std::lock_guard lock(send_mutex_);
    link_ = std::move(link).value();
  }
  log_->info("mavlink: {} open", options_.link.Describe());
  std::lock_guard lock(mutex_);
  // Whoever answers may have restarted: streams and origin asked for again.
  session_.OnLinkReopened();
  return true;
}

std::int64_t MavlinkBackend::SetpointDueNs() const {
  std::lock_guard lock(mutex_);
  // A command newer than the last setpoint goes out as soon as the minimum
  // gap allows; the latest one is repeated when a period (and a tenth, so
  // that the control step's own sends are not doubled) passed without one.
  return last_setpoint_try_ns_ + (command_pending_ ? min_gap_ns_ : period_ns_ + period_ns_ / 10);
}

bool MavlinkBackend::ReceiveFor(milliseconds timeout) {
  std::array<std::uint8_t, 2048> buffer{};
  Result<std::size_t> n = link_->Receive(buffer, timeout);
  if (!n) {
    // A UDP peer that is not there yet answers every datagram with an ICMP
    // error: said once, not at the setpoint rate.
    if (n.error().message != last_receive_error_) {
      last_receive_error_ = n.error().message;
      log_->warn("mavlink: {}: {}", options_.link.Describe(), n.error().message);
    }
    return false;
  }
  last_receive_error_.clear();
  if (n.value() == 0) return true;
  const StampNs now = WallClockNowNs();
  std::lock_guard lock(mutex_);
  const SessionState before = session_.state();
  parser_.Parse(std::span<const std::uint8_t>(buffer.data(), n.value()),
                [&](const mavlink::Received& r) { OnReceived(r, now); });
  parser_stats_ = retired_stats_;
  parser_stats_ += parser_.stats();
  Report(before);
  return true;
}

void MavlinkBackend::OnReceived(const mavlink::Received& r, StampNs now_ns) {
  session_.OnMessage(r, now_ns);
  const auto* adsb = std::get_if<mavlink::AdsbVehicle>(&r.message);
  if (adsb == nullptr || !options_.adsb_from_autopilot) return;
  std::optional<Plot> plot = AdsbToPlot(*adsb, frame_, adsb_datums_, options_.vehicle_id + "/adsb",
                                        options_.adsb_position_sigma_m, now_ns);
  if (plot && plots_.size() < kMaxQueuedPlots) {
    plots_.push_back(std::move(*plot));
    ++adsb_plots_;
  }
}

void MavlinkBackend::RetireParser(StampNs now_ns) {
  parser_.Finish();
  while (auto r = parser_.Next()) OnReceived(*r, now_ns);
  retired_stats_ += parser_.stats();
  parser_stats_ = retired_stats_;
  parser_ = mavlink::Parser();
}

void MavlinkBackend::TickSession() {
  std::vector<mavlink::Message> out;
  {
    std::lock_guard lock(mutex_);
    const SessionState before = session_.state();
    session_.Tick(WallClockNowNs());
    if (options_.resume && session_.state() == SessionState::kPilot) session_.Resume();
    out = session_.TakeOutgoing();
    Report(before);
  }
  Send(out);
}

void MavlinkBackend::SendSetpoint(std::int64_t mono_ns) {
  std::vector<mavlink::Message> out;
  {
    std::lock_guard lock(mutex_);
    TakeSetpoint(mono_ns, out);
  }
  Send(out);
}

void MavlinkBackend::TakeSetpoint(std::int64_t mono_ns, std::vector<mavlink::Message>& out) {
  last_setpoint_try_ns_ = mono_ns;
  command_pending_ = false;
  if (auto setpoint = session_.Setpoint(WallClockNowNs())) {
    out.emplace_back(*setpoint);
    if (last_setpoint_ns_ != 0) {
      intervals_.Add(mono_ns - last_setpoint_ns_);
      jitter_.Add(std::abs(mono_ns - last_setpoint_ns_ - period_ns_));
    }
    last_setpoint_ns_ = mono_ns;
  } else {
    last_setpoint_ns_ = 0;  // the stream stopped: the next interval starts over
  }
}

void MavlinkBackend::Send(const std::vector<mavlink::Message>& messages) {
  if (messages.empty()) return;
  std::lock_guard lock(send_mutex_);
  if (!link_) return;
  for (const mavlink::Message& m : messages) {
    // One frame per datagram on UDP; a stream takes them back to back.
    frame_buffer_.clear();
    mavlink::Encode({sequence_++, options_.autopilot.own_system, options_.autopilot.own_component},
                    m, frame_buffer_);
    if (Result<void> sent = link_->Send(frame_buffer_); !sent) {
      if (options_.link.reopens()) link_failed_ = true;  // the link thread reopens it
      return;
    }
  }
}

void MavlinkBackend::Report(SessionState before) {
  const SessionState now = session_.state();
  if (now != before) {
    if (now == SessionState::kLinkLost) {
      ++link_losses_;
      log_->warn("mavlink: LINK_LOST: no HEARTBEAT for {} s; not commanding",
                 FormatNumber(options_.autopilot.link_timeout_s));
    } else if (now == SessionState::kPilot) {
      log_->warn("mavlink: PILOT: the autopilot left {}; not commanding until a new mission{}",
                 options_.autopilot.kind == AutopilotKind::kPx4 ? "OFFBOARD" : "GUIDED",
                 options_.resume ? " (resume: asking again)" : "");
    } else {
      log_->info("mavlink: {} -> {}", ToString(before), ToString(now));
    }
  }
  if (session_.refusals() != refusals_logged_) {
    refusals_logged_ = session_.refusals();
    log_->warn("mavlink: refused: {}", session_.last_refusal());
  }
  ReportPlacement();
}

void MavlinkBackend::ReportPlacement() {
  if (const std::optional<double> home = session_.home_from_ekf_origin_m();
      home && (!home_logged_m_ || std::abs(*home - *home_logged_m_) > kHomeLogStepM)) {
    home_logged_m_ = home;
    log_->info(
        "mavlink: HOME_POSITION is {} m from the EKF origin (GPS_GLOBAL_ORIGIN); "
        "positions are placed through the EKF origin",
        FormatNumber(std::round(*home * 10.0) / 10.0));
  }
  const std::optional<double> difference = session_.placement_difference_m();
  if (!difference) return;
  const bool beyond = *difference > kPlacementCheckM;
  if (beyond == placement_warned_) return;
  placement_warned_ = beyond;
  if (beyond) {
    log_->warn(
        "mavlink: GLOBAL_POSITION_INT is {} m from LOCAL_POSITION_NED placed through the "
        "EKF origin; asking for GPS_GLOBAL_ORIGIN again",
        FormatNumber(std::round(*difference * 10.0) / 10.0));
  } else {
    log_->info("mavlink: GLOBAL_POSITION_INT agrees with the placement again ({} m)",
               FormatNumber(std::round(*difference * 10.0) / 10.0));
  }
}

void MavlinkBackend::DropLink(const std::string& why) {
  if (!options_.link.reopens()) return;  // UDP: the socket stays; the timeout says the rest
  log_->warn("mavlink: {}: {}; reopening", options_.link.Describe(), why);
  {
    std::lock_guard lock(send_mutex_);
    link_.reset();
  }
  std::lock_guard lock(mutex_);
  ++link_failures_;
  RetireParser(WallClockNowNs());
}

std::optional<avoidance::Kinematics> MavlinkBackend::Read(StampNs now_ns) {
  std::lock_guard lock(mutex_);
  // The link timeout at the control step's own time: LINK_LOST is seen (and
  // Override() says so) at the first step after it is due, not at the link
  // thread's next tick up to a setpoint period later.
  const SessionState before = session_.state();
  session_.CheckLink(now_ns);
  Report(before);
  std::optional<avoidance::Kinematics> k = session_.kinematics();
  // The autopilot's last report (up to a setpoint period old) carried to
  // now at its velocity, while the link is alive.
  const double age_s = NsToSeconds(now_ns - session_.kinematics_stamp_ns());
  if (k && age_s > 0.0 && age_s < options_.autopilot.link_timeout_s)
    k->position += k->velocity * age_s;
  return k;
}

void MavlinkBackend::Command(const Vec2& velocity_command, StampNs /*now_ns*/) {
  // Sent at once from the control step's thread (no phase lag between the
  // law and the autopilot), unless the last setpoint is younger than the
  // minimum gap: then the link thread sends it when the gap has passed.
  std::vector<mavlink::Message> out;
  {
    std::lock_guard lock(mutex_);
    session_.SetCommand(velocity_command);
    command_pending_ = true;
    const std::int64_t mono = MonotonicNowNs();
    if (mono - last_setpoint_try_ns_ >= min_gap_ns_) TakeSetpoint(mono, out);
  }
  Send(out);
}

std::optional<std::pair<double, double>> MavlinkBackend::Altitude() const {
  std::lock_guard lock(mutex_);
  if (!session_.kinematics()) return std::nullopt;
  return std::pair{session_.altitude_m(), session_.vertical_speed_mps()};
}

std::optional<VehicleMode> MavlinkBackend::Override() const {
  std::lock_guard lock(mutex_);
  switch (session_.state()) {
    case SessionState::kActive:
      return std::nullopt;
    case SessionState::kPilot:
      return VehicleMode::kPilot;
    case SessionState::kLinkLost:
      return VehicleMode::kLinkLost;
    case SessionState::kWaitingForHeartbeat:
    case SessionState::kConnecting:
      break;
  }
  return VehicleMode::kIdle;
}

void MavlinkBackend::Resume() {
  std::lock_guard lock(mutex_);
  if (session_.state() == SessionState::kPilot)
    log_->info("mavlink: new mission: asking for the mode again");
  session_.Resume();
}

std::vector<Plot> MavlinkBackend::TakePlots() {
  std::lock_guard lock(mutex_);
  std::vector<Plot> out;
  out.swap(plots_);
  return out;
}

SessionState MavlinkBackend::session_state() const {
  std::lock_guard lock(mutex_);
  return session_.state();
}

std::string MavlinkBackend::NotPlacedReason() const {
  std::lock_guard lock(mutex_);
  if (session_.kinematics()) return {};
  if (session_.state() == SessionState::kWaitingForHeartbeat)
    return "no HEARTBEAT from the autopilot yet";
  if (!session_.ekf_origin_offset())
    return "no EKF origin (GPS_GLOBAL_ORIGIN) from the autopilot yet";
  return "no LOCAL_POSITION_NED from the autopilot yet";
}

void MavlinkBackend::FillStatus(bus::StatusPublisher& status) const {
  std::lock_guard lock(mutex_);
  // 0 until the autopilot's position is known in the airspace frame: no
  // VehicleState is published before (the status detail says why).
  status.SetCounter("mavlink.placed", session_.kinematics() ? 1 : 0);
  const auto us = [](double ms) { return static_cast<std::int64_t>(std::lround(ms * 1000.0)); };
  status.SetCounter("mavlink.setpoints_sent", static_cast<std::int64_t>(session_.setpoints_sent()));
  status.SetCounter("mavlink.setpoint_interval_p50_us", us(intervals_.QuantileMs(0.5)));
  status.SetCounter("mavlink.setpoint_interval_p99_us", us(intervals_.QuantileMs(0.99)));
  status.SetCounter("mavlink.setpoint_jitter_p99_us", us(jitter_.QuantileMs(0.99)));
  status.SetCounter("mavlink.messages_in", static_cast<std::int64_t>(parser_stats_.messages));
  status.SetCounter("mavlink.bad_crc", static_cast<std::int64_t>(parser_stats_.bad_crc));
  status.SetCounter("mavlink.unknown_id", static_cast<std::int64_t>(parser_stats_.unknown_id));
  status.SetCounter("mavlink.signed_skipped",
                    static_cast<std::int64_t>(parser_stats_.signed_skipped));
  status.SetCounter("mavlink.incompatible", static_cast<std::int64_t>(parser_stats_.incompatible));
  status.SetCounter("mavlink.truncated", static_cast<std::int64_t>(parser_stats_.truncated));
  status.SetCounter("mavlink.stream_requests",
                    static_cast<std::int64_t>(session_.stream_requests()));
  status.SetCounter("mavlink.origin_requests",
                    static_cast<std::int64_t>(session_.origin_requests()));
  status.SetCounter("mavlink.home_positions", static_cast<std::int64_t>(session_.home_positions()));
  if (const auto home = session_.home_from_ekf_origin_m())
    status.SetCounter("mavlink.home_from_ekf_origin_m", std::lround(*home));
  if (const auto difference = session_.placement_difference_m())
    status.SetCounter("mavlink.placement_difference_cm", std::lround(*difference * 100.0));
  status.SetCounter("mavlink.refusals", static_cast<std::int64_t>(session_.refusals()));
  status.SetCounter("mavlink.link_losses", static_cast<std::int64_t>(link_losses_));
  status.SetCounter("mavlink.link_failures", static_cast<std::int64_t>(link_failures_));
  if (options_.adsb_from_autopilot)
    status.SetCounter("mavlink.adsb_plots", static_cast<std::int64_t>(adsb_plots_));
}

std::string MavlinkBackend::Describe() const {
  return std::string("MAVLINK ") +
         (options_.autopilot.kind == AutopilotKind::kPx4 ? "PX4" : "ARDUPILOT") + " " +
         options_.link.Describe();
}

std::string MavlinkBackend::IntervalSummary() const {
  std::lock_guard lock(mutex_);
  return "setpoints " + std::to_string(session_.setpoints_sent()) + ", interval p50 " +
         FormatNumber(intervals_.QuantileMs(0.5)) + " ms, p99 " +
         FormatNumber(intervals_.QuantileMs(0.99)) + " ms, max " +
         FormatNumber(intervals_.max_ms()) + " ms over " + std::to_string(intervals_.count()) +
         "; jitter (|interval - " + FormatNumber(NsToSeconds(period_ns_) * 1e3) + " ms|) p50 " +
         FormatNumber(jitter_.QuantileMs(0.5)) + " ms, p99 " +
         FormatNumber(jitter_.QuantileMs(0.99)) + " ms";
}

}  // namespace wellclear::agent
