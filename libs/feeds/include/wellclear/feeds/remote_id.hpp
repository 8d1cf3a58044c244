#pragma once

// Broadcast Remote ID ("Open Drone ID"): the 25-byte messages of ASTM
// F3411-22a "Standard Specification for Remote ID and Tracking" and ASD-STAN
// prEN 4709-002 that drones send over Bluetooth 4 legacy advertising,
// Bluetooth 5 long range and Wi-Fi NAN / beacon, and the message pack that
// carries several of them.
//
// The facts (layouts, byte offsets, scalings, limits, "unknown" values,
// rounding) are taken from the reference implementation opendroneid-core-c
// (Apache-2.0, commit beb5639), libopendroneid/opendroneid.h and
// opendroneid.c; a field cites the symbol there that defines it
// ("opendroneid.h INV_SPEED_H"). Where the reference's tests name the spec,
// so do we: F3411-22 §5.4.5.4 Table 4 (the header byte), §5.4.5.5 Table 5
// (Basic ID), §5.4.5.7 (Location/Vector), as test/unit_odid_wifi_beacon.cpp
// cites them. The code is ours. The reference does its arithmetic in
// float, we in double: for an input within a float rounding of a code's
// edge (an altitude of 1953.99988 m, a timestamp of 3153.44995 s) the two
// can differ by one code; otherwise the bytes agree (compared on 200 000
// random Location and 100 000 System messages), and its decoder agrees with
// ours on every field of 500 000 random Location messages.
//
// Every message is 25 bytes (opendroneid.h ODID_MESSAGE_SIZE). Byte 0 holds
// the message type in its high nibble and the protocol version in its low
// nibble (Table 4; ODID_messagetype_t):
//   0 Basic ID, 1 Location/Vector, 2 Authentication, 3 Self-ID, 4 System,
//   5 Operator ID, 0xF Message Pack; 6–14 are not defined.
// Protocol versions: 0 F3411-19, 1 ASD-STAN prEN 4709-002 P1, 2 F3411-22
// (ODID_PROTOCOL_VERSION). The encoders send 2. Like the reference, the
// decoder does not refuse other versions: the standards add fields in
// bytes that were reserved (zero), so an older message decodes with those
// fields empty (e.g. the System timestamp, absent before version 2, is 0).
// Multi-byte fields are little-endian, signed ones two's complement (the
// reference's packed structs on a little-endian host, which is how every
// transmitter built on it sends them; the byte dumps of test_inout.c agree).
//
// Decoded: Basic ID, Location/Vector, Self-ID, System, Operator ID and the
// Message Pack. Authentication messages (type 2: signature pages that need
// the signer's key to be of any use) are counted as ignored, not decoded.
//
// ## Our UDP framing
//
// There is no standard way to carry Remote ID over IP; we define one so
// that a bridge from any Bluetooth or Wi-Fi receiver can feed us. One UDP
// datagram is:
//
//   byte 0–5   the transmitter's MAC address (Bluetooth advertiser address or
//              Wi-Fi source address), most significant byte first, i.e. in
//              the order of its text form: AA:BB:CC:DD:EE:FF sends 0xAA first
//   byte 6     RSSI in dBm, signed (two's complement); 127 (0x7F) when the
//              receiver gives none (the Bluetooth HCI "not available" value)
//   byte 7–    either one 25-byte message (datagram of 32 bytes), or one
//              message pack: 0xF2 (type 0xF, version), 25 (message size),
//              n (1–9 messages), then n × 25 bytes (10 + 25 n bytes in all).
//
// The bridge strips everything of the transport around the message or pack:
// the Bluetooth AD structure (length, AD type 0x16 service data, UUID
// 0xFFFA, application code 0x0D) and its message counter byte, or the Wi-Fi
// vendor-specific element (OUI FA-0B-BC, type 0x0D) and its counter. All
// messages from one MAC are one drone: the MAC is what ties a Location
// message (which carries no identity) to its Basic ID. A transmitter that
// changes its (random) Bluetooth address is a new drone until its Basic ID
// arrives at the new address.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "wellclear/core/time.hpp"

namespace wellclear::feeds {

inline constexpr std::size_t kRemoteIdMessageSize = 25;      ///< opendroneid.h ODID_MESSAGE_SIZE
inline constexpr std::size_t kRemoteIdIdSize = 20;           ///< ODID_ID_SIZE: UAS ID, operator ID
inline constexpr std::size_t kRemoteIdDescriptionSize = 23;  ///< ODID_STR_SIZE: Self-ID text
inline constexpr std::size_t kRemoteIdPackMaxMessages = 9;   ///< ODID_PACK_MAX_MESSAGES
inline constexpr std::size_t kRemoteIdPackHeaderSize = 3;    ///< type/version, size, count
inline constexpr std::uint8_t kRemoteIdProtocolVersion = 2;  ///< ODID_PROTOCOL_VERSION (F3411-22)
inline constexpr std::size_t kRemoteIdMacSize = 6;
/// Our framing: MAC and RSSI before the message or pack.
inline constexpr std::size_t kRemoteIdDatagramHeaderSize = kRemoteIdMacSize + 1;
inline constexpr std::size_t kRemoteIdMaxDatagramSize =
    kRemoteIdDatagramHeaderSize + kRemoteIdPackHeaderSize +
    kRemoteIdPackMaxMessages * kRemoteIdMessageSize;  // 235
/// The System timestamp counts seconds from 2019-01-01 00:00:00 UTC
/// (opendroneid.h ODID_System_data::Timestamp); that instant in UNIX seconds.
inline constexpr std::int64_t kRemoteIdEpoch2019UnixSeconds = 1'546'300'800;
/// Drones the decoder keeps at most (a flood of made-up MACs cannot grow it).
inline constexpr std::size_t kRemoteIdDefaultMaxDrones = 1024;

using RemoteIdMessageBytes = std::array<std::uint8_t, kRemoteIdMessageSize>;
using RemoteIdMac = std::array<std::uint8_t, kRemoteIdMacSize>;

/// Byte 0, high nibble (Table 4; opendroneid.h ODID_messagetype_t).
enum class RemoteIdMessageType : std::uint8_t {
  kBasicId = 0,
  kLocation = 1,
  kAuthentication = 2,
  kSelfId = 3,
  kSystem = 4,
  kOperatorId = 5,
  kMessagePack = 0xF,
};

/// Basic ID byte 1 bits 7..4 (Table 5; ODID_idtype_t); 5–15 reserved.
enum class RemoteIdIdType : std::uint8_t {
  kNone = 0,
  kSerialNumber = 1,       ///< ANSI/CTA-2063-A physical serial number, ASCII
  kCaaRegistration = 2,    ///< CAA-assigned registration "[ICAO nationality mark].[id]", ASCII
  kUtmAssignedUuid = 3,    ///< UTM-assigned UUID (RFC 4122), binary
  kSpecificSessionId = 4,  ///< first byte: session ID type (ICAO-managed), then the ID; binary
};

/// Basic ID byte 1 bits 3..0 (Table 5; ODID_uatype_t).
enum class RemoteIdUaType : std::uint8_t {
  kNone = 0,
  kAeroplane = 1,
  kHelicopterOrMultirotor = 2,
  kGyroplane = 3,
  kHybridLift = 4,  ///< fixed wing that takes off vertically
  kOrnithopter = 5,
  kGlider = 6,
  kKite = 7,
  kFreeBalloon = 8,
  kCaptiveBalloon = 9,
  kAirship = 10,
  kFreeFallParachute = 11,
  kRocket = 12,
  kTetheredPoweredAircraft = 13,
  kGroundObstacle = 14,
  kOther = 15,
};

/// Location byte 1 bits 7..4 (ODID_status_t); 5–15 reserved.
enum class RemoteIdStatus : std::uint8_t {
  kUndeclared = 0,
  kGround = 1,
  kAirborne = 2,
  kEmergency = 3,
  kSystemFailure = 4,  ///< "Remote ID system failure", protocol version 2
};

/// Location byte 1 bit 2 (ODID_Height_reference_t): what `height_m` is above.
enum class RemoteIdHeightType : std::uint8_t {
  kAboveTakeoff = 0,
  kAboveGround = 1,
};

/// Location byte 19 bits 3..0 (ODID_Horizontal_accuracy_t): a 95 % bound on
/// the horizontal position error; 13–15 reserved.
enum class RemoteIdHorizontalAccuracy : std::uint8_t {
  kUnknown = 0,  ///< ≥ 18.52 km or unknown
  k10Nm = 1,     ///< < 18520 m
  k4Nm = 2,      ///< < 7408 m
  k2Nm = 3,      ///< < 3704 m
  k1Nm = 4,      ///< < 1852 m
  k05Nm = 5,     ///< < 926 m
  k03Nm = 6,     ///< < 555.6 m
  k01Nm = 7,     ///< < 185.2 m
  k005Nm = 8,    ///< < 92.6 m
  k30M = 9,      ///< < 30 m
  k10M = 10,     ///< < 10 m
  k3M = 11,      ///< < 3 m
  k1M = 12,      ///< < 1 m
};

/// Location byte 19 bits 7..4 (geodetic altitude) and byte 20 bits 7..4
/// (barometric altitude), ODID_Vertical_accuracy_t: a 95 % bound; 7–15 reserved.
enum class RemoteIdVerticalAccuracy : std::uint8_t {
  kUnknown = 0,  ///< ≥ 150 m or unknown
  k150M = 1,     ///< < 150 m
  k45M = 2,      ///< < 45 m
  k25M = 3,      ///< < 25 m
  k10M = 4,      ///< < 10 m
  k3M = 5,       ///< < 3 m
  k1M = 6,       ///< < 1 m
};

/// Location byte 20 bits 3..0 (ODID_Speed_accuracy_t): a 95 % bound on the
/// horizontal velocity error; 5–15 reserved.
enum class RemoteIdSpeedAccuracy : std::uint8_t {
  kUnknown = 0,  ///< ≥ 10 m/s or unknown
  k10Mps = 1,    ///< < 10 m/s
  k3Mps = 2,     ///< < 3 m/s
  k1Mps = 3,     ///< < 1 m/s
  k03Mps = 4,    ///< < 0.3 m/s
};

/// Basic ID (type 0), Table 5 (opendroneid.h ODID_BasicID_encoded):
///   byte 1 id type << 4 | UA type, bytes 2–21 UAS ID, 22–24 reserved.
struct RemoteIdBasicId {
  RemoteIdIdType id_type = RemoteIdIdType::kNone;  ///< or 5–15 reserved, kept as sent
  RemoteIdUaType ua_type = RemoteIdUaType::kNone;
  /// Bytes 2–21. ID types 0, 1, 2: ASCII text, up to 20 characters, NUL-padded
  /// on the air; decoded up to the first NUL, and refused (kText) when a
  /// byte before it is not printable ASCII (0x20–0x7E). ID types 3, 4 and
  /// the reserved ones are binary: the 20 bytes with trailing NULs removed
  /// (the encoder pads them back). See RemoteIdUasIdText for a printable form.
  std::string uas_id;
  bool operator==(const RemoteIdBasicId&) const = default;
};

/// Location/Vector (type 1), §5.4.5.7 (opendroneid.h ODID_Location_encoded):
///   byte 1  status << 4 | reserved bit 3 | height type bit 2 |
///           E/W direction segment bit 1 | speed multiplier bit 0
///   2 direction, 3 speed, 4 vertical speed (int8), 5–8 latitude (int32),
///   9–12 longitude, 13–14 pressure altitude, 15–16 geodetic altitude,
///   17–18 height (uint16 each), 19 vertical << 4 | horizontal accuracy,
///   20 baro << 4 | speed accuracy, 21–22 timestamp, 23 timestamp accuracy
///   (bits 3..0), 24 reserved.
/// Empty optionals are the spec's "Invalid, No Value, or Unknown" codes.
struct RemoteIdLocation {
  RemoteIdStatus status = RemoteIdStatus::kUndeclared;  ///< or 5–15 reserved
  RemoteIdHeightType height_type = RemoteIdHeightType::kAboveTakeoff;
  /// Track over ground, degrees clockwise from true north, whole degrees
  /// 0–359: byte 2 + 180 × the E/W bit (decodeDirection). Unknown is 361
  /// (opendroneid.h INV_DIR: byte 181 with the E/W bit). The encoder takes
  /// any finite angle (wrapped into [0, 360)), rounds it half away from zero
  /// (roundf) and sends 360 as 0. Decoding, 360 (byte 180 with the E/W bit)
  /// is taken as 0; 362 and more (bytes 182–255 with the bit) are not a
  /// direction: dropped (empty, see RemoteIdMessage::dropped_fields).
  std::optional<double> direction_deg;
  /// Horizontal ground speed, m/s. Multiplier bit 0: byte × 0.25 (0–63.75);
  /// bit 1: byte × 0.75 + 63.75 (63.75–254.25). Unknown: 255 m/s
  /// (INV_SPEED_H: byte 255 with the bit). The encoder uses bit 0 up to 63.75
  /// m/s and rounds half up, (int)(v / 0.25 + 0.5), else bit 1 and
  /// (int)((v − 63.75) / 0.75 + 0.5); above 254.25 m/s (MAX_SPEED_H) it
  /// sends 254.25, as opendroneid.h asks of the caller.
  std::optional<double> speed_mps;
  /// Vertical speed, m/s, up positive: int8 × 0.5, ±62 m/s (MIN/MAX_SPEED_V).
  /// Unknown: 63 m/s (INV_SPEED_V, byte 126). The encoder truncates toward
  /// zero, (int)(v / 0.5), as encodeSpeedVertical does, and clamps to ±62.
  /// Decoding, bytes beyond ±124 other than 126 are dropped.
  std::optional<double> vertical_speed_mps;
  /// int32 × 1e-7 degrees (LATLON_MULT), WGS-84; the encoder rounds half away
  /// from zero (encodeLatLon). Both empty, or both set: 0, 0 means unknown
  /// (opendroneid.h ODID_Location_data). A latitude beyond ±90° or a longitude
  /// beyond ±180° is refused (kValue).
  std::optional<double> latitude_deg, longitude_deg;
  /// Barometric (pressure) altitude, 1013.25 hPa datum, m; geodetic altitude,
  /// WGS-84 HAE, m; height above `height_type`'s reference, m. Each uint16,
  /// value × 0.5 − 1000 (ALT_DIV, ALT_ADDER): −1000 to 31767.5 m (MIN_ALT,
  /// MAX_ALT). Code 0 = −1000 m is "unknown" (INV_ALT) and decodes empty. The
  /// encoder truncates, (int)((h + 1000) / 0.5) (encodeAltitude), after
  /// clamping into [−1000, 31767.5].
  std::optional<double> pressure_altitude_m, geodetic_altitude_m, height_m;
  RemoteIdHorizontalAccuracy horizontal_accuracy = RemoteIdHorizontalAccuracy::kUnknown;
  RemoteIdVerticalAccuracy vertical_accuracy = RemoteIdVerticalAccuracy::kUnknown;  ///< geodetic
  RemoteIdVerticalAccuracy baro_accuracy = RemoteIdVerticalAccuracy::kUnknown;
  RemoteIdSpeedAccuracy speed_accuracy = RemoteIdSpeedAccuracy::kUnknown;
  /// Time of the position: seconds after the full hour, UTC, in tenths of a
  /// second (uint16), 0–3600 s (MAX_TIMESTAMP). Unknown: 0xFFFF
  /// (INV_TIMESTAMP). The encoder rounds half away from zero, roundf(s × 10),
  /// after clamping into [0, 3600]; decoding, codes 36001–65534 are dropped.
  /// RemoteIdTimeAfterHourToStampNs turns it into a time stamp.
  std::optional<double> timestamp_s;
  /// Byte 23 bits 3..0: the timestamp's accuracy in tenths of a second,
  /// 1–15 = 0.1–1.5 s; 0 unknown (ODID_Timestamp_accuracy_t).
  std::uint8_t timestamp_accuracy = 0;
  bool operator==(const RemoteIdLocation&) const = default;
};

/// Self-ID (type 3), opendroneid.h ODID_SelfID_encoded: byte 1 description
/// type (ODID_desctype_t: 0 text, 1 emergency, 2 extended status, 3–200
/// reserved, 201–255 private), bytes 2–24 the description, ASCII,
/// NUL-padded (decoded and refused like a text UAS ID).
struct RemoteIdSelfId {
  std::uint8_t description_type = 0;
  std::string description;
  bool operator==(const RemoteIdSelfId&) const = default;
};

/// Operator location type, System byte 1 bits 1..0
/// (ODID_operator_location_type_t); 3 reserved.
enum class RemoteIdOperatorLocationType : std::uint8_t {
  kTakeoff = 0,   ///< the take-off location and altitude
  kLiveGnss = 1,  ///< the operator's live GNSS position
  kFixed = 2,     ///< a fixed location
};

/// Classification type, System byte 1 bits 4..2 (ODID_classification_type_t);
/// 2–7 reserved.
enum class RemoteIdClassificationType : std::uint8_t {
  kUndeclared = 0,
  kEu = 1,  ///< category and class per EU regulation 2019/945
};

/// System (type 4), opendroneid.h ODID_System_encoded:
///   byte 1 reserved bits 7..5 | classification type bits 4..2 | operator
///   location type bits 1..0, 2–5 operator latitude (int32), 6–9 operator
///   longitude, 10–11 area count (uint16), 12 area radius, 13–14 area ceiling,
///   15–16 area floor (altitude code), 17 category << 4 | class, 18–19
///   operator geodetic altitude, 20–23 timestamp (uint32), 24 reserved.
struct RemoteIdSystem {
  RemoteIdOperatorLocationType operator_location_type = RemoteIdOperatorLocationType::kTakeoff;
  RemoteIdClassificationType classification_type = RemoteIdClassificationType::kUndeclared;
  /// The operator (or take-off) position, coded and refused like the
  /// Location's; both empty for 0, 0.
  std::optional<double> operator_latitude_deg, operator_longitude_deg;
  /// Aircraft in the group or swarm (ODID_System_data: default 1).
  std::uint16_t area_count = 1;
  /// Radius of the group's area, m: byte × 10 (decodeAreaRadius), 0–2550 m
  /// (MAX_AREA_RADIUS). The encoder truncates to tens of metres (Radius / 10)
  /// and clamps at 2550.
  std::uint16_t area_radius_m = 0;
  /// The group's ceiling and floor, geodetic (WGS-84 HAE), m; the altitude
  /// code of RemoteIdLocation (empty = −1000 m = unknown).
  std::optional<double> area_ceiling_m, area_floor_m;
  /// Byte 17 bits 7..4 (ODID_category_EU_t: 0 undeclared, 1 open, 2 specific,
  /// 3 certified) and bits 3..0 (ODID_class_EU_t: 0 undeclared, 1–7 = class
  /// C0–C6); meaningful with classification_type kEu.
  std::uint8_t category_eu = 0, class_eu = 0;
  /// Operator geodetic altitude (WGS-84 HAE), m, the altitude code.
  std::optional<double> operator_altitude_m;
  /// Seconds since 2019-01-01 00:00:00 UTC (kRemoteIdEpoch2019UnixSeconds),
  /// the time of the message. Empty for 0: not set, or a protocol version
  /// before 2, which has no timestamp (those bytes were reserved).
  std::optional<std::uint32_t> timestamp_s;
  bool operator==(const RemoteIdSystem&) const = default;
};

/// Operator ID (type 5), opendroneid.h ODID_OperatorID_encoded: byte 1
/// operator ID type (ODID_operatorIdType_t: 0 operator ID, 1–200 reserved,
/// 201–255 private), bytes 2–21 the ID, ASCII, NUL-padded (decoded and
/// refused like a text UAS ID), 22–24 reserved.
struct RemoteIdOperatorId {
  std::uint8_t operator_id_type = 0;
  std::string operator_id;
  bool operator==(const RemoteIdOperatorId&) const = default;
};

/// One decoded 25-byte message. `body` is monostate for Authentication.
struct RemoteIdMessage {
  RemoteIdMessageType type = RemoteIdMessageType::kBasicId;
  std::uint8_t protocol_version = 0;  ///< byte 0 bits 3..0, as sent
  std::variant<std::monostate, RemoteIdBasicId, RemoteIdLocation, RemoteIdSelfId, RemoteIdSystem,
               RemoteIdOperatorId>
      body;
  /// Fields left empty because their code is outside the spec's range
  /// (the field, the code and the range, one line each); the rest of the
  /// message stands.
  std::vector<std::string> dropped_fields;
};

/// Why a datagram, a pack or a message was refused (counted per reason).
enum class RemoteIdReject {
  kShortDatagram,  ///< fewer than 8 bytes: no message type after MAC and RSSI
  kMessageLength,  ///< a single message that is not 25 bytes (datagram ≠ 32 bytes)
  kUnknownType,    ///< message type 6–14 (not in Table 4)
  kPackSize,       ///< pack's message size byte is not 25
  kPackCount,      ///< pack's message count is 0 or more than 9 (ODID_PACK_MAX_MESSAGES)
  kPackLength,     ///< the datagram is not 3 + 25 × count bytes after MAC and RSSI
  kPackContent,    ///< a pack inside a pack, a type 6–14, or two Location, Self-ID,
                   ///< System or Operator ID messages in one pack (checkPackContent)
  kNoPosition,     ///< a Location with latitude = longitude = 0 (unknown)
  kValue,          ///< latitude beyond ±90° or longitude beyond ±180°
  kText,           ///< a text field (UAS ID, Self-ID, operator ID) with non-ASCII bytes
  kDroneLimit,     ///< a new MAC while the decoder already holds its maximum of drones
};
inline constexpr int kRemoteIdRejectCount = 11;
/// "short_datagram", "message_length", "unknown_type", "pack_size", ...
const char* RemoteIdRejectName(RemoteIdReject reason);

struct RemoteIdError {
  RemoteIdReject reason;
  std::string message;  ///< names the field or byte and the value
};

/// One 25-byte message (not a pack). Never throws.
std::variant<RemoteIdMessage, RemoteIdError> DecodeRemoteIdMessage(
    std::span<const std::uint8_t> message);

/// A message pack (header and messages, nothing after them): checks the
/// header and content (kPackSize, kPackCount, kPackLength, kPackContent),
/// then decodes each message; a message that fails alone is returned as its
/// error in its place. Never throws.
struct RemoteIdPack {
  std::uint8_t protocol_version = 0;
  std::vector<std::variant<RemoteIdMessage, RemoteIdError>> messages;
};
std::variant<RemoteIdPack, RemoteIdError> DecodeRemoteIdPack(std::span<const std::uint8_t> pack);

/// One datagram of our framing (file comment). Never throws.
struct RemoteIdDatagram {
  RemoteIdMac mac{};
  std::int8_t rssi_dbm = 0;
  bool packed = false;  ///< the payload was a message pack
  std::uint8_t pack_protocol_version = 0;
  std::vector<std::variant<RemoteIdMessage, RemoteIdError>> messages;
};
std::variant<RemoteIdDatagram, RemoteIdError> ParseRemoteIdDatagram(
    std::span<const std::uint8_t> datagram);

// --- Encoders (the simulator sends Remote ID) ------------------------------
//
// Each gives the 25 bytes with protocol version 2 and zero reserved bits.
// Physical values are coded as the field comments say (the reference's
// rounding, truncation and clamping). They throw std::invalid_argument on
// what is a caller's bug rather than a value to round: an enum beyond its
// bits, a text longer than its field or with bytes outside printable ASCII,
// a non-finite number, a negative speed or a latitude/longitude beyond
// ±90°/±180° (the reference refuses all of these with ODID_FAIL), or only
// one of latitude and longitude.

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdBasicId& basic_id);
RemoteIdMessageBytes EncodeRemoteId(const RemoteIdLocation& location);
RemoteIdMessageBytes EncodeRemoteId(const RemoteIdSelfId& self_id);
RemoteIdMessageBytes EncodeRemoteId(const RemoteIdSystem& system);
RemoteIdMessageBytes EncodeRemoteId(const RemoteIdOperatorId& operator_id);

/// A message pack of 1–9 messages (0xF2, 25, n, the messages); throws
/// std::invalid_argument for another count or content the decoder refuses
/// (kPackContent).
std::vector<std::uint8_t> EncodeRemoteIdPack(std::span<const RemoteIdMessageBytes> messages);

/// A datagram of our framing; `message_or_pack` is one message or a pack
/// (throws std::invalid_argument for anything else).
std::vector<std::uint8_t> EncodeRemoteIdDatagram(const RemoteIdMac& mac, std::int8_t rssi_dbm,
                                                 std::span<const std::uint8_t> message_or_pack);

// --- Accuracy and time ---------------------------------------------------

/// The 95 % bounds the accuracy codes stand for (the enums' comments; the
/// values of opendroneid.c decodeHorizontalAccuracy & co., except that its
/// 4 NM case returns 7808 where 4 NM is 7408 m, the value its
/// createEnumHorizontalAccuracy uses). Empty for "unknown" and the reserved
/// codes (the reference returns the largest bound there; a caller that
/// wants that can do value_or).
std::optional<double> RemoteIdHorizontalAccuracyM(RemoteIdHorizontalAccuracy code);
std::optional<double> RemoteIdVerticalAccuracyM(RemoteIdVerticalAccuracy code);
std::optional<double> RemoteIdSpeedAccuracyMps(RemoteIdSpeedAccuracy code);
std::optional<double> RemoteIdTimestampAccuracyS(std::uint8_t tenths);

/// The circular 2-D Gaussian whose 95 % circle has the radius of the bound:
/// P(r < R) = 1 − exp(−R² / 2σ²) = 0.95 gives R = σ √(−2 ln 0.05) = 2.4477 σ,
/// so σ (per axis, north and east alike) = bound / 2.4477.
inline constexpr double kRemoteIdCircular95 = 2.4477468306808161;
/// One-dimensional two-sided 95 %: bound = 1.96 σ.
inline constexpr double kRemoteIdLinear95 = 1.9599639845400540;

/// σ per horizontal axis, m: RemoteIdHorizontalAccuracyM / kRemoteIdCircular95.
std::optional<double> RemoteIdHorizontalSigmaM(RemoteIdHorizontalAccuracy code);
/// σ of an altitude, m: RemoteIdVerticalAccuracyM / kRemoteIdLinear95.
std::optional<double> RemoteIdVerticalSigmaM(RemoteIdVerticalAccuracy code);
/// σ per horizontal velocity axis, m/s: the speed bound is on the horizontal
/// velocity error, a 2-D quantity, so RemoteIdSpeedAccuracyMps / kRemoteIdCircular95.
std::optional<double> RemoteIdSpeedSigmaMps(RemoteIdSpeedAccuracy code);

/// The tightest code whose bound the value is below (createEnumHorizontalAccuracy
/// & co.: 2.5 m → k3M, 3 m → k10M); unknown for ≤ 0, NaN or beyond the widest.
RemoteIdHorizontalAccuracy RemoteIdHorizontalAccuracyFor(double bound_m);
RemoteIdVerticalAccuracy RemoteIdVerticalAccuracyFor(double bound_m);
RemoteIdSpeedAccuracy RemoteIdSpeedAccuracyFor(double bound_mps);
/// Tenths of a second, rounded up (createEnumTimestampAccuracy: 0.2 → 2,
/// 0.21 → 3); 0 (unknown) for ≤ 0, NaN or more than 1.5 s.
std::uint8_t RemoteIdTimestampAccuracyFor(double accuracy_s);

/// Seconds after the full UTC hour of `stamp_ns` (for the encoder).
double RemoteIdSecondsAfterHour(StampNs stamp_ns);
/// The instant `seconds_after_hour` after a full UTC hour nearest to
/// `near_ns` (e.g. when it was received): 3599.9 s received 0.5 s after the
/// hour is the previous hour's. The Location's time of applicability
/// (core's StampFromTimeOfHour).
StampNs RemoteIdTimeAfterHourToStampNs(double seconds_after_hour, StampNs near_ns);
/// The UNIX time of a System timestamp.
StampNs RemoteIdSystemTimeToStampNs(std::uint32_t seconds_since_2019);

/// "AA:BB:CC:DD:EE:FF".
std::string RemoteIdMacText(const RemoteIdMac& mac);
/// A printable UAS ID: the text for ID types 0–2; for a UTM-assigned UUID
/// the RFC 4122 form of its first 16 bytes ("123e4567-e89b-12d3-a456-
/// 426614174000", lower case); for a session ID and reserved types the
/// bytes in upper-case hex. Empty for an empty ID.
std::string RemoteIdUasIdText(const RemoteIdBasicId& basic_id);

// --- The decoder -----------------------------------------------------------

/// One drone's view after one of its Location messages.
struct RemoteIdReport {
  RemoteIdMac mac{};
  std::string mac_text;  ///< "AA:BB:CC:DD:EE:FF"
  /// From the Basic IDs heard at this MAC, printable (RemoteIdUasIdText);
  /// empty until one arrived. With several ID types the most lasting one is
  /// taken: serial number, then CAA registration, UTM UUID, session ID, any
  /// other (not the newest, so the identity does not flip between messages).
  std::string uas_id;
  int id_type = 0, ua_type = 0;  ///< of that Basic ID (RemoteIdIdType, RemoteIdUaType)
  std::vector<RemoteIdBasicId>
      basic_ids;                      ///< every ID type heard, newest of each, in order of arrival
  std::int8_t rssi_dbm = 0;           ///< of this datagram; 127 = not available
  RemoteIdLocation location;          ///< this one, with latitude and longitude
  std::uint8_t protocol_version = 0;  ///< of the Location message
  std::optional<RemoteIdSystem> system;    ///< newest System message, if any
  std::optional<std::string> operator_id;  ///< newest Operator ID
  std::optional<RemoteIdSelfId> self_id;   ///< newest Self-ID
  StampNs received_ns = 0;
};

/// What a decoder has seen, per reason for what it refused.
struct RemoteIdCounters {
  std::int64_t datagrams = 0;  ///< Feed calls
  std::int64_t packs = 0;      ///< message packs that passed the pack checks
  std::int64_t messages = 0;   ///< messages decoded, alone or in a pack
  std::int64_t basic_ids = 0, locations = 0, self_ids = 0, systems = 0, operator_ids = 0;
  std::int64_t ignored = 0;         ///< Authentication messages (not decoded)
  std::int64_t reports = 0;         ///< RemoteIdReports handed out
  std::int64_t fields_dropped = 0;  ///< fields left empty (RemoteIdMessage::dropped_fields)
  std::int64_t drones_expired = 0;  ///< forgotten by Expire
  std::array<std::int64_t, kRemoteIdRejectCount> rejected{};  ///< by RemoteIdReject
  [[nodiscard]] std::int64_t rejected_total() const;
};

/// Datagrams of our framing → drones. Every message updates the state of
/// its MAC (Basic IDs, System, Operator ID, Self-ID); every Location with a
/// position becomes a RemoteIdReport, whatever its status — an undeclared,
/// grounded or failing Remote ID with a position is still something there;
/// the report carries the status for the tracker to weigh. A pack's other
/// messages are applied before its Location, so a pack's Basic ID is in the
/// report of its Location. Refusals are counted by reason and handed to
/// `on_reject` with that reason's count so far (for rate-limited logging);
/// in a pack each bad message is refused alone. Never throws on input.
class RemoteIdDecoder {
 public:
  using OnReport = std::function<void(const RemoteIdReport&)>;
  using OnReject = std::function<void(const RemoteIdError&, std::int64_t reason_count)>;
  RemoteIdDecoder(OnReport on_report, OnReject on_reject,
                  std::size_t max_drones = kRemoteIdDefaultMaxDrones);

  /// One UDP datagram, received at `received_ns`.
  void Feed(std::span<const std::uint8_t> datagram, StampNs received_ns);
  /// Forget the drones not heard since `older_than_ns` (received_ns of their
  /// newest datagram with at least one good message).
  void Expire(StampNs older_than_ns);

  [[nodiscard]] const RemoteIdCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t drone_count() const { return drones_.size(); }

 private:
  struct Drone {
    std::vector<RemoteIdBasicId> basic_ids;
    std::optional<RemoteIdSystem> system;
    std::optional<std::string> operator_id;
    std::optional<RemoteIdSelfId> self_id;
    StampNs heard_ns = 0;
  };
  void Reject(const RemoteIdError& error);
  void Apply(Drone& drone, const RemoteIdMessage& message);
  void Report(const RemoteIdMac& mac, std::int8_t rssi_dbm, const Drone& drone,
              const RemoteIdMessage& location, StampNs received_ns);

  OnReport on_report_;
  OnReject on_reject_;
  std::size_t max_drones_;
  RemoteIdCounters counters_;
  std::map<std::uint64_t, Drone> drones_;  ///< by MAC, its 48 bits
};

}  // namespace wellclear::feeds
