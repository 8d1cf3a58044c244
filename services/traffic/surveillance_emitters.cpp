#include "surveillance_emitters.hpp"

#include <charconv>
#include <cmath>
#include <functional>

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"
#include "wellclear/geo/radar_polar.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear::traffic {
namespace {

constexpr double kFeetPerFlightLevel = 100.0;
constexpr int kNacp10Metres = 10;  // I021/090 NACp 10: EPU < 10 m
constexpr std::int8_t kRssiDbm = -60;

std::optional<std::uint32_t> Address(const std::string& hex) {
  std::uint32_t value = 0;
  const char* end = hex.data() + hex.size();
  const auto [at, error] = std::from_chars(hex.data(), end, value, 16);
  if (hex.empty() || hex.size() > 6 || error != std::errc() || at != end) return std::nullopt;
  return value;
}

// [021] I021/020 ECAT of a category, the inverse of feeds::AsterixEmitterCategory:
// 10 rotorcraft, 12 lighter-than-air, 13 unmanned aerial vehicle; anything
// else 0, "no ADS-B emitter category information", which a decoder takes
// as manned traffic (the code table has no bird, and no weight class is
// known for a manned aircraft).
std::uint8_t EmitterCategoryOf(ObjectCategory category) {
  switch (category) {
    case ObjectCategory::kRotorcraft:
      return 10;
    case ObjectCategory::kBalloon:
      return 12;
    case ObjectCategory::kUas:
      return 13;
    default:
      return 0;
  }
}

// Two blocks in one datagram [P1 block: several per datagram].
Result<std::vector<std::uint8_t>> Join(Result<std::vector<std::uint8_t>> first,
                                       Result<std::vector<std::uint8_t>> second) {
  if (!first) return first.error();
  if (!second) return second.error();
  std::vector<std::uint8_t> out = std::move(first).value();
  out.insert(out.end(), second.value().begin(), second.value().end());
  return out;
}

}  // namespace

double TimeOfDayS(StampNs stamp_ns) {
  constexpr StampNs kDayNs = 86400 * kNsPerSecond;
  return NsToSeconds(((stamp_ns % kDayNs) + kDayNs) % kDayNs);
}

AsterixEmitter::AsterixEmitter(const geo::Geodetic& origin) : frame_(origin) {}

Result<std::vector<std::uint8_t>> AsterixEmitter::Scan(std::uint8_t sac, std::uint8_t sic,
                                                       const sim::RadarParams& radar,
                                                       const sim::RadarScan& scan) const {
  const double origin_height = frame_.origin().height_m;
  const geo::Geodetic site =
      frame_.ToGeodetic({radar.site_position.x(), radar.site_position.y(), 0.0});
  feeds::AsterixServiceMessage north;
  north.sac = sac;
  north.sic = sic;
  north.type = static_cast<std::uint8_t>(feeds::AsterixServiceType::kNorthMarker);
  north.time_of_day_s = TimeOfDayS(scan.stamp_ns);
  north.rotation_period_s = radar.update_period_s;
  std::vector<feeds::AsterixPlot> records;
  for (const sim::RadarPlot& p : scan.plots) {
    feeds::AsterixPlot r;
    r.sac = sac;
    r.sic = sic;
    r.time_of_day_s = TimeOfDayS(p.stamp_ns);
    const double height = origin_height + p.altitude_m.value_or(0.0);
    const geo::Geodetic target =
        frame_.ToGeodetic({p.position.x(), p.position.y(), height - origin_height});
    const geo::PolarMeasurement m =
        geo::GeodeticToPolar(site, {target.latitude_deg, target.longitude_deg, height});
    r.rho_nm = m.slant_range_m / geo::kMetresPerNauticalMile;
    r.theta_deg = m.azimuth_deg;
    feeds::AsterixTargetDescriptor d;
    if (const auto address = Address(p.external_id)) {
      d.type = feeds::AsterixTargetType::kModeSRollCall;
      r.address = *address;
      r.callsign = p.callsign;
      if (p.altitude_m) {
        r.flight_level = feeds::AsterixFlightLevel{
            (origin_height + *p.altitude_m) / geo::kMetresPerFoot / kFeetPerFlightLevel, false,
            false};
      }
    } else {
      d.type = feeds::AsterixTargetType::kPsr;
    }
    r.descriptor = d;
    records.push_back(std::move(r));
  }
  const feeds::AsterixServiceMessage service[] = {north};
  Result<std::vector<std::uint8_t>> blocks = feeds::EncodeAsterixBlock(service);
  if (records.empty()) return blocks;
  return Join(std::move(blocks), feeds::EncodeAsterixBlock(records));
}

Result<std::vector<std::uint8_t>> AsterixEmitter::Adsb(std::uint8_t sac, std::uint8_t sic,
                                                       StampNs now,
                                                       std::span<const SbsTarget> targets) const {
  std::vector<feeds::AsterixAdsbReport> reports;
  for (const SbsTarget& t : targets) {
    const auto address = Address(t.icao);
    if (!address) continue;
    const double height = frame_.origin().height_m + t.altitude_m.value_or(0.0);
    const geo::Geodetic g =
        frame_.ToGeodetic({t.position.x(), t.position.y(), height - frame_.origin().height_m});
    feeds::AsterixAdsbReport r;
    r.sac = sac;
    r.sic = sic;
    r.descriptor = feeds::AsterixAdsbDescriptor{};
    r.position_time_s = TimeOfDayS(now);
    r.latitude_deg = r.latitude_hr_deg = g.latitude_deg;
    r.longitude_deg = r.longitude_hr_deg = g.longitude_deg;
    const double feet = height / geo::kMetresPerFoot;
    r.geometric_height_ft = feet;
    r.flight_level = feet / kFeetPerFlightLevel;  // barometric taken as geometric
    const double speed = t.velocity.norm();
    r.ground_speed_kt = speed / geo::kMpsPerKnot;
    double track = geo::RadiansToDegrees(std::atan2(t.velocity.x(), t.velocity.y()));
    r.track_deg = track < 0.0 ? track + 360.0 : track;
    r.address = *address;
    r.callsign = t.callsign;
    feeds::AsterixAdsbQuality q;
    q.nac_p = kNacp10Metres;
    q.octets = 2;
    r.quality = q;
    r.emitter_category = EmitterCategoryOf(t.category);
    reports.push_back(std::move(r));
  }
  if (reports.empty()) return std::vector<std::uint8_t>{};
  return feeds::EncodeAsterixBlock(reports);
}

RemoteIdEmitter::RemoteIdEmitter(const geo::Geodetic& origin, double position_sigma_m,
                                 std::uint64_t seed)
    : frame_(origin), sigma_m_(position_sigma_m), random_(seed) {}

feeds::RemoteIdMac RemoteIdEmitter::MacOf(const std::string& object_id) {
  // FNV-1a, 64 bits: the same id gives the same MAC in every run.
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : object_id) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  feeds::RemoteIdMac mac{};
  mac[0] = 0x02;  // locally administered, unicast
  for (std::size_t i = 1; i < mac.size(); ++i) mac[i] = static_cast<std::uint8_t>(h >> (8 * i));
  return mac;
}

std::vector<std::vector<std::uint8_t>> RemoteIdEmitter::Due(
    StampNs now, std::span<const RemoteIdTarget> targets) {
  std::vector<std::vector<std::uint8_t>> out;
  for (const RemoteIdTarget& t : targets) {
    const double height = frame_.origin().height_m + t.altitude_m.value_or(0.0);
    const Vec2 noisy = t.position + Vec2(random_.Normal(), random_.Normal()) * sigma_m_;
    const geo::Geodetic g =
        frame_.ToGeodetic({noisy.x(), noisy.y(), height - frame_.origin().height_m});
    const geo::Geodetic& takeoff = takeoff_.try_emplace(t.object_id, g).first->second;

    feeds::RemoteIdBasicId basic;
    basic.id_type = feeds::RemoteIdIdType::kSerialNumber;
    basic.ua_type = feeds::RemoteIdUaType::kHelicopterOrMultirotor;
    basic.uas_id = ("WC" + t.object_id).substr(0, 20);

    feeds::RemoteIdLocation l;
    l.status = feeds::RemoteIdStatus::kAirborne;
    const double speed = t.velocity.norm();
    l.speed_mps = speed;
    const double direction = geo::RadiansToDegrees(std::atan2(t.velocity.x(), t.velocity.y()));
    l.direction_deg = direction < 0.0 ? direction + 360.0 : direction;
    l.vertical_speed_mps = 0.0;
    l.latitude_deg = g.latitude_deg;
    l.longitude_deg = g.longitude_deg;
    l.geodetic_altitude_m = height;
    l.horizontal_accuracy =
        feeds::RemoteIdHorizontalAccuracyFor(sigma_m_ * feeds::kRemoteIdCircular95);
    l.vertical_accuracy = feeds::RemoteIdVerticalAccuracy::k10M;
    l.speed_accuracy = feeds::RemoteIdSpeedAccuracy::k1Mps;
    l.timestamp_s = feeds::RemoteIdSecondsAfterHour(now);
    l.timestamp_accuracy = feeds::RemoteIdTimestampAccuracyFor(0.1);

    feeds::RemoteIdSystem system;
    system.operator_location_type = feeds::RemoteIdOperatorLocationType::kTakeoff;
    system.operator_latitude_deg = takeoff.latitude_deg;
    system.operator_longitude_deg = takeoff.longitude_deg;
    system.operator_altitude_m = takeoff.height_m;

    feeds::RemoteIdOperatorId operator_id;
    operator_id.operator_id = ("WCOP" + t.object_id).substr(0, 20);

    const feeds::RemoteIdMessageBytes messages[] = {
        feeds::EncodeRemoteId(basic), feeds::EncodeRemoteId(l), feeds::EncodeRemoteId(system),
        feeds::EncodeRemoteId(operator_id)};
    out.push_back(feeds::EncodeRemoteIdDatagram(MacOf(t.object_id), kRssiDbm,
                                                feeds::EncodeRemoteIdPack(messages)));
  }
  return out;
}

}  // namespace wellclear::traffic
