#pragma once

// GDL 90 as Stratux and portable ADS-B receivers broadcast it on UDP port
// 4000: binary messages in "async HDLC" frames, per the FAA/Garmin "GDL 90
// Data Interface Specification", 560-1058-00 Rev A (June 5, 2007), cited
// below as §section of that document.
//
//   0x7E | id | data ... | FCS lo | FCS hi | 0x7E                 (§2.2.1)
//
// The FCS is a CRC-CCITT (polynomial 0x1021, initial value 0) over the id
// and the data, computed with the table and loop of §2.2.3 and sent least
// significant byte first. That loop, crc = T[crc >> 8] ^ (crc << 8) ^ byte,
// XORs the byte in after the look-up: it is the remainder of the message
// itself, not the common CRC-16/XMODEM (of message · x^16); the §2.2.4
// heartbeat example (FCS 0x8BB3) agrees with the spec's loop only.
//
// A 0x7E or 0x7D inside a frame is sent as 0x7D followed by the byte XOR
// 0x20 (§2.2.1), after the FCS is computed. Back-to-back messages have two
// flags in a row; one shared flag is accepted as well.
//
// Decoded (Table 2): Heartbeat (id 0, §3.1), Ownship Report (10, §3.4),
// Ownship Geometric Altitude (11, §3.8) and Traffic Report (20, §3.5). The
// other ids of Table 2 — Initialization (2), Uplink Data (7, FIS-B), Height
// Above Terrain (9), Basic and Long pass-through reports (30, 31, raw UAT
// payloads per DO-282) — and the vendor extensions Stratux sends beside
// them (0x53 'S' status, 0x65 ForeFlight, 0xCC Stratux heartbeat) pass the
// CRC and are counted as ignored; any other id is refused.
//
// Multi-byte fields are most significant byte first (§3) except the FCS and
// the heartbeat's time stamp (§3.1.3).

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "wellclear/core/time.hpp"
#include "wellclear/feeds/sbs.hpp"  // AircraftReport

namespace wellclear::feeds {

inline constexpr std::uint8_t kGdl90Flag = 0x7E;           ///< §2.2.1
inline constexpr std::uint8_t kGdl90ControlEscape = 0x7D;  ///< §2.2.1
inline constexpr std::uint8_t kGdl90EscapeXor = 0x20;      ///< §2.2.1
/// Longest frame between flags, stuffed: the longest message (Uplink Data,
/// 436 bytes, Table 5) plus its FCS is 438 bytes, 876 if every byte is stuffed.
inline constexpr std::size_t kGdl90MaxFrame = 1024;

/// Message ids, Table 2 (§2.2.2: the id byte's MSB is always zero).
enum class Gdl90Id : std::uint8_t {
  kHeartbeat = 0,
  kInitialization = 2,
  kUplinkData = 7,
  kHeightAboveTerrain = 9,
  kOwnshipReport = 10,
  kOwnshipGeometricAltitude = 11,
  kTrafficReport = 20,
  kBasicReport = 30,
  kLongReport = 31,
};

/// Heartbeat, §3.1 Table 3 (7 bytes with the id).
struct Gdl90Heartbeat {
  // Status byte 1, §3.1.1.
  bool gps_position_valid = false;     ///< bit 7: a valid fix goes out in the receiver's ADS-B
  bool maintenance_required = false;   ///< bit 6
  bool ident = false;                  ///< bit 5: IDENT talkback
  bool address_type_talkback = false;  ///< bit 4: transmitting a self-assigned address
  bool gps_battery_low = false;        ///< bit 3
  bool ratcs = false;                  ///< bit 2: ATC services talkback
  bool uat_initialized = false;        ///< bit 0: always set by a GDL 90
  // Status byte 2, §3.1.2.
  bool csa_requested = false;      ///< bit 6
  bool csa_not_available = false;  ///< bit 5
  bool utc_ok = false;             ///< bit 0: the time stamp is UTC
  /// §3.1.3: whole seconds since 0000Z, 17 bits (status byte 2 bit 7 is bit
  /// 16; bytes 4–5 bits 15–0, least significant byte first). 0–131071 as sent:
  /// values from 86400 on are not a time of day.
  std::uint32_t seconds_since_midnight = 0;
  // Message counts of the previous second, §3.1.4.
  int uplink_count = 0;      ///< 5 bits: byte 6 bits 7..3
  int basic_long_count = 0;  ///< 10 bits: byte 6 bits 1..0 and byte 7; holds at 1023
};

/// Address type "t", §3.5.1.2. Values 6–15 are reserved (Stratux sends 6 for
/// ADS-R); they are kept as numbers.
enum class Gdl90AddressType : std::uint8_t {
  kAdsbIcao = 0,
  kAdsbSelfAssigned = 1,
  kTisbIcao = 2,
  kTisbTrackFile = 3,
  kSurfaceVehicle = 4,
  kGroundStationBeacon = 5,
};

/// What the track/heading byte "tt" holds: the misc field's bits 1..0,
/// §3.5.1.5 Table 9.
enum class Gdl90TrackType : std::uint8_t {
  kInvalid = 0,
  kTrueTrack = 1,
  kMagneticHeading = 2,
  kTrueHeading = 3,
};

/// A Traffic Report (§3.5) or an Ownship Report (§3.4, the same 27 bytes):
/// the fields of §3.5.1 Figure 2 / Table 8,
///   st aa aa aa ll ll ll nn nn nn dd dm ia hh hv vv tt ee cc×8 px
/// in physical units. The encoder in tests/feeds/gdl90_encoder.hpp takes the
/// same struct, so decoding its output gives the values back to each field's
/// resolution.
struct Gdl90Traffic {
  int alert_status = 0;           ///< "s", §3.5.1.1: 0 no alert, 1 traffic alert, 2–15 reserved
  std::uint8_t address_type = 0;  ///< "t", §3.5.1.2: a Gdl90AddressType or 6–15 reserved
  std::uint32_t address = 0;      ///< "aaaaaa", §3.5.1.2: 24-bit participant address
  /// "llllll", "nnnnnn", §3.5.1.3: 24-bit two's complement semicircles,
  /// value × 180 / 2^23 degrees (≈ 2.15e-5°, 2.4 m). Latitude −90…+90;
  /// longitude −180…+180 − LSB. Both empty when the report has no valid
  /// position, which §3.5.1.3 sends as latitude = longitude = 0 (and NIC 0).
  std::optional<double> latitude_deg, longitude_deg;
  /// "ddd", §3.5.1.4: pressure altitude (29.92 inHg), ddd × 25 − 1000 ft,
  /// −1000…+101350 ft; empty for 0xFFF (invalid).
  std::optional<double> pressure_altitude_ft;
  // "m", §3.5.1.5 Table 9.
  Gdl90TrackType track_type = Gdl90TrackType::kInvalid;  ///< bits 1..0
  bool extrapolated = false;                             ///< bit 2: 0 updated, 1 extrapolated
  bool airborne = false;                                 ///< bit 3: 0 on ground, 1 airborne
  int nic = 0;   ///< "i", §3.5.1.6 Table 10: 0 unknown … 11 (HPL < 7.5 m)
  int nacp = 0;  ///< "a", §3.5.1.6 Table 10: 0 unknown … 11 (HFOM < 3 m)
  /// "hhh", §3.5.1.7: ground speed, 1 kt, 0–4094 (4094 = 4094 kt or more);
  /// empty for 0xFFF (not available).
  std::optional<double> horizontal_velocity_kt;
  /// "vvv", §3.5.1.8: 12-bit signed × 64 fpm, ±32576 (±32640 = beyond);
  /// empty for 0x800 (not available) and for the unused codes 0x1FF–0x7FF
  /// and 0x801–0xE01.
  std::optional<double> vertical_velocity_fpm;
  /// "tt", §3.5.1.9: tt × 360/256°, 0 north, clockwise; what it is says
  /// track_type. Empty when track_type is kInvalid.
  std::optional<double> track_deg;
  int emitter_category = 0;  ///< "ee", §3.5.1.10 Table 11: 0–39 (1 light, 7 rotorcraft, 14 UAV)
  /// "cc"×8, §3.5.1.11: '0'–'9', 'A'–'Z', space as trailing pad (and '-'
  /// for an unavailable character before SW Mod D). Trailing spaces
  /// removed; empty when absent or when it held any other byte.
  std::string callsign;
  bool callsign_dropped = false;  ///< the call sign held a byte outside §3.5.1.11 (and was dropped)
  int emergency_code = 0;  ///< "p", §3.5.1.12: 0 none, 1 general … 6 downed, 7–15 reserved
};

/// Ownship Geometric Altitude, §3.8 Table 16 (5 bytes with the id).
struct Gdl90GeoAltitude {
  /// "dddd": 16-bit signed × 5 ft, height above the WGS-84 ellipsoid per the
  /// spec. (Stratux sends MSL here and says so in its ForeFlight ID message.)
  double altitude_ft = 0.0;
  bool vertical_warning = false;  ///< byte 4 bit 7: a position alarm, or no fault detection
  /// The other 15 bits: vertical figure of merit in metres; 32766 means
  /// 32766 m or more (0x7FFE); empty for 0x7FFF (not available).
  std::optional<double> vfom_m;
};

/// One message that passed its FCS. `body` is empty (monostate) for an id
/// that is known but not decoded (see the file comment).
struct Gdl90Message {
  std::uint8_t id = 0;
  std::variant<std::monostate, Gdl90Heartbeat, Gdl90Traffic, Gdl90GeoAltitude> body;
};

/// Why a frame or a message was refused (counted per reason by the decoder).
enum class Gdl90Reject {
  kOversize,       ///< more than kGdl90MaxFrame bytes between flags
  kEscape,         ///< 0x7D last in the frame, or not followed by 0x5D/0x5E (§2.2.1 step 3)
  kTooShort,       ///< fewer than 3 bytes (id + FCS) once unstuffed
  kCrc,            ///< FCS does not match (§2.2.3)
  kUnknownId,      ///< an id neither in Table 2 nor a known vendor extension
  kLength,         ///< the length Table 3/6/7/16 gives for the id does not match
  kNoPosition,     ///< a traffic report with latitude = longitude = 0 (§3.5.1.3)
  kPosition,       ///< latitude beyond ±90° (§3.5.1.3)
  kOwnshipShadow,  ///< traffic with the ownship's ICAO address (§3.5.1.2's "shadow")
};
inline constexpr int kGdl90RejectCount = 9;
const char* Gdl90RejectName(Gdl90Reject reason);  ///< "oversize", "escape", "crc", ...

struct Gdl90Error {
  Gdl90Reject reason;
  std::string message;  ///< names the field or byte and the value
};

/// The FCS of §2.2.3 (table-driven CRC-CCITT, initial 0) over `bytes`.
std::uint16_t Gdl90Crc(std::span<const std::uint8_t> bytes);

/// One clear message: id and data, without flags, stuffing or FCS.
std::variant<Gdl90Message, Gdl90Error> DecodeGdl90Message(std::span<const std::uint8_t> message);

/// One frame as received between two flags (stuffed, FCS included):
/// unstuffs, checks the FCS (§2.2.1 reception steps 3–5), decodes.
std::variant<Gdl90Message, Gdl90Error> ParseGdl90Frame(std::span<const std::uint8_t> frame);

/// Cuts a byte stream (or a sequence of datagrams) into frames at the flags
/// (§2.2.1 reception steps 1–2). Bytes before the first flag are skipped; an
/// empty frame (two flags in a row) is not reported; a frame still open at
/// the end of a Feed is kept for the next one, so a message split across
/// datagrams is put back together. A frame longer than `max_frame` is not
/// buffered past that: it is reported once as its first `max_frame + 1`
/// bytes (which ParseGdl90Frame refuses as oversize) and the rest, up to the
/// next flag, is dropped.
class Gdl90Deframer {
 public:
  explicit Gdl90Deframer(std::size_t max_frame = kGdl90MaxFrame) : max_frame_(max_frame) {}
  void Feed(std::span<const std::uint8_t> bytes,
            const std::function<void(std::span<const std::uint8_t> frame)>& on_frame);
  /// Forget a partial frame and skip to the next flag.
  void Restart();
  [[nodiscard]] std::int64_t skipped_bytes() const { return skipped_bytes_; }

 private:
  std::size_t max_frame_;
  std::vector<std::uint8_t> partial_;
  bool synced_ = false;    ///< a flag has been seen
  bool skipping_ = false;  ///< dropping the rest of an oversize frame
  std::int64_t skipped_bytes_ = 0;
};

/// The UNIX time of a heartbeat time stamp (§3.1.3, seconds since 0000Z):
/// the instant with that UTC time of day nearest to `near_ns` (e.g. when it
/// was received), so a heartbeat of 23:59:59 received at 00:00:01 is
/// yesterday's. The time of applicability of the traffic reports that
/// follow it in that second (§3.5). Meaningful only with utc_ok.
StampNs Gdl90TimeOfDayToStampNs(std::uint32_t seconds_since_midnight, StampNs near_ns);

/// The identity a target gets in AircraftReport::icao: for an ICAO address
/// (address types 0 ADS-B and 2 TIS-B) its 6 upper-case hex digits, so the
/// same aircraft heard both ways is one target; for any other address type
/// (self-assigned, TIS-B track file, surface vehicle, beacon, reserved) "~"
/// and the 6 hex digits, as readsb and tar1090 mark non-ICAO addresses, so
/// it cannot be taken for (or merged with) an ICAO address.
std::string Gdl90TargetId(std::uint8_t address_type, std::uint32_t address);

/// The AircraftReport for a traffic report with a position, received at
/// `received_ns` (stamps the position, and the velocity when there is one).
/// Altitude: the pressure altitude. Velocity (ground speed, track, vertical
/// rate; velocity_ns) only with a speed and a true track or true heading —
/// §3.5.1.7 gives tt as the velocity's direction — never a magnetic heading,
/// whose declination is not known here. on_ground = !airborne.
AircraftReport ToAircraftReport(const Gdl90Traffic& traffic, StampNs received_ns);

/// What a decoder has seen, per reason for the refused frames.
struct Gdl90Counters {
  std::int64_t datagrams = 0;  ///< Feed calls
  std::int64_t frames = 0;     ///< non-empty frames between flags, refused or not
  std::int64_t messages = 0;   ///< frames that passed framing and FCS and decoded
  std::int64_t heartbeats = 0, ownship_reports = 0, geo_altitudes = 0, traffic_reports = 0;
  std::int64_t ignored = 0;            ///< known ids not decoded (uplink, pass-through, vendor)
  std::int64_t reports = 0;            ///< AircraftReports handed out
  std::int64_t callsigns_dropped = 0;  ///< traffic whose call sign held bytes outside §3.5.1.11
  std::int64_t skipped_bytes = 0;      ///< before the first flag (or after Restart)
  std::array<std::int64_t, kGdl90RejectCount> rejected{};  ///< by Gdl90Reject
  [[nodiscard]] std::int64_t rejected_total() const;
};

/// One GDL 90 source: datagrams → frames → messages. Each traffic report
/// with a valid position becomes an AircraftReport (position_ns =
/// received_ns: the report's time of applicability is the start of the
/// heartbeat's second, §3.5, but the receiver's clock is not ours). The
/// latest heartbeat, ownship report and ownship geometric altitude are kept
/// for the accessors: the receiver's own position is not traffic. A bad
/// frame is counted by reason and handed to `on_reject` with that reason's
/// count so far (for rate-limited logging); the stream goes on. Never throws
/// on input.
class Gdl90Decoder {
 public:
  using OnReport = std::function<void(const AircraftReport&)>;
  using OnReject = std::function<void(const Gdl90Error&, std::int64_t reason_count)>;
  Gdl90Decoder(OnReport on_report, OnReject on_reject);

  /// One UDP datagram (or any chunk of a stream), received at `received_ns`.
  void Feed(std::span<const std::uint8_t> bytes, StampNs received_ns);
  void Feed(std::string_view bytes, StampNs received_ns);
  /// A new source: a partial frame of the old one is dropped.
  void Restart() { deframer_.Restart(); }

  [[nodiscard]] const Gdl90Counters& counters() const { return counters_; }
  /// The latest heartbeat and when it came (0 = none yet).
  [[nodiscard]] const std::optional<Gdl90Heartbeat>& heartbeat() const { return heartbeat_; }
  [[nodiscard]] StampNs heartbeat_ns() const { return heartbeat_ns_; }
  /// The latest ownship report (§3.4; no position while the receiver has no
  /// fix) and when it came.
  [[nodiscard]] const std::optional<Gdl90Traffic>& ownship() const { return ownship_; }
  [[nodiscard]] StampNs ownship_ns() const { return ownship_ns_; }
  /// The latest ownship geometric altitude (§3.8) and when it came.
  [[nodiscard]] const std::optional<Gdl90GeoAltitude>& ownship_geo_altitude() const {
    return geo_altitude_;
  }
  [[nodiscard]] StampNs ownship_geo_altitude_ns() const { return geo_altitude_ns_; }

 private:
  void OnFrame(std::span<const std::uint8_t> frame, StampNs received_ns);
  void OnTraffic(const Gdl90Traffic& traffic, StampNs received_ns);
  void Reject(const Gdl90Error& error);

  OnReport on_report_;
  OnReject on_reject_;
  Gdl90Deframer deframer_;
  Gdl90Counters counters_;
  std::optional<Gdl90Heartbeat> heartbeat_;
  std::optional<Gdl90Traffic> ownship_;
  std::optional<Gdl90GeoAltitude> geo_altitude_;
  StampNs heartbeat_ns_ = 0, ownship_ns_ = 0, geo_altitude_ns_ = 0;
};

}  // namespace wellclear::feeds
