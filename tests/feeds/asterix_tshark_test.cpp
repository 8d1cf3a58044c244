// The ASTERIX library checked against an independent decoder: Wireshark's
// ASTERIX dissector, run as `tshark -r FILE -d udp.port==8600,asterix -T ek`.
//
// Records of all four categories covering many field values — each
// category's extremes, negative heights and levels, both hemispheres and
// the antimeridian, every flag and small integer of the descriptors, the
// quality indicators and the track status — are encoded by the library
// encoder (wellclear/feeds/asterix_encode.hpp) into a classic libpcap file
// of Ethernet/IPv4/UDP datagrams to 127.0.0.1:8600, written here. For every
// field, three readings are compared:
//   what we meant (the struct given to the encoder) with what our decoder
//   reads back, within half the item's LSB; and what our decoder reads
//   with what tshark reads, within 1e-9 (both decode the same bits).
// tshark names its fields after the asterix-specs item and subfield names
// ("021_130_LAT"); the few whose unit or form differs are mapped below
// (ground speeds in NM/s, Mode-3/A as the 12-bit number, call signs with
// trailing spaces). The editions differ in places, each an explicit
// exception below: TShark 4.0 decodes CAT048 Ed. 1.31, CAT021 Ed. 2.6 and
// CAT062 Ed. 1.19, where we follow Ed. 1.32, 2.7 and 1.21.
//
// Without tshark the test fails, unless WELLCLEAR_ALLOW_MISSING_PEERS=1
// makes it a skip (deploy/install-deps.sh installs tshark).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"

namespace wellclear::feeds {
namespace {

using Bytes = std::vector<std::uint8_t>;

// --- the capture file ----------------------------------------------------------

void Le(Bytes& b, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void Be(Bytes& b, std::uint32_t v, int n) {
  for (int i = n - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Classic libpcap: the global header (magic 0xA1B2C3D4 little-endian,
// version 2.4, snaplen 65535, LINKTYPE_ETHERNET), then per datagram a record
// header and an Ethernet II / IPv4 (checksummed) / UDP (checksum 0: none)
// frame from 127.0.0.1:40000 to 127.0.0.1:8600.
Bytes Pcap(const std::vector<Bytes>& payloads) {
  Bytes f;
  Le(f, 0xA1B2C3D4, 4);
  Le(f, 2, 2);
  Le(f, 4, 2);
  Le(f, 0, 4);
  Le(f, 0, 4);
  Le(f, 65535, 4);
  Le(f, 1, 4);
  std::uint32_t t = 1'700'000'000;
  for (const Bytes& payload : payloads) {
    Bytes frame(12, 0);  // destination and source MAC
    Be(frame, 0x0800, 2);
    Bytes ip;
    Be(ip, 0x4500, 2);
    Be(ip, static_cast<std::uint32_t>(20 + 8 + payload.size()), 2);
    Be(ip, 0, 4);       // identification, flags, fragment offset
    Be(ip, 0x4011, 2);  // TTL 64, UDP
    Be(ip, 0, 2);       // checksum, below
    Be(ip, 0x7F000001, 4);
    Be(ip, 0x7F000001, 4);
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < ip.size(); i += 2) sum += (ip[i] << 8) | ip[i + 1];
    while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
    ip[10] = static_cast<std::uint8_t>(~sum >> 8);
    ip[11] = static_cast<std::uint8_t>(~sum);
    frame.insert(frame.end(), ip.begin(), ip.end());
    Be(frame, 40000, 2);
    Be(frame, kAsterixDefaultPort, 2);
    Be(frame, static_cast<std::uint32_t>(8 + payload.size()), 2);
    Be(frame, 0, 2);
    frame.insert(frame.end(), payload.begin(), payload.end());
    Le(f, t++, 4);
    Le(f, 0, 4);
    Le(f, static_cast<std::uint32_t>(frame.size()), 4);
    Le(f, static_cast<std::uint32_t>(frame.size()), 4);
    f.insert(f.end(), frame.begin(), frame.end());
  }
  return f;
}

// --- the records ---------------------------------------------------------------

constexpr double kLat23 = 180.0 / 8388608.0;
constexpr double kLat25 = 180.0 / 33554432.0;
constexpr double kLat30 = 180.0 / 1073741824.0;
constexpr double kAngle16 = 360.0 / 65536.0;
constexpr double kSpeedKt = 3600.0 / 16384.0;

std::string Callsign(int k) {
  static const char* kNames[] = {"DLH4TK", "N825V7", "A", "BAW12AB", "ZZZZ9999", "KLM 605", "EZY1"};
  return kNames[k % 7];
}

std::vector<AsterixPlot> Plots() {
  std::vector<AsterixPlot> out;
  for (int k = 0; k < 16; ++k) {
    AsterixPlot p;
    p.sac = static_cast<std::uint8_t>(k * 17);
    p.sic = static_cast<std::uint8_t>(255 - k);
    p.time_of_day_s = k == 15 ? 86399.9921875 : 3600.0 * k + 0.5;
    AsterixTargetDescriptor d;
    d.type = static_cast<AsterixTargetType>(k % 8);
    d.simulated = k % 2 == 1;
    d.spi = k % 3 == 0;
    d.field_monitor = k % 5 == 0;
    d.test = k % 4 == 1;
    d.foe_fri = k % 4;
    d.octets = k % 2 == 0 ? 2 : 1;
    if (d.octets == 1) {  // the encoder would add the part these flags need
      d.test = false;
      d.foe_fri = 0;
    }
    p.descriptor = d;
    p.rho_nm = k == 15 ? 255.99 : 16.0 * k + 0.3;
    p.theta_deg = 22.5 * k + 0.7;
    p.mode3a = AsterixMode3A{static_cast<std::uint16_t>((k * 0511) & 07777), k % 2 == 0, k % 3 == 0,
                             k % 4 == 0};
    // k = 3, 7: negative levels (see the I048/090 exception).
    p.flight_level =
        AsterixFlightLevel{k % 4 == 3 ? -12.25 * k : 27.75 * k, k % 5 == 1, k % 6 == 2};
    p.address = 0x100000u * static_cast<std::uint32_t>(k) + 0x0A0B0Cu;
    p.callsign = Callsign(k);
    p.track_number = static_cast<std::uint16_t>(k * 273);
    p.ground_speed_kt = 60.0 * k;
    p.heading_deg = 359.9 - 23.0 * k;
    out.push_back(p);
  }
  return out;
}

std::vector<AsterixServiceMessage> Services() {
  std::vector<AsterixServiceMessage> out;
  for (int k = 0; k < 4; ++k) {
    AsterixServiceMessage m;
    m.sac = 25;
    m.sic = static_cast<std::uint8_t>(201 + k);
    m.type = static_cast<std::uint8_t>(k + 1);
    m.time_of_day_s = 45290.0 + 1.0078125 * k;
    if (k == 1) m.sector_deg = 90.0;
    if (k == 0 || k == 2) {
      m.rotation_period_s = 4.0 + k;
      m.source_height_m = k == 0 ? 312.0 : -20.0;
      m.source_latitude_deg = k == 0 ? 50.0379 : -33.9;
      m.source_longitude_deg = k == 0 ? 8.5622 : -179.99;
    }
    out.push_back(m);
  }
  return out;
}

std::vector<AsterixAdsbReport> AdsbReports() {
  std::vector<AsterixAdsbReport> out;
  for (int k = 0; k < 40; ++k) {
    AsterixAdsbReport r;
    r.sac = static_cast<std::uint8_t>(k);
    r.sic = static_cast<std::uint8_t>(3 * k);
    AsterixAdsbDescriptor d;
    d.address_type = k % 4;
    d.altitude_reporting = k % 3;
    d.range_check = k % 2 == 0;
    d.field_monitor = k % 7 == 1;
    d.differential_correction = k % 3 == 1;
    d.ground = k % 5 == 2;
    d.simulated = k % 4 == 3;
    d.test = k % 6 == 5;
    d.selected_altitude_available = k % 2 == 1;
    d.confidence_level = k % 3;
    d.list_lookup_failed = k % 5 == 0;
    d.independent_position_failed = k % 5 == 1;
    d.no_go = k % 5 == 2;
    d.cpr_failed = k % 5 == 3;
    d.local_decoding_jump = k % 5 == 4;
    d.range_check_failed = k % 3 == 2;
    d.octets = 1 + k % 3;
    // Flags only in the parts sent: the encoder would add the parts they need.
    if (d.octets < 2) {
      d.differential_correction = d.ground = d.simulated = d.test = false;
      d.selected_altitude_available = false;
      d.confidence_level = 0;
    }
    if (d.octets < 3) {
      d.list_lookup_failed = d.independent_position_failed = d.no_go = false;
      d.cpr_failed = d.local_decoding_jump = d.range_check_failed = false;
    }
    r.descriptor = d;
    r.track_number = static_cast<std::uint16_t>(k * 101);
    r.position_time_s = 2150.0 * k + 0.25;
    r.position_received_s = k == 39 ? 86399.9921875 : 2150.0 * k + 0.5;
    r.latitude_deg = k == 0 ? -90.0 : -89.9 + 4.6 * k;
    r.longitude_deg = k == 0 ? -180.0 : (k == 39 ? 180.0 - kLat23 : -179.9 + 9.2 * k);
    r.latitude_hr_deg = -89.99 + 4.61 * k + 1e-7;
    r.longitude_hr_deg = 179.99 - 9.21 * k;
    // From −1500 ft up; k = 38 is above the field ("greater than", 0x7FFF).
    r.geometric_height_ft = k == 38 ? 250000.0 : -1500.0 + 3875.5 * k;
    r.flight_level = -15.0 + 38.25 * k;
    // Up to 2 NM/s; k = 37 beyond (RE set, the largest value).
    r.ground_speed_kt = k == 37 ? 9000.0 : 184.6 * k;
    r.track_deg = 9.1 * k;
    r.address = 0x3C0000u + 0x1357u * static_cast<std::uint32_t>(k);
    r.callsign = Callsign(k);
    // I021/020, every code of the table (0..24) and some records without it.
    if (k % 8 != 7) r.emitter_category = static_cast<std::uint8_t>(k % 25);
    AsterixAdsbQuality q;
    q.nuc_r_nac_v = k % 8;
    q.nuc_p_nic = k % 16;
    q.nic_baro = k % 2;
    q.sil = k % 4;
    q.nac_p = (k + 5) % 16;
    q.sil_per_sample = k % 3 == 0;
    q.sda = (k + 1) % 4;
    q.gva = (k + 2) % 4;
    q.pic = (k + 3) % 16;
    // Exception, [021] Ed. 2.7 against 2.6: SRC (third extension, bit 4)
    // and the fourth to eighth extensions are new in 2.7; TShark 4.0 reads
    // 2.6, where bit 4 is spare and FX there ends the item. So no SRC and at
    // most four parts here; tests/feeds/asterix_test.cpp covers them.
    q.pic_received = false;
    q.octets = 1 + k % 4;
    if (q.octets < 2) q.nic_baro = q.sil = q.nac_p = 0;
    if (q.octets < 3) {
      q.sil_per_sample = false;
      q.sda = q.gva = 0;
    }
    if (q.octets < 4) q.pic = 0;
    r.quality = q;
    out.push_back(r);
  }
  return out;
}

std::vector<AsterixSystemTrack> SystemTracks() {
  std::vector<AsterixSystemTrack> out;
  for (int k = 0; k < 40; ++k) {
    AsterixSystemTrack t;
    t.sac = static_cast<std::uint8_t>(100 + k);
    t.sic = static_cast<std::uint8_t>(k);
    t.track_number = static_cast<std::uint16_t>(k * 1680 + 1);
    t.time_of_track_s = k == 39 ? 86399.9921875 : 2160.0 * k + 0.125;
    t.latitude_deg = k == 0 ? -90.0 : (k == 39 ? 90.0 : -89.5 + 4.55 * k);
    t.longitude_deg = k == 0 ? -180.0 : (k == 39 ? 180.0 : 179.5 - 9.1 * k);
    t.x_m = k == 0 ? -4194304.0 : -4000000.0 + 205128.5 * k;
    t.y_m = k == 39 ? 4194303.5 : 3000000.0 - 150000.25 * k;
    t.vx_mps = k == 0 ? -8192.0 : -300.0 + 15.25 * k;
    t.vy_mps = k == 39 ? 8191.75 : 250.0 - 12.5 * k;
    t.mode3a = AsterixTrackMode3A{static_cast<std::uint16_t>((k * 0123) & 07777), k % 2 == 0,
                                  k % 3 == 0, k % 5 == 0};
    t.flight_level = -15.0 + 38.25 * k;
    if (k % 4 != 3) t.address = 0x400000u + 0x2468u * static_cast<std::uint32_t>(k);
    if (k % 4 != 2) t.callsign = Callsign(k);
    // I062/380 EMC (codes 1..24), I062/130 and /135 across their ranges.
    if (k % 4 != 1) t.emitter_category = static_cast<std::uint8_t>(1 + (k * 7) % 24);
    if (k % 5 != 2) t.geometric_altitude_ft = -1500.0 + 3800.0 * k;
    if (k % 5 != 3) {
      t.barometric_altitude_fl = -15.0 + 38.25 * k;
      t.barometric_altitude_qnh = k % 2 == 0;
    }
    AsterixTrackStatus s;
    s.mono_sensor = k % 2 == 0;
    s.spi = k % 3 == 0;
    s.geometric_height_reliable = k % 4 == 0;
    s.altitude_source = k % 8;
    s.tentative = k % 5 == 0;
    s.simulated = k % 2 == 1;
    s.last_message = k % 3 == 1;
    s.first_message = k % 4 == 1;
    s.flight_plan_correlated = k % 5 == 1;
    s.adsb_inconsistent = k % 6 == 1;
    s.slave_track_promotion = k % 7 == 1;
    s.background_service = k % 8 == 1;
    s.amalgamated = k % 2 == 0;
    s.mode4 = k % 4;
    s.military_emergency = k % 3 == 2;
    s.military_identification = k % 4 == 2;
    s.mode5 = (k + 1) % 4;
    s.coasting = k % 2 == 1;
    s.psr_coasting = k % 3 == 0;
    s.ssr_coasting = k % 4 == 0;
    s.mode_s_coasting = k % 5 == 0;
    s.adsb_coasting = k % 6 == 0;
    s.special_used_code = k % 7 == 0;
    s.assigned_code_conflict = k % 8 == 0;
    s.surveillance_data_source = k % 4;
    s.emergency = k % 8;
    s.potential_false_track = k % 2 == 0;
    s.flight_plan_data = k % 3 == 0;
    s.duplicate_mode3a = k % 2 == 1;
    s.duplicate_flight_plan = k % 3 == 1;
    s.duplicate_manual = k % 4 == 1;
    s.surface = k % 5 == 1;
    s.duplicate_flight_id = k % 6 == 1;
    s.inconsistent_emergency = k % 7 == 1;
    // Exception, [062] Ed. 1.21 against 1.19: MLAT (sixth part, bit 2) and
    // the seventh part (M5I) are new since 1.20; TShark 4.0 reads 1.19, where
    // bit 2 is spare and the item ends with the sixth part. So neither here.
    s.mlat_coasting = false;
    s.mode5_coasting = false;
    s.octets = 1 + k % 6;
    // The encoder writes the parts the flags need: keep only `octets` parts.
    if (s.octets < 6) {
      const AsterixTrackStatus all = s;
      s = AsterixTrackStatus{};
      s.octets = all.octets;
      s.mono_sensor = all.mono_sensor;
      s.spi = all.spi;
      s.geometric_height_reliable = all.geometric_height_reliable;
      s.altitude_source = all.altitude_source;
      s.tentative = all.tentative;
      if (s.octets >= 2) {
        s.simulated = all.simulated;
        s.last_message = all.last_message;
        s.first_message = all.first_message;
        s.flight_plan_correlated = all.flight_plan_correlated;
        s.adsb_inconsistent = all.adsb_inconsistent;
        s.slave_track_promotion = all.slave_track_promotion;
        s.background_service = all.background_service;
      }
      if (s.octets >= 3) {
        s.amalgamated = all.amalgamated;
        s.mode4 = all.mode4;
        s.military_emergency = all.military_emergency;
        s.military_identification = all.military_identification;
        s.mode5 = all.mode5;
      }
      if (s.octets >= 4) {
        s.coasting = all.coasting;
        s.psr_coasting = all.psr_coasting;
        s.ssr_coasting = all.ssr_coasting;
        s.mode_s_coasting = all.mode_s_coasting;
        s.adsb_coasting = all.adsb_coasting;
        s.special_used_code = all.special_used_code;
        s.assigned_code_conflict = all.assigned_code_conflict;
      }
      if (s.octets >= 5) {
        s.surveillance_data_source = all.surveillance_data_source;
        s.emergency = all.emergency;
        s.potential_false_track = all.potential_false_track;
        s.flight_plan_data = all.flight_plan_data;
      }
    }
    t.status = s;
    AsterixTrackAccuracy a;
    if (k % 3 != 1) {
      a.sigma_x_m = k == 0 ? 32767.5 : 12.5 * k;
      a.sigma_y_m = 7.0 * k;
    }
    if (k % 3 != 2) {
      a.sigma_latitude_deg = kLat25 * 65535 * (k % 2);
      a.sigma_longitude_deg = 0.0001 * k;
    }
    if (k % 2 == 0) {
      a.sigma_vx_mps = k == 0 ? 63.75 : 1.25 * k;
      a.sigma_vy_mps = 0.25 * k;
    }
    t.accuracy = a;
    out.push_back(t);
  }
  return out;
}

// --- fields as tshark names them -------------------------------------------------

// One field value: a number, or a text (call signs).
struct Value {
  double number = 0.0;
  std::string text;
  bool is_text = false;
  double lsb = 0.0;  // what we meant vs. what we read: within lsb / 2
};
using Fields = std::map<std::string, std::vector<Value>>;  // tshark field → values, record order

struct Sink {
  Fields& fields;
  void Num(const std::string& name, double v, double lsb = 0.0) {
    fields[name].push_back({v, "", false, lsb});
  }
  void Flag(const std::string& name, bool v) { Num(name, v ? 1.0 : 0.0); }
  void Text(const std::string& name, const std::string& v) {
    fields[name].push_back({0, v, true, 0});
  }
};

void Emit(const AsterixPlot& p, Sink& s) {
  s.Num("048_010_SAC", p.sac);
  s.Num("048_010_SIC", p.sic);
  s.Num("048_140_VALUE", *p.time_of_day_s, 1.0 / 128);
  const auto& d = *p.descriptor;
  s.Num("048_020_TYP", static_cast<int>(d.type));
  s.Flag("048_020_SIM", d.simulated);
  s.Flag("048_020_RDP", d.rdp_chain_2);
  s.Flag("048_020_SPI", d.spi);
  s.Flag("048_020_RAB", d.field_monitor);
  if (d.octets >= 2) {
    s.Flag("048_020_TST", d.test);
    s.Flag("048_020_ERR", d.extended_range);
    s.Flag("048_020_XPP", d.x_pulse);
    s.Flag("048_020_ME", d.military_emergency);
    s.Flag("048_020_MI", d.military_identification);
    s.Num("048_020_FOEFRI", d.foe_fri);
  }
  s.Num("048_040_RHO", *p.rho_nm, 1.0 / 256);
  s.Num("048_040_THETA", *p.theta_deg, kAngle16);
  s.Num("048_070_MODE3A", p.mode3a->code);
  s.Flag("048_070_V", p.mode3a->not_validated);
  s.Flag("048_070_G", p.mode3a->garbled);
  s.Flag("048_070_L", p.mode3a->smoothed);
  s.Num("048_090_FL", p.flight_level->flight_level, 0.25);
  s.Flag("048_090_V", p.flight_level->not_validated);
  s.Flag("048_090_G", p.flight_level->garbled);
  s.Num("048_220_VALUE", *p.address);
  s.Text("048_240_VALUE", p.callsign);
  s.Num("048_161_TRN", *p.track_number);
  s.Num("048_200_GSP", *p.ground_speed_kt / 3600.0, 1.0 / 16384);  // tshark: NM/s
  s.Num("048_200_HDG", *p.heading_deg, kAngle16);
}

void Emit(const AsterixServiceMessage& m, Sink& s) {
  s.Num("034_010_SAC", m.sac);
  s.Num("034_010_SIC", m.sic);
  s.Num("034_000_VALUE", m.type);
  s.Num("034_030_VALUE", *m.time_of_day_s, 1.0 / 128);
  if (m.sector_deg) s.Num("034_020_VALUE", *m.sector_deg, 360.0 / 256);
  if (m.rotation_period_s) s.Num("034_041_VALUE", *m.rotation_period_s, 1.0 / 128);
  if (m.source_height_m) {
    s.Num("034_120_HGT", *m.source_height_m, 1.0);
    s.Num("034_120_LAT", *m.source_latitude_deg, kLat23);
    s.Num("034_120_LON", *m.source_longitude_deg, kLat23);
  }
}

void Emit(const AsterixAdsbReport& r, Sink& s) {
  s.Num("021_010_SAC", r.sac);
  s.Num("021_010_SIC", r.sic);
  const auto& d = *r.descriptor;
  s.Num("021_040_ATP", d.address_type);
  s.Num("021_040_ARC", d.altitude_reporting);
  s.Flag("021_040_RC", d.range_check);
  s.Flag("021_040_RAB", d.field_monitor);
  if (d.octets >= 2) {
    s.Flag("021_040_DCR", d.differential_correction);
    s.Flag("021_040_GBS", d.ground);
    s.Flag("021_040_SIM", d.simulated);
    s.Flag("021_040_TST", d.test);
    s.Flag("021_040_SAA", d.selected_altitude_available);
    s.Num("021_040_CL", d.confidence_level);
  }
  if (d.octets >= 3) {
    s.Flag("021_040_LLC", d.list_lookup_failed);
    s.Flag("021_040_IPC", d.independent_position_failed);
    s.Flag("021_040_NOGO", d.no_go);
    s.Flag("021_040_CPR", d.cpr_failed);
    s.Flag("021_040_LDPJ", d.local_decoding_jump);
    s.Flag("021_040_RCF", d.range_check_failed);
  }
  s.Num("021_161_TRNUM", *r.track_number);
  s.Num("021_071_VALUE", *r.position_time_s, 1.0 / 128);
  s.Num("021_130_LAT", *r.latitude_deg, kLat23);
  s.Num("021_130_LON", *r.longitude_deg, kLat23);
  s.Num("021_131_LAT", *r.latitude_hr_deg, kLat30);
  s.Num("021_131_LON", *r.longitude_hr_deg, kLat30);
  s.Num("021_080_VALUE", *r.address);
  s.Num("021_073_VALUE", *r.position_received_s, 1.0 / 128);
  // Heights above the field are "greater than" 0x7FFF × 6.25 ft.
  s.Num("021_140_VALUE", std::min(*r.geometric_height_ft, 0x7FFF * 6.25), 6.25);
  const auto& q = *r.quality;
  s.Num("021_090_NUCRNACV", q.nuc_r_nac_v);
  s.Num("021_090_NUCPNIC", q.nuc_p_nic);
  if (q.octets >= 2) {
    s.Num("021_090_NICBARO", q.nic_baro);
    s.Num("021_090_SIL", q.sil);
    s.Num("021_090_NACP", q.nac_p);
  }
  if (q.octets >= 3) {
    s.Flag("021_090_SILS", q.sil_per_sample);
    s.Num("021_090_SDA", q.sda);
    s.Num("021_090_GVA", q.gva);
  }
  if (q.octets >= 4) s.Num("021_090_PIC", q.pic);
  s.Num("021_145_VALUE", *r.flight_level, 0.25);
  // Ground speed in NM/s; beyond the field the largest value with RE.
  const double gs = std::min(*r.ground_speed_kt, 0x7FFF * kSpeedKt);
  s.Flag("021_160_RE", r.ground_speed_exceeded || *r.ground_speed_kt > 0x7FFF * kSpeedKt);
  s.Num("021_160_GS", gs / 3600.0, 1.0 / 16384);
  s.Num("021_160_TA", *r.track_deg, kAngle16);
  s.Text("021_170_VALUE", r.callsign);
  if (r.emitter_category) s.Num("021_020_VALUE", *r.emitter_category);
}

void Emit(const AsterixSystemTrack& t, Sink& s) {
  s.Num("062_010_SAC", t.sac);
  s.Num("062_010_SIC", t.sic);
  s.Num("062_070_VALUE", *t.time_of_track_s, 1.0 / 128);
  s.Num("062_105_LAT", *t.latitude_deg, kLat25);
  s.Num("062_105_LON", *t.longitude_deg, kLat25);
  s.Num("062_100_X", *t.x_m, 0.5);
  s.Num("062_100_Y", *t.y_m, 0.5);
  s.Num("062_185_VX", *t.vx_mps, 0.25);
  s.Num("062_185_VY", *t.vy_mps, 0.25);
  s.Flag("062_060_V", t.mode3a->not_validated);
  s.Flag("062_060_G", t.mode3a->garbled);
  s.Flag("062_060_CH", t.mode3a->changed);
  s.Num("062_060_MODE3A", t.mode3a->code);
  if (t.address) s.Num("062_380_ADR_VALUE", *t.address);
  if (!t.callsign.empty()) s.Text("062_380_ID_VALUE", t.callsign);
  if (t.emitter_category) s.Num("062_380_EMC_VALUE", *t.emitter_category);
  s.Num("062_040_VALUE", *t.track_number);
  const auto& st = *t.status;
  s.Flag("062_080_MON", st.mono_sensor);
  s.Flag("062_080_SPI", st.spi);
  s.Flag("062_080_MRH", st.geometric_height_reliable);
  s.Num("062_080_SRC", st.altitude_source);
  s.Flag("062_080_CNF", st.tentative);
  if (st.octets >= 2) {
    s.Flag("062_080_SIM", st.simulated);
    s.Flag("062_080_TSE", st.last_message);
    s.Flag("062_080_TSB", st.first_message);
    s.Flag("062_080_FPC", st.flight_plan_correlated);
    s.Flag("062_080_AFF", st.adsb_inconsistent);
    s.Flag("062_080_STP", st.slave_track_promotion);
    s.Flag("062_080_KOS", st.background_service);
  }
  if (st.octets >= 3) {
    s.Flag("062_080_AMA", st.amalgamated);
    s.Num("062_080_MD4", st.mode4);
    s.Flag("062_080_ME", st.military_emergency);
    s.Flag("062_080_MI", st.military_identification);
    s.Num("062_080_MD5", st.mode5);
  }
  if (st.octets >= 4) {
    s.Flag("062_080_CST", st.coasting);
    s.Flag("062_080_PSR", st.psr_coasting);
    s.Flag("062_080_SSR", st.ssr_coasting);
    s.Flag("062_080_MDS", st.mode_s_coasting);
    s.Flag("062_080_ADS", st.adsb_coasting);
    s.Flag("062_080_SUC", st.special_used_code);
    s.Flag("062_080_AAC", st.assigned_code_conflict);
  }
  if (st.octets >= 5) {
    s.Num("062_080_SDS", st.surveillance_data_source);
    s.Num("062_080_EMS", st.emergency);
    s.Flag("062_080_PFT", st.potential_false_track);
    s.Flag("062_080_FPLT", st.flight_plan_data);
  }
  if (st.octets >= 6) {
    s.Flag("062_080_DUPT", st.duplicate_mode3a);
    s.Flag("062_080_DUPF", st.duplicate_flight_plan);
    s.Flag("062_080_DUPM", st.duplicate_manual);
    s.Flag("062_080_SFC", st.surface);
    s.Flag("062_080_IDD", st.duplicate_flight_id);
    s.Flag("062_080_IEC", st.inconsistent_emergency);
  }
  s.Num("062_136_VALUE", *t.flight_level, 0.25);
  if (t.geometric_altitude_ft) s.Num("062_130_VALUE", *t.geometric_altitude_ft, 6.25);
  if (t.barometric_altitude_fl) {
    s.Flag("062_135_QNH", t.barometric_altitude_qnh);
    s.Num("062_135_CTB", *t.barometric_altitude_fl, 0.25);
  }
  const auto& a = *t.accuracy;
  if (a.sigma_x_m) {
    s.Num("062_500_APC_X", *a.sigma_x_m, 0.5);
    s.Num("062_500_APC_Y", *a.sigma_y_m, 0.5);
  }
  if (a.sigma_latitude_deg) {
    s.Num("062_500_APW_LAT", *a.sigma_latitude_deg, kLat25);
    s.Num("062_500_APW_LON", *a.sigma_longitude_deg, kLat25);
  }
  if (a.sigma_vx_mps) {
    s.Num("062_500_ATV_X", *a.sigma_vx_mps, 0.25);
    s.Num("062_500_ATV_Y", *a.sigma_vy_mps, 0.25);
  }
}

// What tshark shows for a value we read, where the editions differ.
double AsTsharkReads(const std::string& field, double ours) {
  // Exception, [048] Ed. 1.32 against 1.31: I048/090 FL became a "signed
  // quantity" (two's complement) in Ed. 1.32; TShark 4.0 follows the
  // unsigned transcription of Ed. 1.27–1.31, so a negative level −x shows
  // as 4096 − x there (14 bits × 1/4 FL). We keep the two's complement
  // (see asterix_test.cpp); the bits are the same, checked this way.
  if (field == "048_090_FL" && ours < 0) return ours + 16384 / 4.0;
  // Exception, not an edition: [034] I034/120 HGT is a "signed quantity 1
  // m" in every edition asterix-specs has (1.27, 1.28, 1.29), but TShark
  // 4.0.17 shows it unsigned, so −20 m appears as 65516. We follow the spec.
  if (field == "034_120_HGT" && ours < 0) return ours + 65536.0;
  return ours;
}

// --- running tshark --------------------------------------------------------------

std::optional<std::string> FindTshark() {
  if (const char* env = std::getenv("WELLCLEAR_TSHARK"); env && *env) return std::string(env);
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / "tshark";
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  }
  return std::nullopt;
}

std::string RunCommand(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    status = -1;
    return out;
  }
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  status = pclose(pipe);
  return out;
}

// The values of a tshark -T ek field: a string, or a list of strings.
void Collect(const nlohmann::json& v, std::vector<std::string>& out) {
  if (v.is_array()) {
    for (const auto& e : v) Collect(e, out);
  } else if (v.is_string()) {
    out.push_back(v.get<std::string>());
  } else if (v.is_boolean()) {
    out.push_back(v.get<bool>() ? "1" : "0");
  } else if (v.is_number()) {
    out.push_back(v.dump());
  }
}

// A tshark value as a number: "0x19" hex, "45296.5", "1".
std::optional<double> Number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const bool hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
  const double v =
      hex ? static_cast<double>(std::strtoull(s.c_str(), &end, 16)) : std::strtod(s.c_str(), &end);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return v;
}

std::string Rstrip(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

TEST(AsterixTshark, LibraryEncoderOurDecoderAndTsharkAgreeFieldByField) {
  const auto tshark = FindTshark();
  if (!tshark) {
    const char* allow = std::getenv("WELLCLEAR_ALLOW_MISSING_PEERS");
    if (allow != nullptr && std::string(allow) == "1") {
      GTEST_SKIP() << "tshark not found (WELLCLEAR_ALLOW_MISSING_PEERS=1)";
    }
    FAIL() << "tshark not found on PATH (install it, deploy/install-deps.sh; or set "
              "WELLCLEAR_ALLOW_MISSING_PEERS=1 to skip)";
  }

  // Given the records, as datagrams: most one block of one record; some of
  // several records, and one of all four categories.
  const auto plots = Plots();
  const auto services = Services();
  const auto reports = AdsbReports();
  const auto tracks = SystemTracks();
  std::vector<Bytes> datagrams;
  std::vector<Fields> meant;
  const auto add = [&](const std::vector<Bytes>& blocks, Fields f) {
    Bytes d;
    for (const Bytes& b : blocks) d.insert(d.end(), b.begin(), b.end());
    datagrams.push_back(std::move(d));
    meant.push_back(std::move(f));
  };
  const auto block = [](auto span) {
    auto b = EncodeAsterixBlock(span);
    if (!b) ADD_FAILURE() << b.error().message;
    return b ? b.value() : Bytes{};
  };
  const auto fields_of = [](auto span, Fields f = {}) {
    Sink s{f};
    for (const auto& r : span) Emit(r, s);
    return f;
  };
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const std::span one(&plots[i], 1);
    add({block(one)}, fields_of(one));
  }
  add({block(std::span(services))}, fields_of(std::span(services)));
  for (std::size_t i = 0; i + 1 < reports.size(); ++i) {
    const std::span one(&reports[i], 1);
    add({block(one)}, fields_of(one));
  }
  for (std::size_t i = 0; i + 1 < tracks.size(); ++i) {
    const std::span one(&tracks[i], 1);
    add({block(one)}, fields_of(one));
  }
  // Three records in one block, per category.
  add({block(std::span(reports).last(3))}, fields_of(std::span(reports).last(3)));
  add({block(std::span(tracks).last(3))}, fields_of(std::span(tracks).last(3)));
  ASSERT_FALSE(HasFailure());

  const auto dir = std::filesystem::temp_directory_path() /
                   ("wellclear_asterix_tshark_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto pcap = dir / "asterix.pcap";
  {
    const Bytes file = Pcap(datagrams);
    std::ofstream out(pcap, std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.data()),
              static_cast<std::streamsize>(file.size()));
  }

  // When tshark and our decoder read them.
  int status = 0;
  const std::string ek = RunCommand(
      "'" + *tshark + "' -r '" + pcap.string() + "' -d udp.port==8600,asterix -T ek 2>/dev/null",
      status);
  ASSERT_EQ(status, 0) << *tshark << " failed";
  std::vector<nlohmann::json> packets;
  std::istringstream lines(ek);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"layers\"") == std::string::npos) continue;
    packets.push_back(nlohmann::json::parse(line)["layers"]);
  }
  ASSERT_EQ(packets.size(), datagrams.size());

  // Then every field agrees three ways.
  int compared = 0, problems = 0;
  std::map<std::string, int> by_category;
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    Fields ours;
    Sink sink{ours};
    AsterixDecoder decoder{AsterixHandlers{
        .plot = [&](const AsterixPlot& p) { Emit(p, sink); },
        .service = [&](const AsterixServiceMessage& m) { Emit(m, sink); },
        .adsb = [&](const AsterixAdsbReport& r) { Emit(r, sink); },
        .system_track = [&](const AsterixSystemTrack& t) { Emit(t, sink); },
        .reject = [&](const AsterixError& e,
                      std::int64_t) { ADD_FAILURE() << "packet " << i + 1 << ": " << e.message; }}};
    decoder.Feed(datagrams[i], 0);

    const nlohmann::json& layers = packets[i];
    ASSERT_TRUE(layers.contains("asterix")) << "packet " << i + 1;
    EXPECT_FALSE(layers.contains("_ws_malformed")) << "packet " << i + 1 << ": tshark: malformed";
    EXPECT_FALSE(layers.contains("_ws_expert")) << "packet " << i + 1 << ": tshark expert info";
    std::map<std::string, std::vector<std::string>> theirs;
    const nlohmann::json& asterix = layers["asterix"];
    for (const auto& layer : asterix.is_array() ? asterix : nlohmann::json::array({asterix})) {
      for (const auto& [key, value] : layer.items()) {
        std::string name = key;
        const std::string prefix = "asterix_asterix_";
        if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
        Collect(value, theirs[name]);
      }
    }

    ASSERT_EQ(ours.size(), meant[i].size()) << "packet " << i + 1;
    for (const auto& [field, want] : meant[i]) {
      const auto& got = ours[field];
      const auto& shown = theirs[field];
      const std::string where = "packet " + std::to_string(i + 1) + " " + field;
      ++by_category[field.substr(0, 3)];
      if (got.size() != want.size() || shown.size() != want.size()) {
        ADD_FAILURE() << where << ": " << want.size() << " values meant, " << got.size()
                      << " decoded, " << shown.size() << " in tshark";
        ++problems;
        continue;
      }
      for (std::size_t k = 0; k < want.size(); ++k) {
        ++compared;
        if (want[k].is_text) {
          const bool ok = got[k].text == want[k].text && Rstrip(shown[k]) == want[k].text;
          if (!ok) {
            ADD_FAILURE() << where << "[" << k << "]: meant \"" << want[k].text << "\", decoded \""
                          << got[k].text << "\", tshark \"" << shown[k] << "\"";
            ++problems;
          }
          continue;
        }
        const auto t = Number(shown[k]);
        const double ours_k = got[k].number;
        const double tolerance_meant = want[k].lsb / 2 + 1e-9 * std::max(1.0, std::abs(ours_k));
        const double expected_shown = AsTsharkReads(field, ours_k);
        const bool meant_ok = std::abs(ours_k - want[k].number) <= tolerance_meant;
        const bool shown_ok =
            t && std::abs(*t - expected_shown) <= 1e-9 * std::max(1.0, std::abs(expected_shown));
        if (!meant_ok || !shown_ok) {
          ADD_FAILURE() << where << "[" << k << "]: meant " << want[k].number << ", decoded "
                        << ours_k << ", tshark " << shown[k] << " (expected " << expected_shown
                        << ")";
          ++problems;
        }
      }
    }
  }
  std::printf(
      "tshark comparison: %zu datagrams, %d field values compared; field lists CAT021 %d, "
      "CAT034 %d, CAT048 %d, CAT062 %d; %d problems\n",
      datagrams.size(), compared, by_category["021"], by_category["034"], by_category["048"],
      by_category["062"], problems);
  EXPECT_EQ(problems, 0);
  EXPECT_GT(compared, 2000);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wellclear::feeds
