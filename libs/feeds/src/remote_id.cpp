#include "wellclear/feeds/remote_id.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "wellclear/core/format.hpp"

namespace wellclear::feeds {
namespace {

// opendroneid.c SPEED_DIV, VSPEED_DIV, LATLON_MULT, ALT_DIV, ALT_ADDER and
// opendroneid.h MIN_/MAX_/INV_ limits.
constexpr double kSpeedStep = 0.25;                      // SPEED_DIV[0], multiplier bit 0
constexpr double kSpeedStepFast = 0.75;                  // SPEED_DIV[1], multiplier bit 1
constexpr double kSpeedFastOffset = 63.75;               // UINT8_MAX * SPEED_DIV[0]
constexpr double kSpeedMax = 254.25;                     // MAX_SPEED_H
constexpr std::uint8_t kSpeedUnknown = 255;              // INV_SPEED_H = 255 m/s: 255 with bit 1
constexpr double kVerticalStep = 0.5;                    // VSPEED_DIV
constexpr double kVerticalMax = 62.0;                    // MAX_SPEED_V, −MIN_SPEED_V
constexpr int kVerticalMaxCode = 124;                    // 62 / 0.5
constexpr int kVerticalUnknown = 126;                    // INV_SPEED_V = 63 m/s
constexpr double kLatLonScale = 1e7;                     // LATLON_MULT
constexpr std::int64_t kLatitudeLimit = 900'000'000;     // MAX_LAT × LATLON_MULT
constexpr std::int64_t kLongitudeLimit = 1'800'000'000;  // MAX_LON × LATLON_MULT
constexpr double kAltitudeStep = 0.5;                    // ALT_DIV
constexpr double kAltitudeOffset = 1000.0;               // ALT_ADDER; MIN_ALT = INV_ALT = −1000
constexpr double kAltitudeMax = 31767.5;                 // MAX_ALT = 65535 × 0.5 − 1000
constexpr int kDirectionUnknown = 361;                   // INV_DIR
constexpr std::uint16_t kTimestampUnknown = 0xFFFF;      // INV_TIMESTAMP
constexpr std::uint16_t kTimestampMaxCode = 36000;       // MAX_TIMESTAMP × 10
constexpr std::uint16_t kAreaRadiusMax = 2550;           // MAX_AREA_RADIUS

constexpr std::int64_t kHourNs = 3600 * kNsPerSecond;

std::string Hex(unsigned value, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*X", digits, value);
  return text;
}

std::uint16_t Le16(std::span<const std::uint8_t> m, std::size_t at) {
  return static_cast<std::uint16_t>(m[at] | (m[at + 1] << 8));
}

std::uint32_t Le32(std::span<const std::uint8_t> m, std::size_t at) {
  return static_cast<std::uint32_t>(m[at]) | (static_cast<std::uint32_t>(m[at + 1]) << 8) |
         (static_cast<std::uint32_t>(m[at + 2]) << 16) |
         (static_cast<std::uint32_t>(m[at + 3]) << 24);
}

void PutLe16(RemoteIdMessageBytes& m, std::size_t at, std::uint16_t v) {
  m[at] = static_cast<std::uint8_t>(v);
  m[at + 1] = static_cast<std::uint8_t>(v >> 8);
}

void PutLe32(RemoteIdMessageBytes& m, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) m[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

bool Printable(std::uint8_t c) { return c >= 0x20 && c <= 0x7E; }

bool IsTextIdType(RemoteIdIdType t) {
  return t == RemoteIdIdType::kNone || t == RemoteIdIdType::kSerialNumber ||
         t == RemoteIdIdType::kCaaRegistration;
}

// A NUL-padded ASCII field: the text up to the first NUL (safe_dec_copyfill's
// strncpy), or the offset of the first byte that is not printable ASCII.
std::variant<std::string, std::size_t> Text(std::span<const std::uint8_t> field) {
  std::string text;
  for (std::size_t i = 0; i < field.size(); ++i) {
    if (field[i] == 0) break;
    if (!Printable(field[i])) return i;
    text.push_back(static_cast<char>(field[i]));
  }
  return text;
}

std::optional<RemoteIdError> TextInto(std::span<const std::uint8_t> field, std::size_t offset,
                                      const char* name, std::string& out) {
  auto text = Text(field);
  if (const auto* bad = std::get_if<std::size_t>(&text)) {
    return RemoteIdError{RemoteIdReject::kText, std::string(name) + " byte " +
                                                    std::to_string(offset + *bad) + " " +
                                                    Hex(field[*bad], 2) + ": not printable ASCII"};
  }
  out = std::get<std::string>(std::move(text));
  return std::nullopt;
}

std::optional<double> DecodeAltitude(std::uint16_t code) {
  if (code == 0) return std::nullopt;  // −1000 m = INV_ALT
  return code * kAltitudeStep - kAltitudeOffset;
}

// Latitude and longitude as int32 × 1e-7°, both 0 = unknown.
std::optional<RemoteIdError> DecodeLatLon(std::span<const std::uint8_t> m, std::size_t at,
                                          const char* what, std::optional<double>& lat,
                                          std::optional<double>& lon) {
  const auto lat_code = static_cast<std::int32_t>(Le32(m, at));
  const auto lon_code = static_cast<std::int32_t>(Le32(m, at + 4));
  if (std::abs(static_cast<std::int64_t>(lat_code)) > kLatitudeLimit) {
    return RemoteIdError{RemoteIdReject::kValue, std::string(what) + " latitude " +
                                                     std::to_string(lat_code) +
                                                     " (1e-7 deg): beyond +-90 deg"};
  }
  if (std::abs(static_cast<std::int64_t>(lon_code)) > kLongitudeLimit) {
    return RemoteIdError{RemoteIdReject::kValue, std::string(what) + " longitude " +
                                                     std::to_string(lon_code) +
                                                     " (1e-7 deg): beyond +-180 deg"};
  }
  if (lat_code != 0 || lon_code != 0) {
    lat = lat_code / kLatLonScale;  // decodeLatLon divides
    lon = lon_code / kLatLonScale;
  }
  return std::nullopt;
}

std::variant<RemoteIdBasicId, RemoteIdError> DecodeBasicId(std::span<const std::uint8_t> m) {
  RemoteIdBasicId b;
  b.id_type = static_cast<RemoteIdIdType>(m[1] >> 4);
  b.ua_type = static_cast<RemoteIdUaType>(m[1] & 0x0F);
  const auto field = m.subspan(2, kRemoteIdIdSize);
  if (IsTextIdType(b.id_type)) {
    if (auto e = TextInto(field, 2, "UAS ID", b.uas_id)) return *e;
  } else {
    std::size_t n = field.size();
    while (n > 0 && field[n - 1] == 0) --n;
    b.uas_id.assign(reinterpret_cast<const char*>(field.data()), n);
  }
  return b;
}

std::variant<RemoteIdLocation, RemoteIdError> DecodeLocation(std::span<const std::uint8_t> m,
                                                             std::vector<std::string>& dropped) {
  RemoteIdLocation l;
  const std::uint8_t flags = m[1];
  l.status = static_cast<RemoteIdStatus>(flags >> 4);
  l.height_type = static_cast<RemoteIdHeightType>((flags >> 2) & 1);
  const int east_west = (flags >> 1) & 1;
  const int multiplier = flags & 1;

  const int direction = m[2] + 180 * east_west;  // decodeDirection
  if (direction == 360) {
    l.direction_deg = 0.0;
  } else if (direction < 360) {
    l.direction_deg = direction;
  } else if (direction > kDirectionUnknown) {
    dropped.push_back("direction byte " + std::to_string(m[2]) + " with the E/W bit (" +
                      std::to_string(direction) + " deg): beyond 0-359 and 361 (unknown)");
  }

  if (!(multiplier == 1 && m[3] == kSpeedUnknown)) {  // decodeSpeedHorizontal
    l.speed_mps = multiplier ? m[3] * kSpeedStepFast + kSpeedFastOffset : m[3] * kSpeedStep;
  }

  const int vertical = static_cast<std::int8_t>(m[4]);  // NOLINT(bugprone-signed-char-misuse): int8
  if (vertical != kVerticalUnknown) {
    if (vertical > kVerticalMaxCode || vertical < -kVerticalMaxCode) {
      dropped.push_back("vertical speed byte " + std::to_string(vertical) + " (" +
                        FormatNumber(vertical * kVerticalStep) + " m/s): beyond +-62 m/s");
    } else {
      l.vertical_speed_mps = vertical * kVerticalStep;
    }
  }

  if (auto e = DecodeLatLon(m, 5, "location", l.latitude_deg, l.longitude_deg)) return *e;
  l.pressure_altitude_m = DecodeAltitude(Le16(m, 13));
  l.geodetic_altitude_m = DecodeAltitude(Le16(m, 15));
  l.height_m = DecodeAltitude(Le16(m, 17));
  l.horizontal_accuracy = static_cast<RemoteIdHorizontalAccuracy>(m[19] & 0x0F);
  l.vertical_accuracy = static_cast<RemoteIdVerticalAccuracy>(m[19] >> 4);
  l.speed_accuracy = static_cast<RemoteIdSpeedAccuracy>(m[20] & 0x0F);
  l.baro_accuracy = static_cast<RemoteIdVerticalAccuracy>(m[20] >> 4);

  const std::uint16_t timestamp = Le16(m, 21);
  if (timestamp != kTimestampUnknown) {
    if (timestamp > kTimestampMaxCode) {
      dropped.push_back("timestamp " + std::to_string(timestamp) +
                        " (0.1 s): beyond 36000 (one hour) and 65535 (unknown)");
    } else {
      l.timestamp_s = timestamp / 10.0;  // decodeTimeStamp
    }
  }
  l.timestamp_accuracy = m[23] & 0x0F;
  return l;
}

std::variant<RemoteIdSelfId, RemoteIdError> DecodeSelfId(std::span<const std::uint8_t> m) {
  RemoteIdSelfId s;
  s.description_type = m[1];
  if (auto e = TextInto(m.subspan(2, kRemoteIdDescriptionSize), 2, "Self-ID", s.description)) {
    return *e;
  }
  return s;
}

std::variant<RemoteIdSystem, RemoteIdError> DecodeSystem(std::span<const std::uint8_t> m) {
  RemoteIdSystem s;
  s.operator_location_type = static_cast<RemoteIdOperatorLocationType>(m[1] & 0x03);
  s.classification_type = static_cast<RemoteIdClassificationType>((m[1] >> 2) & 0x07);
  if (auto e = DecodeLatLon(m, 2, "operator", s.operator_latitude_deg, s.operator_longitude_deg)) {
    return *e;
  }
  s.area_count = Le16(m, 10);
  s.area_radius_m = static_cast<std::uint16_t>(m[12] * 10);  // decodeAreaRadius
  s.area_ceiling_m = DecodeAltitude(Le16(m, 13));
  s.area_floor_m = DecodeAltitude(Le16(m, 15));
  s.category_eu = m[17] >> 4;
  s.class_eu = m[17] & 0x0F;
  s.operator_altitude_m = DecodeAltitude(Le16(m, 18));
  const std::uint32_t timestamp = Le32(m, 20);
  if (timestamp != 0) s.timestamp_s = timestamp;
  return s;
}

std::variant<RemoteIdOperatorId, RemoteIdError> DecodeOperatorId(std::span<const std::uint8_t> m) {
  RemoteIdOperatorId o;
  o.operator_id_type = m[1];
  if (auto e = TextInto(m.subspan(2, kRemoteIdIdSize), 2, "operator ID", o.operator_id)) return *e;
  return o;
}

bool KnownType(unsigned type) { return type <= 5 || type == 0xF; }

// opendroneid.c checkPackContent: 1–9 messages, no pack inside a pack and no
// undefined type; at most one Location, Self-ID, System and Operator ID (which
// one would be current?). The reference also limits Basic IDs to its
// ODID_BASIC_ID_MAX_MESSAGES storage slots (2 by default), a memory setting
// rather than a rule of the spec: any number of them is taken here.
std::optional<RemoteIdError> CheckPackContent(std::span<const std::uint8_t> messages,
                                              std::size_t count) {
  std::array<int, 6> seen{};
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned type = messages[i * kRemoteIdMessageSize] >> 4;
    if (type > 5) {
      return RemoteIdError{RemoteIdReject::kPackContent,
                           "pack message " + std::to_string(i) + " of type " +
                               std::to_string(type) +
                               (type == 0xF ? ": a pack inside a pack" : ": not in Table 4")};
    }
    ++seen[type];
  }
  constexpr std::array<const char*, 6> kNames = {"Basic ID", "Location", "Authentication",
                                                 "Self-ID",  "System",   "Operator ID"};
  for (const unsigned type : {1u, 3u, 4u, 5u}) {
    if (seen[type] > 1) {
      return RemoteIdError{
          RemoteIdReject::kPackContent,
          std::to_string(seen[type]) + " " + kNames[type] + " messages in one pack: at most 1"};
    }
  }
  return std::nullopt;
}

// --- encoding ---

[[noreturn]] void Refuse(const std::string& what) {
  throw std::invalid_argument("Remote ID encoder: " + what);
}

std::uint8_t Nibble(unsigned value, unsigned limit, const char* name) {
  if (value > limit) Refuse(std::string(name) + " " + std::to_string(value) + " beyond its bits");
  return static_cast<std::uint8_t>(value);
}

double Finite(double v, const char* name) {
  if (!std::isfinite(v)) Refuse(std::string(name) + " is not finite");
  return v;
}

RemoteIdMessageBytes Header(RemoteIdMessageType type) {
  RemoteIdMessageBytes m{};
  m[0] = static_cast<std::uint8_t>((static_cast<unsigned>(type) << 4) | kRemoteIdProtocolVersion);
  return m;
}

std::uint16_t EncodeAltitude(const std::optional<double>& h, const char* name) {
  if (!h) return 0;
  const double v = std::clamp(Finite(*h, name), -kAltitudeOffset, kAltitudeMax);
  return static_cast<std::uint16_t>((v + kAltitudeOffset) / kAltitudeStep);  // truncates
}

void EncodeLatLon(RemoteIdMessageBytes& m, std::size_t at, const std::optional<double>& lat,
                  const std::optional<double>& lon, const char* what) {
  if (lat.has_value() != lon.has_value()) {
    Refuse(std::string(what) + ": latitude and longitude must both be set or both empty");
  }
  if (!lat) return;  // 0, 0
  const double la = Finite(*lat, "latitude"), lo = Finite(*lon, "longitude");
  if (la < -90.0 || la > 90.0) Refuse(std::string(what) + " latitude " + FormatNumber(la));
  if (lo < -180.0 || lo > 180.0) Refuse(std::string(what) + " longitude " + FormatNumber(lo));
  PutLe32(m, at,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(la * kLatLonScale))));
  PutLe32(m, at + 4,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(lo * kLatLonScale))));
}

void PutText(RemoteIdMessageBytes& m, std::size_t at, std::size_t size, const std::string& text,
             bool ascii, const char* name) {
  if (text.size() > size) {
    Refuse(std::string(name) + " of " + std::to_string(text.size()) + " bytes: at most " +
           std::to_string(size));
  }
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<std::uint8_t>(text[i]);
    if (ascii && !Printable(c)) Refuse(std::string(name) + " byte " + Hex(c, 2) + ": not ASCII");
    m[at + i] = c;
  }
}

}  // namespace

const char* RemoteIdRejectName(RemoteIdReject reason) {
  switch (reason) {
    case RemoteIdReject::kShortDatagram:
      return "short_datagram";
    case RemoteIdReject::kMessageLength:
      return "message_length";
    case RemoteIdReject::kUnknownType:
      return "unknown_type";
    case RemoteIdReject::kPackSize:
      return "pack_size";
    case RemoteIdReject::kPackCount:
      return "pack_count";
    case RemoteIdReject::kPackLength:
      return "pack_length";
    case RemoteIdReject::kPackContent:
      return "pack_content";
    case RemoteIdReject::kNoPosition:
      return "no_position";
    case RemoteIdReject::kValue:
      return "value";
    case RemoteIdReject::kText:
      return "text";
    case RemoteIdReject::kDroneLimit:
      return "drone_limit";
  }
  return "unknown";
}

std::variant<RemoteIdMessage, RemoteIdError> DecodeRemoteIdMessage(
    std::span<const std::uint8_t> m) {
  if (m.size() != kRemoteIdMessageSize) {
    return RemoteIdError{RemoteIdReject::kMessageLength,
                         "message of " + std::to_string(m.size()) + " bytes: must be 25"};
  }
  const unsigned type = m[0] >> 4;
  if (!KnownType(type)) {
    return RemoteIdError{RemoteIdReject::kUnknownType,
                         "message type " + std::to_string(type) + ": not in Table 4"};
  }
  RemoteIdMessage message;
  message.type = static_cast<RemoteIdMessageType>(type);
  message.protocol_version = m[0] & 0x0F;
  auto take = [&](auto decoded) -> std::variant<RemoteIdMessage, RemoteIdError> {
    if (auto* e = std::get_if<RemoteIdError>(&decoded)) return *e;
    message.body = std::get<0>(std::move(decoded));
    return std::move(message);
  };
  switch (message.type) {
    case RemoteIdMessageType::kBasicId:
      return take(DecodeBasicId(m));
    case RemoteIdMessageType::kLocation:
      return take(DecodeLocation(m, message.dropped_fields));
    case RemoteIdMessageType::kAuthentication:
      return message;  // counted as ignored
    case RemoteIdMessageType::kSelfId:
      return take(DecodeSelfId(m));
    case RemoteIdMessageType::kSystem:
      return take(DecodeSystem(m));
    case RemoteIdMessageType::kOperatorId:
      return take(DecodeOperatorId(m));
    case RemoteIdMessageType::kMessagePack:
      break;
  }
  return RemoteIdError{RemoteIdReject::kPackContent,
                       "a message pack where one 25-byte message belongs"};
}

std::variant<RemoteIdPack, RemoteIdError> DecodeRemoteIdPack(std::span<const std::uint8_t> p) {
  if (p.size() < kRemoteIdPackHeaderSize) {
    return RemoteIdError{
        RemoteIdReject::kPackLength,
        "message pack of " + std::to_string(p.size()) + " bytes: shorter than its 3-byte header"};
  }
  if ((p[0] >> 4) != static_cast<unsigned>(RemoteIdMessageType::kMessagePack)) {
    return RemoteIdError{RemoteIdReject::kPackContent,
                         "message type " + std::to_string(p[0] >> 4) + ": not a message pack"};
  }
  if (p[1] != kRemoteIdMessageSize) {
    return RemoteIdError{RemoteIdReject::kPackSize,
                         "pack message size " + std::to_string(p[1]) + ": must be 25"};
  }
  const std::size_t count = p[2];
  if (count == 0 || count > kRemoteIdPackMaxMessages) {
    return RemoteIdError{RemoteIdReject::kPackCount,
                         "pack of " + std::to_string(count) + " messages: must be 1-9"};
  }
  const std::size_t want = kRemoteIdPackHeaderSize + count * kRemoteIdMessageSize;
  if (p.size() != want) {
    return RemoteIdError{RemoteIdReject::kPackLength,
                         "pack of " + std::to_string(count) + " messages in " +
                             std::to_string(p.size()) + " bytes: must be " + std::to_string(want)};
  }
  const auto body = p.subspan(kRemoteIdPackHeaderSize);
  if (auto e = CheckPackContent(body, count)) return *e;
  RemoteIdPack pack;
  pack.protocol_version = p[0] & 0x0F;
  for (std::size_t i = 0; i < count; ++i) {
    pack.messages.push_back(
        DecodeRemoteIdMessage(body.subspan(i * kRemoteIdMessageSize, kRemoteIdMessageSize)));
  }
  return pack;
}

std::variant<RemoteIdDatagram, RemoteIdError> ParseRemoteIdDatagram(
    std::span<const std::uint8_t> d) {
  if (d.size() < kRemoteIdDatagramHeaderSize + 1) {
    return RemoteIdError{
        RemoteIdReject::kShortDatagram,
        "datagram of " + std::to_string(d.size()) + " bytes: needs MAC, RSSI and a message"};
  }
  RemoteIdDatagram out;
  std::copy_n(d.begin(), kRemoteIdMacSize, out.mac.begin());
  out.rssi_dbm = static_cast<std::int8_t>(d[kRemoteIdMacSize]);
  const auto payload = d.subspan(kRemoteIdDatagramHeaderSize);
  const unsigned type = payload[0] >> 4;
  if (!KnownType(type)) {
    return RemoteIdError{RemoteIdReject::kUnknownType, "message type " + std::to_string(type) +
                                                           " from " + RemoteIdMacText(out.mac) +
                                                           ": not in Table 4"};
  }
  if (type == static_cast<unsigned>(RemoteIdMessageType::kMessagePack)) {
    auto pack = DecodeRemoteIdPack(payload);
    if (auto* e = std::get_if<RemoteIdError>(&pack)) return *e;
    auto& p = std::get<RemoteIdPack>(pack);
    out.packed = true;
    out.pack_protocol_version = p.protocol_version;
    out.messages = std::move(p.messages);
    return out;
  }
  if (payload.size() != kRemoteIdMessageSize) {
    return RemoteIdError{RemoteIdReject::kMessageLength,
                         "datagram of " + std::to_string(d.size()) + " bytes from " +
                             RemoteIdMacText(out.mac) + ": one message is 7 + 25 = 32"};
  }
  out.messages.push_back(DecodeRemoteIdMessage(payload));
  return out;
}

// --- encoders ---

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdBasicId& b) {
  RemoteIdMessageBytes m = Header(RemoteIdMessageType::kBasicId);
  m[1] = static_cast<std::uint8_t>((Nibble(static_cast<unsigned>(b.id_type), 15, "ID type") << 4) |
                                   Nibble(static_cast<unsigned>(b.ua_type), 15, "UA type"));
  PutText(m, 2, kRemoteIdIdSize, b.uas_id, IsTextIdType(b.id_type), "UAS ID");
  return m;
}

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdLocation& l) {
  RemoteIdMessageBytes m = Header(RemoteIdMessageType::kLocation);
  int east_west = 1, direction_byte = kDirectionUnknown - 180;  // INV_DIR
  if (l.direction_deg) {
    double d = std::fmod(Finite(*l.direction_deg, "direction"), 360.0);
    if (d < 0.0) d += 360.0;
    auto whole = static_cast<int>(std::round(d));  // encodeDirection's roundf
    if (whole >= 360) whole = 0;
    east_west = whole >= 180 ? 1 : 0;
    direction_byte = whole - 180 * east_west;
  }
  int multiplier = 1, speed_byte = kSpeedUnknown;  // INV_SPEED_H
  if (l.speed_mps) {
    const double v = Finite(*l.speed_mps, "speed");
    if (v < 0.0) Refuse("speed " + FormatNumber(v) + " m/s: negative");
    const double s = std::min(v, kSpeedMax);
    // encodeSpeedHorizontal's (int)(x + 0.5): half rounds up, s ≥ 0 here.
    if (s <= kSpeedFastOffset) {
      multiplier = 0;
      speed_byte = static_cast<int>(s / kSpeedStep + 0.5);  // NOLINT(bugprone-incorrect-roundings)
    } else {
      multiplier = 1;
      const double steps = (s - kSpeedFastOffset) / kSpeedStepFast;
      speed_byte =
          std::min(255, static_cast<int>(steps + 0.5));  // NOLINT(bugprone-incorrect-roundings)
    }
  }
  int vertical = kVerticalUnknown;
  if (l.vertical_speed_mps) {
    const double v =
        std::clamp(Finite(*l.vertical_speed_mps, "vertical speed"), -kVerticalMax, kVerticalMax);
    vertical = static_cast<int>(v / kVerticalStep);  // truncates toward zero
  }
  m[1] = static_cast<std::uint8_t>(
      (Nibble(static_cast<unsigned>(l.status), 15, "status") << 4) |
      (Nibble(static_cast<unsigned>(l.height_type), 1, "height type") << 2) | (east_west << 1) |
      multiplier);
  m[2] = static_cast<std::uint8_t>(direction_byte);
  m[3] = static_cast<std::uint8_t>(speed_byte);
  m[4] = static_cast<std::uint8_t>(static_cast<std::int8_t>(vertical));
  EncodeLatLon(m, 5, l.latitude_deg, l.longitude_deg, "location");
  PutLe16(m, 13, EncodeAltitude(l.pressure_altitude_m, "pressure altitude"));
  PutLe16(m, 15, EncodeAltitude(l.geodetic_altitude_m, "geodetic altitude"));
  PutLe16(m, 17, EncodeAltitude(l.height_m, "height"));
  m[19] = static_cast<std::uint8_t>(
      (Nibble(static_cast<unsigned>(l.vertical_accuracy), 15, "vertical accuracy") << 4) |
      Nibble(static_cast<unsigned>(l.horizontal_accuracy), 15, "horizontal accuracy"));
  m[20] = static_cast<std::uint8_t>(
      (Nibble(static_cast<unsigned>(l.baro_accuracy), 15, "baro accuracy") << 4) |
      Nibble(static_cast<unsigned>(l.speed_accuracy), 15, "speed accuracy"));
  std::uint16_t timestamp = kTimestampUnknown;
  if (l.timestamp_s) {
    const double s = std::clamp(Finite(*l.timestamp_s, "timestamp"), 0.0, 3600.0);
    timestamp = static_cast<std::uint16_t>(std::round(s * 10.0));  // encodeTimeStamp's roundf
  }
  PutLe16(m, 21, timestamp);
  m[23] = Nibble(l.timestamp_accuracy, 15, "timestamp accuracy");
  return m;
}

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdSelfId& s) {
  RemoteIdMessageBytes m = Header(RemoteIdMessageType::kSelfId);
  m[1] = s.description_type;
  PutText(m, 2, kRemoteIdDescriptionSize, s.description, true, "Self-ID description");
  return m;
}

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdSystem& s) {
  RemoteIdMessageBytes m = Header(RemoteIdMessageType::kSystem);
  m[1] = static_cast<std::uint8_t>(
      (Nibble(static_cast<unsigned>(s.classification_type), 7, "classification type") << 2) |
      Nibble(static_cast<unsigned>(s.operator_location_type), 3, "operator location type"));
  EncodeLatLon(m, 2, s.operator_latitude_deg, s.operator_longitude_deg, "operator");
  PutLe16(m, 10, s.area_count);
  m[12] = static_cast<std::uint8_t>(std::min(s.area_radius_m, kAreaRadiusMax) / 10);
  PutLe16(m, 13, EncodeAltitude(s.area_ceiling_m, "area ceiling"));
  PutLe16(m, 15, EncodeAltitude(s.area_floor_m, "area floor"));
  m[17] = static_cast<std::uint8_t>((Nibble(s.category_eu, 15, "EU category") << 4) |
                                    Nibble(s.class_eu, 15, "EU class"));
  PutLe16(m, 18, EncodeAltitude(s.operator_altitude_m, "operator altitude"));
  PutLe32(m, 20, s.timestamp_s.value_or(0));
  return m;
}

RemoteIdMessageBytes EncodeRemoteId(const RemoteIdOperatorId& o) {
  RemoteIdMessageBytes m = Header(RemoteIdMessageType::kOperatorId);
  m[1] = o.operator_id_type;
  PutText(m, 2, kRemoteIdIdSize, o.operator_id, true, "operator ID");
  return m;
}

std::vector<std::uint8_t> EncodeRemoteIdPack(std::span<const RemoteIdMessageBytes> messages) {
  if (messages.empty() || messages.size() > kRemoteIdPackMaxMessages) {
    Refuse("a pack of " + std::to_string(messages.size()) + " messages: must be 1-9");
  }
  std::vector<std::uint8_t> out = {
      static_cast<std::uint8_t>((static_cast<unsigned>(RemoteIdMessageType::kMessagePack) << 4) |
                                kRemoteIdProtocolVersion),
      static_cast<std::uint8_t>(kRemoteIdMessageSize), static_cast<std::uint8_t>(messages.size())};
  for (const auto& m : messages) out.insert(out.end(), m.begin(), m.end());
  if (auto e = CheckPackContent(std::span(out).subspan(kRemoteIdPackHeaderSize), messages.size())) {
    Refuse(e->message);
  }
  return out;
}

std::vector<std::uint8_t> EncodeRemoteIdDatagram(const RemoteIdMac& mac, std::int8_t rssi_dbm,
                                                 std::span<const std::uint8_t> payload) {
  if (payload.empty()) Refuse("an empty datagram payload");
  if ((payload[0] >> 4) == static_cast<unsigned>(RemoteIdMessageType::kMessagePack)) {
    const auto pack = DecodeRemoteIdPack(payload);
    if (const auto* e = std::get_if<RemoteIdError>(&pack)) Refuse(e->message);
  } else if (payload.size() != kRemoteIdMessageSize) {
    Refuse("a payload of " + std::to_string(payload.size()) + " bytes: one message is 25");
  }
  std::vector<std::uint8_t> out(mac.begin(), mac.end());
  out.push_back(static_cast<std::uint8_t>(rssi_dbm));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

// --- accuracy and time ---

namespace {
constexpr std::array<double, 13> kHorizontalBoundsM = {
    0.0, 18520.0, 7408.0, 3704.0, 1852.0, 926.0, 555.6, 185.2, 92.6, 30.0, 10.0, 3.0, 1.0};
constexpr std::array<double, 7> kVerticalBoundsM = {0.0, 150.0, 45.0, 25.0, 10.0, 3.0, 1.0};
constexpr std::array<double, 5> kSpeedBoundsMps = {0.0, 10.0, 3.0, 1.0, 0.3};

template <std::size_t N>
std::optional<double> Bound(const std::array<double, N>& bounds, unsigned code) {
  if (code == 0 || code >= N) return std::nullopt;
  return bounds[code];
}

// The tightest code whose bound is above the value (the value is below it).
template <std::size_t N>
unsigned CodeFor(const std::array<double, N>& bounds, double value) {
  if (!(value > 0.0)) return 0;
  for (unsigned code = N - 1; code >= 1; --code) {
    if (value < bounds[code]) return code;
  }
  return 0;
}
}  // namespace

std::optional<double> RemoteIdHorizontalAccuracyM(RemoteIdHorizontalAccuracy code) {
  return Bound(kHorizontalBoundsM, static_cast<unsigned>(code));
}
std::optional<double> RemoteIdVerticalAccuracyM(RemoteIdVerticalAccuracy code) {
  return Bound(kVerticalBoundsM, static_cast<unsigned>(code));
}
std::optional<double> RemoteIdSpeedAccuracyMps(RemoteIdSpeedAccuracy code) {
  return Bound(kSpeedBoundsMps, static_cast<unsigned>(code));
}
std::optional<double> RemoteIdTimestampAccuracyS(std::uint8_t tenths) {
  if (tenths == 0 || tenths > 15) return std::nullopt;
  return tenths / 10.0;
}

std::optional<double> RemoteIdHorizontalSigmaM(RemoteIdHorizontalAccuracy code) {
  const auto bound = RemoteIdHorizontalAccuracyM(code);
  if (!bound) return std::nullopt;
  return *bound / kRemoteIdCircular95;
}
std::optional<double> RemoteIdVerticalSigmaM(RemoteIdVerticalAccuracy code) {
  const auto bound = RemoteIdVerticalAccuracyM(code);
  if (!bound) return std::nullopt;
  return *bound / kRemoteIdLinear95;
}
std::optional<double> RemoteIdSpeedSigmaMps(RemoteIdSpeedAccuracy code) {
  const auto bound = RemoteIdSpeedAccuracyMps(code);
  if (!bound) return std::nullopt;
  return *bound / kRemoteIdCircular95;
}

RemoteIdHorizontalAccuracy RemoteIdHorizontalAccuracyFor(double bound_m) {
  return static_cast<RemoteIdHorizontalAccuracy>(CodeFor(kHorizontalBoundsM, bound_m));
}
RemoteIdVerticalAccuracy RemoteIdVerticalAccuracyFor(double bound_m) {
  return static_cast<RemoteIdVerticalAccuracy>(CodeFor(kVerticalBoundsM, bound_m));
}
RemoteIdSpeedAccuracy RemoteIdSpeedAccuracyFor(double bound_mps) {
  return static_cast<RemoteIdSpeedAccuracy>(CodeFor(kSpeedBoundsMps, bound_mps));
}
std::uint8_t RemoteIdTimestampAccuracyFor(double accuracy_s) {
  if (!(accuracy_s > 0.0)) return 0;
  // createEnumTimestampAccuracy: the first n with accuracy ≤ n / 10 (a
  // nanosecond's slack so that 0.3, not exactly 3/10 in binary, is 3).
  for (std::uint8_t n = 1; n <= 15; ++n) {
    if (accuracy_s <= n / 10.0 + 1e-9) return n;
  }
  return 0;
}

double RemoteIdSecondsAfterHour(StampNs stamp_ns) {
  return NsToSeconds(((stamp_ns % kHourNs) + kHourNs) % kHourNs);
}

StampNs RemoteIdTimeAfterHourToStampNs(double seconds_after_hour, StampNs near_ns) {
  return StampFromTimeOfHour(seconds_after_hour, near_ns);
}

StampNs RemoteIdSystemTimeToStampNs(std::uint32_t seconds_since_2019) {
  return (kRemoteIdEpoch2019UnixSeconds + static_cast<std::int64_t>(seconds_since_2019)) *
         kNsPerSecond;
}

std::string RemoteIdMacText(const RemoteIdMac& mac) {
  char text[18];
  std::snprintf(text, sizeof text, "%02X:%02X:%02X:%02X:%02X:%02X", mac[0], mac[1], mac[2], mac[3],
                mac[4], mac[5]);
  return text;
}

std::string RemoteIdUasIdText(const RemoteIdBasicId& b) {
  if (IsTextIdType(b.id_type) || b.uas_id.empty()) return b.uas_id;
  std::string out;
  char digits[3];
  if (b.id_type == RemoteIdIdType::kUtmAssignedUuid) {
    for (std::size_t i = 0; i < 16; ++i) {
      const unsigned byte = i < b.uas_id.size() ? static_cast<std::uint8_t>(b.uas_id[i]) : 0;
      std::snprintf(digits, sizeof digits, "%02x", byte);
      out += digits;
      if (i == 3 || i == 5 || i == 7 || i == 9) out += '-';
    }
    return out;
  }
  for (const char c : b.uas_id) {
    std::snprintf(digits, sizeof digits, "%02X",
                  static_cast<unsigned>(static_cast<std::uint8_t>(c)));
    out += digits;
  }
  return out;
}

// --- the decoder ---

std::int64_t RemoteIdCounters::rejected_total() const {
  std::int64_t total = 0;
  for (const std::int64_t n : rejected) total += n;
  return total;
}

RemoteIdDecoder::RemoteIdDecoder(OnReport on_report, OnReject on_reject, std::size_t max_drones)
    : on_report_(std::move(on_report)), on_reject_(std::move(on_reject)), max_drones_(max_drones) {}

void RemoteIdDecoder::Reject(const RemoteIdError& error) {
  std::int64_t& n = counters_.rejected[static_cast<std::size_t>(error.reason)];
  ++n;
  if (on_reject_) on_reject_(error, n);
}

void RemoteIdDecoder::Feed(std::span<const std::uint8_t> bytes, StampNs received_ns) {
  ++counters_.datagrams;
  auto parsed = ParseRemoteIdDatagram(bytes);
  if (const auto* e = std::get_if<RemoteIdError>(&parsed)) {
    Reject(*e);
    return;
  }
  const RemoteIdDatagram& d = std::get<RemoteIdDatagram>(parsed);
  std::vector<const RemoteIdMessage*> good;
  for (const auto& m : d.messages) {
    if (const auto* e = std::get_if<RemoteIdError>(&m)) {
      Reject(*e);
    } else {
      good.push_back(&std::get<RemoteIdMessage>(m));
    }
  }
  if (d.packed) ++counters_.packs;
  if (good.empty()) return;

  std::uint64_t key = 0;
  for (const std::uint8_t b : d.mac) key = (key << 8) | b;
  auto it = drones_.find(key);
  if (it == drones_.end()) {
    if (drones_.size() >= max_drones_) {
      Reject({RemoteIdReject::kDroneLimit, "new drone " + RemoteIdMacText(d.mac) + ": already " +
                                               std::to_string(drones_.size()) + " drones"});
      return;
    }
    it = drones_.emplace(key, Drone{}).first;
  }
  Drone& drone = it->second;
  drone.heard_ns = received_ns;
  counters_.messages += static_cast<std::int64_t>(good.size());
  const RemoteIdMessage* location = nullptr;
  for (const RemoteIdMessage* m : good) {
    counters_.fields_dropped += static_cast<std::int64_t>(m->dropped_fields.size());
    if (m->type == RemoteIdMessageType::kLocation) {
      location = m;  // after the rest (a pack has at most one)
    } else {
      Apply(drone, *m);
    }
  }
  if (location == nullptr) return;
  ++counters_.locations;
  if (!std::get<RemoteIdLocation>(location->body).latitude_deg) {
    Reject({RemoteIdReject::kNoPosition,
            "Location from " + RemoteIdMacText(d.mac) + ": latitude and longitude 0 (unknown)"});
    return;
  }
  Report(d.mac, d.rssi_dbm, drone, *location, received_ns);
}

void RemoteIdDecoder::Apply(Drone& drone, const RemoteIdMessage& m) {
  switch (m.type) {
    case RemoteIdMessageType::kBasicId: {
      ++counters_.basic_ids;
      const auto& b = std::get<RemoteIdBasicId>(m.body);
      auto same = std::find_if(drone.basic_ids.begin(), drone.basic_ids.end(),
                               [&](const RemoteIdBasicId& x) { return x.id_type == b.id_type; });
      if (same != drone.basic_ids.end()) {
        *same = b;
      } else {
        drone.basic_ids.push_back(b);  // at most 16: one per 4-bit ID type
      }
      break;
    }
    case RemoteIdMessageType::kSelfId:
      ++counters_.self_ids;
      drone.self_id = std::get<RemoteIdSelfId>(m.body);
      break;
    case RemoteIdMessageType::kSystem:
      ++counters_.systems;
      drone.system = std::get<RemoteIdSystem>(m.body);
      break;
    case RemoteIdMessageType::kOperatorId:
      ++counters_.operator_ids;
      drone.operator_id = std::get<RemoteIdOperatorId>(m.body).operator_id;
      break;
    case RemoteIdMessageType::kAuthentication:
      ++counters_.ignored;
      break;
    case RemoteIdMessageType::kLocation:
    case RemoteIdMessageType::kMessagePack:
      break;
  }
}

namespace {
// Which Basic ID names the drone: the most lasting ID type first.
int IdPreference(RemoteIdIdType t) {
  switch (t) {
    case RemoteIdIdType::kSerialNumber:
      return 0;
    case RemoteIdIdType::kCaaRegistration:
      return 1;
    case RemoteIdIdType::kUtmAssignedUuid:
      return 2;
    case RemoteIdIdType::kSpecificSessionId:
      return 3;
    case RemoteIdIdType::kNone:
      return 5;
  }
  return 4;  // reserved
}
}  // namespace

void RemoteIdDecoder::Report(const RemoteIdMac& mac, std::int8_t rssi_dbm, const Drone& drone,
                             const RemoteIdMessage& location, StampNs received_ns) {
  RemoteIdReport r;
  r.mac = mac;
  r.mac_text = RemoteIdMacText(mac);
  const RemoteIdBasicId* best = nullptr;
  for (const auto& b : drone.basic_ids) {
    if (b.uas_id.empty()) continue;
    if (best == nullptr || IdPreference(b.id_type) < IdPreference(best->id_type)) best = &b;
  }
  if (best != nullptr) {
    r.uas_id = RemoteIdUasIdText(*best);
    r.id_type = static_cast<int>(best->id_type);
    r.ua_type = static_cast<int>(best->ua_type);
  }
  r.basic_ids = drone.basic_ids;
  r.rssi_dbm = rssi_dbm;
  r.location = std::get<RemoteIdLocation>(location.body);
  r.protocol_version = location.protocol_version;
  r.system = drone.system;
  r.operator_id = drone.operator_id;
  r.self_id = drone.self_id;
  r.received_ns = received_ns;
  ++counters_.reports;
  if (on_report_) on_report_(r);
}

void RemoteIdDecoder::Expire(StampNs older_than_ns) {
  for (auto it = drones_.begin(); it != drones_.end();) {
    if (it->second.heard_ns < older_than_ns) {
      it = drones_.erase(it);
      ++counters_.drones_expired;
    } else {
      ++it;
    }
  }
}

}  // namespace wellclear::feeds
