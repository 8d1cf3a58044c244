#pragma once

// EUROCONTROL ASTERIX as surveillance radars send it over UDP: decoding of
// CAT048 (monoradar target reports) and CAT034 (monoradar service
// messages). Output stays in the radar's terms — slant range and azimuth
// from the radar, Mode-3/A, flight level, Mode S identity — and the service
// converts it later.
//
// Sources, cited below as:
//   [P1]  EUROCONTROL-SPEC-0149-1, ASTERIX Part 1 "Data Structure": the
//         data block, the record and its FSPEC, and the data-field length
//         classes (fixed, extended, repetitive, explicit, compound), cited
//         as [P1 block], [P1 record], [P1 items]; the asterix-specs item
//         types below model the same classes.
//   [048] EUROCONTROL-SPEC-0149-4, ASTERIX Part 4 Category 048, Ed. 1.32
//         (2024-07-01) — the items and UAP as transcribed in the
//         machine-readable specs/cat048/cat-1.32.ast of
//         github.com/zoranbosnjak/asterix-specs (commit c2b3d676). The UAP
//         and the items decoded here are unchanged since Ed. 1.21.
//   [034] EUROCONTROL-SPEC-0149-2b, ASTERIX Part 2b Category 034, Ed. 1.29
//         (2021-03-15), as specs/cat034/cat-1.29.ast of the same commit.
//
// One datagram holds one or more data blocks [P1 block]:
//
//   CAT (1 byte) | LEN (2 bytes, big-endian, the whole block with these 3) |
//   record | record | ...
//
// and each record [P1 record] is an FSPEC — octets whose bits 8..2 say which
// UAP items (FRN 1, 2, ... in order) follow and whose bit 1 (FX) says
// another FSPEC octet follows — then the items present, in FRN order. A
// record has no length of its own: the items not decoded are skipped by the
// length class the UAP gives them. A record that cannot be walked (an FSPEC
// or an item running past the block, an FSPEC bit for an FRN the UAP does
// not define) loses the rest of its block; a block of an unknown category
// is skipped whole, by LEN. Never throws on input.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "wellclear/core/time.hpp"

namespace wellclear::feeds {

inline constexpr std::uint8_t kAsterixCat034 = 34;  ///< [034] service messages
inline constexpr std::uint8_t kAsterixCat048 = 48;  ///< [048] target reports
/// CAT and LEN, [P1 block].
inline constexpr std::size_t kAsterixBlockHeader = 3;
/// The conventional UDP port (Wireshark's default for ASTERIX is 8600).
inline constexpr std::uint16_t kAsterixDefaultPort = 8600;

/// How the length of an item is found [P1 items]; the UAP gives each FRN one.
enum class AsterixItemClass : std::uint8_t {
  kSpare,         ///< no item at this FRN: a set FSPEC bit cannot be skipped
  kFixed,         ///< `size` bytes
  kExtended,      ///< 1-byte parts, each with FX in bit 1, until FX = 0
  kRepetitive,    ///< a REP octet, then REP × `size` bytes
  kRepetitiveFx,  ///< 1-byte elements, each with FX in bit 1 ([048] I048/030)
  kExplicit,      ///< a length octet counting itself, then the rest (SP, RE)
  kCompound,      ///< a primary subfield (FX-extended bits), then its subitems
};

/// One entry of a UAP, or one subitem of a compound item. For kCompound,
/// `subitems` lists the subfields in primary-subfield bit order (bit 8 of
/// the first octet first, 7 per octet); a kSpare entry stands for a bit the
/// spec leaves undefined.
struct AsterixItemSpec {
  std::string_view name;  ///< "I048/010"
  AsterixItemClass item_class = AsterixItemClass::kSpare;
  std::uint8_t size = 0;  ///< kFixed: bytes; kRepetitive: bytes per repetition
  std::span<const AsterixItemSpec> subitems = {};
};

/// The UAP of `category` indexed by FRN − 1 ([048] and [034] "uap"); empty
/// for a category not decoded here.
std::span<const AsterixItemSpec> AsterixUap(std::uint8_t category);

/// I048/020 TYP, [048] 020 first part bits 8..6.
enum class AsterixTargetType : std::uint8_t {
  kNoDetection = 0,
  kPsr = 1,               ///< single PSR detection
  kSsr = 2,               ///< single SSR detection
  kSsrPsr = 3,            ///< SSR + PSR detection
  kModeSAllCall = 4,      ///< single Mode S all-call
  kModeSRollCall = 5,     ///< single Mode S roll-call
  kModeSAllCallPsr = 6,   ///< Mode S all-call + PSR
  kModeSRollCallPsr = 7,  ///< Mode S roll-call + PSR
};
const char* AsterixTargetTypeName(
    AsterixTargetType type);  ///< "psr", "ssr", "mode_s_roll_call", ...

/// I048/020 Target Report Descriptor, [048] 020: the first part and its
/// first extension; later extensions (on-site ADS-B, ACAS Xu, Dataflash,
/// IRM flags) are only counted.
struct AsterixTargetDescriptor {
  AsterixTargetType type = AsterixTargetType::kNoDetection;  ///< TYP, bits 8..6
  bool simulated = false;      ///< SIM, bit 5: simulated target report
  bool rdp_chain_2 = false;    ///< RDP, bit 4: from RDP chain 2
  bool spi = false;            ///< SPI, bit 3: special position identification
  bool field_monitor = false;  ///< RAB, bit 2: from a fixed transponder
  // First extension.
  bool test = false;                     ///< TST, bit 8: test target report
  bool extended_range = false;           ///< ERR, bit 7: range beyond I048/040's, in RE
  bool x_pulse = false;                  ///< XPP, bit 6
  bool military_emergency = false;       ///< ME, bit 5
  bool military_identification = false;  ///< MI, bit 4
  int foe_fri = 0;  ///< FOE/FRI, bits 3..2: 0 no Mode 4, 1 friendly, 2 unknown, 3 no reply
  int octets = 1;   ///< parts sent (1 + extensions)
};

/// I048/070 Mode-3/A code, [048] 070.
struct AsterixMode3A {
  std::uint16_t code = 0;      ///< MODE3A, 12 bits: the four octal digits ABCD (print with %04o)
  bool not_validated = false;  ///< V, bit 16
  bool garbled = false;        ///< G, bit 15
  bool smoothed = false;       ///< L, bit 14: from a local tracker, not this reply
};

/// I048/090 flight level, [048] 090.
struct AsterixFlightLevel {
  double flight_level = 0.0;   ///< FL, 14-bit two's complement × 1/4 FL (100 ft)
  bool not_validated = false;  ///< V, bit 16
  bool garbled = false;        ///< G, bit 15
};

/// One CAT048 record in physical units. The encoder in
/// tests/feeds/asterix_encoder.hpp takes the same struct.
struct AsterixPlot {
  std::uint8_t sac = 0, sic = 0;  ///< I048/010 system area and identification codes
  /// I048/140: UTC seconds since midnight, 24 bits × 1/128 s, < 86400.
  std::optional<double> time_of_day_s;
  /// I048/020; empty when the record has no descriptor.
  std::optional<AsterixTargetDescriptor> descriptor;
  /// I048/040: slant range RHO (16 bits × 1/256 NM, < 256 NM) and azimuth
  /// THETA (16 bits × 360/2^16 °, clockwise from north) from the radar.
  std::optional<double> rho_nm, theta_deg;
  std::optional<AsterixMode3A> mode3a;             ///< I048/070
  std::optional<AsterixFlightLevel> flight_level;  ///< I048/090
  std::optional<std::uint32_t> address;            ///< I048/220: 24-bit Mode S address
  /// I048/240: 8 characters of 6 bits, ICAO Annex 10 Vol IV Table 3-9
  /// ('A'–'Z' = 1–26, space = 32, '0'–'9' = 48–57), trailing spaces removed.
  /// Empty when absent or when a code is outside that table.
  std::string callsign;
  bool callsign_dropped = false;              ///< I048/240 held a code outside the table
  std::optional<std::uint16_t> track_number;  ///< I048/161 TRN, 12 bits
  /// I048/200: ground speed (16 bits × 2^-14 NM/s, given here in knots) and
  /// heading (16 bits × 360/2^16 °), both or neither.
  std::optional<double> ground_speed_kt, heading_deg;
  int items_skipped = 0;  ///< items present and walked over but not decoded
  StampNs received_ns = 0;
};

/// I034/000 message type, [034] 000.
enum class AsterixServiceType : std::uint8_t {
  kNorthMarker = 1,
  kSectorCrossing = 2,
  kGeographicalFiltering = 3,
  kJammingStrobe = 4,
  kSolarStorm = 5,
  kSsrJammingStrobe = 6,
  kModeSJammingStrobe = 7,
};

/// One CAT034 record in physical units.
struct AsterixServiceMessage {
  std::uint8_t sac = 0, sic = 0;  ///< I034/010
  std::uint8_t type = 0;          ///< I034/000: an AsterixServiceType or another value as sent
  std::optional<double> time_of_day_s;  ///< I034/030: 24 bits × 1/128 s, < 86400
  std::optional<double> sector_deg;     ///< I034/020: 8 bits × 360/2^8 °
  /// I034/041 antenna rotation period, 16 bits × 1/128 s.
  std::optional<double> rotation_period_s;
  /// I034/120 3D position of the data source, WGS-84: height (16-bit signed
  /// m), latitude and longitude (24-bit signed × 180/2^23 °).
  std::optional<double> source_height_m, source_latitude_deg, source_longitude_deg;
  int items_skipped = 0;
  StampNs received_ns = 0;
};

/// Why a block, or the rest of one, or a record was refused.
enum class AsterixReject {
  kShortBlock,       ///< fewer than 3 bytes left for CAT and LEN [P1 block]
  kBlockLength,      ///< LEN < 3 or beyond the datagram's end
  kEmptyBlock,       ///< LEN = 3: a block without a record
  kUnknownCategory,  ///< a CAT not decoded here; skipped by LEN
  kFspecOverrun,     ///< FX set in the block's last byte, or more FSPEC octets than the UAP has
  kItemOverrun,      ///< an item runs past the block's end
  kUndefinedItem,    ///< FSPEC (or compound subfield) bit for an item the spec does not define
  kExplicitLength,   ///< explicit item with length octet 0
  kMissingItem,      ///< a record without I048/010, I034/010 or I034/000
  kValue,            ///< a field outside its range (time of day ≥ 86400 s)
};
inline constexpr int kAsterixRejectCount = 10;
const char* AsterixRejectName(AsterixReject reason);  ///< "short_block", "block_length", ...

struct AsterixError {
  AsterixReject reason;
  std::string message;  ///< names the category, record, item and the value
};

/// The length of the item of `spec` at the start of `bytes` [P1 items], or
/// why it cannot be had (kItemOverrun, kExplicitLength, kUndefinedItem).
std::variant<std::size_t, AsterixError> AsterixItemLength(const AsterixItemSpec& spec,
                                                          std::span<const std::uint8_t> bytes);

/// What a decoder has seen.
struct AsterixCounters {
  std::int64_t datagrams = 0;         ///< Feed calls
  std::int64_t blocks = 0;            ///< block headers read, refused or not
  std::int64_t records = 0;           ///< records walked to their end, refused or not
  std::int64_t plots = 0;             ///< AsterixPlots handed out
  std::int64_t service_messages = 0;  ///< AsterixServiceMessages handed out
  std::int64_t items_skipped = 0;     ///< items walked over without decoding
  std::int64_t callsigns_dropped = 0;
  std::int64_t dropped_bytes = 0;  ///< of refused blocks, and of blocks after a refused record
  std::array<std::int64_t, kAsterixRejectCount> rejected{};  ///< by AsterixReject
  [[nodiscard]] std::int64_t rejected_total() const;
};

/// One ASTERIX source: datagrams → blocks → records. CAT048 records become
/// AsterixPlots, CAT034 records AsterixServiceMessages, stamped with
/// `received_ns`. Each refusal is counted by reason and handed to
/// `on_reject` with that reason's count so far (for rate-limited logging).
/// Stateless between datagrams: a block never spans two.
class AsterixDecoder {
 public:
  using OnPlot = std::function<void(const AsterixPlot&)>;
  using OnServiceMessage = std::function<void(const AsterixServiceMessage&)>;
  using OnReject = std::function<void(const AsterixError&, std::int64_t reason_count)>;
  AsterixDecoder(OnPlot on_plot, OnServiceMessage on_service, OnReject on_reject);

  /// One UDP datagram, received at `received_ns`.
  void Feed(std::span<const std::uint8_t> datagram, StampNs received_ns);
  void Feed(std::string_view datagram, StampNs received_ns);

  [[nodiscard]] const AsterixCounters& counters() const { return counters_; }

 private:
  void Block(std::uint8_t category, std::span<const std::uint8_t> records, StampNs received_ns);
  void Reject(const AsterixError& error);

  OnPlot on_plot_;
  OnServiceMessage on_service_;
  OnReject on_reject_;
  AsterixCounters counters_;
};

}  // namespace wellclear::feeds
