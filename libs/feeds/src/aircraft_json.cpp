#include "wellclear/feeds/aircraft_json.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace wellclear::feeds {
namespace {

using nlohmann::json;

std::optional<double> NumberField(const json& a, const char* key, bool& bad) {
  const auto it = a.find(key);
  if (it == a.end() || it->is_null()) return std::nullopt;
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    bad = true;
    return std::nullopt;
  }
  return it->get<double>();
}

std::variant<AircraftReport, SbsError, std::monostate> ParseOne(const json& a, double now_s) {
  if (!a.is_object()) return SbsError{SbsReject::kFieldCount, "aircraft entry: not an object"};
  const auto hex = a.find("hex");
  if (hex == a.end() || !hex->is_string()) return SbsError{SbsReject::kAddress, "hex: missing"};
  std::string icao = hex->get<std::string>();
  // readsb marks non-ICAO addresses with '~': not an aircraft address we track.
  if (icao.size() != 6 || !std::all_of(icao.begin(), icao.end(),
                                       [](unsigned char c) { return std::isxdigit(c) != 0; })) {
    return SbsError{SbsReject::kAddress, "hex '" + icao.substr(0, 12) + "': must be 6 hex digits"};
  }
  for (char& c : icao) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  AircraftReport r;
  r.icao = icao;
  if (const auto flight = a.find("flight"); flight != a.end() && flight->is_string()) {
    std::string cs = flight->get<std::string>();
    while (!cs.empty() && cs.back() == ' ') cs.pop_back();
    if (cs.size() > 8 || !std::all_of(cs.begin(), cs.end(), [](unsigned char c) {
          return std::isupper(c) != 0 || std::isdigit(c) != 0 || c == ' ';
        })) {
      return SbsError{SbsReject::kCallsign,
                      "flight '" + cs.substr(0, 12) + "': must be up to 8 of [A-Z0-9 ]"};
    }
    r.callsign = cs;
  }
  bool bad = false;
  const auto lat = NumberField(a, "lat", bad);
  const auto lon = NumberField(a, "lon", bad);
  const auto seen_pos = NumberField(a, "seen_pos", bad);
  const auto seen = NumberField(a, "seen", bad);
  const auto gs = NumberField(a, "gs", bad);
  const auto track = NumberField(a, "track", bad);
  const auto rate = NumberField(a, "baro_rate", bad);
  std::optional<double> altitude;
  if (const auto alt = a.find("alt_baro"); alt != a.end() && alt->is_string()) {
    if (alt->get<std::string>() != "ground")
      return SbsError{SbsReject::kNumber, "alt_baro: a number or \"ground\""};
    r.on_ground = true;
  } else {
    altitude = NumberField(a, "alt_baro", bad);
  }
  if (!altitude) altitude = NumberField(a, "alt_geom", bad);
  if (bad)
    return SbsError{SbsReject::kNumber,
                    "aircraft " + icao + ": a numeric field is not a finite number"};
  if (altitude && (*altitude < -5000.0 || *altitude > 100000.0)) {
    return SbsError{SbsReject::kAltitude,
                    "aircraft " + icao + ": altitude out of -5000..100000 ft"};
  }
  if (lat.has_value() != lon.has_value() ||
      (lat && (std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0))) {
    return SbsError{SbsReject::kPosition,
                    "aircraft " + icao + ": latitude/longitude out of range or alone"};
  }
  if (!lat || (*lat == 0.0 && *lon == 0.0)) return std::monostate{};
  // Ages beyond a day are not a live feed (and would overflow the ns stamps).
  for (const auto& age : {seen_pos, seen}) {
    if (age && (*age < 0.0 || *age > 86400.0)) {
      return SbsError{SbsReject::kNumber,
                      "aircraft " + icao + ": seen/seen_pos outside 0..86400 s"};
    }
  }
  r.latitude_deg = *lat;
  r.longitude_deg = *lon;
  r.position_ns = SecondsToNs(now_s - seen_pos.value_or(0.0));
  r.altitude_ft = altitude;
  if (gs && track) {
    r.ground_speed_kt = gs;
    r.track_deg = track;
    r.vertical_rate_fpm = rate;
    r.velocity_ns = SecondsToNs(now_s - seen.value_or(seen_pos.value_or(0.0)));
  }
  return r;
}

}  // namespace

Result<AircraftJson> ParseAircraftJson(std::string_view document) {
  const json doc =
      json::parse(document.begin(), document.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return Error{"aircraft.json: not a JSON document"};
  if (!doc.is_object()) return Error{"aircraft.json: not a JSON object"};
  const auto now = doc.find("now");
  // UNIX seconds up to about the year 2100: a stamp in ns must fit in int64.
  if (now == doc.end() || !now->is_number() || !(now->get<double>() >= 0.0) ||
      !(now->get<double>() <= 4.1e9)) {
    return Error{"aircraft.json: now: missing or not a time in seconds"};
  }
  const auto aircraft = doc.find("aircraft");
  if (aircraft == doc.end() || !aircraft->is_array())
    return Error{"aircraft.json: aircraft: missing or not an array"};
  AircraftJson out;
  const double now_s = now->get<double>();
  out.now_ns = SecondsToNs(now_s);
  for (const json& a : *aircraft) {
    auto one = ParseOne(a, now_s);
    if (auto* r = std::get_if<AircraftReport>(&one))
      out.reports.push_back(std::move(*r));
    else if (auto* e = std::get_if<SbsError>(&one))
      out.refused.push_back(std::move(*e));
    else
      ++out.without_position;
  }
  return out;
}

}  // namespace wellclear::feeds
