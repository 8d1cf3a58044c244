// CAT062 SDPS track messages, [062] Ed. 1.21: the UAP with every item's
// length class (the compound items' subfields each with its own), and the
// decoding of the items of AsterixSystemTrack.
#include <utility>

#include "asterix_items.hpp"

namespace wellclear::feeds {
namespace asterix_detail {
namespace {

// [062] 380 Aircraft Derived Data, 28 subfields in 4 primary octets.
constexpr std::array<AsterixItemSpec, 28> kSub062_380 = {
    Fixed("I062/380/ADR", 3),                    // 1: target address, 24 bits
    Fixed("I062/380/ID", 6),                     // 2: target identification, 8 × 6 bits
    Fixed("I062/380/MHG", 2),                    // 3: magnetic heading
    Fixed("I062/380/IAS", 2),                    // 4: IM + indicated airspeed/Mach, 15
    Fixed("I062/380/TAS", 2),                    // 5: true airspeed
    Fixed("I062/380/SAL", 2),                    // 6: selected altitude, SAS SRC + 13
    Fixed("I062/380/FSS", 2),                    // 7: final state selected altitude, MV AH AM + 13
    Of("I062/380/TIS", Class::kExtended),        // 8: trajectory intent status, NAV NVB spare FX
    Of("I062/380/TID", Class::kRepetitive, 15),  // 9: trajectory intent data, 15 bytes each
    Fixed("I062/380/COM", 2),  // 10: communications/ACAS capability, flight status
    Fixed("I062/380/SAB", 2),  // 11: status reported by ADS-B
    Fixed("I062/380/ACS", 7),  // 12: ACAS resolution advisory report, 56 bits
    Fixed("I062/380/BVR", 2),  // 13: barometric vertical rate
    Fixed("I062/380/GVR", 2),  // 14: geometric vertical rate
    Fixed("I062/380/RAN", 2),  // 15: roll angle
    Fixed("I062/380/TAR", 2),  // 16: track angle rate, TI spare + 7
    Fixed("I062/380/TAN", 2),  // 17: track angle
    Fixed("I062/380/GS", 2),   // 18: ground speed
    Fixed("I062/380/VUN", 1),  // 19: velocity uncertainty
    Fixed("I062/380/MET", 8),  // 20: meteorological data, flags + WS WD TMP TRB
    Fixed("I062/380/EMC", 1),  // 21: emitter category
    Fixed("I062/380/POS", 6),  // 22: position, LAT 24 + LON 24
    Fixed("I062/380/GAL", 2),  // 23: geometric altitude
    Fixed("I062/380/PUN", 1),  // 24: position uncertainty, spare 4 + 4
    Of("I062/380/BDSDATA", Class::kRepetitive, 8),  // 25: BDS register data, 56 + 4 + 4 bits each
    Fixed("I062/380/IAR", 2),                       // 26: indicated airspeed
    Fixed("I062/380/MAC", 2),                       // 27: Mach number
    Fixed("I062/380/BPS", 2),                       // 28: barometric pressure setting, spare 4 + 12
};
// [062] 290 System Track Update Ages, 10 subfields (ADS-C age 2 bytes).
constexpr std::array<AsterixItemSpec, 10> kSub062_290 = {
    Fixed("I062/290/TRK", 1), Fixed("I062/290/PSR", 1), Fixed("I062/290/SSR", 1),
    Fixed("I062/290/MDS", 1), Fixed("I062/290/ADS", 2), Fixed("I062/290/ES", 1),
    Fixed("I062/290/VDL", 1), Fixed("I062/290/UAT", 1), Fixed("I062/290/LOP", 1),
    Fixed("I062/290/MLT", 1)};
// [062] 295 Track Data Ages, 31 subfields of one byte each.
constexpr std::array<AsterixItemSpec, 31> kSub062_295 = {
    Fixed("I062/295/MFL", 1), Fixed("I062/295/MD1", 1), Fixed("I062/295/MD2", 1),
    Fixed("I062/295/MDA", 1), Fixed("I062/295/MD4", 1), Fixed("I062/295/MD5", 1),
    Fixed("I062/295/MHG", 1), Fixed("I062/295/IAS", 1), Fixed("I062/295/TAS", 1),
    Fixed("I062/295/SAL", 1), Fixed("I062/295/FSS", 1), Fixed("I062/295/TID", 1),
    Fixed("I062/295/COM", 1), Fixed("I062/295/SAB", 1), Fixed("I062/295/ACS", 1),
    Fixed("I062/295/BVR", 1), Fixed("I062/295/GVR", 1), Fixed("I062/295/RAN", 1),
    Fixed("I062/295/TAR", 1), Fixed("I062/295/TAN", 1), Fixed("I062/295/GSP", 1),
    Fixed("I062/295/VUN", 1), Fixed("I062/295/MET", 1), Fixed("I062/295/EMC", 1),
    Fixed("I062/295/POS", 1), Fixed("I062/295/GAL", 1), Fixed("I062/295/PUN", 1),
    Fixed("I062/295/MB", 1),  Fixed("I062/295/IAR", 1), Fixed("I062/295/MAC", 1),
    Fixed("I062/295/BPS", 1)};
// [062] 390 Flight Plan Related Data, 18 subfields.
constexpr std::array<AsterixItemSpec, 18> kSub062_390 = {
    Fixed("I062/390/TAG", 2),                   // 1: FPPS SAC, SIC
    Fixed("I062/390/CS", 7),                    // 2: callsign, 7 ASCII characters
    Fixed("I062/390/IFI", 4),                   // 3: IFPS flight ID, TYP spare + 27
    Fixed("I062/390/FCT", 1),                   // 4: flight category
    Fixed("I062/390/TAC", 4),                   // 5: type of aircraft, 4 ASCII characters
    Fixed("I062/390/WTC", 1),                   // 6: wake turbulence category
    Fixed("I062/390/DEP", 4),                   // 7: departure airport, 4 characters
    Fixed("I062/390/DST", 4),                   // 8: destination airport, 4 characters
    Fixed("I062/390/RDS", 3),                   // 9: runway designation, 3 characters
    Fixed("I062/390/CFL", 2),                   // 10: current cleared flight level
    Fixed("I062/390/CTL", 2),                   // 11: current control position, centre + position
    Of("I062/390/TOD", Class::kRepetitive, 4),  // 12: time of departure/arrival, 4 bytes each
    Fixed("I062/390/AST", 6),                   // 13: aircraft stand, 6 characters
    Fixed("I062/390/STS", 1),                   // 14: stand status
    Fixed("I062/390/STD", 7),                   // 15: standard instrument departure
    Fixed("I062/390/STA", 7),                   // 16: standard instrument arrival
    Fixed("I062/390/PEM", 2),                   // 17: pre-emergency Mode 3/A, spare 3 VA + 12
    Fixed("I062/390/PEC", 7),                   // 18: pre-emergency callsign
};
// [062] 110 Mode 5 Data Reports and Extended Mode 1 Code, 7 subfields.
constexpr std::array<AsterixItemSpec, 7> kSub062_110 = {
    Fixed("I062/110/SUM", 1), Fixed("I062/110/PMN", 4), Fixed("I062/110/POS", 6),
    Fixed("I062/110/GA", 2),  Fixed("I062/110/EM1", 2), Fixed("I062/110/TOS", 1),
    Fixed("I062/110/XP", 1)};
// [062] 500 Estimated Accuracies, 8 subfields.
constexpr std::array<AsterixItemSpec, 8> kSub062_500 = {
    Fixed("I062/500/APC", 4),  // 1: σ X, σ Y, 16 bits × 0.5 m each
    Fixed("I062/500/COV", 2),  // 2: XY covariance
    Fixed("I062/500/APW", 4),  // 3: σ latitude, σ longitude, 16 bits × 180/2^25 ° each
    Fixed("I062/500/AGA", 1),  // 4: geometric altitude
    Fixed("I062/500/ABA", 1),  // 5: barometric altitude
    Fixed("I062/500/ATV", 2),  // 6: σ Vx, σ Vy, 8 bits × 0.25 m/s each
    Fixed("I062/500/AA", 2),   // 7: acceleration X, Y
    Fixed("I062/500/ARC", 1),  // 8: rate of climb/descent
};
// [062] 340 Measured Information, 6 subfields.
constexpr std::array<AsterixItemSpec, 6> kSub062_340 = {
    Fixed("I062/340/SID", 2), Fixed("I062/340/POS", 4), Fixed("I062/340/HEIGHT", 2),
    Fixed("I062/340/MDC", 2), Fixed("I062/340/MDA", 2), Fixed("I062/340/TYP", 1)};

// [062] "uap", FRN 1..35, with each item's length class from its definition.
constexpr std::array<AsterixItemSpec, 35> kUap062 = {
    Fixed("I062/010", 2),                     // 1: SAC, SIC
    kSpare,                                   // 2
    Fixed("I062/015", 1),                     // 3: service identification
    Fixed("I062/070", 3),                     // 4: time of track information
    Fixed("I062/105", 8),                     // 5: calculated position WGS-84, 32 + 32
    Fixed("I062/100", 6),                     // 6: calculated position Cartesian, 24 + 24
    Fixed("I062/185", 4),                     // 7: calculated velocity Cartesian, 16 + 16
    Fixed("I062/210", 2),                     // 8: calculated acceleration, 8 + 8
    Fixed("I062/060", 2),                     // 9: track Mode 3/A code
    Fixed("I062/245", 7),                     // 10: target identification, STI spare + 48
    Compound("I062/380", kSub062_380),        // 11: aircraft derived data
    Fixed("I062/040", 2),                     // 12: track number
    Of("I062/080", Class::kExtended),         // 13: track status
    Compound("I062/290", kSub062_290),        // 14: system track update ages
    Fixed("I062/200", 1),                     // 15: mode of movement
    Compound("I062/295", kSub062_295),        // 16: track data ages
    Fixed("I062/136", 2),                     // 17: measured flight level
    Fixed("I062/130", 2),                     // 18: calculated track geometric altitude
    Fixed("I062/135", 2),                     // 19: calculated track barometric altitude, QNH + 15
    Fixed("I062/220", 2),                     // 20: calculated rate of climb/descent
    Compound("I062/390", kSub062_390),        // 21: flight plan related data
    Of("I062/270", Class::kExtended),         // 22: target size and orientation
    Fixed("I062/300", 1),                     // 23: vehicle fleet identification
    Compound("I062/110", kSub062_110),        // 24: Mode 5 data reports, extended Mode 1
    Fixed("I062/120", 2),                     // 25: track Mode 2 code
    Of("I062/510", Class::kRepetitiveFx, 3),  // 26: composed track number, IDENT 8 + TRACK 15 + FX
    Compound("I062/500", kSub062_500),        // 27: estimated accuracies
    Compound("I062/340", kSub062_340),        // 28: measured information
    kSpare,                                   // 29
    kSpare,                                   // 30
    kSpare,                                   // 31
    kSpare,                                   // 32
    kSpare,                                   // 33
    Of("I062/RE", Class::kExplicit),          // 34: reserved expansion field
    Of("I062/SP", Class::kExplicit),          // 35: special purpose field
};

// FRNs (1-based) of the items decoded.
enum Frn062 : int {
  k062_010 = 1,
  k062_070 = 4,
  k062_105 = 5,
  k062_100 = 6,
  k062_185 = 7,
  k062_060 = 9,
  k062_380 = 11,
  k062_040 = 12,
  k062_080 = 13,
  k062_136 = 17,
  k062_130 = 18,
  k062_135 = 19,
  k062_500 = 27,
};
// I062/380 subfields decoded: ADR (#1), ID (#2), EMC (#21).
constexpr std::size_t kSub380Adr = 0, kSub380Id = 1, kSub380Emc = 20;

constexpr double kDegreesPer25 = 180.0 / 33554432.0;  // I062/105, I062/500 APW: 180/2^25 °

bool Bit(std::uint8_t octet, int bit) { return (octet & (1u << (bit - 1))) != 0; }

// [062] 080, the seven parts of Ed. 1.21 (bit 1 of each is FX).
AsterixTrackStatus DecodeStatus(Bytes b) {
  AsterixTrackStatus s;
  s.octets = static_cast<int>(b.size());
  s.mono_sensor = Bit(b[0], 8);
  s.spi = Bit(b[0], 7);
  s.geometric_height_reliable = Bit(b[0], 6);
  s.altitude_source = (b[0] >> 2) & 0x07;
  s.tentative = Bit(b[0], 2);
  if (b.size() >= 2) {
    s.simulated = Bit(b[1], 8);
    s.last_message = Bit(b[1], 7);
    s.first_message = Bit(b[1], 6);
    s.flight_plan_correlated = Bit(b[1], 5);
    s.adsb_inconsistent = Bit(b[1], 4);
    s.slave_track_promotion = Bit(b[1], 3);
    s.background_service = Bit(b[1], 2);
  }
  if (b.size() >= 3) {
    s.amalgamated = Bit(b[2], 8);
    s.mode4 = (b[2] >> 5) & 0x03;
    s.military_emergency = Bit(b[2], 5);
    s.military_identification = Bit(b[2], 4);
    s.mode5 = (b[2] >> 1) & 0x03;
  }
  if (b.size() >= 4) {
    s.coasting = Bit(b[3], 8);
    s.psr_coasting = Bit(b[3], 7);
    s.ssr_coasting = Bit(b[3], 6);
    s.mode_s_coasting = Bit(b[3], 5);
    s.adsb_coasting = Bit(b[3], 4);
    s.special_used_code = Bit(b[3], 3);
    s.assigned_code_conflict = Bit(b[3], 2);
  }
  if (b.size() >= 5) {
    s.surveillance_data_source = b[4] >> 6;
    s.emergency = (b[4] >> 3) & 0x07;
    s.potential_false_track = Bit(b[4], 3);
    s.flight_plan_data = Bit(b[4], 2);
  }
  if (b.size() >= 6) {
    s.duplicate_mode3a = Bit(b[5], 8);
    s.duplicate_flight_plan = Bit(b[5], 7);
    s.duplicate_manual = Bit(b[5], 6);
    s.surface = Bit(b[5], 5);
    s.duplicate_flight_id = Bit(b[5], 4);
    s.inconsistent_emergency = Bit(b[5], 3);
    s.mlat_coasting = Bit(b[5], 2);
  }
  if (b.size() >= 7) s.mode5_coasting = Bit(b[6], 8);
  return s;
}

}  // namespace

std::span<const AsterixItemSpec> Uap062() { return kUap062; }

std::variant<AsterixSystemTrack, AsterixError> Decode062(const Items& item,
                                                         const Present& present) {
  AsterixSystemTrack t;
  if (!present[k062_010]) {
    return AsterixError{AsterixReject::kMissingItem, "CAT062 record without I062/010"};
  }
  t.sac = item[k062_010][0];
  t.sic = item[k062_010][1];
  if (present[k062_070]) {
    t.time_of_track_s = TimeOfDay(item[k062_070]);
    if (!t.time_of_track_s) return TimeError("I062/070", item[k062_070]);
  }
  if (present[k062_105]) {
    const Bytes b = item[k062_105];
    t.latitude_deg = SignExtend(Be(b, 0, 4), 32) * kDegreesPer25;
    t.longitude_deg = SignExtend(Be(b, 4, 4), 32) * kDegreesPer25;
  }
  if (present[k062_100]) {
    const Bytes b = item[k062_100];
    t.x_m = SignExtend(Be(b, 0, 3), 24) * 0.5;
    t.y_m = SignExtend(Be(b, 3, 3), 24) * 0.5;
  }
  if (present[k062_185]) {
    const Bytes b = item[k062_185];
    t.vx_mps = SignExtend(Be(b, 0, 2), 16) * 0.25;
    t.vy_mps = SignExtend(Be(b, 2, 2), 16) * 0.25;
  }
  if (present[k062_060]) {  // V G CH spare MODE3A(12)
    const std::uint32_t v = Be(item[k062_060], 0, 2);
    t.mode3a = AsterixTrackMode3A{static_cast<std::uint16_t>(v & 0x0FFF), (v & 0x8000) != 0,
                                  (v & 0x4000) != 0, (v & 0x2000) != 0};
  }
  if (present[k062_380]) {  // subfields ADR, ID and EMC; the record walk checked the rest
    std::array<Bytes, kSub380Emc + 1> sub{};
    WalkCompound(kUap062[k062_380 - 1], item[k062_380], sub);
    if (!sub[kSub380Adr].empty()) t.address = Be(sub[kSub380Adr], 0, 3);
    if (!sub[kSub380Id].empty()) {
      if (auto callsign = DecodeCallsign(sub[kSub380Id])) {
        t.callsign = std::move(*callsign);
      } else {
        t.callsign_dropped = true;
      }
    }
    if (!sub[kSub380Emc].empty()) t.emitter_category = sub[kSub380Emc][0];
  }
  if (present[k062_040]) t.track_number = static_cast<std::uint16_t>(Be(item[k062_040], 0, 2));
  if (present[k062_080]) t.status = DecodeStatus(item[k062_080]);
  if (present[k062_136]) t.flight_level = SignExtend(Be(item[k062_136], 0, 2), 16) / 4.0;
  if (present[k062_130])  // 16 bits × 25/2^2 ft
    t.geometric_altitude_ft = SignExtend(Be(item[k062_130], 0, 2), 16) * 6.25;
  if (present[k062_135]) {  // QNH (bit 16), CTB 15 bits × 1/4 FL
    const std::uint32_t v = Be(item[k062_135], 0, 2);
    t.barometric_altitude_qnh = (v & 0x8000) != 0;
    t.barometric_altitude_fl = SignExtend(v & 0x7FFF, 15) / 4.0;
  }
  if (present[k062_500]) {  // subfields APC (1), APW (3), ATV (6)
    std::array<Bytes, 6> sub{};
    WalkCompound(kUap062[k062_500 - 1], item[k062_500], sub);
    AsterixTrackAccuracy a;
    if (!sub[0].empty()) {
      a.sigma_x_m = Be(sub[0], 0, 2) * 0.5;
      a.sigma_y_m = Be(sub[0], 2, 2) * 0.5;
    }
    if (!sub[2].empty()) {
      a.sigma_latitude_deg = Be(sub[2], 0, 2) * kDegreesPer25;
      a.sigma_longitude_deg = Be(sub[2], 2, 2) * kDegreesPer25;
    }
    if (!sub[5].empty()) {
      a.sigma_vx_mps = sub[5][0] * 0.25;
      a.sigma_vy_mps = sub[5][1] * 0.25;
    }
    t.accuracy = a;
  }
  t.items_skipped = SkippedItems(
      present, FrnMask({k062_010, k062_070, k062_105, k062_100, k062_185, k062_060, k062_380,
                        k062_040, k062_080, k062_136, k062_130, k062_135, k062_500}));
  return t;
}

}  // namespace asterix_detail

ObjectCategory AsterixSystemTrackCategory(const AsterixSystemTrack& track) {
  if (track.emitter_category) return AsterixEmitterCategory(*track.emitter_category);
  return track.address ? ObjectCategory::kMannedAircraft : ObjectCategory::kUnknown;
}

std::optional<AsterixTrackAltitude> AsterixSystemTrackAltitude(const AsterixSystemTrack& track) {
  // [062] 080 SRC: 1 GNSS, 2 3D radar, 3 triangulation and 7 multilateration
  // measure the height; 4 coverage, 5 a speed look-up table and 6 a default
  // height guess it, and 0 is no source.
  const int src = track.status ? track.status->altitude_source : 0;
  const bool measured = src == 1 || src == 2 || src == 3 || src == 7;
  const bool geometric = track.geometric_altitude_ft.has_value() && measured;
  const AsterixTrackAltitude from_geometric{track.geometric_altitude_ft.value_or(0.0),
                                            AltitudeSource::kGeometric, false};
  if (geometric && track.status->geometric_height_reliable) return from_geometric;
  if (track.flight_level) {
    return AsterixTrackAltitude{*track.flight_level * 100.0, AltitudeSource::kPressure, false};
  }
  if (track.barometric_altitude_fl) {
    return AsterixTrackAltitude{*track.barometric_altitude_fl * 100.0, AltitudeSource::kPressure,
                                track.barometric_altitude_qnh};
  }
  if (geometric) return from_geometric;
  return std::nullopt;
}
}  // namespace wellclear::feeds
