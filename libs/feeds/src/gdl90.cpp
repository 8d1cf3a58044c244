#include "wellclear/feeds/gdl90.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "wellclear/core/format.hpp"

namespace wellclear::feeds {
namespace {

// Message lengths with the id byte, without the FCS: Tables 3, 6, 7, 16.
constexpr std::size_t kHeartbeatLength = 7;
constexpr std::size_t kReportLength = 28;
constexpr std::size_t kGeoAltitudeLength = 5;
constexpr std::size_t kFcsLength = 2;

// §3.5.1.3: 24-bit semicircles, 180 / 2^23 degrees per unit.
constexpr double kDegreesPerSemicircleUnit = 180.0 / 8388608.0;
constexpr std::int32_t kLatitudeLimit = 0x400000;  // 90°

// The table of §2.2.3's crcInit(), built at compile time.
constexpr std::array<std::uint16_t, 256> MakeCrcTable() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i << 8;
    for (int bit = 0; bit < 8; ++bit) crc = ((crc << 1) ^ ((crc & 0x8000) ? 0x1021 : 0)) & 0xFFFF;
    table[i] = static_cast<std::uint16_t>(crc);
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = MakeCrcTable();

std::string Hex(unsigned value, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*X", digits, value);
  return text;
}

// Ids that pass the FCS and are dropped without being decoded: the rest of
// Table 2, and the extensions Stratux sends among them ('S' status,
// ForeFlight 0x65, Stratux heartbeat 0xCC).
bool IsIgnoredId(std::uint8_t id) {
  switch (id) {
    case static_cast<std::uint8_t>(Gdl90Id::kInitialization):
    case static_cast<std::uint8_t>(Gdl90Id::kUplinkData):
    case static_cast<std::uint8_t>(Gdl90Id::kHeightAboveTerrain):
    case static_cast<std::uint8_t>(Gdl90Id::kBasicReport):
    case static_cast<std::uint8_t>(Gdl90Id::kLongReport):
    case 0x53:
    case 0x65:
    case 0xCC:
      return true;
    default:
      return false;
  }
}

std::int32_t SignExtend(std::uint32_t value, int bits) {
  const std::uint32_t sign = 1u << (bits - 1);
  return static_cast<std::int32_t>((value ^ sign) - sign);
}

Gdl90Heartbeat DecodeHeartbeat(std::span<const std::uint8_t> m) {
  Gdl90Heartbeat h;
  const std::uint8_t s1 = m[1], s2 = m[2];
  h.gps_position_valid = (s1 & 0x80) != 0;
  h.maintenance_required = (s1 & 0x40) != 0;
  h.ident = (s1 & 0x20) != 0;
  h.address_type_talkback = (s1 & 0x10) != 0;
  h.gps_battery_low = (s1 & 0x08) != 0;
  h.ratcs = (s1 & 0x04) != 0;
  h.uat_initialized = (s1 & 0x01) != 0;
  h.csa_requested = (s2 & 0x40) != 0;
  h.csa_not_available = (s2 & 0x20) != 0;
  h.utc_ok = (s2 & 0x01) != 0;
  // §3.1.3: bit 16 in status byte 2 bit 7, bits 15–0 least significant byte first.
  h.seconds_since_midnight =
      (static_cast<std::uint32_t>(s2 >> 7) << 16) | (static_cast<std::uint32_t>(m[4]) << 8) | m[3];
  h.uplink_count = m[5] >> 3;                        // §3.1.4 a)
  h.basic_long_count = ((m[5] & 0x03) << 8) | m[6];  // §3.1.4 c)
  return h;
}

// §3.5.1; `m` is the whole 28-byte message, id at m[0].
std::variant<Gdl90Traffic, Gdl90Error> DecodeReport(std::span<const std::uint8_t> m) {
  Gdl90Traffic t;
  t.alert_status = m[1] >> 4;
  t.address_type = m[1] & 0x0F;
  t.address = (static_cast<std::uint32_t>(m[2]) << 16) | (m[3] << 8) | m[4];
  const std::uint32_t lat_raw = (static_cast<std::uint32_t>(m[5]) << 16) | (m[6] << 8) | m[7];
  const std::uint32_t lon_raw = (static_cast<std::uint32_t>(m[8]) << 16) | (m[9] << 8) | m[10];
  const std::int32_t lat = SignExtend(lat_raw, 24), lon = SignExtend(lon_raw, 24);
  if (lat > kLatitudeLimit || lat < -kLatitudeLimit) {
    return Gdl90Error{Gdl90Reject::kPosition, "latitude " + Hex(lat_raw, 6) + " (" +
                                                  FormatNumber(lat * kDegreesPerSemicircleUnit) +
                                                  " deg): beyond +-90"};
  }
  if (lat != 0 || lon != 0) {  // §3.5.1.3: 0, 0 (and NIC 0) = no valid position
    t.latitude_deg = lat * kDegreesPerSemicircleUnit;
    t.longitude_deg = lon * kDegreesPerSemicircleUnit;
  }
  const unsigned altitude = (static_cast<unsigned>(m[11]) << 4) | (m[12] >> 4);  // "ddd"
  if (altitude != 0xFFF) t.pressure_altitude_ft = altitude * 25.0 - 1000.0;      // §3.5.1.4
  const unsigned misc = m[12] & 0x0F;                                            // §3.5.1.5
  t.track_type = static_cast<Gdl90TrackType>(misc & 0x03);
  t.extrapolated = (misc & 0x04) != 0;
  t.airborne = (misc & 0x08) != 0;
  t.nic = m[13] >> 4;  // §3.5.1.6
  t.nacp = m[13] & 0x0F;
  const unsigned speed = (static_cast<unsigned>(m[14]) << 4) | (m[15] >> 4);  // "hhh", §3.5.1.7
  if (speed != 0xFFF) t.horizontal_velocity_kt = speed;
  const unsigned vertical = ((m[15] & 0x0Fu) << 8) | m[16];  // "vvv", §3.5.1.8
  // Codes in use: 0x000–0x1FE (climb) and 0xE02–0xFFF (descent); 0x800 = none.
  if (vertical <= 0x1FE || vertical >= 0xE02) {
    t.vertical_velocity_fpm = SignExtend(vertical, 12) * 64.0;
  }
  if (t.track_type != Gdl90TrackType::kInvalid) t.track_deg = m[17] * (360.0 / 256.0);  // §3.5.1.9
  t.emitter_category = m[18];  // §3.5.1.10
  // §3.5.1.11: 8 characters, trailing spaces as padding. '-' stands for an
  // unavailable character (SW Mod C and earlier). NULs are taken as padding
  // too, as some receivers send them.
  std::string_view callsign(reinterpret_cast<const char*>(m.data() + 19), 8);
  while (!callsign.empty() && (callsign.back() == ' ' || callsign.back() == '\0')) {
    callsign.remove_suffix(1);
  }
  const bool valid = std::all_of(callsign.begin(), callsign.end(), [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || c == ' ' || c == '-';
  });
  if (valid) {
    t.callsign.assign(callsign);
  } else {
    t.callsign_dropped = true;
  }
  t.emergency_code = m[27] >> 4;  // §3.5.1.12; the low nibble "x" is spare
  return t;
}

Gdl90GeoAltitude DecodeGeoAltitude(std::span<const std::uint8_t> m) {
  Gdl90GeoAltitude g;
  g.altitude_ft = SignExtend((static_cast<std::uint32_t>(m[1]) << 8) | m[2], 16) * 5.0;
  const unsigned metrics = (static_cast<unsigned>(m[3]) << 8) | m[4];
  g.vertical_warning = (metrics & 0x8000) != 0;
  const unsigned vfom = metrics & 0x7FFF;
  if (vfom != 0x7FFF) g.vfom_m = vfom;
  return g;
}

Gdl90Error WrongLength(std::uint8_t id, std::size_t got, std::size_t want) {
  return {Gdl90Reject::kLength, "message id " + std::to_string(id) + " of " + std::to_string(got) +
                                    " bytes: must be " + std::to_string(want)};
}

}  // namespace

const char* Gdl90RejectName(Gdl90Reject reason) {
  switch (reason) {
    case Gdl90Reject::kOversize:
      return "oversize";
    case Gdl90Reject::kEscape:
      return "escape";
    case Gdl90Reject::kTooShort:
      return "too_short";
    case Gdl90Reject::kCrc:
      return "crc";
    case Gdl90Reject::kUnknownId:
      return "unknown_id";
    case Gdl90Reject::kLength:
      return "length";
    case Gdl90Reject::kNoPosition:
      return "no_position";
    case Gdl90Reject::kPosition:
      return "position";
    case Gdl90Reject::kOwnshipShadow:
      return "ownship_shadow";
  }
  return "unknown";
}

std::uint16_t Gdl90Crc(std::span<const std::uint8_t> bytes) {
  // §2.2.3 crcCompute(), with its 16-bit int made explicit.
  std::uint16_t crc = 0;
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(kCrcTable[crc >> 8] ^ (crc << 8) ^ b);
  }
  return crc;
}

std::variant<Gdl90Message, Gdl90Error> DecodeGdl90Message(std::span<const std::uint8_t> m) {
  if (m.empty()) return Gdl90Error{Gdl90Reject::kTooShort, "empty message"};
  Gdl90Message message;
  message.id = m[0];
  auto expect = [&](std::size_t want) -> std::optional<Gdl90Error> {
    if (m.size() == want) return std::nullopt;
    return WrongLength(message.id, m.size(), want);
  };
  switch (message.id) {
    case static_cast<std::uint8_t>(Gdl90Id::kHeartbeat):
      if (auto e = expect(kHeartbeatLength)) return *e;
      message.body = DecodeHeartbeat(m);
      return message;
    case static_cast<std::uint8_t>(Gdl90Id::kOwnshipReport):
    case static_cast<std::uint8_t>(Gdl90Id::kTrafficReport): {
      if (auto e = expect(kReportLength)) return *e;
      auto report = DecodeReport(m);
      if (auto* e = std::get_if<Gdl90Error>(&report)) return *e;
      message.body = std::get<Gdl90Traffic>(std::move(report));
      return message;
    }
    case static_cast<std::uint8_t>(Gdl90Id::kOwnshipGeometricAltitude):
      if (auto e = expect(kGeoAltitudeLength)) return *e;
      message.body = DecodeGeoAltitude(m);
      return message;
    default:
      if (IsIgnoredId(message.id)) return message;
      return Gdl90Error{Gdl90Reject::kUnknownId,
                        "message id " + std::to_string(message.id) + ": not in Table 2"};
  }
}

std::variant<Gdl90Message, Gdl90Error> ParseGdl90Frame(std::span<const std::uint8_t> frame) {
  if (frame.size() > kGdl90MaxFrame) {
    return Gdl90Error{
        Gdl90Reject::kOversize,
        "frame of more than " + std::to_string(kGdl90MaxFrame) + " bytes between flags"};
  }
  // §2.2.1 reception step 3: drop each control-escape, XOR the next byte.
  std::array<std::uint8_t, kGdl90MaxFrame> clear{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    std::uint8_t b = frame[i];
    if (b == kGdl90ControlEscape) {
      if (i + 1 == frame.size()) {
        return Gdl90Error{Gdl90Reject::kEscape, "control-escape 0x7D last before the flag"};
      }
      b = frame[++i] ^ kGdl90EscapeXor;
      if (b != kGdl90Flag && b != kGdl90ControlEscape) {
        return Gdl90Error{Gdl90Reject::kEscape,
                          "0x7D followed by " + Hex(frame[i], 2) + ": must be 0x5D or 0x5E"};
      }
    }
    clear[n++] = b;
  }
  if (n < 1 + kFcsLength) {
    return Gdl90Error{Gdl90Reject::kTooShort,
                      "frame of " + std::to_string(n) + " bytes: needs an id and a 2-byte FCS"};
  }
  // Step 4: the FCS over id and data, sent least significant byte first.
  const std::span<const std::uint8_t> message(clear.data(), n - kFcsLength);
  const std::uint16_t sent = static_cast<std::uint16_t>(clear[n - 2] | (clear[n - 1] << 8));
  const std::uint16_t computed = Gdl90Crc(message);
  if (sent != computed) {
    return Gdl90Error{Gdl90Reject::kCrc, "FCS " + Hex(sent, 4) + " of message id " +
                                             std::to_string(clear[0]) + ": computed " +
                                             Hex(computed, 4)};
  }
  return DecodeGdl90Message(message);
}

void Gdl90Deframer::Feed(std::span<const std::uint8_t> bytes,
                         const std::function<void(std::span<const std::uint8_t>)>& on_frame) {
  while (!bytes.empty()) {
    const auto flag = std::find(bytes.begin(), bytes.end(), kGdl90Flag);
    const auto piece = bytes.first(static_cast<std::size_t>(flag - bytes.begin()));
    if (!synced_) {
      skipped_bytes_ += static_cast<std::int64_t>(piece.size());
    } else if (!skipping_) {
      const std::size_t room = max_frame_ + 1 - std::min(partial_.size(), max_frame_ + 1);
      const auto kept = piece.first(std::min(room, piece.size()));
      partial_.insert(partial_.end(), kept.begin(), kept.end());
      if (partial_.size() > max_frame_) {
        // Too long already: report what we have (refused as oversize) and
        // drop the rest of the frame.
        on_frame(partial_);
        partial_.clear();
        skipping_ = true;
      }
    }
    if (flag == bytes.end()) return;
    if (synced_ && !skipping_ && !partial_.empty()) on_frame(partial_);
    partial_.clear();
    synced_ = true;
    skipping_ = false;
    bytes = bytes.subspan(piece.size() + 1);
  }
}

void Gdl90Deframer::Restart() {
  partial_.clear();
  synced_ = false;
  skipping_ = false;
}

StampNs Gdl90TimeOfDayToStampNs(std::uint32_t seconds_since_midnight, StampNs near_ns) {
  return StampFromTimeOfDay(seconds_since_midnight, near_ns);
}

std::string Gdl90TargetId(std::uint8_t address_type, std::uint32_t address) {
  const bool icao = address_type == static_cast<std::uint8_t>(Gdl90AddressType::kAdsbIcao) ||
                    address_type == static_cast<std::uint8_t>(Gdl90AddressType::kTisbIcao);
  return icao ? IcaoHex(address) : "~" + IcaoHex(address);
}

AircraftReport ToAircraftReport(const Gdl90Traffic& t, StampNs received_ns) {
  AircraftReport r;
  r.icao = Gdl90TargetId(t.address_type, t.address);
  r.callsign = t.callsign;
  r.latitude_deg = t.latitude_deg.value_or(0.0);
  r.longitude_deg = t.longitude_deg.value_or(0.0);
  r.position_ns = received_ns;
  r.altitude_ft = t.pressure_altitude_ft;
  // GDL 90 §3.5.1.10 Table 11 numbers the DO-260B sets A, B, C in eights.
  r.category =
      CategoryOfEmitter(static_cast<char>('A' + t.emitter_category / 8), t.emitter_category % 8);
  const bool true_direction =
      t.track_type == Gdl90TrackType::kTrueTrack || t.track_type == Gdl90TrackType::kTrueHeading;
  if (t.horizontal_velocity_kt && t.track_deg && true_direction) {
    r.ground_speed_kt = t.horizontal_velocity_kt;
    r.track_deg = t.track_deg;
    r.vertical_rate_fpm = t.vertical_velocity_fpm;
    r.velocity_ns = received_ns;
  }
  r.on_ground = !t.airborne;
  // §3.5.1.6 Table 10: the DO-260B NIC and NACp categories, 0 = unknown.
  r.nic = t.nic;
  r.nac_p = t.nacp;
  return r;
}

std::int64_t Gdl90Counters::rejected_total() const {
  std::int64_t total = 0;
  for (const std::int64_t n : rejected) total += n;
  return total;
}

Gdl90Decoder::Gdl90Decoder(OnReport on_report, OnReject on_reject)
    : on_report_(std::move(on_report)), on_reject_(std::move(on_reject)) {}

void Gdl90Decoder::Feed(std::span<const std::uint8_t> bytes, StampNs received_ns) {
  ++counters_.datagrams;
  deframer_.Feed(bytes, [&](std::span<const std::uint8_t> frame) { OnFrame(frame, received_ns); });
  counters_.skipped_bytes = deframer_.skipped_bytes();
}

void Gdl90Decoder::Feed(std::string_view bytes, StampNs received_ns) {
  Feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), received_ns);
}

void Gdl90Decoder::Reject(const Gdl90Error& error) {
  std::int64_t& n = counters_.rejected[static_cast<std::size_t>(error.reason)];
  ++n;
  if (on_reject_) on_reject_(error, n);
}

void Gdl90Decoder::OnFrame(std::span<const std::uint8_t> frame, StampNs received_ns) {
  ++counters_.frames;
  auto parsed = ParseGdl90Frame(frame);
  if (const auto* error = std::get_if<Gdl90Error>(&parsed)) {
    Reject(*error);
    return;
  }
  ++counters_.messages;
  Gdl90Message& m = std::get<Gdl90Message>(parsed);
  if (auto* h = std::get_if<Gdl90Heartbeat>(&m.body)) {
    ++counters_.heartbeats;
    heartbeat_ = *h;
    heartbeat_ns_ = received_ns;
  } else if (auto* g = std::get_if<Gdl90GeoAltitude>(&m.body)) {
    ++counters_.geo_altitudes;
    geo_altitude_ = *g;
    geo_altitude_ns_ = received_ns;
  } else if (auto* t = std::get_if<Gdl90Traffic>(&m.body)) {
    if (m.id == static_cast<std::uint8_t>(Gdl90Id::kOwnshipReport)) {
      ++counters_.ownship_reports;
      ownship_ = std::move(*t);
      ownship_ns_ = received_ns;
    } else {
      OnTraffic(*t, received_ns);
    }
  } else {
    ++counters_.ignored;
  }
}

void Gdl90Decoder::OnTraffic(const Gdl90Traffic& t, StampNs received_ns) {
  ++counters_.traffic_reports;
  if (t.callsign_dropped) ++counters_.callsigns_dropped;
  const std::string id = Gdl90TargetId(t.address_type, t.address);
  if (!t.latitude_deg) {
    Reject({Gdl90Reject::kNoPosition, "traffic " + id + ": latitude and longitude 0 (no fix)"});
    return;
  }
  // §3.5.1.2 warns of an ownship "shadow": a TIS-B (or ADS-R) target of the
  // receiver's own aircraft. Only an ICAO ownship address can be matched.
  if (ownship_ &&
      ownship_->address_type == static_cast<std::uint8_t>(Gdl90AddressType::kAdsbIcao) &&
      ownship_->address != 0 && Gdl90TargetId(0, ownship_->address) == id) {
    Reject({Gdl90Reject::kOwnshipShadow, "traffic " + id + ": the ownship's own address"});
    return;
  }
  ++counters_.reports;
  if (on_report_) on_report_(ToAircraftReport(t, received_ns));
}

}  // namespace wellclear::feeds
