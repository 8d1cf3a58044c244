#pragma once

// Mode S downlink frames (1090 MHz), as a receiver hands them over raw in
// Beast binary (port 30005) or AVR text (port 30002), decoded into the
// AircraftReport every feed produces.
//
// Sources, cited per field in mode_s.cpp:
//   [A10]   ICAO Annex 10 Vol IV (Surveillance and Collision Avoidance
//           Systems), §3.1.2 Mode S: formats, parity (§3.1.2.3.3), altitude
//           code AC (§3.1.2.6.5.4), identity code ID (§3.1.2.6.7.1).
//   [B]     RTCA DO-260B, §2.2.3.2 extended squitter messages: §2.2.3.2.3
//           airborne position, §2.2.3.2.4 surface position, §2.2.3.2.5
//           identification, §2.2.3.2.6 airborne velocity, §2.2.3.2.7.2
//           operational status; Appendix A.1.7 CPR.
//   [Riddle] Junzi Sun, "The 1090 MHz Riddle" (mode-s.org/decode), chapters
//           "Mode S basics / CRC", "ADS-B: Aircraft identification",
//           "Airborne position", "Surface position", "Airborne velocity",
//           "Aircraft operational status", "Mode S: altitude and identity
//           replies".
//
// What is decoded: DF17, and DF18 with CF 0 (non-transponder ADS-B, ICAO
// address) or CF 6 (ADS-R rebroadcast with IMF 0): identification (TC 1–4),
// surface position (TC 5–8, only when allowed), airborne position with
// barometric altitude (TC 9–18) or GNSS height (TC 20–22), airborne velocity
// (TC 19: ground speed subtypes 1–2, airspeed and heading subtypes 3–4, each
// with its vertical rate and GNSS–baro difference), operational status (TC 31). DF4/DF20 altitude
// and DF5/DF21 identity replies for aircraft already known from an extended squitter. Frames are
// checked by CRC-24 and dropped when it fails: no error correction.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>

#include "wellclear/core/time.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {

inline constexpr std::size_t kModeSShortBytes = 7;  ///< 56-bit frame: DF 0, 4, 5, 11
inline constexpr std::size_t kModeSLongBytes = 14;  ///< 112-bit frame: DF 16–24
inline constexpr std::uint32_t kModeSGenerator =
    0xFFF409;  ///< [A10] §3.1.2.3.3.1.2, x^24 term implied

/// CRC-24 remainder of `bytes`·x^24 modulo the Mode S generator polynomial,
/// MSB first, register starting at zero ([A10] §3.1.2.3.3; [Riddle] "CRC").
std::uint32_t ModeSCrc(std::span<const std::uint8_t> bytes);

/// The parity field (last 3 bytes) XOR the CRC of the rest of `frame`. For
/// DF11/17/18 a good frame gives 0; for DF0/4/5/16/20/21 it gives the
/// aircraft address the transponder overlaid on the parity ([A10]
/// §3.1.2.3.3.2, "address/parity"). `frame` must be 7 or 14 bytes.
std::uint32_t ModeSResidual(std::span<const std::uint8_t> frame);

/// 13-bit altitude code AC (DF0/4/16/20, [A10] §3.1.2.6.5.4) in feet:
/// Q = 1 → 25 ft steps; Q = 0 → Gillham (100 ft, Mode C); M = 1 (metres)
/// and illegal Gillham codes → nullopt; all zero = "no altitude" → nullopt.
std::optional<int> DecodeAltitudeCode13Ft(std::uint32_t ac13);
/// The 12-bit ES altitude (the AC code without its M bit, [B] §2.2.3.2.3.4).
std::optional<int> DecodeAltitudeCode12Ft(std::uint32_t ac12);
/// 13-bit identity code ID (DF5/21, [A10] §3.1.2.6.7.1) as the four octal
/// digits read as a decimal number, like SbsMessage::squawk (7700 is 7700).
int DecodeIdentityCode(std::uint32_t id13);

struct LatLon {
  double latitude_deg = 0.0, longitude_deg = 0.0;
};

/// Number of CPR longitude zones at `latitude_deg` ([B] A.1.7.2 d, NZ = 15):
/// NL = floor(2π / acos(1 − (1 − cos(π/2NZ)) / cos²(π·lat/180))), 59 at the
/// equator, 1 beyond ±87°. Computed from a table of the transition latitudes.
int CprNl(double latitude_deg);

/// Why a CPR decode gave no position.
enum class CprFailure { kNlMismatch, kLatitudeRange };

/// Globally unambiguous airborne decode of an even/odd pair of 17-bit CPR
/// coordinates ([B] A.1.7.7; [Riddle] "Airborne position", globally
/// unambiguous decoding). The position is that of the newer frame.
std::optional<LatLon> CprGlobalAirborne(std::uint32_t even_lat, std::uint32_t even_lon,
                                        std::uint32_t odd_lat, std::uint32_t odd_lon,
                                        bool odd_is_newer, CprFailure* failure = nullptr);

/// Locally unambiguous decode of one frame against a reference position
/// ([B] A.1.7.6 airborne, A.1.7.6 with 90° zones for the surface): correct
/// when the aircraft is within half a zone of the reference (airborne
/// ≈ 180 NM in latitude, surface ≈ 45 NM).
LatLon CprLocal(std::uint32_t lat_cpr, std::uint32_t lon_cpr, bool odd, LatLon reference,
                bool surface);

/// Great-circle distance (spherical Earth, R = 3440.065 NM).
double DistanceNm(LatLon a, LatLon b);

/// The NIC of a position of type code `tc` (airborne 9–18, 20–22; surface
/// 5–8) with NIC supplements A and B of ADS-B version ≥ 1 ([B] §2.2.3.2.3.1
/// and §2.2.3.2.4.1, the type code / NIC tables; [Riddle] "Airborne
/// position", "ADS-B version 1 and 2"). Where the supplements do not pick
/// one of a type code's NICs the lower is given (TC 11: 9 only with A = B =
/// 1; TC 16: 3 only with A = B = 1; TC 7: 9 only with A = 1; TC 8, whose
/// NIC needs supplement C, 0). nullopt for other type codes.
std::optional<int> PositionNic(int tc, int nic_supplement_a, int nic_supplement_b);

/// Why a frame gave nothing (counted per reason by the decoder).
enum class ModeSReject {
  kLength,           ///< not 7 or 14 bytes, or the length the DF requires
  kBadCrc,           ///< CRC-24 parity failed (DF11/17/18), no correction tried
  kUnknownDf,        ///< DF 1–3, 6–10, 12–15, 22–23, or Comm-D (24+)
  kUnusedDf,         ///< a valid kind we do not use: DF0, DF11, DF16, Mode A/C
  kNonIcao,          ///< DF18 with CF ≠ 0, 6, or CF 6 with IMF = 1 (no ICAO address)
  kUnknownAddress,   ///< DF4/5/20/21 whose overlaid address is no known aircraft
  kUnusedTypeCode,   ///< ES type code 0, 23–30 (test, reserved, status, TCAS...)
  kBadCallsign,      ///< a character outside the 6-bit set (A–Z, 0–9, space)
  kBadAltitude,      ///< altitude code absent (0), metric, or illegal Gillham
  kSurfaceRejected,  ///< surface position (TC 5–8) while surface is not allowed
  kCprNoPair,        ///< first frame of a pair: no other-format frame within 10 s, no reference
  kCprTooFar,        ///< local decode farther than the reference range from the reference
  kCprNlMismatch,    ///< even and odd latitudes in different NL zones, or |lat| > 90°
  kPositionJump,     ///< position implausibly far from the previous one
  kNoVelocity,       ///< subtype 1/2 with a component "not available", 3/4 with nothing, 0/5–7
  kMlat,             ///< a multilateration frame while accept_mlat is false
};
inline constexpr int kModeSRejectCount = 16;
const char* ModeSRejectName(ModeSReject reason);  ///< "bad_crc", "cpr_no_pair", ...

struct ModeSError {
  ModeSReject reason;
  std::string message;  ///< names the aircraft and the field; filled only when on_reject is set
};

struct ModeSConfig {
  /// Reference for locally unambiguous decoding of an aircraft's first
  /// position: the receiver's position (services pass the airspace origin
  /// when none is configured). nullopt: first positions need an even/odd pair.
  std::optional<LatLon> reference;
  /// A position decoded against `reference` farther than this is refused.
  /// Local decoding is only unambiguous within half a zone (≈ 180 NM), so
  /// the receiver's real range must be below this.
  double reference_range_nm = 180.0;
  /// Decode surface positions (TC 5–8) instead of refusing them.
  bool allow_surface = false;
  /// Take frames a multilateration server synthesised (BeastFrame::mlat).
  bool accept_mlat = true;
  /// Even and odd frames must be received within this of each other
  /// ([Riddle] "Airborne position": 10 s).
  StampNs pair_window_ns = 10 * kNsPerSecond;
  /// Jump rule: a new position must lie within jump_margin_nm +
  /// max_speed_kt · (time since the previous position) of it; after
  /// kJumpResetCount refusals in a row the previous position is forgotten.
  double max_speed_kt = 1000.0;
  double jump_margin_nm = 2.0;
};
inline constexpr int kJumpResetCount = 3;

/// What the decoder keeps about one aircraft (see ModeSDecoder::Aircraft).
struct ModeSAircraft {
  std::uint32_t address = 0;  ///< 24-bit ICAO address
  AircraftReport report;
  StampNs heard_ns = 0;
  bool has_position = false;
  bool altitude_is_gnss = false;  ///< report.altitude_ft came from a TC 20–22 GNSS height
  bool position_is_mlat = false;  ///< the newest position came from a multilateration frame
  std::optional<int> squawk;      ///< DF5/21 identity, octal digits as decimal
  std::optional<int> category;    ///< emitter category: TC·8 + CA of the identification (TC 1–4)
  std::optional<bool> vertical_rate_is_baro;  ///< velocity VrSrc bit: true baro, false GNSS
  std::optional<double> gnss_minus_baro_ft;   ///< velocity "difference from baro altitude"
  /// Velocity subtypes 3–4 ([B] §2.2.3.2.6.3–4): the airspeed, IAS or TAS
  /// (`airspeed_is_true`), and the heading, clockwise from magnetic north
  /// (true north when the operational status's HRD bit says so). Not a
  /// velocity over ground: kept here, never put into the report's ground
  /// speed and track.
  std::optional<double> airspeed_kt;
  std::optional<bool> airspeed_is_true;
  std::optional<double> heading_deg;
  StampNs airspeed_ns = 0;              ///< when the newest subtype 3/4 frame was received
  std::optional<int> adsb_version;      ///< operational status, 0–2
  std::optional<int> nic_supplement_a;  ///< operational status (version ≥ 1)
  std::optional<int> nic_supplement_b;  ///< airborne position bit 8 (version ≥ 1)
  std::optional<int> nac_p;             ///< operational status (version ≥ 1), 0–11
  std::optional<int> sil;               ///< operational status (version ≥ 1), 0–3
  std::optional<int> nic_baro;          ///< operational status, airborne (version ≥ 1)
  int position_tc = 0;                  ///< type code of the newest position frame
  struct CprFrame {
    std::uint32_t lat = 0, lon = 0;
    StampNs received_ns = 0;
    bool valid = false;
    bool surface = false;
  };
  std::array<CprFrame, 2> cpr{};  ///< [0] even, [1] odd: the newest of each
  int jump_refusals = 0;          ///< in a row
};

/// What a decoder has seen, per reason for the refused frames.
struct ModeSCounters {
  std::int64_t frames = 0;                                 ///< every frame handed in
  std::int64_t decoded = 0;                                ///< frames that updated an aircraft
  std::int64_t reports = 0;                                ///< positions reported (AircraftReport)
  std::int64_t mlat = 0;                                   ///< frames marked as multilateration
  std::array<std::int64_t, kModeSRejectCount> rejected{};  ///< by ModeSReject
  [[nodiscard]] std::int64_t rejected_total() const;
  [[nodiscard]] std::int64_t count(ModeSReject r) const {
    return rejected[static_cast<std::size_t>(r)];
  }
};

/// Frames → per-aircraft state → reports. A refused frame is counted by
/// reason and handed to `on_reject` with that reason's count so far (for
/// rate-limited logging); nothing on the input throws.
class ModeSDecoder {
 public:
  using OnReport = std::function<void(const AircraftReport&)>;
  using OnReject = std::function<void(const ModeSError&, std::int64_t reason_count)>;
  ModeSDecoder(ModeSConfig config, OnReport on_report, OnReject on_reject);

  /// One frame (7 or 14 bytes; anything else is refused for its length)
  /// received at `received_ns`; `mlat` for frames a multilateration server
  /// made (BeastFrame::mlat).
  void Decode(std::span<const std::uint8_t> frame, StampNs received_ns, bool mlat = false);
  /// Forgets aircraft not heard from since `older_than_ns`.
  void Expire(StampNs older_than_ns);

  /// The state of aircraft `address` (24 bits), or nullptr.
  [[nodiscard]] const ModeSAircraft* Aircraft(std::uint32_t address) const;
  [[nodiscard]] std::size_t aircraft() const { return aircraft_.size(); }
  [[nodiscard]] const ModeSCounters& counters() const { return counters_; }
  [[nodiscard]] const ModeSConfig& config() const { return config_; }

 private:
  void Refuse(ModeSReject reason, std::uint32_t address, const char* what);
  void ExtendedSquitter(std::span<const std::uint8_t> frame, std::uint32_t address,
                        StampNs received_ns, bool mlat, bool check_imf);
  void Identification(ModeSAircraft& a, std::uint64_t me);
  void Position(ModeSAircraft& a, std::uint64_t me, int tc, StampNs received_ns, bool mlat);
  void Velocity(ModeSAircraft& a, std::uint64_t me, StampNs received_ns, bool check_imf);
  void OperationalStatus(ModeSAircraft& a, std::uint64_t me);
  void Reply(std::span<const std::uint8_t> frame, int df, StampNs received_ns);
  ModeSAircraft& Entry(std::uint32_t address);

  ModeSConfig config_;
  OnReport on_report_;
  OnReject on_reject_;
  std::unordered_map<std::uint32_t, ModeSAircraft> aircraft_;
  ModeSCounters counters_;
};

}  // namespace wellclear::feeds
