#include "wellclear/feeds/asterix.hpp"

#include <cstdio>
#include <utility>

#include "asterix_items.hpp"

#include "wellclear/core/format.hpp"

namespace wellclear::feeds {
namespace asterix_detail {

std::string Hex(unsigned value, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*X", digits, value);
  return text;
}

namespace {

AsterixError Overrun(const AsterixItemSpec& spec, std::size_t want, std::size_t have) {
  return {AsterixReject::kItemOverrun, std::string(spec.name) + " of " + std::to_string(want) +
                                           " bytes: only " + std::to_string(have) +
                                           " left in the block"};
}

// [048] 240: ICAO Annex 10 Vol IV Table 3-9 six-bit characters.
char IcaoChar(unsigned code) {
  if (code >= 1 && code <= 26) return static_cast<char>('A' + code - 1);
  if (code == 32) return ' ';
  if (code >= 48 && code <= 57) return static_cast<char>('0' + code - 48);
  return '\0';
}

}  // namespace

// [P1 items] compound: a primary subfield of FX-extended octets, bit 8 of
// the first octet for the first subitem, then the subitems present in order.
std::variant<std::size_t, AsterixError> WalkCompound(const AsterixItemSpec& spec, Bytes bytes,
                                                     std::span<Bytes> subitems) {
  const auto primary = FxChain(bytes);
  if (!primary) {
    return AsterixError{AsterixReject::kItemOverrun,
                        std::string(spec.name) + ": primary subfield runs past the block"};
  }
  std::size_t length = *primary;
  for (std::size_t octet = 0; octet < *primary; ++octet) {
    for (int bit = 0; bit < kBitsPerFspecOctet; ++bit) {
      if ((bytes[octet] & (0x80 >> bit)) == 0) continue;
      const std::size_t index = octet * kBitsPerFspecOctet + static_cast<std::size_t>(bit);
      if (index >= spec.subitems.size() || spec.subitems[index].item_class == Class::kSpare) {
        return AsterixError{AsterixReject::kUndefinedItem,
                            std::string(spec.name) + ": subfield " + std::to_string(index + 1) +
                                " (primary octet " + Hex(bytes[octet], 2) + ") is not defined"};
      }
      auto sub = AsterixItemLength(spec.subitems[index], bytes.subspan(length));
      if (auto* e = std::get_if<AsterixError>(&sub)) return *e;
      const std::size_t n = std::get<std::size_t>(sub);
      if (index < subitems.size()) subitems[index] = bytes.subspan(length, n);
      length += n;
    }
  }
  return length;
}

std::optional<std::string> DecodeCallsign(Bytes six) {
  const std::uint64_t bits = (static_cast<std::uint64_t>(Be(six, 0, 3)) << 24) | Be(six, 3, 3);
  std::array<unsigned, 8> codes{};
  for (int i = 0; i < 8; ++i) codes[static_cast<std::size_t>(i)] = (bits >> (42 - 6 * i)) & 0x3F;
  std::size_t end = codes.size();
  while (end > 0 && (codes[end - 1] == 32 || codes[end - 1] == 0)) --end;
  std::string text;
  for (std::size_t i = 0; i < end; ++i) {
    const char c = IcaoChar(codes[i]);
    if (c == '\0') return std::nullopt;
    text.push_back(c);
  }
  return text;
}

std::optional<double> TimeOfDay(Bytes b) {
  const double t = Be(b, 0, 3) * kSecondsPerTimeUnit;
  if (t >= kSecondsPerDay) return std::nullopt;
  return t;
}

AsterixError TimeError(std::string_view item, Bytes b) {
  return {AsterixReject::kValue, std::string(item) + " time of day " + Hex(Be(b, 0, 3), 6) + " (" +
                                     FormatNumber(Be(b, 0, 3) * kSecondsPerTimeUnit) +
                                     " s): must be below 86400 s"};
}

}  // namespace asterix_detail

namespace {

using namespace asterix_detail;

// [048] 130: SRL SRR SAM PRL PAM RPD APD, one byte each.
constexpr std::array<AsterixItemSpec, 7> k048_130 = {
    Fixed("I048/130/SRL", 1), Fixed("I048/130/SRR", 1), Fixed("I048/130/SAM", 1),
    Fixed("I048/130/PRL", 1), Fixed("I048/130/PAM", 1), Fixed("I048/130/RPD", 1),
    Fixed("I048/130/APD", 1)};
// [048] 120: CAL (D, spare 5, CAL 10 bits), RDS (repetitive 1 of DOP AMB FRQ, 16 bits each).
constexpr std::array<AsterixItemSpec, 2> k048_120 = {Fixed("I048/120/CAL", 2),
                                                     Of("I048/120/RDS", Class::kRepetitive, 6)};

// [048] "uap", FRN 1..28, with each item's length class from its definition.
constexpr std::array<AsterixItemSpec, 28> kUap048 = {
    Fixed("I048/010", 2),                         // 1: SAC, SIC
    Fixed("I048/140", 3),                         // 2: time of day, 24 bits
    Of("I048/020", Class::kExtended),             // 3: target report descriptor
    Fixed("I048/040", 4),                         // 4: RHO, THETA
    Fixed("I048/070", 2),                         // 5: Mode-3/A
    Fixed("I048/090", 2),                         // 6: flight level
    {"I048/130", Class::kCompound, 0, k048_130},  // 7: radar plot characteristics
    Fixed("I048/220", 3),                         // 8: aircraft address
    Fixed("I048/240", 6),                         // 9: aircraft identification, 48 bits
    Of("I048/250", Class::kRepetitive, 8),        // 10: BDS register data, 56 + 4 + 4 bits each
    Fixed("I048/161", 2),                         // 11: track number
    Fixed("I048/042", 4),                         // 12: calculated position, X, Y
    Fixed("I048/200", 4),                         // 13: GSP, HDG
    Of("I048/170", Class::kExtended),             // 14: track status
    Fixed("I048/210", 4),                         // 15: track quality
    Of("I048/030", Class::kRepetitiveFx, 1),      // 16: warning/error conditions ("repetitive fx")
    Fixed("I048/080", 2),                         // 17: Mode-3/A confidence
    Fixed("I048/100", 4),                         // 18: Mode-C code and confidence
    Fixed("I048/110", 2),                         // 19: 3D height
    {"I048/120", Class::kCompound, 0, k048_120},  // 20: radial Doppler speed
    Fixed("I048/230", 2),                         // 21: communications/ACAS capability
    Fixed("I048/260", 7),                         // 22: ACAS resolution advisory, 56 bits
    Fixed("I048/055", 1),                         // 23: Mode-1 code
    Fixed("I048/050", 2),                         // 24: Mode-2 code
    Fixed("I048/065", 1),                         // 25: Mode-1 confidence
    Fixed("I048/060", 2),                         // 26: Mode-2 confidence
    Of("I048/SP", Class::kExplicit),              // 27: special purpose field
    Of("I048/RE", Class::kExplicit),              // 28: reserved expansion field
};

// [034] 050: COM, -, -, PSR, SSR, MDS (16 bits); 060: the same with MDS of 8 bits.
constexpr std::array<AsterixItemSpec, 6> k034_050 = {
    Fixed("I034/050/COM", 1), kSpare, kSpare, Fixed("I034/050/PSR", 1), Fixed("I034/050/SSR", 1),
    Fixed("I034/050/MDS", 2)};
constexpr std::array<AsterixItemSpec, 6> k034_060 = {
    Fixed("I034/060/COM", 1), kSpare, kSpare, Fixed("I034/060/PSR", 1), Fixed("I034/060/SSR", 1),
    Fixed("I034/060/MDS", 1)};

// [034] "uap", FRN 1..14. Note RE before SP, unlike CAT048.
constexpr std::array<AsterixItemSpec, 14> kUap034 = {
    Fixed("I034/010", 2),                         // 1: SAC, SIC
    Fixed("I034/000", 1),                         // 2: message type
    Fixed("I034/030", 3),                         // 3: time of day
    Fixed("I034/020", 1),                         // 4: sector number
    Fixed("I034/041", 2),                         // 5: antenna rotation period
    {"I034/050", Class::kCompound, 0, k034_050},  // 6: system configuration and status
    {"I034/060", Class::kCompound, 0, k034_060},  // 7: system processing mode
    Of("I034/070", Class::kRepetitive, 2),        // 8: message count values, TYP 5 + COUNT 11
    Fixed("I034/100", 8),                         // 9: generic polar window
    Fixed("I034/110", 1),                         // 10: data filter
    Fixed("I034/120", 8),                         // 11: 3D position of data source, 16 + 24 + 24
    Fixed("I034/090", 2),                         // 12: collimation error
    Of("I034/RE", Class::kExplicit),              // 13: reserved expansion field
    Of("I034/SP", Class::kExplicit),              // 14: special purpose field
};

// FRNs (1-based) of the items decoded.
enum Frn048 : int {
  k048_010 = 1,
  k048_140 = 2,
  k048_020 = 3,
  k048_040 = 4,
  k048_070 = 5,
  k048_090 = 6,
  k048_220 = 8,
  k048_240 = 9,
  k048_161 = 11,
  k048_200 = 13,
};
enum Frn034 : int {
  k034_010 = 1,
  k034_000 = 2,
  k034_030 = 3,
  k034_020 = 4,
  k034_041 = 5,
  k034_120 = 11,
};
AsterixTargetDescriptor DecodeDescriptor(Bytes b) {
  AsterixTargetDescriptor d;
  d.type = static_cast<AsterixTargetType>(b[0] >> 5);
  d.simulated = (b[0] & 0x10) != 0;
  d.rdp_chain_2 = (b[0] & 0x08) != 0;
  d.spi = (b[0] & 0x04) != 0;
  d.field_monitor = (b[0] & 0x02) != 0;
  d.octets = static_cast<int>(b.size());
  if (b.size() >= 2) {  // first extension
    d.test = (b[1] & 0x80) != 0;
    d.extended_range = (b[1] & 0x40) != 0;
    d.x_pulse = (b[1] & 0x20) != 0;
    d.military_emergency = (b[1] & 0x10) != 0;
    d.military_identification = (b[1] & 0x08) != 0;
    d.foe_fri = (b[1] >> 1) & 0x03;
  }
  return d;
}

std::variant<AsterixPlot, AsterixError> Decode048(const Items& item, const Present& present) {
  AsterixPlot p;
  if (!present[k048_010]) {
    return AsterixError{AsterixReject::kMissingItem, "CAT048 record without I048/010"};
  }
  p.sac = item[k048_010][0];
  p.sic = item[k048_010][1];
  if (present[k048_140]) {
    p.time_of_day_s = TimeOfDay(item[k048_140]);
    if (!p.time_of_day_s) return TimeError("I048/140", item[k048_140]);
  }
  if (present[k048_020]) p.descriptor = DecodeDescriptor(item[k048_020]);
  if (present[k048_040]) {
    const Bytes b = item[k048_040];
    p.rho_nm = Be(b, 0, 2) / 256.0;
    p.theta_deg = Be(b, 2, 2) * kDegreesPer16;
  }
  if (present[k048_070]) {
    const std::uint32_t v = Be(item[k048_070], 0, 2);
    p.mode3a = AsterixMode3A{static_cast<std::uint16_t>(v & 0x0FFF), (v & 0x8000) != 0,
                             (v & 0x4000) != 0, (v & 0x2000) != 0};
  }
  if (present[k048_090]) {
    const std::uint32_t v = Be(item[k048_090], 0, 2);
    p.flight_level =
        AsterixFlightLevel{SignExtend(v & 0x3FFF, 14) / 4.0, (v & 0x8000) != 0, (v & 0x4000) != 0};
  }
  if (present[k048_220]) p.address = Be(item[k048_220], 0, 3);
  if (present[k048_240]) {
    if (auto callsign = DecodeCallsign(item[k048_240])) {
      p.callsign = std::move(*callsign);
    } else {
      p.callsign_dropped = true;
    }
  }
  if (present[k048_161])
    p.track_number = static_cast<std::uint16_t>(Be(item[k048_161], 0, 2) & 0x0FFF);
  if (present[k048_200]) {
    const Bytes b = item[k048_200];
    p.ground_speed_kt = Be(b, 0, 2) / 16384.0 * kSecondsPerHour;  // 2^-14 NM/s
    p.heading_deg = Be(b, 2, 2) * kDegreesPer16;
  }
  p.items_skipped =
      SkippedItems(present, FrnMask({k048_010, k048_140, k048_020, k048_040, k048_070, k048_090,
                                     k048_220, k048_240, k048_161, k048_200}));
  return p;
}

std::variant<AsterixServiceMessage, AsterixError> Decode034(const Items& item,
                                                            const Present& present) {
  AsterixServiceMessage m;
  if (!present[k034_010] || !present[k034_000]) {
    return AsterixError{
        AsterixReject::kMissingItem,
        std::string("CAT034 record without ") + (present[k034_010] ? "I034/000" : "I034/010")};
  }
  m.sac = item[k034_010][0];
  m.sic = item[k034_010][1];
  m.type = item[k034_000][0];
  if (present[k034_030]) {
    m.time_of_day_s = TimeOfDay(item[k034_030]);
    if (!m.time_of_day_s) return TimeError("I034/030", item[k034_030]);
  }
  if (present[k034_020]) m.sector_deg = item[k034_020][0] * (360.0 / 256.0);
  if (present[k034_041]) m.rotation_period_s = Be(item[k034_041], 0, 2) * kSecondsPerTimeUnit;
  if (present[k034_120]) {
    const Bytes b = item[k034_120];
    constexpr double kDegreesPer24 = 180.0 / 8388608.0;
    m.source_height_m = SignExtend(Be(b, 0, 2), 16);
    m.source_latitude_deg = SignExtend(Be(b, 2, 3), 24) * kDegreesPer24;
    m.source_longitude_deg = SignExtend(Be(b, 5, 3), 24) * kDegreesPer24;
  }
  m.items_skipped =
      SkippedItems(present, FrnMask({k034_010, k034_000, k034_030, k034_020, k034_041, k034_120}));
  return m;
}

// One record at the start of `bytes` [P1 record]: its FSPEC, then each item
// present by its UAP length class. Returns the record's length.
std::variant<std::size_t, AsterixError> WalkRecord(std::span<const AsterixItemSpec> uap,
                                                   Bytes bytes, Items& item, Present& present) {
  present.fill(false);
  const auto fspec = FxChain(bytes);
  const std::size_t max_octets = (uap.size() + kBitsPerFspecOctet - 1) / kBitsPerFspecOctet;
  if (!fspec) {
    return AsterixError{
        AsterixReject::kFspecOverrun,
        "FSPEC of " + std::to_string(bytes.size()) + " octets with FX set runs past the block"};
  }
  if (*fspec > max_octets) {
    return AsterixError{AsterixReject::kFspecOverrun,
                        "FSPEC of " + std::to_string(*fspec) + " octets: the UAP has " +
                            std::to_string(uap.size()) + " items, at most " +
                            std::to_string(max_octets) + " octets"};
  }
  std::size_t at = *fspec;
  for (std::size_t octet = 0; octet < *fspec; ++octet) {
    for (int bit = 0; bit < kBitsPerFspecOctet; ++bit) {
      if ((bytes[octet] & (0x80 >> bit)) == 0) continue;
      const std::size_t frn = octet * kBitsPerFspecOctet + static_cast<std::size_t>(bit) + 1;
      if (frn > uap.size() || uap[frn - 1].item_class == Class::kSpare) {
        return AsterixError{AsterixReject::kUndefinedItem,
                            "FRN " + std::to_string(frn) + " (FSPEC octet " + Hex(bytes[octet], 2) +
                                "): not in the UAP"};
      }
      auto length = AsterixItemLength(uap[frn - 1], bytes.subspan(at));
      if (auto* e = std::get_if<AsterixError>(&length)) return *e;
      const std::size_t n = std::get<std::size_t>(length);
      item[frn] = bytes.subspan(at, n);
      present[frn] = true;
      at += n;
    }
  }
  return at;
}

}  // namespace

std::span<const AsterixItemSpec> AsterixUap(std::uint8_t category) {
  switch (category) {
    case kAsterixCat048:
      return kUap048;
    case kAsterixCat034:
      return kUap034;
    case kAsterixCat021:
      return Uap021();
    case kAsterixCat062:
      return Uap062();
    default:
      return {};
  }
}

const char* AsterixTargetTypeName(AsterixTargetType type) {
  switch (type) {
    case AsterixTargetType::kNoDetection:
      return "no_detection";
    case AsterixTargetType::kPsr:
      return "psr";
    case AsterixTargetType::kSsr:
      return "ssr";
    case AsterixTargetType::kSsrPsr:
      return "ssr_psr";
    case AsterixTargetType::kModeSAllCall:
      return "mode_s_all_call";
    case AsterixTargetType::kModeSRollCall:
      return "mode_s_roll_call";
    case AsterixTargetType::kModeSAllCallPsr:
      return "mode_s_all_call_psr";
    case AsterixTargetType::kModeSRollCallPsr:
      return "mode_s_roll_call_psr";
  }
  return "unknown";
}

const char* AsterixRejectName(AsterixReject reason) {
  switch (reason) {
    case AsterixReject::kShortBlock:
      return "short_block";
    case AsterixReject::kBlockLength:
      return "block_length";
    case AsterixReject::kEmptyBlock:
      return "empty_block";
    case AsterixReject::kUnknownCategory:
      return "unknown_category";
    case AsterixReject::kFspecOverrun:
      return "fspec_overrun";
    case AsterixReject::kItemOverrun:
      return "item_overrun";
    case AsterixReject::kUndefinedItem:
      return "undefined_item";
    case AsterixReject::kExplicitLength:
      return "explicit_length";
    case AsterixReject::kMissingItem:
      return "missing_item";
    case AsterixReject::kValue:
      return "value";
  }
  return "unknown";
}

std::variant<std::size_t, AsterixError> AsterixItemLength(const AsterixItemSpec& spec,
                                                          Bytes bytes) {
  switch (spec.item_class) {
    case Class::kSpare:
      return AsterixError{AsterixReject::kUndefinedItem,
                          std::string(spec.name) + ": no length class"};
    case Class::kFixed:
      if (bytes.size() < spec.size) return Overrun(spec, spec.size, bytes.size());
      return std::size_t{spec.size};
    case Class::kExtended:
      if (auto n = FxChain(bytes)) return *n;
      return AsterixError{AsterixReject::kItemOverrun,
                          std::string(spec.name) + ": FX set up to the block's end"};
    case Class::kRepetitiveFx: {
      // Elements of `size` bytes until one whose last byte has FX clear.
      const std::size_t size = spec.size == 0 ? 1 : spec.size;
      for (std::size_t n = size; n <= bytes.size(); n += size) {
        if ((bytes[n - 1] & kFx) == 0) return n;
      }
      return AsterixError{AsterixReject::kItemOverrun,
                          std::string(spec.name) + ": FX set up to the block's end"};
    }
    case Class::kRepetitive: {
      if (bytes.empty()) return Overrun(spec, 1, 0);
      const std::size_t n = 1 + std::size_t{bytes[0]} * spec.size;  // REP octet, REP × size
      if (bytes.size() < n) return Overrun(spec, n, bytes.size());
      return n;
    }
    case Class::kExplicit: {
      if (bytes.empty()) return Overrun(spec, 1, 0);
      const std::size_t n = bytes[0];  // the length octet counts itself
      if (n == 0) {
        return AsterixError{AsterixReject::kExplicitLength,
                            std::string(spec.name) + ": length octet 0 (at least 1)"};
      }
      if (bytes.size() < n) return Overrun(spec, n, bytes.size());
      return n;
    }
    case Class::kCompound:
      return WalkCompound(spec, bytes, {});
  }
  return AsterixError{AsterixReject::kUndefinedItem, std::string(spec.name) + ": bad class"};
}

std::int64_t AsterixCounters::rejected_total() const {
  std::int64_t total = 0;
  for (const std::int64_t n : rejected) total += n;
  return total;
}

AsterixDecoder::AsterixDecoder(AsterixHandlers handlers) : handlers_(std::move(handlers)) {}

void AsterixDecoder::Reject(const AsterixError& error) {
  std::int64_t& n = counters_.rejected[static_cast<std::size_t>(error.reason)];
  ++n;
  if (handlers_.reject) handlers_.reject(error, n);
}

void AsterixDecoder::Feed(std::string_view datagram, StampNs received_ns) {
  Feed(std::span(reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()),
       received_ns);
}

void AsterixDecoder::Feed(Bytes datagram, StampNs received_ns) {
  ++counters_.datagrams;
  std::size_t at = 0;
  // Messages are only built for a refusal: the good path allocates nothing.
  const auto where = [&] { return " at byte " + std::to_string(at); };
  while (at < datagram.size()) {
    const std::size_t left = datagram.size() - at;
    if (left < kAsterixBlockHeader) {
      Reject({AsterixReject::kShortBlock,
              std::to_string(left) + " bytes" + where() + ": too few for CAT and LEN"});
      counters_.dropped_bytes += static_cast<std::int64_t>(left);
      return;
    }
    ++counters_.blocks;
    const std::uint8_t category = datagram[at];
    const std::size_t length = Be(datagram, at + 1, 2);
    if (length < kAsterixBlockHeader || length > left) {
      Reject({AsterixReject::kBlockLength, "CAT" + std::to_string(category) + " block" + where() +
                                               ": LEN " + std::to_string(length) + " with " +
                                               std::to_string(left) + " bytes left"});
      counters_.dropped_bytes += static_cast<std::int64_t>(left);
      return;
    }
    if (length == kAsterixBlockHeader) {
      Reject({AsterixReject::kEmptyBlock,
              "CAT" + std::to_string(category) + " block" + where() + ": LEN 3, no record"});
    } else if (AsterixUap(category).empty()) {
      Reject({AsterixReject::kUnknownCategory, "CAT" + std::to_string(category) + " block" +
                                                   where() + " of " + std::to_string(length) +
                                                   " bytes: category not decoded"});
      counters_.dropped_bytes += static_cast<std::int64_t>(length);
    } else {
      Block(category, datagram.subspan(at + kAsterixBlockHeader, length - kAsterixBlockHeader),
            received_ns);
    }
    at += length;
  }
}

namespace {

// "CAT048" for 48.
std::string CategoryName(std::uint8_t category) {
  char text[8];
  std::snprintf(text, sizeof text, "CAT%03u", static_cast<unsigned>(category));
  return text;
}

}  // namespace

void AsterixDecoder::Block(std::uint8_t category, Bytes records, StampNs received_ns) {
  const auto uap = AsterixUap(category);
  Items item{};
  Present present{};
  std::size_t at = 0;
  // A record decoded to `value` or refused: counts it and hands it out.
  const auto deliver = [&](int index, auto&& value, std::int64_t& count, const auto& handler) {
    if (auto* e = std::get_if<AsterixError>(&value)) {
      e->message = CategoryName(category) + " record " + std::to_string(index) + ": " + e->message;
      Reject(*e);
      return;
    }
    auto& r = std::get<0>(value);
    r.received_ns = received_ns;
    counters_.items_skipped += r.items_skipped;
    ++count;
    if (handler) handler(r);
  };
  for (int index = 1; at < records.size(); ++index) {
    auto walked = WalkRecord(uap, records.subspan(at), item, present);
    if (auto* e = std::get_if<AsterixError>(&walked)) {
      e->message = CategoryName(category) + " record " + std::to_string(index) + " at block byte " +
                   std::to_string(at + kAsterixBlockHeader) + ": " + e->message +
                   "; rest of the block dropped";
      counters_.dropped_bytes += static_cast<std::int64_t>(records.size() - at);
      Reject(*e);
      return;
    }
    at += std::get<std::size_t>(walked);
    ++counters_.records;
    switch (category) {
      case kAsterixCat048: {
        auto plot = Decode048(item, present);
        if (auto* p = std::get_if<AsterixPlot>(&plot); p && p->callsign_dropped) {
          ++counters_.callsigns_dropped;
        }
        deliver(index, plot, counters_.plots, handlers_.plot);
        break;
      }
      case kAsterixCat034:
        deliver(index, Decode034(item, present), counters_.service_messages, handlers_.service);
        break;
      case kAsterixCat021: {
        auto report = Decode021(item, present);
        if (auto* r = std::get_if<AsterixAdsbReport>(&report); r && r->callsign_dropped) {
          ++counters_.callsigns_dropped;
        }
        deliver(index, report, counters_.adsb_reports, handlers_.adsb);
        break;
      }
      case kAsterixCat062: {
        auto track = Decode062(item, present);
        if (auto* t = std::get_if<AsterixSystemTrack>(&track); t && t->callsign_dropped) {
          ++counters_.callsigns_dropped;
        }
        deliver(index, track, counters_.system_tracks, handlers_.system_track);
        break;
      }
      default:
        break;  // AsterixUap gave no UAP: Feed skipped the block
    }
  }
}

}  // namespace wellclear::feeds
