#pragma once

// SBS-1 "BaseStation" text, as dump1090 and readsb serve it on TCP port
// 30003: one comma-separated line of 22 fields per message,
//
//   MSG,3,1,1,4CA2D6,1,2016/05/17,10:01:02.123,2016/05/17,10:01:02.124,,
//   37000,,,51.45678,-0.98765,,,0,0,0,0
//
//   1 message type (MSG, SEL, ID, AIR, STA, CLK)   2 transmission type 1–8
//   3 session  4 aircraft  5 hex ident (ICAO address)  6 flight
//   7–10 dates and times generated/logged   11 callsign   12 altitude (ft)
//   13 ground speed (kt)  14 track (deg)  15 latitude  16 longitude
//   17 vertical rate (ft/min)  18 squawk  19 alert  20 emergency  21 SPI
//   22 on ground                                      (flags: -1 / 0 / empty)
//
// Each MSG transmission type carries only some fields, and only those are
// taken: 1 callsign; 2 altitude, speed, track, position, on ground; 3
// altitude, position, flags; 4 speed, track, vertical rate; 5 altitude,
// alert, SPI, on ground; 6 altitude, squawk, flags; 7 altitude, on ground;
// 8 on ground. Validation follows readsb: line 20–200 bytes, 22 fields, a
// 6-hex-digit address, callsign [A-Z0-9 ], altitude −5000…100000 ft,
// latitude/longitude in range, 0,0 meaning "no position".

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::feeds {

struct SbsMessage {
  int transmission_type = 0;            ///< 1–8
  std::string icao;                     ///< 6 hex digits, upper case
  std::optional<std::string> callsign;  ///< trailing spaces removed
  std::optional<double> altitude_ft;
  std::optional<double> ground_speed_kt;
  std::optional<double> track_deg;     ///< clockwise from true north
  std::optional<double> latitude_deg;  ///< set together with longitude_deg
  std::optional<double> longitude_deg;
  std::optional<double> vertical_rate_fpm;
  std::optional<int> squawk;  ///< the four octal digits read as a decimal number: 7700 is "7700"
  std::optional<bool> alert, emergency, spi, on_ground;
};

/// Why a line was refused (counted per reason by the feeds).
enum class SbsReject {
  kEmpty,             ///< nothing but line ends or blanks
  kLength,            ///< shorter than 20 or longer than 200 bytes
  kFieldCount,        ///< not 22 fields
  kNotMsg,            ///< SEL, ID, AIR, STA, CLK or garbage in field 1
  kTransmissionType,  ///< not 1–8
  kAddress,           ///< not 6 hex digits
  kCallsign,          ///< characters outside [A-Z0-9 ] or longer than 8
  kNumber,            ///< a numeric field that is not a finite number
  kAltitude,          ///< outside −5000…100000 ft
  kPosition,          ///< latitude/longitude out of range or only one of them
  kFlag,              ///< a flag that is not -1, 0 or empty
};
inline constexpr int kSbsRejectCount = 11;
const char* SbsRejectName(SbsReject reason);  ///< "length", "field_count", ...

struct SbsError {
  SbsReject reason;
  std::string message;  ///< names the field and the value
};

/// Parses one line (without or with its '\r'/'\n').
std::variant<SbsMessage, SbsError> ParseSbsLine(std::string_view line);

/// The line for `message`, generated and logged at `generated_ns`, with
/// only the fields its transmission type carries (no line end). The formats
/// dump1090 uses: altitude and vertical rate whole numbers, speed and track
/// to 0.1, latitude and longitude to 1e-6 degrees (≈ 0.1 m). ParseSbsLine of
/// the result gives `message` back, to those precisions.
std::string FormatSbsLine(const SbsMessage& message, StampNs generated_ns);

/// Cuts a TCP byte stream into lines (LF or CRLF). A line longer than
/// `max_line` bytes is not buffered past that: it is reported once, as its
/// first `max_line + 1` bytes (which the parser refuses for its length), and
/// the rest up to the next line end is dropped — a 10 MB line costs no memory.
class LineSplitter {
 public:
  explicit LineSplitter(std::size_t max_line = 200) : max_line_(max_line) {}
  void Feed(std::string_view bytes, const std::function<void(std::string_view line)>& on_line);

 private:
  std::size_t max_line_;
  std::string partial_;
  bool skipping_ = false;
};

/// A 24-bit ICAO address as every feed's AircraftReport::icao gives it: 6
/// upper-case hex digits ("4CA1FA").
std::string IcaoHex(std::uint32_t address);

/// One aircraft as the feed knows it: the newest position and the newest
/// velocity, each with the time it was received.
struct AircraftReport {
  std::string icao;
  std::string callsign;  ///< empty until a MSG 1 arrived
  double latitude_deg = 0.0, longitude_deg = 0.0;
  StampNs position_ns = 0;
  std::optional<double> altitude_ft;
  std::optional<double> ground_speed_kt, track_deg, vertical_rate_fpm;
  StampNs velocity_ns = 0;  ///< 0 = no velocity yet
  std::optional<bool> on_ground;
  /// altitude_ft is a geometric height (GNSS, above the WGS-84 ellipsoid:
  /// ADS-B TC 20–22, alt_geom alone) rather than a barometric altitude.
  bool altitude_geometric = false;
  /// The GNSS − baro difference the aircraft reports (ADS-B velocity
  /// message, TC 19), ft: a barometric altitude plus it is geometric.
  std::optional<double> gnss_minus_baro_ft;
  /// What the feed says it is: a transponder-equipped aircraft is manned
  /// traffic unless its ADS-B emitter category says otherwise.
  ObjectCategory category = ObjectCategory::kMannedAircraft;
  /// The position is a multilateration result (a Beast/AVR frame with
  /// readsb's MLAT timestamp, aircraft.json `type: "mlat"` or "lat" in its
  /// `mlat[]`), not the aircraft's own report of itself.
  bool mlat = false;
  /// Navigation integrity and accuracy categories the aircraft reports for
  /// this position, 0–11, 0 = unknown ([DO-260B]: NIC from the position's
  /// type code and NIC supplements, NACp from the operational status
  /// §2.2.3.2.7.2); empty when the feed does not say, and for MLAT positions
  /// (not the aircraft's own).
  std::optional<int> nic, nac_p;
};

/// The object category of an ADS-B emitter category ([DO-260B] §2.2.3.2.5.2,
/// sets A–D as TC 4, 3, 2, 1 with CA 0–7; `set` 'A'..'D'): A7 rotorcraft,
/// B2 lighter than air (a balloon), B6 UAV, A1–A6 and B1/B4 (glider,
/// ultralight) manned, surface and obstacle kinds (C) unknown; no
/// category information (CA 0): manned aircraft (a transponder).
ObjectCategory CategoryOfEmitter(char set, int code);

/// Combines the messages of each aircraft (MSG 1 callsign, MSG 3 position,
/// MSG 4 velocity, ...) into reports.
class SbsAggregator {
 public:
  /// Takes a message received at `received_ns`; returns the aircraft's report
  /// when the message brought a new position.
  std::optional<AircraftReport> Add(const SbsMessage& message, StampNs received_ns);
  /// Forgets aircraft not heard from since `older_than_ns`.
  void Expire(StampNs older_than_ns);
  [[nodiscard]] std::size_t size() const { return aircraft_.size(); }

 private:
  struct Entry {
    AircraftReport report;
    bool has_position = false;
    StampNs heard_ns = 0;
  };
  std::unordered_map<std::string, Entry> aircraft_;
};

/// What a feed's decoder has seen, per reason for the refused lines.
struct SbsCounters {
  std::int64_t lines = 0;                                ///< every line, refused or not
  std::int64_t messages = 0;                             ///< lines that parsed
  std::int64_t reports = 0;                              ///< positions reported (AircraftReport)
  std::array<std::int64_t, kSbsRejectCount> rejected{};  ///< by SbsReject
  [[nodiscard]] std::int64_t rejected_total() const;
};

/// One SBS-1 stream: lines → messages → per-aircraft reports. A bad line is
/// counted by reason and handed to `on_reject` with that reason's count so
/// far (for rate-limited logging); the stream goes on.
class SbsDecoder {
 public:
  using OnReport = std::function<void(const AircraftReport&)>;
  using OnReject = std::function<void(const SbsError&, std::int64_t reason_count)>;
  SbsDecoder(OnReport on_report, OnReject on_reject);

  /// Bytes of a stream (any split), all received at `received_ns`.
  void Feed(std::string_view bytes, StampNs received_ns);
  /// One whole line received at `received_ns`.
  void FeedLine(std::string_view line, StampNs received_ns);
  /// A new connection: a partial line of the old one is dropped.
  void Restart() { splitter_ = LineSplitter(); }
  /// Forgets aircraft not heard from since `older_than_ns`.
  void Expire(StampNs older_than_ns) { aircraft_.Expire(older_than_ns); }

  [[nodiscard]] const SbsCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t aircraft() const { return aircraft_.size(); }

 private:
  OnReport on_report_;
  OnReject on_reject_;
  LineSplitter splitter_;
  SbsAggregator aircraft_;
  SbsCounters counters_;
};

}  // namespace wellclear::feeds
