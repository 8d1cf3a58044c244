// CAT021 ADS-B target reports, [021] Ed. 2.7: the UAP with every item's
// length class, and the decoding of the items of AsterixAdsbReport.
#include <cstdio>
#include <utility>

#include "asterix_items.hpp"

namespace wellclear::feeds {
namespace asterix_detail {
namespace {

// [021] 220 Met Information: WS, WD, TMP (16 bits each), TRB (8 bits).
constexpr std::array<AsterixItemSpec, 4> kSub021_220 = {
    Fixed("I021/220/WS", 2), Fixed("I021/220/WD", 2), Fixed("I021/220/TMP", 2),
    Fixed("I021/220/TRB", 1)};
// [021] 110 Trajectory Intent: TIS (extended: NAV NVB spare FX), TID
// (repetitive, 15 bytes: TCA NC TCPN 8, ALT 16, LAT 24, LON 24, PT TD TRA
// TOA 8, TOV 24, TTR 16).
constexpr std::array<AsterixItemSpec, 2> kSub021_110 = {Of("I021/110/TIS", Class::kExtended),
                                                        Of("I021/110/TID", Class::kRepetitive, 15)};
// [021] 295 Data Ages: 23 subfields of one byte each (AOS ... SCC).
constexpr std::array<AsterixItemSpec, 23> kSub021_295 = {
    Fixed("I021/295/AOS", 1), Fixed("I021/295/TRD", 1), Fixed("I021/295/M3A", 1),
    Fixed("I021/295/QI", 1),  Fixed("I021/295/TI1", 1), Fixed("I021/295/MAM", 1),
    Fixed("I021/295/GH", 1),  Fixed("I021/295/FL", 1),  Fixed("I021/295/SAL", 1),
    Fixed("I021/295/FSA", 1), Fixed("I021/295/AS", 1),  Fixed("I021/295/TAS", 1),
    Fixed("I021/295/MH", 1),  Fixed("I021/295/BVR", 1), Fixed("I021/295/GVR", 1),
    Fixed("I021/295/GV", 1),  Fixed("I021/295/TAR", 1), Fixed("I021/295/TI2", 1),
    Fixed("I021/295/TS", 1),  Fixed("I021/295/MET", 1), Fixed("I021/295/ROA", 1),
    Fixed("I021/295/ARA", 1), Fixed("I021/295/SCC", 1)};

// [021] "uap", FRN 1..49, with each item's length class from its definition.
constexpr std::array<AsterixItemSpec, 49> kUap021 = {
    Fixed("I021/010", 2),                   // 1: SAC, SIC
    Of("I021/040", Class::kExtended),       // 2: target report descriptor
    Fixed("I021/161", 2),                   // 3: track number, spare 4 + 12
    Fixed("I021/015", 1),                   // 4: service identification
    Fixed("I021/071", 3),                   // 5: time of applicability for position
    Fixed("I021/130", 6),                   // 6: position, LAT 24 + LON 24
    Fixed("I021/131", 8),                   // 7: high-resolution position, 32 + 32
    Fixed("I021/072", 3),                   // 8: time of applicability for velocity
    Fixed("I021/150", 2),                   // 9: air speed, IM + 15
    Fixed("I021/151", 2),                   // 10: true air speed, RE + 15
    Fixed("I021/080", 3),                   // 11: target address
    Fixed("I021/073", 3),                   // 12: time of message reception of position
    Fixed("I021/074", 4),                   // 13: same, high precision, FSI 2 + 30
    Fixed("I021/075", 3),                   // 14: time of message reception of velocity
    Fixed("I021/076", 4),                   // 15: same, high precision, FSI 2 + 30
    Fixed("I021/140", 2),                   // 16: geometric height
    Of("I021/090", Class::kExtended),       // 17: quality indicators
    Fixed("I021/210", 1),                   // 18: MOPS version
    Fixed("I021/070", 2),                   // 19: Mode 3/A code
    Fixed("I021/230", 2),                   // 20: roll angle
    Fixed("I021/145", 2),                   // 21: flight level
    Fixed("I021/152", 2),                   // 22: magnetic heading
    Fixed("I021/200", 1),                   // 23: target status
    Fixed("I021/155", 2),                   // 24: barometric vertical rate, RE + 15
    Fixed("I021/157", 2),                   // 25: geometric vertical rate, RE + 15
    Fixed("I021/160", 4),                   // 26: airborne ground vector, RE + 15, 16
    Fixed("I021/165", 2),                   // 27: track angle rate, spare 6 + 10
    Fixed("I021/077", 3),                   // 28: time of report transmission
    Fixed("I021/170", 6),                   // 29: target identification, 8 × 6 bits
    Fixed("I021/020", 1),                   // 30: emitter category
    Compound("I021/220", kSub021_220),      // 31: met information
    Fixed("I021/146", 2),                   // 32: selected altitude
    Fixed("I021/148", 2),                   // 33: final state selected altitude
    Compound("I021/110", kSub021_110),      // 34: trajectory intent
    Fixed("I021/016", 1),                   // 35: service management
    Fixed("I021/008", 1),                   // 36: aircraft operational status
    Of("I021/271", Class::kExtended),       // 37: surface capabilities and characteristics
    Fixed("I021/132", 1),                   // 38: message amplitude
    Of("I021/250", Class::kRepetitive, 8),  // 39: BDS register data, 56 + 4 + 4 bits each
    Fixed("I021/260", 7),                   // 40: ACAS resolution advisory report
    Fixed("I021/400", 1),                   // 41: receiver ID
    Compound("I021/295", kSub021_295),      // 42: data ages
    kSpare,                                 // 43
    kSpare,                                 // 44
    kSpare,                                 // 45
    kSpare,                                 // 46
    kSpare,                                 // 47
    Of("I021/RE", Class::kExplicit),        // 48: reserved expansion field
    Of("I021/SP", Class::kExplicit),        // 49: special purpose field
};

// FRNs (1-based) of the items decoded.
enum Frn021 : int {
  k021_010 = 1,
  k021_040 = 2,
  k021_161 = 3,
  k021_071 = 5,
  k021_130 = 6,
  k021_131 = 7,
  k021_080 = 11,
  k021_073 = 12,
  k021_140 = 16,
  k021_090 = 17,
  k021_145 = 21,
  k021_160 = 26,
  k021_170 = 29,
  k021_020 = 30,
};

constexpr double kDegreesPer24 = 180.0 / 8388608.0;     // I021/130: 180/2^23 °
constexpr double kDegreesPer32 = 180.0 / 1073741824.0;  // I021/131: 180/2^30 °
constexpr double kFeetPerHeight = 6.25;                 // I021/140: 25/2^2 ft
constexpr std::uint32_t kHeightExceeded = 0x7FFF;       // I021/140 note 2: "greater than"

bool Bit(std::uint8_t octet, int bit) { return (octet & (1u << (bit - 1))) != 0; }

// [021] 040: ATP ARC RC RAB FX | DCR GBS SIM TST SAA CL FX | spare LLC IPC
// NOGO CPR LDPJ RCF FX | TBC | MBC.
AsterixAdsbDescriptor DecodeDescriptor(Bytes b) {
  AsterixAdsbDescriptor d;
  d.address_type = b[0] >> 5;
  d.altitude_reporting = (b[0] >> 3) & 0x03;
  d.range_check = Bit(b[0], 3);
  d.field_monitor = Bit(b[0], 2);
  d.octets = static_cast<int>(b.size());
  if (b.size() >= 2) {
    d.differential_correction = Bit(b[1], 8);
    d.ground = Bit(b[1], 7);
    d.simulated = Bit(b[1], 6);
    d.test = Bit(b[1], 5);
    d.selected_altitude_available = Bit(b[1], 4);
    d.confidence_level = (b[1] >> 1) & 0x03;
  }
  if (b.size() >= 3) {
    d.list_lookup_failed = Bit(b[2], 7);
    d.independent_position_failed = Bit(b[2], 6);
    d.no_go = Bit(b[2], 5);
    d.cpr_failed = Bit(b[2], 4);
    d.local_decoding_jump = Bit(b[2], 3);
    d.range_check_failed = Bit(b[2], 2);
  }
  return d;
}

// [021] 090: NUCr/NACv NUCp/NIC FX | NICbaro SIL NACp FX | spare 2 SILS SDA
// GVA FX | PIC SRC spare 2 FX | (Ed. 2.7 position validation parts).
AsterixAdsbQuality DecodeQuality(Bytes b) {
  AsterixAdsbQuality q;
  q.nuc_r_nac_v = b[0] >> 5;
  q.nuc_p_nic = (b[0] >> 1) & 0x0F;
  q.octets = static_cast<int>(b.size());
  if (b.size() >= 2) {
    q.nic_baro = b[1] >> 7;
    q.sil = (b[1] >> 5) & 0x03;
    q.nac_p = (b[1] >> 1) & 0x0F;
  }
  if (b.size() >= 3) {
    q.sil_per_sample = Bit(b[2], 6);
    q.sda = (b[2] >> 3) & 0x03;
    q.gva = (b[2] >> 1) & 0x03;
  }
  if (b.size() >= 4) {
    q.pic = b[3] >> 4;
    q.pic_received = Bit(b[3], 4);
  }
  return q;
}

}  // namespace

std::span<const AsterixItemSpec> Uap021() { return kUap021; }

std::variant<AsterixAdsbReport, AsterixError> Decode021(const Items& item, const Present& present) {
  AsterixAdsbReport r;
  if (!present[k021_010]) {
    return AsterixError{AsterixReject::kMissingItem, "CAT021 record without I021/010"};
  }
  r.sac = item[k021_010][0];
  r.sic = item[k021_010][1];
  if (present[k021_040]) r.descriptor = DecodeDescriptor(item[k021_040]);
  if (present[k021_161]) {
    r.track_number = static_cast<std::uint16_t>(Be(item[k021_161], 0, 2) & 0x0FFF);  // TRNUM
  }
  if (present[k021_071]) {
    r.position_time_s = TimeOfDay(item[k021_071]);
    if (!r.position_time_s) return TimeError("I021/071", item[k021_071]);
  }
  if (present[k021_073]) {
    r.position_received_s = TimeOfDay(item[k021_073]);
    if (!r.position_received_s) return TimeError("I021/073", item[k021_073]);
  }
  if (present[k021_130]) {
    const Bytes b = item[k021_130];
    r.latitude_deg = SignExtend(Be(b, 0, 3), 24) * kDegreesPer24;
    r.longitude_deg = SignExtend(Be(b, 3, 3), 24) * kDegreesPer24;
  }
  if (present[k021_131]) {
    const Bytes b = item[k021_131];
    r.latitude_hr_deg = SignExtend(Be(b, 0, 4), 32) * kDegreesPer32;
    r.longitude_hr_deg = SignExtend(Be(b, 4, 4), 32) * kDegreesPer32;
  }
  if (present[k021_080]) r.address = Be(item[k021_080], 0, 3);
  if (present[k021_140]) {
    const std::uint32_t v = Be(item[k021_140], 0, 2);
    r.geometric_height_ft = SignExtend(v, 16) * kFeetPerHeight;
    r.geometric_height_exceeded = v == kHeightExceeded;
  }
  if (present[k021_090]) r.quality = DecodeQuality(item[k021_090]);
  if (present[k021_145]) r.flight_level = SignExtend(Be(item[k021_145], 0, 2), 16) / 4.0;
  if (present[k021_160]) {  // RE, GS 15 bits × 2^-14 NM/s, TA 16 bits × 360/2^16 °
    const Bytes b = item[k021_160];
    const std::uint32_t gs = Be(b, 0, 2);
    r.ground_speed_exceeded = (gs & 0x8000) != 0;
    r.ground_speed_kt = (gs & 0x7FFF) / 16384.0 * kSecondsPerHour;
    r.track_deg = Be(b, 2, 2) * kDegreesPer16;
  }
  if (present[k021_170]) {
    if (auto callsign = DecodeCallsign(item[k021_170])) {
      r.callsign = std::move(*callsign);
    } else {
      r.callsign_dropped = true;
    }
  }
  if (present[k021_020]) r.emitter_category = item[k021_020][0];  // ECAT
  r.items_skipped = SkippedItems(
      present, FrnMask({k021_010, k021_040, k021_161, k021_071, k021_130, k021_131, k021_080,
                        k021_073, k021_140, k021_090, k021_145, k021_160, k021_170, k021_020}));
  return r;
}

}  // namespace asterix_detail

ObjectCategory AsterixEmitterCategory(std::uint8_t code) {
  // [021] 020 and [062] 380 #21 against DO-260B's sets: 1–6 are A1–A6, 10
  // A7, 11 B1, 12 B2, 16 B3, 15 B4, 13 B6, 14 B7, 20–24 C1–C5.
  switch (code) {
    case 10:
      return ObjectCategory::kRotorcraft;
    case 12:
      return ObjectCategory::kBalloon;
    case 13:
      return ObjectCategory::kUas;
    case 14:
    case 16:
      return ObjectCategory::kUnknown;
    default:
      return code >= 20 ? ObjectCategory::kUnknown : ObjectCategory::kMannedAircraft;
  }
}

std::optional<AircraftReport> AsterixAdsbToReport(const AsterixAdsbReport& report,
                                                  StampNs position_ns) {
  if (!report.address) return std::nullopt;
  const bool high_resolution = report.latitude_hr_deg && report.longitude_hr_deg;
  if (!high_resolution && !(report.latitude_deg && report.longitude_deg)) return std::nullopt;
  AircraftReport a;
  a.icao = IcaoHex(*report.address);
  a.callsign = report.callsign;
  a.latitude_deg = high_resolution ? *report.latitude_hr_deg : *report.latitude_deg;
  a.longitude_deg = high_resolution ? *report.longitude_hr_deg : *report.longitude_deg;
  a.position_ns = position_ns;
  if (report.flight_level) {
    a.altitude_ft = *report.flight_level * 100.0;
  } else if (report.geometric_height_ft && !report.geometric_height_exceeded) {
    // I021/140: above the WGS-84 ellipsoid (the tracker converts each datum).
    a.altitude_ft = report.geometric_height_ft;
    a.altitude_geometric = true;
  }
  if (report.ground_speed_kt && report.track_deg) {
    a.ground_speed_kt = report.ground_speed_kt;
    a.track_deg = report.track_deg;
    a.velocity_ns = position_ns;
  }
  if (report.descriptor && report.descriptor->octets >= 2) a.on_ground = report.descriptor->ground;
  if (report.emitter_category) a.category = AsterixEmitterCategory(*report.emitter_category);
  return a;
}

}  // namespace wellclear::feeds
