#pragma once

// EUROCONTROL ASTERIX as surveillance sensors and trackers send it over
// UDP: decoding of CAT048 (monoradar target reports), CAT034 (monoradar
// service messages), CAT021 (ADS-B target reports) and CAT062 (SDPS system
// tracks). Output stays in the sender's terms — slant range and azimuth
// from the radar, Mode-3/A, flight level, Mode S identity, WGS-84 and the
// tracker's Cartesian plane — and the service converts it later
// (AsterixAdsbToReport below is the one conversion offered here).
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
//         github.com/zoranbosnjak/asterix-specs (commit c2b3d676a335). The
//         UAP and the items decoded here are unchanged since Ed. 1.21.
//   [034] EUROCONTROL-SPEC-0149-2b, ASTERIX Part 2b Category 034, Ed. 1.29
//         (2021-03-15), as specs/cat034/cat-1.29.ast of the same commit.
//   [021] EUROCONTROL-SPEC-0149-12, ASTERIX Part 12 Category 021 "ADS-B
//         Target Reports", Ed. 2.7 (2025-07-02), as specs/cat021/cat-2.7.ast
//         of the same commit. Ed. 2.7 differs from 2.6 only in I021/090:
//         SRC in the third extension (spare in 2.6) and a fourth to eighth
//         extension (position validation).
//   [062] EUROCONTROL-SPEC-0149-9, ASTERIX Part 9 Category 062 "SDPS Track
//         Messages", Ed. 1.21 (2025-06-05), as specs/cat062/cat-1.21.ast of
//         the same commit. Against Ed. 1.19 the UAP and every length are the
//         same except I062/080: MLAT (bit 2 of the sixth part, spare in
//         1.19) and a seventh part (M5I) were added in Ed. 1.20/1.21.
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

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {

inline constexpr std::uint8_t kAsterixCat021 = 21;  ///< [021] ADS-B target reports
inline constexpr std::uint8_t kAsterixCat034 = 34;  ///< [034] service messages
inline constexpr std::uint8_t kAsterixCat048 = 48;  ///< [048] target reports
inline constexpr std::uint8_t kAsterixCat062 = 62;  ///< [062] SDPS system tracks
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
  kRepetitiveFx,  ///< `size`-byte elements, FX in bit 1 of each one's last byte
                  ///< ([048] I048/030: 1 byte, [062] I062/510: 3 bytes)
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

/// The UAP of `category` indexed by FRN − 1 ([048], [034], [021], [062]
/// "uap"); empty for a category not decoded here.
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

/// One CAT048 record in physical units. The encoder of
/// wellclear/feeds/asterix_encode.hpp takes the same struct.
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

/// I021/040 Target Report Descriptor, [021] 040: the first part and its
/// first and second extensions; later extensions (TBC, MBC bit-correction
/// counts) are only counted in `octets`.
struct AsterixAdsbDescriptor {
  /// ATP, bits 8..6: 0 24-bit ICAO address, 1 duplicate address, 2 surface
  /// vehicle address, 3 anonymous address, 4–7 reserved.
  int address_type = 0;
  /// ARC, bits 5..4: altitude reporting capability, 0 25 ft, 1 100 ft, 2 unknown, 3 invalid.
  int altitude_reporting = 0;
  bool range_check = false;    ///< RC, bit 3: range check passed, CPR validation pending
  bool field_monitor = false;  ///< RAB, bit 2: report from a field monitor (fixed transponder)
  // First extension.
  bool differential_correction = false;      ///< DCR, bit 8
  bool ground = false;                       ///< GBS, bit 7: ground bit set
  bool simulated = false;                    ///< SIM, bit 6: simulated target report
  bool test = false;                         ///< TST, bit 5: test target
  bool selected_altitude_available = false;  ///< SAA, bit 4
  /// CL, bits 3..2: confidence level, 0 report valid, 1 suspect, 2 no information, 3 reserved.
  int confidence_level = 0;
  // Second extension (bit 8 spare).
  bool list_lookup_failed = false;           ///< LLC, bit 7: black/white list says suspect
  bool independent_position_failed = false;  ///< IPC, bit 6: independent check found a discrepancy
  bool no_go = false;                        ///< NOGO, bit 5: I023/100 NOGO bit set
  bool cpr_failed = false;                   ///< CPR, bit 4: CPR validation failed
  bool local_decoding_jump = false;          ///< LDPJ, bit 3: local decoding position jump
  bool range_check_failed = false;           ///< RCF, bit 2: outside the credible range
  int octets = 1;                            ///< parts sent (1 + extensions)
};

/// I021/090 Quality Indicators, [021] 090, through the third extension;
/// later extensions (Ed. 2.7 position validation) are only counted in
/// `octets`. Values as the MOPS version of I021/210 defines them.
struct AsterixAdsbQuality {
  int nuc_r_nac_v = 0;  ///< NUCr or NACv, bits 8..6
  int nuc_p_nic = 0;    ///< NUCp or NIC, bits 5..2
  // First extension.
  int nic_baro = 0;  ///< NICbaro, bit 8
  int sil = 0;       ///< SIL, bits 7..6
  int nac_p = 0;     ///< NACp, bits 5..2
  // Second extension (bits 8..7 spare).
  bool sil_per_sample = false;  ///< SILS, bit 6: SIL supplement, 0 per flight hour, 1 per sample
  int sda = 0;                  ///< SDA, bits 5..4
  int gva = 0;                  ///< GVA, bits 3..2
  // Third extension.
  int pic = 0;                ///< PIC, bits 8..5: position integrity category
  bool pic_received = false;  ///< SRC, bit 4 (Ed. 2.7; spare before): PIC sent by the aircraft
  int octets = 1;             ///< parts sent (1 + extensions)
};

/// One CAT021 record in physical units. Times are UTC seconds since
/// midnight, 24 bits × 1/128 s, < 86400.
struct AsterixAdsbReport {
  std::uint8_t sac = 0, sic = 0;  ///< I021/010 system area and identification codes
  std::optional<AsterixAdsbDescriptor> descriptor;  ///< I021/040
  std::optional<std::uint16_t> track_number;        ///< I021/161 TRNUM, 12 bits
  /// I021/071 time of applicability for position: when the position was valid.
  std::optional<double> position_time_s;
  /// I021/073 time of message reception for position: when the ground
  /// station received the newest position squitter.
  std::optional<double> position_received_s;
  /// I021/130 position, WGS-84: 24-bit two's complement × 180/2^23 ° each,
  /// both or neither.
  std::optional<double> latitude_deg, longitude_deg;
  /// I021/131 high-resolution position, WGS-84: 32-bit two's complement ×
  /// 180/2^30 ° each, both or neither.
  std::optional<double> latitude_hr_deg, longitude_hr_deg;
  /// I021/140 geometric height above the WGS-84 ellipsoid: 16-bit two's
  /// complement × 6.25 ft. 0x7FFF means "greater than" (its value, 204793.75
  /// ft, is then a lower bound): see `geometric_height_exceeded`.
  std::optional<double> geometric_height_ft;
  bool geometric_height_exceeded = false;  ///< I021/140 was 0x7FFF
  /// I021/145 flight level, barometric, not QNH corrected: 16-bit two's
  /// complement × 1/4 FL (1 FL = 100 ft).
  std::optional<double> flight_level;
  /// I021/160 airborne ground vector: ground speed (15 bits × 2^-14 NM/s,
  /// given here in knots) and track angle (16 bits × 360/2^16 °, clockwise
  /// from true north), both or neither.
  std::optional<double> ground_speed_kt, track_deg;
  /// I021/160 RE: the speed is beyond the item's range; `ground_speed_kt`
  /// is then the largest the avionics report, a lower bound.
  bool ground_speed_exceeded = false;
  std::optional<std::uint32_t> address;  ///< I021/080: 24-bit target address (ATP says which kind)
  /// I021/170: 8 characters of ICAO Annex 10 Vol IV Table 3-9, trailing
  /// spaces removed; empty when absent or when a code is outside the table.
  std::string callsign;
  bool callsign_dropped = false;              ///< I021/170 held a code outside the table
  std::optional<AsterixAdsbQuality> quality;  ///< I021/090
  /// I021/020 emitter category ECAT, [021] 020: 8 bits, the code table of
  /// AsterixEmitterCategory below (0 = no emitter category information).
  std::optional<std::uint8_t> emitter_category;
  int items_skipped = 0;  ///< items present and walked over but not decoded
  StampNs received_ns = 0;
};

/// What an ASTERIX emitter category code says the object is. [021] I021/020
/// ECAT and [062] I062/380 subfield #21 EMC share one code table (the
/// ADS-B emitter categories of DO-260B sets A–C renumbered): 1–6 (light,
/// small, medium, high vortex large, heavy, highly manoeuvrable) manned
/// aircraft; 10 rotorcraft; 11 glider, 15 ultralight / hang glider /
/// paraglider manned aircraft; 12 lighter-than-air a balloon; 13 unmanned
/// aerial vehicle a UAS; 14 space vehicle, 16 parachutist and 20–24
/// (surface vehicles, obstructions; reserved in [062]) unknown — the same
/// choices as CategoryOfEmitter (sbs.hpp) for A1–A7, B1–B7 and C. 0 (no
/// emitter category information, [021] only) and the reserved 7–9 and 17–19
/// manned aircraft: an ADS-B emitter is a transponder, manned traffic
/// unless its category says otherwise, as every feed takes it.
ObjectCategory AsterixEmitterCategory(std::uint8_t code);

/// `report` as a feed's AircraftReport, or nullopt without an I021/080
/// address or a position. Its category is AsterixEmitterCategory of I021/020
/// when sent, else manned aircraft (AircraftReport's transponder default). `icao` is the address as
/// 6 upper-case hex digits (whatever ATP says it is); latitude/longitude the high-resolution
/// I021/131 when present, else I021/130; `altitude_ft` the barometric
/// flight level × 100 ft, as SBS-1 and Mode S feeds report altitude, or
/// without I021/145 the geometric height I021/140 (above the WGS-84
/// ellipsoid) with `altitude_geometric` set: the tracker puts each datum
/// above the origin its own way (QNH, geoid undulation). Ground speed and track from I021/160,
/// stamped `position_ns` like the position (the time of day → epoch conversion is the caller's);
/// `on_ground` from I021/040 GBS when the descriptor's first extension was sent.
std::optional<AircraftReport> AsterixAdsbToReport(const AsterixAdsbReport& report,
                                                  StampNs position_ns);

/// I062/060 track Mode-3/A code, [062] 060.
struct AsterixTrackMode3A {
  std::uint16_t code = 0;      ///< MODE3A, 12 bits: the four octal digits ABCD
  bool not_validated = false;  ///< V, bit 16
  bool garbled = false;        ///< G, bit 15
  bool changed = false;        ///< CH, bit 14: the code changed
};

/// I062/080 Track Status, [062] 080: every flag of the seven parts of Ed.
/// 1.21 that were sent (`octets` of them); flags of parts not sent are 0.
struct AsterixTrackStatus {
  bool mono_sensor = false;                ///< MON, bit 8: monosensor (not multisensor) track
  bool spi = false;                        ///< SPI, bit 7
  bool geometric_height_reliable = false;  ///< MRH, bit 6: geometric more reliable than Mode C
  /// SRC, bits 5..3: source of I062/130, 0 none, 1 GNSS, 2 3D radar, 3
  /// triangulation, 4 height from coverage, 5 speed look-up table, 6 default
  /// height, 7 multilateration.
  int altitude_source = 0;
  bool tentative = false;  ///< CNF, bit 2: tentative (not confirmed) track
  // First extension.
  bool simulated = false;               ///< SIM, bit 8
  bool last_message = false;            ///< TSE, bit 7: the track's last message (track ended)
  bool first_message = false;           ///< TSB, bit 6: the track's first message
  bool flight_plan_correlated = false;  ///< FPC, bit 5
  bool adsb_inconsistent = false;       ///< AFF, bit 4: ADS-B inconsistent with other surveillance
  bool slave_track_promotion = false;   ///< STP, bit 3
  bool background_service = false;      ///< KOS, bit 2: background (not complementary) service
  // Second extension.
  bool amalgamated = false;         ///< AMA, bit 8
  int mode4 = 0;                    ///< MD4, bits 7..6: 0 none, 1 friendly, 2 unknown, 3 no reply
  bool military_emergency = false;  ///< ME, bit 5
  bool military_identification = false;  ///< MI, bit 4
  int mode5 = 0;  ///< MD5, bits 3..2: 0 none, 1 friendly, 2 unknown, 3 no reply
  // Third extension: the age of the last update of each kind is above the
  // system's threshold (coasting).
  bool coasting = false;                ///< CST, bit 8
  bool psr_coasting = false;            ///< PSR, bit 7
  bool ssr_coasting = false;            ///< SSR, bit 6
  bool mode_s_coasting = false;         ///< MDS, bit 5
  bool adsb_coasting = false;           ///< ADS, bit 4
  bool special_used_code = false;       ///< SUC, bit 3
  bool assigned_code_conflict = false;  ///< AAC, bit 2
  // Fourth extension.
  int surveillance_data_source = 0;  ///< SDS, bits 8..7: 0 combined, 1 co-operative, 2 non-co-op
  /// EMS, bits 6..4: 0 none, 1 general, 2 lifeguard/medical, 3 minimum fuel,
  /// 4 no communications, 5 unlawful interference, 6 downed aircraft, 7 undefined.
  int emergency = 0;
  bool potential_false_track = false;  ///< PFT, bit 3
  bool flight_plan_data = false;       ///< FPLT, bit 2: created/updated with flight plan data
  // Fifth extension.
  bool duplicate_mode3a = false;       ///< DUPT, bit 8
  bool duplicate_flight_plan = false;  ///< DUPF, bit 7
  bool duplicate_manual = false;       ///< DUPM, bit 6: duplicate flight plan by manual correlation
  bool surface = false;                ///< SFC, bit 5: surface target
  bool duplicate_flight_id = false;    ///< IDD, bit 4
  bool inconsistent_emergency = false;  ///< IEC, bit 3
  bool mlat_coasting = false;           ///< MLAT, bit 2 (Ed. 1.20 on; spare before)
  // Sixth extension (Ed. 1.21).
  bool mode5_coasting = false;  ///< M5I, bit 8
  int octets = 1;               ///< parts sent (1 + extensions)
};

/// I062/500 Estimated Accuracies, [062] 500: the subfields decoded here
/// (the others — COV, AGA, ABA, AA, ARC — are walked over). Each σ is a
/// standard deviation.
struct AsterixTrackAccuracy {
  /// APC: σ of the Cartesian position, X and Y, 16 bits × 0.5 m each.
  std::optional<double> sigma_x_m, sigma_y_m;
  /// APW: σ of the WGS-84 position, 16 bits × 180/2^25 ° each.
  std::optional<double> sigma_latitude_deg, sigma_longitude_deg;
  /// ATV: σ of the Cartesian velocity, 8 bits × 0.25 m/s each.
  std::optional<double> sigma_vx_mps, sigma_vy_mps;
};

/// One CAT062 record in physical units: a system track of the SDPS
/// identified by SAC/SIC, in its own Cartesian plane (X east, Y north of
/// the system's reference point) and in WGS-84.
struct AsterixSystemTrack {
  std::uint8_t sac = 0, sic = 0;              ///< I062/010
  std::optional<std::uint16_t> track_number;  ///< I062/040, 16 bits
  /// I062/070 time of track information: UTC seconds since midnight, 24
  /// bits × 1/128 s, < 86400.
  std::optional<double> time_of_track_s;
  /// I062/105 calculated position, WGS-84: 32-bit two's complement ×
  /// 180/2^25 ° each, both or neither.
  std::optional<double> latitude_deg, longitude_deg;
  /// I062/100 calculated position, Cartesian: 24-bit two's complement × 0.5
  /// m each, both or neither.
  std::optional<double> x_m, y_m;
  /// I062/185 calculated velocity, Cartesian: 16-bit two's complement × 0.25
  /// m/s each, both or neither.
  std::optional<double> vx_mps, vy_mps;
  std::optional<AsterixTrackMode3A> mode3a;  ///< I062/060
  /// I062/136 measured flight level: 16-bit two's complement × 1/4 FL; the
  /// last valid Mode C or ADS-B barometric level (not QNH corrected).
  std::optional<double> flight_level;
  /// I062/130 calculated track geometric altitude, above the WGS-84
  /// ellipsoid: 16-bit two's complement × 6.25 ft; its source is I062/080 SRC.
  std::optional<double> geometric_altitude_ft;
  /// I062/135 calculated track barometric altitude: CTB, 15-bit two's
  /// complement × 1/4 FL, and QNH (bit 16): whether QNH correction was applied.
  std::optional<double> barometric_altitude_fl;
  bool barometric_altitude_qnh = false;
  std::optional<std::uint32_t> address;  ///< I062/380 subfield ADR: 24-bit target address
  /// I062/380 subfield ID: 8 characters of Table 3-9 as in I048/240.
  std::string callsign;
  bool callsign_dropped = false;
  /// I062/380 subfield #21 EMC emitter category: 8 bits, the code table of
  /// AsterixEmitterCategory.
  std::optional<std::uint8_t> emitter_category;
  std::optional<AsterixTrackStatus> status;      ///< I062/080
  std::optional<AsterixTrackAccuracy> accuracy;  ///< I062/500
  /// Items present and walked over but not decoded; I062/380 and I062/500
  /// count as decoded even when only subfields not decoded were sent.
  int items_skipped = 0;
  StampNs received_ns = 0;
};

/// What a system track says the object is: AsterixEmitterCategory of
/// I062/380 EMC when sent; else manned aircraft when the track carries an
/// aircraft address (I062/380 ADR: a Mode S transponder, as for CAT048);
/// else unknown (a primary-only track says nothing).
ObjectCategory AsterixSystemTrackCategory(const AsterixSystemTrack& track);

/// A system track's altitude in its datum, for the tracker to put above the
/// origin its own way (QNH, geoid undulation).
struct AsterixTrackAltitude {
  double altitude_ft = 0.0;
  /// PRESSURE: a barometric altitude (a flight level × 100 ft); GEOMETRIC:
  /// a height above the WGS-84 ellipsoid.
  AltitudeSource source = AltitudeSource::kUnknown;
  /// PRESSURE only: QNH correction was applied (I062/135 QNH = 1), so the
  /// value is an altitude above mean sea level, not a pressure altitude.
  bool qnh_corrected = false;
};

/// The altitude a system track carries, by [062] I062/080 notes 18–20 (the
/// three items may come together; MRH says which is more reliable):
///   1. MRH = 1 (geometric more reliable): I062/130, when its SRC is a
///      measurement (1 GNSS, 2 3D radar, 3 triangulation, 7
///      multilateration);
///   2. I062/136, the measured flight level (barometric);
///   3. I062/135, the calculated barometric altitude (with its QNH flag);
///   4. I062/130 with a measured SRC, whatever MRH says.
/// I062/130 whose SRC is 0 (none), 4 (height from coverage), 5 (speed
/// look-up table) or 6 (default height) is no measurement and is not taken;
/// without I062/080, SRC is unknown and I062/130 is not taken either.
/// nullopt when nothing is left: the altitude is unknown (at every altitude).
std::optional<AsterixTrackAltitude> AsterixSystemTrackAltitude(const AsterixSystemTrack& track);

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
  kMissingItem,      ///< a record without I048/010, I034/010, I034/000, I021/010 or I062/010
  kValue,            ///< a field outside its range (a time of day ≥ 86400 s)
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
  std::int64_t adsb_reports = 0;      ///< AsterixAdsbReports handed out
  std::int64_t system_tracks = 0;     ///< AsterixSystemTracks handed out
  std::int64_t items_skipped = 0;     ///< items walked over without decoding
  std::int64_t callsigns_dropped = 0;
  std::int64_t dropped_bytes = 0;  ///< of refused blocks, and of blocks after a refused record
  std::array<std::int64_t, kAsterixRejectCount> rejected{};  ///< by AsterixReject
  [[nodiscard]] std::int64_t rejected_total() const;
};

/// What an AsterixDecoder hands out; any of them may be empty.
struct AsterixHandlers {
  std::function<void(const AsterixPlot&)> plot;                 ///< CAT048
  std::function<void(const AsterixServiceMessage&)> service;    ///< CAT034
  std::function<void(const AsterixAdsbReport&)> adsb;           ///< CAT021
  std::function<void(const AsterixSystemTrack&)> system_track;  ///< CAT062
  /// Each refusal, with its reason's count so far (for rate-limited logging).
  std::function<void(const AsterixError&, std::int64_t reason_count)> reject;
};

/// One ASTERIX source: datagrams → blocks → records. CAT048 records become
/// AsterixPlots, CAT034 records AsterixServiceMessages, CAT021 records
/// AsterixAdsbReports and CAT062 records AsterixSystemTracks, stamped with
/// `received_ns`, each handed to its handler. Each refusal is counted by
/// reason and handed to `reject`. Stateless between datagrams: a block
/// never spans two.
class AsterixDecoder {
 public:
  explicit AsterixDecoder(AsterixHandlers handlers);

  /// One UDP datagram, received at `received_ns`.
  void Feed(std::span<const std::uint8_t> datagram, StampNs received_ns);
  void Feed(std::string_view datagram, StampNs received_ns);

  [[nodiscard]] const AsterixCounters& counters() const { return counters_; }

 private:
  void Block(std::uint8_t category, std::span<const std::uint8_t> records, StampNs received_ns);
  void Reject(const AsterixError& error);

  AsterixHandlers handlers_;
  AsterixCounters counters_;
};

}  // namespace wellclear::feeds
