#include "wellclear/feeds/asterix_encode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "wellclear/core/format.hpp"

namespace wellclear::feeds {
namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr double kTimeLsb = 1.0 / 128.0;                          // every time of day, I034/041
constexpr std::int64_t kTicksPerDay = std::int64_t{86400} * 128;  // [048] 140: < 86400 s
constexpr double kAngle16 = 360.0 / 65536.0;                      // I048/040, /200, I021/160
constexpr double kDegreesPer23 = 180.0 / 8388608.0;               // I034/120, I021/130: 180/2^23 °
constexpr double kDegreesPer25 = 180.0 / 33554432.0;              // I062/105, I062/500 APW
constexpr double kDegreesPer30 = 180.0 / 1073741824.0;            // I021/131
constexpr double kNmPerSecondLsb = 1.0 / 16384.0;                 // I048/200, I021/160: 2^-14 NM/s

// A refusal inside one record; EncodeRecord turns it into the Error.
struct Refusal {
  std::string message;
};

[[noreturn]] void Refuse(std::string_view item, std::string_view field, double value,
                         std::string_view why) {
  throw Refusal{std::string(item) + " " + std::string(field) + " " + FormatNumber(value) + ": " +
                std::string(why)};
}

void Finite(std::string_view item, std::string_view field, double value) {
  if (!std::isfinite(value)) Refuse(item, field, value, "not a finite number");
}

// `value` / `lsb` rounded, which must lie in [min, max].
std::int64_t Scaled(std::string_view item, std::string_view field, double value, double lsb,
                    std::int64_t min, std::int64_t max) {
  Finite(item, field, value);
  const double n = std::round(value / lsb);
  if (n < static_cast<double>(min) || n > static_cast<double>(max)) {
    Refuse(item, field, value,
           "outside " + FormatNumber(static_cast<double>(min) * lsb) + "…" +
               FormatNumber(static_cast<double>(max) * lsb));
  }
  return static_cast<std::int64_t>(n);
}

// Two's complement in `bits` bits of a value scaled by `lsb`.
std::uint32_t Signed(std::string_view item, std::string_view field, double value, double lsb,
                     int bits) {
  const std::int64_t half = std::int64_t{1} << (bits - 1);
  const std::int64_t n = Scaled(item, field, value, lsb, -half, half - 1);
  return static_cast<std::uint32_t>(n) & static_cast<std::uint32_t>((std::int64_t{1} << bits) - 1);
}

std::uint32_t Unsigned(std::string_view item, std::string_view field, double value, double lsb,
                       int bits) {
  return static_cast<std::uint32_t>(
      Scaled(item, field, value, lsb, 0, (std::int64_t{1} << bits) - 1));
}

// An angle modulo 360 °, in 2^bits steps of the circle.
std::uint32_t Angle(std::string_view item, std::string_view field, double degrees, int bits) {
  Finite(item, field, degrees);
  const double steps = std::ldexp(1.0, bits);
  double n = std::round(degrees / 360.0 * steps);
  n = std::fmod(n, steps);
  if (n < 0) n += steps;
  return static_cast<std::uint32_t>(n);
}

// A time of day, 24 bits × 1/128 s: 0 ≤ t < 86400, rounding up to midnight gives 0.
std::uint32_t TimeOfDay(std::string_view item, double seconds) {
  Finite(item, "time of day", seconds);
  if (seconds < 0 || seconds >= 86400.0) {
    Refuse(item, "time of day", seconds, "outside 0 ≤ t < 86400 s");
  }
  const auto n = static_cast<std::int64_t>(std::round(seconds / kTimeLsb));
  return static_cast<std::uint32_t>(n % kTicksPerDay);
}

std::uint32_t Latitude(std::string_view item, double degrees, double lsb, int bits) {
  Finite(item, "latitude", degrees);
  if (degrees < -90.0 || degrees > 90.0) Refuse(item, "latitude", degrees, "outside ±90 °");
  return Signed(item, "latitude", degrees, lsb, bits);
}

// A longitude in [−180, 180]; one that rounds to the field's +180 ° (past
// its largest value) is the same meridian as −180 °.
std::uint32_t Longitude(std::string_view item, double degrees, double lsb, int bits) {
  Finite(item, "longitude", degrees);
  if (degrees < -180.0 || degrees > 180.0) Refuse(item, "longitude", degrees, "outside ±180 °");
  const std::int64_t half = std::int64_t{1} << (bits - 1);
  if (std::round(degrees / lsb) >= static_cast<double>(half)) degrees -= 360.0;
  return Signed(item, "longitude", degrees, lsb, bits);
}

// An integer code of `bits` bits.
std::uint32_t Code(std::string_view item, std::string_view field, std::int64_t value, int bits) {
  if (value < 0 || value >= (std::int64_t{1} << bits)) {
    throw Refusal{std::string(item) + " " + std::string(field) + " " + std::to_string(value) +
                  ": wider than " + std::to_string(bits) + " bits"};
  }
  return static_cast<std::uint32_t>(value);
}

void PutBe(Bytes& out, std::uint32_t value, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

// ICAO Annex 10 Vol IV Table 3-9: 'A'–'Z' → 1–26, space → 32, '0'–'9' →
// 48–57; padded with spaces to 8 characters, 6 bytes.
void PutCallsign(Bytes& out, std::string_view item, std::string_view text) {
  if (text.size() > 8) {
    throw Refusal{std::string(item) + " call sign \"" + std::string(text) +
                  "\": more than 8 characters"};
  }
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    const char c = i < text.size() ? text[i] : ' ';
    unsigned code = 0;
    if (c >= 'A' && c <= 'Z') {
      code = static_cast<unsigned>(c - 'A' + 1);
    } else if (c >= '0' && c <= '9') {
      code = static_cast<unsigned>(c - '0' + 48);
    } else if (c == ' ') {
      code = 32;
    } else {
      throw Refusal{std::string(item) + " call sign \"" + std::string(text) + "\": character '" +
                    std::string(1, c) + "' is not in ICAO Annex 10 Table 3-9"};
    }
    bits = (bits << 6) | code;
  }
  for (int i = 5; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

// Parts of an extended item [P1 items]: each octet's data in bits 8..2, FX
// on all but the last. `parts` are written up to `octets` or to the last
// non-zero one, whichever is further.
void PutExtended(Bytes& out, std::initializer_list<std::uint8_t> parts, int octets) {
  std::size_t n = 1;
  std::size_t i = 0;
  for (const std::uint8_t p : parts) {
    ++i;
    if ((p & 0xFE) != 0) n = std::max(n, i);
  }
  n = std::max(n, static_cast<std::size_t>(std::max(octets, 1)));
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint8_t p = j < parts.size() ? *(parts.begin() + j) : 0;
    out.push_back(static_cast<std::uint8_t>((p & 0xFE) | (j + 1 < n ? 1 : 0)));
  }
}

std::uint8_t Flag(bool set, int bit) {
  return set ? static_cast<std::uint8_t>(1u << (bit - 1)) : 0;
}

// Items by FRN in increasing order, then the FSPEC in front [P1 record]:
// FRN 1, 2, ... are bits 8..2 of octet 1, then of octet 2, ...; FX (bit 1)
// on all but the last.
class RecordWriter {
 public:
  /// The bytes of item `frn`, which must come after the previous one's.
  Bytes& Item(int frn) {
    fspec_.resize(std::max(fspec_.size(), static_cast<std::size_t>((frn + 6) / 7)), 0);
    fspec_[static_cast<std::size_t>((frn - 1) / 7)] |=
        static_cast<std::uint8_t>(0x80 >> ((frn - 1) % 7));
    return body_;
  }
  Bytes Finish() {
    if (fspec_.empty()) fspec_.push_back(0);
    for (std::size_t i = 0; i + 1 < fspec_.size(); ++i) fspec_[i] |= 0x01;
    Bytes out = std::move(fspec_);
    out.insert(out.end(), body_.begin(), body_.end());
    return out;
  }

 private:
  Bytes fspec_, body_;
};

// A compound item [P1 items]: primary subfield (subfield i at octet i / 7,
// bit 8 − i % 7; FX on all but the last octet), then the subfields given,
// by 0-based index in increasing order.
class CompoundWriter {
 public:
  Bytes& Sub(int index) {
    primary_.resize(std::max(primary_.size(), static_cast<std::size_t>(index / 7 + 1)), 0);
    primary_[static_cast<std::size_t>(index / 7)] |= static_cast<std::uint8_t>(0x80 >> (index % 7));
    return body_;
  }
  [[nodiscard]] bool empty() const { return primary_.empty(); }
  void Finish(Bytes& out) {
    for (std::size_t i = 0; i + 1 < primary_.size(); ++i) primary_[i] |= 0x01;
    out.insert(out.end(), primary_.begin(), primary_.end());
    out.insert(out.end(), body_.begin(), body_.end());
  }

 private:
  Bytes primary_, body_;
};

// --- CAT048, [048] ------------------------------------------------------------

Bytes Record048(const AsterixPlot& p) {
  RecordWriter w;
  PutBe(w.Item(1), (std::uint32_t{p.sac} << 8) | p.sic, 2);  // I048/010
  if (p.time_of_day_s) PutBe(w.Item(2), TimeOfDay("I048/140", *p.time_of_day_s), 3);
  if (p.descriptor) {  // I048/020: TYP SIM RDP SPI RAB FX | TST ERR XPP ME MI FOE/FRI FX
    const AsterixTargetDescriptor& d = *p.descriptor;
    const auto first = static_cast<std::uint8_t>(
        (Code("I048/020", "TYP", static_cast<int>(d.type), 3) << 5) | Flag(d.simulated, 5) |
        Flag(d.rdp_chain_2, 4) | Flag(d.spi, 3) | Flag(d.field_monitor, 2));
    const auto second = static_cast<std::uint8_t>(
        Flag(d.test, 8) | Flag(d.extended_range, 7) | Flag(d.x_pulse, 6) |
        Flag(d.military_emergency, 5) | Flag(d.military_identification, 4) |
        (Code("I048/020", "FOE/FRI", d.foe_fri, 2) << 1));
    PutExtended(w.Item(3), {first, second}, d.octets);
  }
  if (p.rho_nm || p.theta_deg) {  // I048/040: RHO 16 bits × 1/256 NM, THETA 360/2^16 °
    if (!p.rho_nm || !p.theta_deg) throw Refusal{"I048/040: RHO and THETA go together"};
    Bytes& b = w.Item(4);
    PutBe(b, Unsigned("I048/040", "RHO", *p.rho_nm, 1.0 / 256.0, 16), 2);
    PutBe(b, Angle("I048/040", "THETA", *p.theta_deg, 16), 2);
  }
  if (p.mode3a) {  // I048/070: V G L spare MODE3A(12)
    const AsterixMode3A& m = *p.mode3a;
    PutBe(w.Item(5),
          (m.not_validated ? 0x8000u : 0) | (m.garbled ? 0x4000u : 0) | (m.smoothed ? 0x2000u : 0) |
              Code("I048/070", "Mode-3/A", m.code, 12),
          2);
  }
  if (p.flight_level) {  // I048/090: V G FL(14, two's complement × 1/4 FL)
    const AsterixFlightLevel& f = *p.flight_level;
    PutBe(w.Item(6),
          (f.not_validated ? 0x8000u : 0) | (f.garbled ? 0x4000u : 0) |
              Signed("I048/090", "FL", f.flight_level, 0.25, 14),
          2);
  }
  if (p.address) PutBe(w.Item(8), Code("I048/220", "address", *p.address, 24), 3);
  if (!p.callsign.empty()) PutCallsign(w.Item(9), "I048/240", p.callsign);
  if (p.track_number) PutBe(w.Item(11), Code("I048/161", "TRN", *p.track_number, 12), 2);
  if (p.ground_speed_kt || p.heading_deg) {  // I048/200: GSP 2^-14 NM/s, HDG 360/2^16 °
    if (!p.ground_speed_kt || !p.heading_deg) throw Refusal{"I048/200: GSP and HDG go together"};
    Bytes& b = w.Item(13);
    PutBe(b, Unsigned("I048/200", "GSP (kt)", *p.ground_speed_kt / 3600.0, kNmPerSecondLsb, 16), 2);
    PutBe(b, Angle("I048/200", "HDG", *p.heading_deg, 16), 2);
  }
  return w.Finish();
}

// --- CAT034, [034] ------------------------------------------------------------

Bytes Record034(const AsterixServiceMessage& m) {
  RecordWriter w;
  PutBe(w.Item(1), (std::uint32_t{m.sac} << 8) | m.sic, 2);  // I034/010
  w.Item(2).push_back(m.type);                               // I034/000
  if (m.time_of_day_s) PutBe(w.Item(3), TimeOfDay("I034/030", *m.time_of_day_s), 3);
  if (m.sector_deg)
    w.Item(4).push_back(static_cast<std::uint8_t>(Angle("I034/020", "sector", *m.sector_deg, 8)));
  if (m.rotation_period_s) {  // I034/041: 16 bits × 1/128 s
    PutBe(w.Item(5), Unsigned("I034/041", "period", *m.rotation_period_s, kTimeLsb, 16), 2);
  }
  const bool any = m.source_height_m || m.source_latitude_deg || m.source_longitude_deg;
  if (any) {  // I034/120: height 16-bit signed m, LAT/LON 24-bit × 180/2^23 °
    if (!m.source_height_m || !m.source_latitude_deg || !m.source_longitude_deg) {
      throw Refusal{"I034/120: height, latitude and longitude go together"};
    }
    Bytes& b = w.Item(11);
    PutBe(b, Signed("I034/120", "height (m)", *m.source_height_m, 1.0, 16), 2);
    PutBe(b, Latitude("I034/120", *m.source_latitude_deg, kDegreesPer23, 24), 3);
    PutBe(b, Longitude("I034/120", *m.source_longitude_deg, kDegreesPer23, 24), 3);
  }
  return w.Finish();
}

// --- CAT021, [021] ------------------------------------------------------------

Bytes Record021(const AsterixAdsbReport& r) {
  RecordWriter w;
  PutBe(w.Item(1), (std::uint32_t{r.sac} << 8) | r.sic, 2);  // I021/010
  if (r.descriptor) {                                        // I021/040
    const AsterixAdsbDescriptor& d = *r.descriptor;
    const auto first =
        static_cast<std::uint8_t>((Code("I021/040", "ATP", d.address_type, 3) << 5) |
                                  (Code("I021/040", "ARC", d.altitude_reporting, 2) << 3) |
                                  Flag(d.range_check, 3) | Flag(d.field_monitor, 2));
    const auto second = static_cast<std::uint8_t>(
        Flag(d.differential_correction, 8) | Flag(d.ground, 7) | Flag(d.simulated, 6) |
        Flag(d.test, 5) | Flag(d.selected_altitude_available, 4) |
        (Code("I021/040", "CL", d.confidence_level, 2) << 1));
    const auto third = static_cast<std::uint8_t>(
        Flag(d.list_lookup_failed, 7) | Flag(d.independent_position_failed, 6) | Flag(d.no_go, 5) |
        Flag(d.cpr_failed, 4) | Flag(d.local_decoding_jump, 3) | Flag(d.range_check_failed, 2));
    PutExtended(w.Item(2), {first, second, third}, d.octets);
  }
  if (r.track_number) PutBe(w.Item(3), Code("I021/161", "TRNUM", *r.track_number, 12), 2);
  if (r.position_time_s) PutBe(w.Item(5), TimeOfDay("I021/071", *r.position_time_s), 3);
  if (r.latitude_deg || r.longitude_deg) {  // I021/130: 24 bits × 180/2^23 ° each
    if (!r.latitude_deg || !r.longitude_deg) throw Refusal{"I021/130: LAT and LON go together"};
    Bytes& b = w.Item(6);
    PutBe(b, Latitude("I021/130", *r.latitude_deg, kDegreesPer23, 24), 3);
    PutBe(b, Longitude("I021/130", *r.longitude_deg, kDegreesPer23, 24), 3);
  }
  if (r.latitude_hr_deg || r.longitude_hr_deg) {  // I021/131: 32 bits × 180/2^30 ° each
    if (!r.latitude_hr_deg || !r.longitude_hr_deg) {
      throw Refusal{"I021/131: LAT and LON go together"};
    }
    Bytes& b = w.Item(7);
    PutBe(b, Latitude("I021/131", *r.latitude_hr_deg, kDegreesPer30, 32), 4);
    PutBe(b, Longitude("I021/131", *r.longitude_hr_deg, kDegreesPer30, 32), 4);
  }
  if (r.address) PutBe(w.Item(11), Code("I021/080", "address", *r.address, 24), 3);
  if (r.position_received_s) PutBe(w.Item(12), TimeOfDay("I021/073", *r.position_received_s), 3);
  if (r.geometric_height_ft) {  // I021/140: 16-bit signed × 6.25 ft, 0x7FFF "greater than"
    const double h = *r.geometric_height_ft;
    Finite("I021/140", "height (ft)", h);
    const bool exceeded = r.geometric_height_exceeded || std::round(h / 6.25) >= 0x7FFF;
    PutBe(w.Item(16), exceeded ? 0x7FFFu : Signed("I021/140", "height (ft)", h, 6.25, 16), 2);
  }
  if (r.quality) {  // I021/090
    const AsterixAdsbQuality& q = *r.quality;
    const auto first =
        static_cast<std::uint8_t>((Code("I021/090", "NUCr/NACv", q.nuc_r_nac_v, 3) << 5) |
                                  (Code("I021/090", "NUCp/NIC", q.nuc_p_nic, 4) << 1));
    const auto second = static_cast<std::uint8_t>(
        (Code("I021/090", "NICbaro", q.nic_baro, 1) << 7) |
        (Code("I021/090", "SIL", q.sil, 2) << 5) | (Code("I021/090", "NACp", q.nac_p, 4) << 1));
    const auto third = static_cast<std::uint8_t>(Flag(q.sil_per_sample, 6) |
                                                 (Code("I021/090", "SDA", q.sda, 2) << 3) |
                                                 (Code("I021/090", "GVA", q.gva, 2) << 1));
    const auto fourth = static_cast<std::uint8_t>((Code("I021/090", "PIC", q.pic, 4) << 4) |
                                                  Flag(q.pic_received, 4));
    PutExtended(w.Item(17), {first, second, third, fourth}, q.octets);
  }
  if (r.flight_level) PutBe(w.Item(21), Signed("I021/145", "FL", *r.flight_level, 0.25, 16), 2);
  if (r.ground_speed_kt || r.track_deg) {  // I021/160: RE, GS 15 bits × 2^-14 NM/s, TA 16 bits
    if (!r.ground_speed_kt || !r.track_deg) throw Refusal{"I021/160: GS and TA go together"};
    const double nm_s = *r.ground_speed_kt / 3600.0;
    Finite("I021/160", "GS (kt)", *r.ground_speed_kt);
    if (nm_s < 0) Refuse("I021/160", "GS (kt)", *r.ground_speed_kt, "negative");
    const double n = std::round(nm_s / kNmPerSecondLsb);
    const bool exceeded = r.ground_speed_exceeded || n > 0x7FFF;
    const std::uint32_t gs = n > 0x7FFF ? 0x7FFFu : static_cast<std::uint32_t>(n);
    Bytes& b = w.Item(26);
    PutBe(b, (exceeded ? 0x8000u : 0) | gs, 2);
    PutBe(b, Angle("I021/160", "TA", *r.track_deg, 16), 2);
  }
  if (!r.callsign.empty()) PutCallsign(w.Item(29), "I021/170", r.callsign);
  if (r.emitter_category) w.Item(30).push_back(*r.emitter_category);  // I021/020 ECAT
  return w.Finish();
}

// --- CAT062, [062] ------------------------------------------------------------

Bytes Record062(const AsterixSystemTrack& t) {
  RecordWriter w;
  PutBe(w.Item(1), (std::uint32_t{t.sac} << 8) | t.sic, 2);  // I062/010
  if (t.time_of_track_s) PutBe(w.Item(4), TimeOfDay("I062/070", *t.time_of_track_s), 3);
  if (t.latitude_deg || t.longitude_deg) {  // I062/105: 32 bits × 180/2^25 ° each
    if (!t.latitude_deg || !t.longitude_deg) throw Refusal{"I062/105: LAT and LON go together"};
    Bytes& b = w.Item(5);
    PutBe(b, Latitude("I062/105", *t.latitude_deg, kDegreesPer25, 32), 4);
    PutBe(b, Longitude("I062/105", *t.longitude_deg, kDegreesPer25, 32), 4);
  }
  if (t.x_m || t.y_m) {  // I062/100: 24 bits × 0.5 m each
    if (!t.x_m || !t.y_m) throw Refusal{"I062/100: X and Y go together"};
    Bytes& b = w.Item(6);
    PutBe(b, Signed("I062/100", "X (m)", *t.x_m, 0.5, 24), 3);
    PutBe(b, Signed("I062/100", "Y (m)", *t.y_m, 0.5, 24), 3);
  }
  if (t.vx_mps || t.vy_mps) {  // I062/185: 16 bits × 0.25 m/s each
    if (!t.vx_mps || !t.vy_mps) throw Refusal{"I062/185: VX and VY go together"};
    Bytes& b = w.Item(7);
    PutBe(b, Signed("I062/185", "VX (m/s)", *t.vx_mps, 0.25, 16), 2);
    PutBe(b, Signed("I062/185", "VY (m/s)", *t.vy_mps, 0.25, 16), 2);
  }
  if (t.mode3a) {  // I062/060: V G CH spare MODE3A(12)
    const AsterixTrackMode3A& m = *t.mode3a;
    PutBe(w.Item(9),
          (m.not_validated ? 0x8000u : 0) | (m.garbled ? 0x4000u : 0) | (m.changed ? 0x2000u : 0) |
              Code("I062/060", "Mode-3/A", m.code, 12),
          2);
  }
  if (t.address || !t.callsign.empty() || t.emitter_category) {
    CompoundWriter c;  // I062/380 subfields ADR (#1), ID (#2), EMC (#21)
    if (t.address) PutBe(c.Sub(0), Code("I062/380", "ADR", *t.address, 24), 3);
    if (!t.callsign.empty()) PutCallsign(c.Sub(1), "I062/380 ID", t.callsign);
    if (t.emitter_category) c.Sub(20).push_back(*t.emitter_category);
    c.Finish(w.Item(11));
  }
  if (t.track_number) PutBe(w.Item(12), *t.track_number, 2);  // I062/040
  if (t.status) {                                             // I062/080
    const AsterixTrackStatus& s = *t.status;
    const auto p1 = static_cast<std::uint8_t>(
        Flag(s.mono_sensor, 8) | Flag(s.spi, 7) | Flag(s.geometric_height_reliable, 6) |
        (Code("I062/080", "SRC", s.altitude_source, 3) << 2) | Flag(s.tentative, 2));
    const auto p2 = static_cast<std::uint8_t>(
        Flag(s.simulated, 8) | Flag(s.last_message, 7) | Flag(s.first_message, 6) |
        Flag(s.flight_plan_correlated, 5) | Flag(s.adsb_inconsistent, 4) |
        Flag(s.slave_track_promotion, 3) | Flag(s.background_service, 2));
    const auto p3 = static_cast<std::uint8_t>(
        Flag(s.amalgamated, 8) | (Code("I062/080", "MD4", s.mode4, 2) << 5) |
        Flag(s.military_emergency, 5) | Flag(s.military_identification, 4) |
        (Code("I062/080", "MD5", s.mode5, 2) << 1));
    const auto p4 = static_cast<std::uint8_t>(
        Flag(s.coasting, 8) | Flag(s.psr_coasting, 7) | Flag(s.ssr_coasting, 6) |
        Flag(s.mode_s_coasting, 5) | Flag(s.adsb_coasting, 4) | Flag(s.special_used_code, 3) |
        Flag(s.assigned_code_conflict, 2));
    const auto p5 =
        static_cast<std::uint8_t>((Code("I062/080", "SDS", s.surveillance_data_source, 2) << 6) |
                                  (Code("I062/080", "EMS", s.emergency, 3) << 3) |
                                  Flag(s.potential_false_track, 3) | Flag(s.flight_plan_data, 2));
    const auto p6 = static_cast<std::uint8_t>(
        Flag(s.duplicate_mode3a, 8) | Flag(s.duplicate_flight_plan, 7) |
        Flag(s.duplicate_manual, 6) | Flag(s.surface, 5) | Flag(s.duplicate_flight_id, 4) |
        Flag(s.inconsistent_emergency, 3) | Flag(s.mlat_coasting, 2));
    const auto p7 = Flag(s.mode5_coasting, 8);
    PutExtended(w.Item(13), {p1, p2, p3, p4, p5, p6, p7}, s.octets);
  }
  if (t.flight_level) PutBe(w.Item(17), Signed("I062/136", "FL", *t.flight_level, 0.25, 16), 2);
  if (t.geometric_altitude_ft) {  // I062/130: 16 bits × 6.25 ft
    PutBe(w.Item(18), Signed("I062/130", "altitude (ft)", *t.geometric_altitude_ft, 6.25, 16), 2);
  }
  if (t.barometric_altitude_fl) {  // I062/135: QNH, CTB 15 bits × 1/4 FL
    PutBe(w.Item(19),
          (t.barometric_altitude_qnh ? 0x8000u : 0) |
              Signed("I062/135", "CTB (FL)", *t.barometric_altitude_fl, 0.25, 15),
          2);
  } else if (t.barometric_altitude_qnh) {
    throw Refusal{"I062/135: QNH without CTB"};
  }
  if (t.accuracy) {  // I062/500 subfields APC (1), APW (3), ATV (6)
    const AsterixTrackAccuracy& a = *t.accuracy;
    CompoundWriter c;
    if (a.sigma_x_m || a.sigma_y_m) {
      if (!a.sigma_x_m || !a.sigma_y_m) throw Refusal{"I062/500 APC: X and Y go together"};
      Bytes& b = c.Sub(0);
      PutBe(b, Unsigned("I062/500 APC", "X (m)", *a.sigma_x_m, 0.5, 16), 2);
      PutBe(b, Unsigned("I062/500 APC", "Y (m)", *a.sigma_y_m, 0.5, 16), 2);
    }
    if (a.sigma_latitude_deg || a.sigma_longitude_deg) {
      if (!a.sigma_latitude_deg || !a.sigma_longitude_deg) {
        throw Refusal{"I062/500 APW: LAT and LON go together"};
      }
      Bytes& b = c.Sub(2);
      PutBe(b, Unsigned("I062/500 APW", "LAT (°)", *a.sigma_latitude_deg, kDegreesPer25, 16), 2);
      PutBe(b, Unsigned("I062/500 APW", "LON (°)", *a.sigma_longitude_deg, kDegreesPer25, 16), 2);
    }
    if (a.sigma_vx_mps || a.sigma_vy_mps) {
      if (!a.sigma_vx_mps || !a.sigma_vy_mps) throw Refusal{"I062/500 ATV: X and Y go together"};
      Bytes& b = c.Sub(5);
      b.push_back(
          static_cast<std::uint8_t>(Unsigned("I062/500 ATV", "X (m/s)", *a.sigma_vx_mps, 0.25, 8)));
      b.push_back(
          static_cast<std::uint8_t>(Unsigned("I062/500 ATV", "Y (m/s)", *a.sigma_vy_mps, 0.25, 8)));
    }
    Bytes& item = w.Item(27);
    if (c.empty()) {
      item.push_back(0);  // a primary subfield without a bit: an empty, valid compound
    } else {
      c.Finish(item);
    }
  }
  return w.Finish();
}

template <typename T, typename F>
Result<Bytes> EncodeRecord(const char* category, int index, const T& value, F encode) {
  try {
    return encode(value);
  } catch (const Refusal& r) {
    return Error{std::string(category) + " record " + std::to_string(index) + ": " + r.message};
  }
}

template <typename T, typename F>
Result<Bytes> EncodeBlock(std::uint8_t cat, const char* category, std::span<const T> records,
                          F encode) {
  if (records.empty()) return Error{std::string(category) + " block without a record"};
  Bytes out{cat, 0, 0};
  int index = 0;
  for (const T& r : records) {
    auto record = EncodeRecord(category, ++index, r, encode);
    if (!record) return record.error();
    out.insert(out.end(), record.value().begin(), record.value().end());
  }
  if (out.size() > 0xFFFF) {
    return Error{std::string(category) + " block of " + std::to_string(records.size()) +
                 " records: " + std::to_string(out.size()) + " bytes, LEN holds at most 65535"};
  }
  out[1] = static_cast<std::uint8_t>(out.size() >> 8);
  out[2] = static_cast<std::uint8_t>(out.size() & 0xFF);
  return out;
}

}  // namespace

Result<Bytes> EncodeAsterixRecord(const AsterixPlot& plot) {
  return EncodeRecord("CAT048", 1, plot, Record048);
}
Result<Bytes> EncodeAsterixRecord(const AsterixServiceMessage& message) {
  return EncodeRecord("CAT034", 1, message, Record034);
}
Result<Bytes> EncodeAsterixRecord(const AsterixAdsbReport& report) {
  return EncodeRecord("CAT021", 1, report, Record021);
}
Result<Bytes> EncodeAsterixRecord(const AsterixSystemTrack& track) {
  return EncodeRecord("CAT062", 1, track, Record062);
}

Result<Bytes> EncodeAsterixBlock(std::span<const AsterixPlot> plots) {
  return EncodeBlock(kAsterixCat048, "CAT048", plots, Record048);
}
Result<Bytes> EncodeAsterixBlock(std::span<const AsterixServiceMessage> messages) {
  return EncodeBlock(kAsterixCat034, "CAT034", messages, Record034);
}
Result<Bytes> EncodeAsterixBlock(std::span<const AsterixAdsbReport> reports) {
  return EncodeBlock(kAsterixCat021, "CAT021", reports, Record021);
}
Result<Bytes> EncodeAsterixBlock(std::span<const AsterixSystemTrack> tracks) {
  return EncodeBlock(kAsterixCat062, "CAT062", tracks, Record062);
}

}  // namespace wellclear::feeds
