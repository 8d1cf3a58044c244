#include "wellclear/feeds/mode_s.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace wellclear::feeds {
namespace {

// CRC-24 one byte at a time: table[b] is the remainder of b·x^24, so the
// register after a byte is (crc << 8) ^ table[(crc >> 16) ^ byte]
// ([A10] §3.1.2.3.3.1; [Riddle] "CRC", the bitwise long division).
constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t crc = b << 16;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x800000) != 0 ? (crc << 1) ^ kModeSGenerator : crc << 1;
    }
    table[b] = crc & 0xFFFFFF;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

constexpr double kCprScale = 131072.0;  // 2^17: airborne and surface CPR use Nb = 17 ([B] A.1.7.1)
constexpr double kEarthRadiusNm = 3440.065;

// CPR transition latitudes, ascending: kNlTable[k] is where NL drops from
// 59 − k to 58 − k, lat = acos(√((1 − cos(π/2NZ)) / (1 − cos(2π/NL)))) with
// NZ = 15 ([B] A.1.7.2 d, note 5; the same table as dump1090's cprNLFunction).
struct NlTable {
  std::array<double, 58> lat{};
  NlTable() {
    const double pi = std::numbers::pi;
    for (int k = 0; k < 58; ++k) {
      const int nl = 59 - k;
      lat[static_cast<std::size_t>(k)] =
          std::acos(std::sqrt((1.0 - std::cos(pi / 30.0)) / (1.0 - std::cos(2.0 * pi / nl)))) *
          180.0 / pi;
    }
  }
};
const NlTable kNl;

// x mod y, always in [0, y) ([B] A.1.7.2 a: MOD(x, y) = x − y·floor(x/y)).
double Mod(double x, double y) { return x - y * std::floor(x / y); }

double NormaliseLongitude(double lon) {
  lon = Mod(lon + 180.0, 360.0) - 180.0;
  return lon;
}

// ME field bits `first`…`last`, numbered 1–56 as DO-260B and the Riddle do.
constexpr std::uint32_t Bits(std::uint64_t me, int first, int last) {
  return static_cast<std::uint32_t>((me >> (56 - last)) &
                                    ((std::uint64_t{1} << (last - first + 1)) - 1));
}

std::uint64_t MessageField(std::span<const std::uint8_t> frame) {
  std::uint64_t me = 0;
  for (std::size_t i = 4; i < 11; ++i) me = (me << 8) | frame[i];
  return me;
}

std::uint32_t Address(std::span<const std::uint8_t> frame) {
  return (std::uint32_t{frame[1]} << 16) | (std::uint32_t{frame[2]} << 8) | frame[3];
}

// Gray code to binary: each bit XOR all the higher ones.
std::uint32_t GrayToBinary(std::uint32_t g) {
  g ^= g >> 8;
  g ^= g >> 4;
  g ^= g >> 2;
  g ^= g >> 1;
  return g;
}

// The 6-bit character set of the identification ([B] §2.2.3.2.5.2, table
// 2-67 / [A10] Table 3-9; [Riddle] "Aircraft identification"): '#' marks the
// codes that are not characters.
constexpr char kCharset[] = "#ABCDEFGHIJKLMNOPQRSTUVWXYZ##### ###############0123456789######";

// Surface movement ([B] §2.2.3.2.4.2, table 2-15; [Riddle] "Surface
// position"): quantised ground speed in kt, nullopt for 0 (no information)
// and 125–127 (reserved).
std::optional<double> SurfaceMovementKt(std::uint32_t mov) {
  if (mov == 1) return 0.0;  // stopped, < 0.125 kt
  if (mov >= 2 && mov <= 8) return 0.125 * (mov - 1);
  if (mov >= 9 && mov <= 12) return 1.0 + 0.25 * (mov - 9);
  if (mov >= 13 && mov <= 38) return 2.0 + 0.5 * (mov - 13);
  if (mov >= 39 && mov <= 93) return 15.0 + 1.0 * (mov - 39);
  if (mov >= 94 && mov <= 108) return 70.0 + 2.0 * (mov - 94);
  if (mov >= 109 && mov <= 123) return 100.0 + 5.0 * (mov - 109);
  if (mov == 124) return 175.0;  // ≥ 175 kt
  return std::nullopt;
}

constexpr const char* kRejectNames[kModeSRejectCount] = {
    "length",          "bad_crc",          "unknown_df",  "unused_df",
    "non_icao",        "unknown_addr",     "unused_tc",   "bad_callsign",
    "bad_altitude",    "surface_rejected", "cpr_no_pair", "cpr_too_far",
    "cpr_nl_mismatch", "position_jump",    "no_velocity", "mlat_rejected"};

}  // namespace

std::uint32_t ModeSCrc(std::span<const std::uint8_t> bytes) {
  std::uint32_t crc = 0;
  for (const std::uint8_t b : bytes) {
    crc = ((crc << 8) ^ kCrcTable[((crc >> 16) ^ b) & 0xFF]) & 0xFFFFFF;
  }
  return crc;
}

std::uint32_t ModeSResidual(std::span<const std::uint8_t> frame) {
  const std::size_t n = frame.size();
  const std::uint32_t parity =
      (std::uint32_t{frame[n - 3]} << 16) | (std::uint32_t{frame[n - 2]} << 8) | frame[n - 1];
  return ModeSCrc(frame.first(n - 3)) ^ parity;
}

std::optional<int> DecodeAltitudeCode13Ft(std::uint32_t ac13) {
  // Bits, MSB first: C1 A1 C2 A2 C4 A4 M B1 Q B2 D2 B4 D4 ([A10] §3.1.2.6.5.4).
  ac13 &= 0x1FFF;
  if (ac13 == 0) return std::nullopt;           // altitude not available
  if ((ac13 & 0x40) != 0) return std::nullopt;  // M = 1: metric altitude, not decoded
  if ((ac13 & 0x10) != 0) {
    // Q = 1: the 11 bits other than M and Q are a binary count of 25 ft from −1000 ft.
    const std::uint32_t n = ((ac13 & 0x1F80) >> 2) | ((ac13 & 0x20) >> 1) | (ac13 & 0x0F);
    return static_cast<int>(n) * 25 - 1000;
  }
  // Q = 0: Gillham (Mode C) code, 100 ft steps. D2 D4 A1 A2 A4 B1 B2 B4 is a
  // Gray-coded count of 500 ft; C1 C2 C4 a "five-cycle" Gray code of 100 ft
  // that runs backwards in odd 500 ft bands ([A10] §3.1.1.7.12.2.3, the
  // pulse positions of the Mode C reply).
  auto bit = [&](int pos_from_msb) { return (ac13 >> (12 - pos_from_msb)) & 1U; };
  const std::uint32_t c1 = bit(0), a1 = bit(1), c2 = bit(2), a2 = bit(3), c4 = bit(4), a4 = bit(5),
                      b1 = bit(7), b2 = bit(9), d2 = bit(10), b4 = bit(11), d4 = bit(12);
  const std::uint32_t gray500 =
      (d2 << 7) | (d4 << 6) | (a1 << 5) | (a2 << 4) | (a4 << 3) | (b1 << 2) | (b2 << 1) | b4;
  const std::uint32_t n500 = GrayToBinary(gray500);
  std::uint32_t n100 = GrayToBinary((c1 << 2) | (c2 << 1) | c4);
  if (n100 == 0 || n100 == 5 || n100 == 6) return std::nullopt;  // not a Mode C code
  if (n100 == 7) n100 = 5;
  if ((n500 & 1) != 0) n100 = 6 - n100;
  const int feet = static_cast<int>(n500) * 500 + static_cast<int>(n100) * 100 - 1300;
  if (feet < -1200) return std::nullopt;
  return feet;
}

std::optional<int> DecodeAltitudeCode12Ft(std::uint32_t ac12) {
  // The ES altitude is the AC code with M removed ([B] §2.2.3.2.3.4.2): put M = 0 back.
  ac12 &= 0xFFF;
  return DecodeAltitudeCode13Ft(((ac12 & 0xFC0) << 1) | (ac12 & 0x3F));
}

int DecodeIdentityCode(std::uint32_t id13) {
  // C1 A1 C2 A2 C4 A4 X B1 D1 B2 D2 B4 D4, MSB first ([A10] §3.1.2.6.7.1).
  auto bit = [&](int pos_from_msb) { return static_cast<int>((id13 >> (12 - pos_from_msb)) & 1U); };
  const int a = bit(1) | (bit(3) << 1) | (bit(5) << 2);
  const int b = bit(7) | (bit(9) << 1) | (bit(11) << 2);
  const int c = bit(0) | (bit(2) << 1) | (bit(4) << 2);
  const int d = bit(8) | (bit(10) << 1) | (bit(12) << 2);
  return a * 1000 + b * 100 + c * 10 + d;
}

int CprNl(double latitude_deg) {
  const double lat = std::fabs(latitude_deg);
  if (lat == 87.0) return 2;  // [B] A.1.7.2 d: NL(±87°) = 2, beyond it 1
  if (lat > 87.0) return 1;
  const auto above = std::upper_bound(kNl.lat.begin(), kNl.lat.end(), lat) - kNl.lat.begin();
  return std::max(59 - static_cast<int>(above), 1);
}

std::optional<LatLon> CprGlobalAirborne(std::uint32_t even_lat, std::uint32_t even_lon,
                                        std::uint32_t odd_lat, std::uint32_t odd_lon,
                                        bool odd_is_newer, CprFailure* failure) {
  // [B] A.1.7.7; [Riddle] "Airborne position", globally unambiguous decoding.
  const double lat0 = even_lat / kCprScale, lat1 = odd_lat / kCprScale;
  const double lon0 = even_lon / kCprScale, lon1 = odd_lon / kCprScale;
  const double dlat0 = 360.0 / 60.0, dlat1 = 360.0 / 59.0;
  const double j = std::floor(59.0 * lat0 - 60.0 * lat1 + 0.5);  // latitude zone index
  double rlat0 = dlat0 * (Mod(j, 60.0) + lat0);
  double rlat1 = dlat1 * (Mod(j, 59.0) + lat1);
  if (rlat0 >= 270.0) rlat0 -= 360.0;  // southern hemisphere
  if (rlat1 >= 270.0) rlat1 -= 360.0;
  if (std::fabs(rlat0) > 90.0 || std::fabs(rlat1) > 90.0) {
    if (failure != nullptr) *failure = CprFailure::kLatitudeRange;
    return std::nullopt;
  }
  // Both latitudes must lie in the same longitude-zone band, or the pair
  // straddles a transition latitude and the longitude would be wrong.
  const int nl = CprNl(rlat0);
  if (nl != CprNl(rlat1)) {
    if (failure != nullptr) *failure = CprFailure::kNlMismatch;
    return std::nullopt;
  }
  const int i = odd_is_newer ? 1 : 0;
  const double lat = odd_is_newer ? rlat1 : rlat0;
  const int ni = std::max(nl - i, 1);
  const double m = std::floor(lon0 * (nl - 1) - lon1 * nl + 0.5);  // longitude zone index
  const double lon = (360.0 / ni) * (Mod(m, ni) + (odd_is_newer ? lon1 : lon0));
  return LatLon{lat, NormaliseLongitude(lon)};
}

LatLon CprLocal(std::uint32_t lat_cpr, std::uint32_t lon_cpr, bool odd, LatLon reference,
                bool surface) {
  // [B] A.1.7.6; [Riddle] "Airborne position", locally unambiguous decoding
  // (surface: the same with 90° instead of 360°).
  const double span = surface ? 90.0 : 360.0;
  const int i = odd ? 1 : 0;
  const double y = lat_cpr / kCprScale, x = lon_cpr / kCprScale;
  const double dlat = span / (60 - i);
  const double j = std::floor(reference.latitude_deg / dlat) +
                   std::floor(0.5 + Mod(reference.latitude_deg, dlat) / dlat - y);
  const double lat = dlat * (j + y);
  const double dlon = span / std::max(CprNl(lat) - i, 1);
  const double m = std::floor(reference.longitude_deg / dlon) +
                   std::floor(0.5 + Mod(reference.longitude_deg, dlon) / dlon - x);
  return LatLon{lat, NormaliseLongitude(dlon * (m + x))};
}

double DistanceNm(LatLon a, LatLon b) {
  const double rad = std::numbers::pi / 180.0;
  const double dlat = (b.latitude_deg - a.latitude_deg) * rad;
  const double dlon = (b.longitude_deg - a.longitude_deg) * rad;
  const double h = std::sin(dlat / 2) * std::sin(dlat / 2) +
                   std::cos(a.latitude_deg * rad) * std::cos(b.latitude_deg * rad) *
                       std::sin(dlon / 2) * std::sin(dlon / 2);
  return 2.0 * kEarthRadiusNm * std::asin(std::sqrt(std::min(h, 1.0)));
}

const char* ModeSRejectName(ModeSReject reason) {
  const auto i = static_cast<std::size_t>(reason);
  return i < static_cast<std::size_t>(kModeSRejectCount) ? kRejectNames[i] : "?";
}

std::optional<int> PositionNic(int tc, int nic_supplement_a, int nic_supplement_b) {
  const bool both = nic_supplement_a == 1 && nic_supplement_b == 1;
  switch (tc) {
    case 5:  // surface: Rc < 7.5 m
    case 9:  // airborne: Rc < 7.5 m
    case 20:
      return 11;
    case 6:  // Rc < 25 m
    case 10:
    case 21:
      return 10;
    case 7:  // Rc < 75 m with A = 1, else < 0.1 NM
      return nic_supplement_a == 1 ? 9 : 8;
    case 11:  // Rc < 75 m with A = B = 1, else < 0.1 NM
      return both ? 9 : 8;
    case 12:  // Rc < 0.2 NM
      return 7;
    case 13:  // Rc < 0.3, 0.5 or 0.6 NM by the supplements: NIC 6 for each
      return 6;
    case 14:  // Rc < 1 NM
      return 5;
    case 15:  // Rc < 2 NM
      return 4;
    case 16:  // Rc < 4 NM with A = B = 1, else < 8 NM
      return both ? 3 : 2;
    case 17:  // Rc < 20 NM
      return 1;
    case 8:  // surface, NIC by supplement C (not decoded): the lowest
    case 18:
    case 22:
      return 0;
    default:
      return std::nullopt;
  }
}

std::int64_t ModeSCounters::rejected_total() const {
  std::int64_t total = 0;
  for (const std::int64_t n : rejected) total += n;
  return total;
}

ModeSDecoder::ModeSDecoder(ModeSConfig config, OnReport on_report, OnReject on_reject)
    : config_(std::move(config)),
      on_report_(std::move(on_report)),
      on_reject_(std::move(on_reject)) {}

void ModeSDecoder::Refuse(ModeSReject reason, std::uint32_t address, const char* what) {
  std::int64_t& n = counters_.rejected[static_cast<std::size_t>(reason)];
  ++n;
  if (!on_reject_) return;
  char text[160];
  std::snprintf(text, sizeof text, "%06X: %s", static_cast<unsigned>(address & 0xFFFFFF), what);
  on_reject_(ModeSError{reason, text}, n);
}

ModeSAircraft& ModeSDecoder::Entry(std::uint32_t address) {
  auto [it, inserted] = aircraft_.try_emplace(address);
  if (inserted) {
    it->second.report.icao = IcaoHex(address);
    it->second.address = address;
  }
  return it->second;
}

const ModeSAircraft* ModeSDecoder::Aircraft(std::uint32_t address) const {
  const auto it = aircraft_.find(address);
  return it == aircraft_.end() ? nullptr : &it->second;
}

void ModeSDecoder::Expire(StampNs older_than_ns) {
  std::erase_if(aircraft_, [&](const auto& item) { return item.second.heard_ns < older_than_ns; });
}

void ModeSDecoder::Decode(std::span<const std::uint8_t> frame, StampNs received_ns, bool mlat) {
  ++counters_.frames;
  if (mlat) ++counters_.mlat;
  if (frame.size() == 2) return Refuse(ModeSReject::kUnusedDf, 0, "Mode A/C reply");
  if (frame.size() != kModeSShortBytes && frame.size() != kModeSLongBytes) {
    return Refuse(ModeSReject::kLength, 0, "frame neither 7 nor 14 bytes");
  }
  // DF: the first 5 bits; 24–31 all mean Comm-D (first two bits 11) ([A10] §3.1.2.3.2.1.2).
  const int df = std::min(frame[0] >> 3, 24);
  // DF 0–15 are 56-bit, 16 and up 112-bit ([A10] §3.1.2.3.2.1.1: first bit).
  if ((df >= 16) != (frame.size() == kModeSLongBytes)) {
    return Refuse(ModeSReject::kLength, 0, "frame length does not match its DF");
  }
  if (mlat && !config_.accept_mlat) return Refuse(ModeSReject::kMlat, 0, "multilateration frame");
  switch (df) {
    case 17:
    case 18: {
      const std::uint32_t address = Address(frame);
      if (ModeSResidual(frame) != 0) return Refuse(ModeSReject::kBadCrc, address, "parity");
      bool check_imf = false;
      if (df == 18) {
        // CF ([B] §2.2.3.2.1.2, table 2-11): 0 ADS-B from a non-transponder
        // device with an ICAO address; 6 ADS-R, whose IMF bit tells ICAO (0)
        // from other addresses (1); 1 and 5 non-ICAO addresses; 2, 3 TIS-B
        // (ground radar tracks); 4 management; 7 reserved.
        const int cf = frame[0] & 7;
        if (cf == 6) {
          check_imf = true;
        } else if (cf != 0) {
          return Refuse(ModeSReject::kNonIcao, address, "DF18 control field not 0 or 6");
        }
      }
      return ExtendedSquitter(frame, address, received_ns, mlat, check_imf);
    }
    case 4:
    case 5:
    case 20:
    case 21:
      return Reply(frame, df, received_ns);
    case 0:
    case 11:
    case 16:
      return Refuse(ModeSReject::kUnusedDf, 0, "DF0/11/16 not used");
    default:
      return Refuse(ModeSReject::kUnknownDf, 0, "downlink format not decoded");
  }
}

void ModeSDecoder::Reply(std::span<const std::uint8_t> frame, int df, StampNs received_ns) {
  // Address/parity: the transponder XORs its address into the parity, so
  // the residual is the address — of a real aircraft only if the frame is
  // intact, hence only addresses already known from ADS-B are taken ([A10]
  // §3.1.2.3.3.2; [Riddle] "Mode S: altitude and identity replies").
  const std::uint32_t address = ModeSResidual(frame);
  const auto it = aircraft_.find(address);
  if (it == aircraft_.end()) {
    return Refuse(ModeSReject::kUnknownAddress, address, "reply from an unknown address");
  }
  ModeSAircraft& a = it->second;
  // AC (DF4/20) or ID (DF5/21): message bits 20–32 ([A10] §3.1.2.6.5.4, §3.1.2.6.7.1).
  const std::uint32_t code = ((std::uint32_t{frame[2]} << 8) | frame[3]) & 0x1FFF;
  if (df == 4 || df == 20) {
    const std::optional<int> feet = DecodeAltitudeCode13Ft(code);
    if (!feet) return Refuse(ModeSReject::kBadAltitude, address, "altitude code AC");
    a.report.altitude_ft = *feet;
    a.altitude_is_gnss = false;
  } else {
    a.squawk = DecodeIdentityCode(code);
  }
  a.heard_ns = received_ns;
  ++counters_.decoded;
}

void ModeSDecoder::ExtendedSquitter(std::span<const std::uint8_t> frame, std::uint32_t address,
                                    StampNs received_ns, bool mlat, bool check_imf) {
  const std::uint64_t me = MessageField(frame);
  const int tc = static_cast<int>(Bits(me, 1, 5));  // type code ([B] §2.2.3.2, table 2-8)
  // An ADS-R frame about a non-ICAO address: the IMF bit sits where the
  // format has room for it (position bit 8, velocity bit 9, status bit 56).
  if (check_imf) {
    const bool imf = (tc >= 5 && tc <= 8)                ? Bits(me, 21, 21) != 0
                     : (tc >= 9 && tc <= 22 && tc != 19) ? Bits(me, 8, 8) != 0
                     : tc == 19                          ? Bits(me, 9, 9) != 0
                     : tc == 31                          ? Bits(me, 56, 56) != 0
                                                         : false;
    if (imf) return Refuse(ModeSReject::kNonIcao, address, "ADS-R with IMF = 1");
  }
  ModeSAircraft& a = Entry(address);
  a.heard_ns = received_ns;
  if (tc >= 1 && tc <= 4) return Identification(a, me);
  if (tc >= 5 && tc <= 8) {
    if (!config_.allow_surface) {
      return Refuse(ModeSReject::kSurfaceRejected, address, "surface position");
    }
    return Position(a, me, tc, received_ns, mlat);
  }
  if ((tc >= 9 && tc <= 18) || (tc >= 20 && tc <= 22))
    return Position(a, me, tc, received_ns, mlat);
  if (tc == 19) return Velocity(a, me, received_ns, check_imf);
  if (tc == 31) return OperationalStatus(a, me);
  return Refuse(ModeSReject::kUnusedTypeCode, address, "type code not decoded");
}

void ModeSDecoder::Identification(ModeSAircraft& a, std::uint64_t me) {
  // TC 1–4 (emitter category set D, C, B, A), CA bits 6–8, eight 6-bit
  // characters in bits 9–56 ([B] §2.2.3.2.5; [Riddle] "Aircraft identification").
  char callsign[9];
  for (int k = 0; k < 8; ++k) {
    const char c = kCharset[Bits(me, 9 + 6 * k, 14 + 6 * k)];
    if (c == '#') {
      return Refuse(ModeSReject::kBadCallsign, a.address,
                    "identification character not in the set");
    }
    callsign[k] = c;
  }
  int length = 8;
  while (length > 0 && callsign[length - 1] == ' ') --length;
  a.report.callsign.assign(callsign, static_cast<std::size_t>(length));
  a.category = static_cast<int>(Bits(me, 1, 5) * 8 + Bits(me, 6, 8));
  ++counters_.decoded;
}

void ModeSDecoder::Position(ModeSAircraft& a, std::uint64_t me, int tc, StampNs received_ns,
                            bool mlat) {
  const std::uint32_t address = a.address;
  const bool surface = tc <= 8;
  // Both formats: T bit 21, F bit 22 (0 even, 1 odd), 17-bit CPR latitude
  // bits 23–39 and longitude bits 40–56 ([B] §2.2.3.2.3.7–9, §2.2.3.2.4.7–9).
  const bool odd = Bits(me, 22, 22) != 0;
  const std::uint32_t lat_cpr = Bits(me, 23, 39), lon_cpr = Bits(me, 40, 56);

  std::optional<int> altitude_ft;
  std::optional<double> speed_kt, track_deg;
  if (surface) {
    // Movement bits 6–12, track status bit 13, track bits 14–20 in 360/128°
    // ([B] §2.2.3.2.4.2–4; [Riddle] "Surface position").
    speed_kt = SurfaceMovementKt(Bits(me, 6, 12));
    if (Bits(me, 13, 13) != 0) track_deg = Bits(me, 14, 20) * 360.0 / 128.0;
  } else {
    // Altitude bits 9–20 ([B] §2.2.3.2.3.4). TC 9–18 barometric; TC 20–22
    // GNSS height (HAE), which DO-260B §2.2.3.2.3.4.3 codes like the
    // barometric altitude (25 ft, Q = 1) — as dump1090 and readsb decode it.
    // (The Riddle and pyModeS read it as whole metres; we follow DO-260B.)
    altitude_ft = DecodeAltitudeCode12Ft(Bits(me, 9, 20));
    if (!altitude_ft) return Refuse(ModeSReject::kBadAltitude, address, "altitude code");
    // Bit 8: NIC supplement-B (version ≥ 1) or single antenna flag (version 0).
    a.nic_supplement_b = static_cast<int>(Bits(me, 8, 8));
  }

  ModeSAircraft::CprFrame& mine = a.cpr[odd ? 1 : 0];
  const ModeSAircraft::CprFrame& other = a.cpr[odd ? 0 : 1];
  mine = {lat_cpr, lon_cpr, received_ns, true, surface};

  std::optional<LatLon> position;
  const StampNs since_other = received_ns - other.received_ns;
  const StampNs since_position = received_ns - a.report.position_ns;
  const LatLon previous{a.report.latitude_deg, a.report.longitude_deg};
  // An aircraft's own last position is a good local reference while it
  // cannot have moved half a zone: 60 s at 1000 kt is 17 NM.
  const bool previous_fresh =
      a.has_position && since_position >= 0 && since_position <= 60 * kNsPerSecond;
  if (!surface && other.valid && !other.surface && since_other >= 0 &&
      since_other <= config_.pair_window_ns) {
    CprFailure failure{};
    const auto& even = odd ? other : mine;
    const auto& oddf = odd ? mine : other;
    position = CprGlobalAirborne(even.lat, even.lon, oddf.lat, oddf.lon, odd, &failure);
    if (!position) {
      return Refuse(ModeSReject::kCprNlMismatch, address,
                    failure == CprFailure::kNlMismatch ? "even/odd pair in different NL zones"
                                                       : "even/odd pair beyond ±90°");
    }
  } else if (previous_fresh) {
    position = CprLocal(lat_cpr, lon_cpr, odd, previous, surface);
  } else if (config_.reference) {
    position = CprLocal(lat_cpr, lon_cpr, odd, *config_.reference, surface);
    // Local decoding is unambiguous within half a zone: ≈ 180 NM airborne,
    // 45 NM on the surface (1.5° zones).
    const double range_nm =
        surface ? std::min(config_.reference_range_nm, 45.0) : config_.reference_range_nm;
    if (DistanceNm(*position, *config_.reference) > range_nm) {
      return Refuse(ModeSReject::kCprTooFar, address, "local decode beyond the reference range");
    }
  } else {
    return Refuse(ModeSReject::kCprNoPair, address,
                  surface ? "surface position without a reference"
                          : "no other-format CPR frame within the pair window");
  }

  // Jump rule: reachable from the previous position at max_speed_kt.
  if (a.has_position && since_position >= 0) {
    const double limit_nm =
        config_.jump_margin_nm + config_.max_speed_kt * NsToSeconds(since_position) / 3600.0;
    if (DistanceNm(previous, *position) > limit_nm) {
      if (++a.jump_refusals >= kJumpResetCount) {
        a.has_position = false;  // the old position was the wrong one: start again
        a.jump_refusals = 0;
      }
      return Refuse(ModeSReject::kPositionJump, address, "position jumped from the previous one");
    }
  }
  a.jump_refusals = 0;

  AircraftReport& r = a.report;
  r.latitude_deg = position->latitude_deg;
  r.longitude_deg = position->longitude_deg;
  r.position_ns = received_ns;
  r.on_ground = surface;
  if (surface) {
    r.altitude_ft.reset();
    a.altitude_is_gnss = false;
    if (speed_kt && track_deg) {
      r.ground_speed_kt = speed_kt;
      r.track_deg = track_deg;
      r.vertical_rate_fpm = 0.0;
      r.velocity_ns = received_ns;
    }
  } else {
    r.altitude_ft = *altitude_ft;
    a.altitude_is_gnss = tc >= 20;
  }
  r.altitude_geometric = a.altitude_is_gnss;
  r.gnss_minus_baro_ft = a.gnss_minus_baro_ft;
  a.position_tc = tc;
  // A multilateration result is the server's position, not the aircraft's:
  // the aircraft's integrity and accuracy categories do not describe it.
  r.mlat = mlat;
  r.nic.reset();
  r.nac_p.reset();
  if (!mlat && a.adsb_version.value_or(0) >= 1) {
    r.nic = PositionNic(tc, a.nic_supplement_a.value_or(0), a.nic_supplement_b.value_or(0));
    r.nac_p = a.nac_p;
  }
  // TC·8 + CA of the identification: TC 4..1 are sets A..D.
  if (a.category)
    r.category = CategoryOfEmitter(static_cast<char>('A' + (4 - *a.category / 8)), *a.category % 8);
  a.has_position = true;
  a.position_is_mlat = mlat;
  ++counters_.decoded;
  ++counters_.reports;
  if (on_report_) on_report_(r);
}

void ModeSDecoder::Velocity(ModeSAircraft& a, std::uint64_t me, StampNs received_ns, bool) {
  // [B] §2.2.3.2.6; [Riddle] "Airborne velocity". Subtype bits 6–8: 1–2
  // ground speed (§2.2.3.2.6.1–2), 3–4 airspeed and heading
  // (§2.2.3.2.6.3–4), 2 and 4 supersonic (×4 kt).
  const std::uint32_t address = a.address;
  const std::uint32_t subtype = Bits(me, 6, 8);
  if (subtype < 1 || subtype > 4) {
    return Refuse(ModeSReject::kNoVelocity, address, "velocity subtype not 1–4");
  }
  const double scale = subtype == 2 || subtype == 4 ? 4.0 : 1.0;
  // Vertical rate, the same in every subtype: source bit 36 (0 GNSS, 1
  // baro), sign bit 37 (1 = down), rate bits 38–46 in 64 ft/min, 0 = not
  // available. GNSS minus baro altitude: sign bit 49 (1 = GNSS below baro),
  // bits 50–56 in 25 ft, 0 = not available.
  const std::uint32_t vr = Bits(me, 38, 46);
  const std::uint32_t diff = Bits(me, 50, 56);
  AircraftReport& r = a.report;
  if (subtype >= 3) {
    // Heading status bit 14, heading bits 15–24 in 360/1024°; airspeed type
    // bit 25 (0 IAS, 1 TAS), airspeed bits 26–35, 0 = not available, else
    // (field − 1) kt.
    const bool has_heading = Bits(me, 14, 14) != 0;
    const std::uint32_t airspeed = Bits(me, 26, 35);
    if (!has_heading && airspeed == 0 && vr == 0 && diff == 0) {
      return Refuse(ModeSReject::kNoVelocity, address, "airspeed velocity with nothing available");
    }
    if (has_heading) {
      a.heading_deg = Bits(me, 15, 24) * 360.0 / 1024.0;
    } else {
      a.heading_deg.reset();
    }
    if (airspeed != 0) {
      a.airspeed_kt = (airspeed - 1.0) * scale;
      a.airspeed_is_true = Bits(me, 25, 25) != 0;
    } else {
      a.airspeed_kt.reset();
      a.airspeed_is_true.reset();
    }
    a.airspeed_ns = received_ns;
    // Airspeed and heading are no velocity over ground: an aircraft that
    // sends them has none to send (it would send subtype 1/2), so the
    // report's ground velocity is no longer current.
    r.ground_speed_kt.reset();
    r.track_deg.reset();
  } else {
    // East-west: direction bit 14 (1 = west), speed bits 15–24; north-south:
    // direction bit 25 (1 = south), speed bits 26–35. Speed field 0 = not
    // available, else (field − 1) kt.
    const std::uint32_t v_ew = Bits(me, 15, 24), v_ns = Bits(me, 26, 35);
    if (v_ew == 0 || v_ns == 0) {
      return Refuse(ModeSReject::kNoVelocity, address, "velocity component not available");
    }
    const double east_kt = (Bits(me, 14, 14) != 0 ? -1.0 : 1.0) * (v_ew - 1.0) * scale;
    const double north_kt = (Bits(me, 25, 25) != 0 ? -1.0 : 1.0) * (v_ns - 1.0) * scale;
    double track = std::atan2(east_kt, north_kt) * 180.0 / std::numbers::pi;
    if (track < 0.0) track += 360.0;
    r.ground_speed_kt = std::hypot(east_kt, north_kt);
    r.track_deg = track;
  }
  if (vr != 0) {
    r.vertical_rate_fpm = (Bits(me, 37, 37) != 0 ? -64.0 : 64.0) * (vr - 1.0);
    a.vertical_rate_is_baro = Bits(me, 36, 36) != 0;
  } else {
    r.vertical_rate_fpm.reset();
  }
  r.velocity_ns = received_ns;
  if (diff != 0) {
    a.gnss_minus_baro_ft = (Bits(me, 49, 49) != 0 ? -25.0 : 25.0) * (diff - 1.0);
  }
  ++counters_.decoded;
}

void ModeSDecoder::OperationalStatus(ModeSAircraft& a, std::uint64_t me) {
  // [B] §2.2.3.2.7.2; [Riddle] "Aircraft operational status". Subtype bits
  // 6–8 (0 airborne, 1 surface); version bits 41–43; from version 1: NIC
  // supplement-A bit 44, NACp bits 45–48, SIL bits 51–52, NICbaro bit 53
  // (airborne; on the surface bit 53 is TRK/HDG).
  const std::uint32_t subtype = Bits(me, 6, 8);
  if (subtype > 1) {
    return Refuse(ModeSReject::kUnusedTypeCode, a.address, "operational status subtype not 0/1");
  }
  const int version = static_cast<int>(Bits(me, 41, 43));
  a.adsb_version = version;
  if (version >= 1) {
    a.nic_supplement_a = static_cast<int>(Bits(me, 44, 44));
    a.nac_p = static_cast<int>(Bits(me, 45, 48));
    a.sil = static_cast<int>(Bits(me, 51, 52));
    if (subtype == 0) a.nic_baro = static_cast<int>(Bits(me, 53, 53));
  }
  ++counters_.decoded;
}

}  // namespace wellclear::feeds
