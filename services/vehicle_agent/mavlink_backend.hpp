#pragma once

// backend MAVLINK: the agent flies a PX4 or ArduPilot autopilot. The
// conversation is AutopilotSession's (autopilot_session.hpp); this class
// owns the link (mavlink_link.hpp) and a thread of its own that reads the
// link, runs the session's timers and keeps the setpoint stream alive.
// Setpoints:
//   - a new command (Command, the control step) is sent at once from the
//     caller's thread, so the autopilot gets it without waiting for a timer
//     (at 20 Hz that wait cost 1 m of clearance in the converging encounter,
//     tests/vehicle_agent/mavlink_agent_test.cpp); at most one per half
//     setpoint period;
//   - when no setpoint went out for 1.1 periods (the control step is slower
//     than the setpoint rate, or stalled), the link thread repeats the latest
//     on a monotonic schedule — whatever drives the control step, the stream
//     never falls below the setpoint rate.

#include <spdlog/logger.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "autopilot_session.hpp"
#include "backend.hpp"
#include "mavlink_link.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/geo/local_frame.hpp"

namespace wellclear::agent {

struct MavlinkOptions {
  MavlinkLinkOptions link;
  AutopilotOptions autopilot;
  /// Ask for the mode again after PILOT without a new Mission revision.
  bool resume = false;
  /// ADSB_VEHICLE from the autopilot published as plots (sensor "ID/adsb").
  bool adsb_from_autopilot = false;
  double adsb_position_sigma_m = 15.0;
  /// ADSB_VEHICLE barometric altitudes onto mean sea level (geo::QnhAltitude).
  double qnh_hpa = 1013.25;
  std::string vehicle_id;  ///< names the plots' sensor
};

/// Setpoint intervals from the backend's own send stamps (monotonic), in
/// 0.1 ms bins up to 1 s; a gap (no setpoint sent in a cycle) starts over.
class IntervalHistogram {
 public:
  void Add(std::int64_t interval_ns);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  /// The q-quantile (0..1) in ms, the bin's upper edge; 0 when empty.
  [[nodiscard]] double QuantileMs(double q) const;
  [[nodiscard]] double max_ms() const { return static_cast<double>(max_ns_) * 1e-6; }

 private:
  static constexpr std::size_t kBins = 10'000;   // 0.1 ms each
  std::array<std::uint32_t, kBins + 1> bins_{};  // the last: ≥ 1 s
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

/// The datums of ADSB_VEHICLE altitudes, as the tracker's feeds have them.
struct AdsbDatums {
  double qnh_hpa = 1013.25;         ///< barometric altitudes → mean sea level
  double geoid_undulation_m = 0.0;  ///< N at the origin: mean sea level → ellipsoid
};

/// ADSB_VEHICLE as a plot in the local frame: ICAO hex as its identity, its
/// altitude above the origin's (ellipsoidal) height by its altitude_type —
/// ADSB_ALTITUDE_TYPE_PRESSURE_QNH: the barometric altitude ADS-B carries
/// (DO-260B: pressure altitude, 1013.25 hPa), through QNH and N like the
/// tracker's feeds (services/surveillance_tracker/feed_plots.cpp);
/// ADSB_ALTITUDE_TYPE_GEOMETRIC: the GNSS height ADS-B carries (DO-260B:
/// above the WGS-84 ellipsoid), as the tracker takes geometric ADS-B; any
/// other type or an out-of-range value: no altitude. Its category from
/// emitter_type (ADSB_EMITTER_TYPE enumerates DO-260B's emitter categories
/// A0..C7 in order). Nothing when it has no valid position.
std::optional<Plot> AdsbToPlot(const mavlink::AdsbVehicle& report, const geo::LocalFrame& frame,
                               const AdsbDatums& datums, const std::string& sensor_id,
                               double sigma_m, StampNs stamp_ns);

/// ADSB_EMITTER_TYPE (common.xml) as the tracker's category: A1..A6 manned
/// aircraft, A7 rotorcraft, B2 lighter than air a balloon, B6 UAV a UAS,
/// B1, B4 manned; no information (A0, B0) taken as manned, as the tracker's
/// feeds take an ADS-B emitter without a category (ADS-B out is a manned
/// aircraft's equipment); parachutist, space vehicle, surface vehicles and
/// obstacles, and values beyond the enum unknown.
ObjectCategory CategoryOfAdsbEmitter(std::uint8_t emitter_type);

class MavlinkBackend final : public VehicleBackend {
 public:
  /// Opens the link and starts the thread. A link that cannot be opened is
  /// an Error for UDP (a wrong address or a port in use will not get
  /// better); TCP and serial links are retried every second.
  static Result<std::unique_ptr<MavlinkBackend>> Start(const MavlinkOptions& options,
                                                       std::shared_ptr<spdlog::logger> log);
  ~MavlinkBackend() override;
  MavlinkBackend(const MavlinkBackend&) = delete;
  MavlinkBackend& operator=(const MavlinkBackend&) = delete;

  std::optional<avoidance::Kinematics> Read(StampNs now_ns) override;
  void Command(const Vec2& velocity_command, StampNs now_ns) override;
  [[nodiscard]] std::optional<VehicleMode> Override() const override;
  [[nodiscard]] std::optional<std::pair<double, double>> Altitude() const override;
  void Resume() override;
  std::vector<Plot> TakePlots() override;
  void FillStatus(bus::StatusPublisher& status) const override;
  [[nodiscard]] std::string Describe() const override;

  /// The session's state now (tests, logs).
  [[nodiscard]] SessionState session_state() const;
  /// Why Read() has no position yet — "no HEARTBEAT from the autopilot yet",
  /// "no EKF origin (GPS_GLOBAL_ORIGIN) from the autopilot yet", "no
  /// LOCAL_POSITION_NED from the autopilot yet" — or empty once it has one.
  /// The status says the same with the counter mavlink.placed (0 or 1).
  [[nodiscard]] std::string NotPlacedReason() const;
  /// "setpoints N, interval p50 X ms, p99 Y ms, max Z ms over K; jitter
  /// (|interval - 50 ms|) p50 A ms, p99 B ms" (logged at the end).
  [[nodiscard]] std::string IntervalSummary() const;

 private:
  MavlinkBackend(const MavlinkOptions& options, std::shared_ptr<spdlog::logger> log,
                 std::unique_ptr<MavlinkLink> link);
  void Run(const std::stop_token& stop);
  // Opens the link again (TCP, serial); false after a failed try and a pause.
  bool Reopen(const std::stop_token& stop);
  // Reads what arrived within `timeout`; false when the link failed.
  bool ReceiveFor(std::chrono::milliseconds timeout);
  // The session's timers and the messages they queue, every period.
  void TickSession();
  // When the link thread sends the next setpoint (monotonic ns).
  [[nodiscard]] std::int64_t SetpointDueNs() const;
  void SendSetpoint(std::int64_t mono_ns);
  // The session's setpoint into `out`, with its interval (under mutex_).
  void TakeSetpoint(std::int64_t mono_ns, std::vector<mavlink::Message>& out);
  // Encodes and sends, from either thread (under send_mutex_).
  void Send(const std::vector<mavlink::Message>& messages);
  void Report(SessionState before);  // logs transitions and refusals (under mutex_)
  void ReportPlacement();            // logs HOME_POSITION and the GLOBAL_POSITION_INT check
  // One message from the link (under mutex_).
  void OnReceived(const mavlink::Received& received, StampNs now_ns);
  // The stream ended (a TCP or serial link dropped): a frame cut in the middle
  // is counted as truncated; the parser starts over (under mutex_).
  void RetireParser(StampNs now_ns);
  void DropLink(const std::string& why);

  MavlinkOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  geo::LocalFrame frame_;
  AdsbDatums adsb_datums_;
  mavlink::Parser parser_;  // the link thread's only
  std::string last_receive_error_;

  // The link: replaced by the link thread only, used by both for sending.
  std::mutex send_mutex_;  // guards link_ (writes, and sends), sequence_, frame_buffer_
  std::unique_ptr<MavlinkLink> link_;
  std::uint8_t sequence_ = 0;
  std::vector<std::uint8_t> frame_buffer_;
  std::atomic<bool> link_failed_{false};  // a send failed; the link thread reopens

  const std::int64_t period_ns_;   // of the setpoint rate
  const std::int64_t min_gap_ns_;  // between two setpoints: half a period

  mutable std::mutex mutex_;  // guards what follows
  AutopilotSession session_;
  std::vector<Plot> plots_;
  IntervalHistogram intervals_;
  IntervalHistogram jitter_;               // |interval − period|
  std::int64_t last_setpoint_ns_ = 0;      // monotonic; 0: the stream (re)starts
  std::int64_t last_setpoint_try_ns_ = 0;  // monotonic, sent or not
  bool command_pending_ = false;           // a command newer than the last setpoint
  std::uint64_t link_failures_ = 0;
  std::uint64_t link_losses_ = 0;
  std::uint64_t adsb_plots_ = 0;
  std::uint64_t refusals_logged_ = 0;
  mavlink::ParserStats parser_stats_;    // of every parser the link had
  mavlink::ParserStats retired_stats_;   // of the parsers before the current one
  std::optional<double> home_logged_m_;  // HOME_POSITION's distance from the EKF origin, logged
  bool placement_warned_ = false;        // GLOBAL_POSITION_INT beyond kPlacementCheckM, warned

  std::jthread thread_;  // last: stopped and joined first
};

}  // namespace wellclear::agent
