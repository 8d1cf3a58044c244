#include "sbs_emitter.hpp"

#include <algorithm>
#include <cmath>

#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear::traffic {

SbsEmitter::SbsEmitter(const geo::Geodetic& origin, std::uint64_t seed)
    : frame_(origin), random_(seed) {}

StampNs SbsEmitter::Jittered(StampNs from) {
  std::uniform_real_distribution<double> period(kMinPeriodS, kMaxPeriodS);
  return from + SecondsToNs(period(random_));
}

std::string SbsEmitter::Due(StampNs now, std::span<const SbsTarget> targets) {
  std::string out;
  auto emit = [&](const feeds::SbsMessage& m) {
    out += feeds::FormatSbsLine(m, now);
    out += "\r\n";
  };
  for (const SbsTarget& t : targets) {
    Schedule& s = schedule_.try_emplace(t.icao, Schedule{now, now, now}).first->second;
    feeds::SbsMessage m;
    m.icao = t.icao;
    if (now >= s.identification) {
      if (!t.callsign.empty()) {
        m.transmission_type = 1;
        m.callsign = t.callsign;
        emit(m);
        m.callsign.reset();
      }
      s.identification = now + SecondsToNs(kIdentificationPeriodS);
    }
    if (now >= s.position) {
      const double height_m = frame_.origin().height_m + t.altitude_m.value_or(0.0);
      const geo::Geodetic g =
          frame_.ToGeodetic({t.position.x(), t.position.y(), t.altitude_m.value_or(0.0)});
      m.transmission_type = 3;
      m.altitude_ft = height_m / geo::kMetresPerFoot;
      m.latitude_deg = g.latitude_deg;
      m.longitude_deg = g.longitude_deg;
      m.alert = m.emergency = m.spi = m.on_ground = false;
      emit(m);
      m = feeds::SbsMessage{};
      m.icao = t.icao;
      s.position = Jittered(now);
    }
    if (now >= s.velocity) {
      m.transmission_type = 4;
      m.ground_speed_kt = t.velocity.norm() / geo::kMpsPerKnot;
      double track = geo::RadiansToDegrees(std::atan2(t.velocity.x(), t.velocity.y()));
      if (track < 0.0) track += 360.0;
      m.track_deg = track;
      m.vertical_rate_fpm = 0.0;
      emit(m);
      s.velocity = Jittered(now);
    }
  }
  return out;
}

StampNs SbsEmitter::NextDueNs() const {
  StampNs next = 0;
  for (const auto& [icao, s] : schedule_) {
    const StampNs earliest = std::min({s.identification, s.position, s.velocity});
    if (next == 0 || earliest < next) next = earliest;
  }
  return next;
}

}  // namespace wellclear::traffic
