// libFuzzer target: arbitrary bytes as an ASTERIX datagram on UDP — as
// sent, and as the records of one block of each decoded category (CAT048,
// CAT034, CAT021, CAT062) with a LEN that fits, so the fuzzer reaches the
// record walk and the item decoding past the block header. Every record
// decoded is encoded again with the library encoder and decoded to the same
// fields; the encoder may refuse only a decoded latitude or longitude
// beyond ±90/±180 ° (the 32-bit I062/105 and I021/131 and the 24-bit
// I021/130 latitude hold more). The counters must agree with the
// callbacks. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"

namespace {

using namespace wellclear::feeds;

bool SameDescriptor(const std::optional<AsterixTargetDescriptor>& a,
                    const std::optional<AsterixTargetDescriptor>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->type == b->type && a->simulated == b->simulated && a->rdp_chain_2 == b->rdp_chain_2 &&
         a->spi == b->spi && a->field_monitor == b->field_monitor && a->test == b->test &&
         a->extended_range == b->extended_range && a->x_pulse == b->x_pulse &&
         a->military_emergency == b->military_emergency &&
         a->military_identification == b->military_identification && a->foe_fri == b->foe_fri &&
         a->octets == b->octets;
}

bool SamePlot(const AsterixPlot& a, const AsterixPlot& b) {
  const auto same3a = [](const AsterixMode3A& x, const AsterixMode3A& y) {
    return x.code == y.code && x.not_validated == y.not_validated && x.garbled == y.garbled &&
           x.smoothed == y.smoothed;
  };
  const auto samefl = [](const AsterixFlightLevel& x, const AsterixFlightLevel& y) {
    return x.flight_level == y.flight_level && x.not_validated == y.not_validated &&
           x.garbled == y.garbled;
  };
  return a.sac == b.sac && a.sic == b.sic && a.time_of_day_s == b.time_of_day_s &&
         SameDescriptor(a.descriptor, b.descriptor) && a.rho_nm == b.rho_nm &&
         a.theta_deg == b.theta_deg && a.mode3a.has_value() == b.mode3a.has_value() &&
         (!a.mode3a || same3a(*a.mode3a, *b.mode3a)) &&
         a.flight_level.has_value() == b.flight_level.has_value() &&
         (!a.flight_level || samefl(*a.flight_level, *b.flight_level)) && a.address == b.address &&
         a.callsign == b.callsign && a.track_number == b.track_number &&
         a.ground_speed_kt == b.ground_speed_kt && a.heading_deg == b.heading_deg;
}

bool SameService(const AsterixServiceMessage& a, const AsterixServiceMessage& b) {
  return a.sac == b.sac && a.sic == b.sic && a.type == b.type &&
         a.time_of_day_s == b.time_of_day_s && a.sector_deg == b.sector_deg &&
         a.rotation_period_s == b.rotation_period_s && a.source_height_m == b.source_height_m &&
         a.source_latitude_deg == b.source_latitude_deg &&
         a.source_longitude_deg == b.source_longitude_deg;
}

bool SameAdsb(const AsterixAdsbReport& a, const AsterixAdsbReport& b) {
  const auto same_descriptor = [](const AsterixAdsbDescriptor& x, const AsterixAdsbDescriptor& y) {
    return x.address_type == y.address_type && x.altitude_reporting == y.altitude_reporting &&
           x.range_check == y.range_check && x.field_monitor == y.field_monitor &&
           x.differential_correction == y.differential_correction && x.ground == y.ground &&
           x.simulated == y.simulated && x.test == y.test &&
           x.selected_altitude_available == y.selected_altitude_available &&
           x.confidence_level == y.confidence_level &&
           x.list_lookup_failed == y.list_lookup_failed &&
           x.independent_position_failed == y.independent_position_failed && x.no_go == y.no_go &&
           x.cpr_failed == y.cpr_failed && x.local_decoding_jump == y.local_decoding_jump &&
           x.range_check_failed == y.range_check_failed && x.octets == y.octets;
  };
  const auto same_quality = [](const AsterixAdsbQuality& x, const AsterixAdsbQuality& y) {
    return x.nuc_r_nac_v == y.nuc_r_nac_v && x.nuc_p_nic == y.nuc_p_nic &&
           x.nic_baro == y.nic_baro && x.sil == y.sil && x.nac_p == y.nac_p &&
           x.sil_per_sample == y.sil_per_sample && x.sda == y.sda && x.gva == y.gva &&
           x.pic == y.pic && x.pic_received == y.pic_received && x.octets == y.octets;
  };
  return a.sac == b.sac && a.sic == b.sic && a.descriptor.has_value() == b.descriptor.has_value() &&
         (!a.descriptor || same_descriptor(*a.descriptor, *b.descriptor)) &&
         a.track_number == b.track_number && a.position_time_s == b.position_time_s &&
         a.position_received_s == b.position_received_s && a.latitude_deg == b.latitude_deg &&
         a.longitude_deg == b.longitude_deg && a.latitude_hr_deg == b.latitude_hr_deg &&
         a.longitude_hr_deg == b.longitude_hr_deg &&
         a.geometric_height_ft == b.geometric_height_ft &&
         a.geometric_height_exceeded == b.geometric_height_exceeded &&
         a.flight_level == b.flight_level && a.ground_speed_kt == b.ground_speed_kt &&
         a.track_deg == b.track_deg && a.ground_speed_exceeded == b.ground_speed_exceeded &&
         a.address == b.address && a.callsign == b.callsign &&
         a.quality.has_value() == b.quality.has_value() &&
         (!a.quality || same_quality(*a.quality, *b.quality));
}

bool SameTrack(const AsterixSystemTrack& a, const AsterixSystemTrack& b) {
  const auto same_status = [](const AsterixTrackStatus& x, const AsterixTrackStatus& y) {
    return x.mono_sensor == y.mono_sensor && x.spi == y.spi &&
           x.geometric_height_reliable == y.geometric_height_reliable &&
           x.altitude_source == y.altitude_source && x.tentative == y.tentative &&
           x.simulated == y.simulated && x.last_message == y.last_message &&
           x.first_message == y.first_message &&
           x.flight_plan_correlated == y.flight_plan_correlated &&
           x.adsb_inconsistent == y.adsb_inconsistent &&
           x.slave_track_promotion == y.slave_track_promotion &&
           x.background_service == y.background_service && x.amalgamated == y.amalgamated &&
           x.mode4 == y.mode4 && x.military_emergency == y.military_emergency &&
           x.military_identification == y.military_identification && x.mode5 == y.mode5 &&
           x.coasting == y.coasting && x.psr_coasting == y.psr_coasting &&
           x.ssr_coasting == y.ssr_coasting && x.mode_s_coasting == y.mode_s_coasting &&
           x.adsb_coasting == y.adsb_coasting && x.special_used_code == y.special_used_code &&
           x.assigned_code_conflict == y.assigned_code_conflict &&
           x.surveillance_data_source == y.surveillance_data_source && x.emergency == y.emergency &&
           x.potential_false_track == y.potential_false_track &&
           x.flight_plan_data == y.flight_plan_data && x.duplicate_mode3a == y.duplicate_mode3a &&
           x.duplicate_flight_plan == y.duplicate_flight_plan &&
           x.duplicate_manual == y.duplicate_manual && x.surface == y.surface &&
           x.duplicate_flight_id == y.duplicate_flight_id &&
           x.inconsistent_emergency == y.inconsistent_emergency &&
           x.mlat_coasting == y.mlat_coasting && x.mode5_coasting == y.mode5_coasting &&
           x.octets == y.octets;
  };
  const auto same_accuracy = [](const AsterixTrackAccuracy& x, const AsterixTrackAccuracy& y) {
    return x.sigma_x_m == y.sigma_x_m && x.sigma_y_m == y.sigma_y_m &&
           x.sigma_latitude_deg == y.sigma_latitude_deg &&
           x.sigma_longitude_deg == y.sigma_longitude_deg && x.sigma_vx_mps == y.sigma_vx_mps &&
           x.sigma_vy_mps == y.sigma_vy_mps;
  };
  const auto same3a = [](const AsterixTrackMode3A& x, const AsterixTrackMode3A& y) {
    return x.code == y.code && x.not_validated == y.not_validated && x.garbled == y.garbled &&
           x.changed == y.changed;
  };
  return a.sac == b.sac && a.sic == b.sic && a.track_number == b.track_number &&
         a.time_of_track_s == b.time_of_track_s && a.latitude_deg == b.latitude_deg &&
         a.longitude_deg == b.longitude_deg && a.x_m == b.x_m && a.y_m == b.y_m &&
         a.vx_mps == b.vx_mps && a.vy_mps == b.vy_mps &&
         a.mode3a.has_value() == b.mode3a.has_value() &&
         (!a.mode3a || same3a(*a.mode3a, *b.mode3a)) && a.flight_level == b.flight_level &&
         a.address == b.address && a.callsign == b.callsign &&
         a.status.has_value() == b.status.has_value() &&
         (!a.status || same_status(*a.status, *b.status)) &&
         a.accuracy.has_value() == b.accuracy.has_value() &&
         (!a.accuracy || same_accuracy(*a.accuracy, *b.accuracy));
}

// `value` encoded by the library and decoded again is `value`, field by field.
template <typename T, typename Same>
void CheckRoundTrip(const T& value, Same same, bool may_refuse_position) {
  const auto block = EncodeAsterixBlock(std::span<const T>(&value, 1));
  if (!block) {
    const std::string& m = block.error().message;
    const bool position =
        m.find("latitude") != std::string::npos || m.find("longitude") != std::string::npos;
    if (!may_refuse_position || !position) __builtin_trap();
    return;
  }
  std::vector<T> back;
  AsterixHandlers handlers;
  const auto keep = [&](const T& q) { back.push_back(q); };
  if constexpr (std::is_same_v<T, AsterixPlot>) handlers.plot = keep;
  if constexpr (std::is_same_v<T, AsterixServiceMessage>) handlers.service = keep;
  if constexpr (std::is_same_v<T, AsterixAdsbReport>) handlers.adsb = keep;
  if constexpr (std::is_same_v<T, AsterixSystemTrack>) handlers.system_track = keep;
  AsterixDecoder again(std::move(handlers));
  again.Feed(block.value(), 0);
  if (back.size() != 1 || !same(back[0], value)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  std::int64_t plots = 0, services = 0, adsb = 0, tracks = 0, rejects = 0;
  AsterixDecoder decoder(
      AsterixHandlers{.plot =
                          [&](const AsterixPlot& p) {
                            ++plots;
                            // The encoder writes the descriptor's `octets` parts, zeros
                            // after the second: the later extensions' flags are not fields
                            // of AsterixPlot.
                            CheckRoundTrip(p, SamePlot, false);
                          },
                      .service =
                          [&](const AsterixServiceMessage& m) {
                            ++services;
                            CheckRoundTrip(m, SameService, true);
                          },
                      .adsb =
                          [&](const AsterixAdsbReport& r) {
                            ++adsb;
                            CheckRoundTrip(r, SameAdsb, true);
                          },
                      .system_track =
                          [&](const AsterixSystemTrack& t) {
                            ++tracks;
                            CheckRoundTrip(t, SameTrack, true);
                          },
                      .reject = [&](const AsterixError&, std::int64_t) { ++rejects; }});
  decoder.Feed(bytes, 1);
  if (size <= 0xFFFF - kAsterixBlockHeader) {
    for (const std::uint8_t category :
         {kAsterixCat048, kAsterixCat034, kAsterixCat021, kAsterixCat062}) {
      std::vector<std::uint8_t> block{category, 0, 0};
      block.insert(block.end(), bytes.begin(), bytes.end());
      block[1] = static_cast<std::uint8_t>(block.size() >> 8);
      block[2] = static_cast<std::uint8_t>(block.size() & 0xFF);
      decoder.Feed(block, 2);
    }
  }
  const auto& c = decoder.counters();
  if (c.plots != plots || c.service_messages != services || c.adsb_reports != adsb ||
      c.system_tracks != tracks || c.rejected_total() != rejects ||
      c.plots + c.service_messages + c.adsb_reports + c.system_tracks > c.records) {
    __builtin_trap();
  }
  return 0;
}
