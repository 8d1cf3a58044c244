#include "wellclear/feeds/aircraft_json.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace wellclear::feeds {
namespace {

using nlohmann::json;

// The field names of one schema.
struct Fields {
  const char* altitude;      // barometric (or "ground")
  const char* altitude_alt;  // taken when the first is absent or unusable; nullptr: none
  const char* speed;
  const char* rate;
  const char* rate_alt;
  const char* accuracy;  // position accuracy category
};
constexpr Fields kReadsbFields{"alt_baro", "alt_geom", "gs", "baro_rate", "geom_rate", "nac_p"};
constexpr Fields kDump1090Fields{"altitude", nullptr, "speed", "vert_rate", nullptr, "nucp"};

// Reads one entry's fields, counting the unusable ones in `unusable`.
class Entry {
 public:
  Entry(const json& a, std::map<std::string, int>& unusable) : a_(a), unusable_(unusable) {}

  std::optional<double> Number(const json& object, const char* key, double lo, double hi) {
    const auto it = object.find(key);
    if (it == object.end() || it->is_null()) return std::nullopt;
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < lo ||
        it->get<double>() > hi) {
      ++unusable_[key];
      return std::nullopt;
    }
    return it->get<double>();
  }
  std::optional<double> Number(const char* key, double lo, double hi) {
    return Number(a_, key, lo, hi);
  }
  // An altitude in ft (−5000…100000, as SBS-1), or "ground".
  std::optional<double> Altitude(const char* key, bool& on_ground) {
    if (key == nullptr) return std::nullopt;
    const auto it = a_.find(key);
    if (it != a_.end() && it->is_string()) {
      if (it->get<std::string>() == "ground") {
        on_ground = true;
      } else {
        ++unusable_[key];
      }
      return std::nullopt;
    }
    return Number(key, -5000.0, 100000.0);
  }
  void Unusable(const char* key) { ++unusable_[key]; }

 private:
  const json& a_;
  std::map<std::string, int>& unusable_;
};

constexpr double kMaxAgeS = 86400.0;  // older is not a live feed (and would overflow ns stamps)

std::variant<AircraftReport, SbsError, std::monostate> ParseOne(
    const json& a, double now_s, const Fields& f, std::map<std::string, int>& unusable) {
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
  Entry e(a, unusable);
  AircraftReport r;
  r.icao = icao;
  if (const auto flight = a.find("flight"); flight != a.end() && flight->is_string()) {
    std::string cs = flight->get<std::string>();
    while (!cs.empty() && cs.back() == ' ') cs.pop_back();
    if (cs.size() > 8 || !std::all_of(cs.begin(), cs.end(), [](unsigned char c) {
          return std::isupper(c) != 0 || std::isdigit(c) != 0 || c == ' ';
        })) {
      e.Unusable("flight");
    } else {
      r.callsign = cs;
    }
  }
  bool on_ground = false;
  std::optional<double> altitude = e.Altitude(f.altitude, on_ground);
  if (!altitude && !on_ground) {
    altitude = e.Altitude(f.altitude_alt, on_ground);
    // readsb's alt_geom: geometric (GNSS, WGS-84) height in ft.
    r.altitude_geometric = altitude.has_value() && f.altitude_alt != nullptr &&
                           std::string_view(f.altitude_alt) == "alt_geom";
  }
  if (on_ground) r.on_ground = true;
  r.altitude_ft = altitude;
  // "category": "A7" (readsb, dump1090-fa, ADS-B Exchange).
  if (const auto c = a.find("category"); c != a.end() && c->is_string()) {
    const std::string text = c->get<std::string>();
    if (text.size() == 2 && text[0] >= 'A' && text[0] <= 'D' && text[1] >= '0' && text[1] <= '7')
      r.category = CategoryOfEmitter(text[0], text[1] - '0');
  }
  const auto seen = e.Number("seen", 0.0, kMaxAgeS);
  // The position: the current one, else readsb's last known one.
  const json* where = &a;
  if (!a.contains("lat") && a.contains("lastPosition") && a["lastPosition"].is_object())
    where = &a["lastPosition"];
  const auto lat = e.Number(*where, "lat", -90.0, 90.0);
  const auto lon = e.Number(*where, "lon", -180.0, 180.0);
  const auto seen_pos = e.Number(*where, "seen_pos", 0.0, kMaxAgeS);
  const bool timed = seen_pos.has_value() || !where->contains("seen_pos");
  if (!lat || !lon || !timed || (*lat == 0.0 && *lon == 0.0)) return std::monostate{};
  r.latitude_deg = *lat;
  r.longitude_deg = *lon;
  r.position_ns = SecondsToNs(now_s - seen_pos.value_or(0.0));
  const auto speed = e.Number(f.speed, 0.0, 4000.0);
  const auto track = e.Number("track", 0.0, 360.0);
  std::optional<double> rate = e.Number(f.rate, -100000.0, 100000.0);
  if (!rate && f.rate_alt != nullptr) rate = e.Number(f.rate_alt, -100000.0, 100000.0);
  if (speed && track) {
    r.ground_speed_kt = speed;
    r.track_deg = track;
    r.vertical_rate_fpm = rate;
    r.velocity_ns = SecondsToNs(now_s - seen.value_or(seen_pos.value_or(0.0)));
  }
  // Where the position came from: readsb's `type` ("mlat": the best source
  // of its data is multilateration) or the fields `mlat[]` lists as
  // multilateration's (readsb, dump1090-fa, dump1090-mutability).
  if (const auto type = a.find("type"); type != a.end()) {
    if (!type->is_string()) {
      e.Unusable("type");
    } else if (type->get<std::string>() == "mlat") {
      r.mlat = true;
    }
  }
  if (const auto mlat = a.find("mlat"); mlat != a.end()) {
    if (!mlat->is_array()) {
      e.Unusable("mlat");
    } else {
      for (const json& field : *mlat)
        if (field.is_string() &&
            (field.get<std::string>() == "lat" || field.get<std::string>() == "lon"))
          r.mlat = true;
    }
  }
  // NIC and NACp (readsb); dump1090-mutability's `nucp` is a version 0
  // NUCp, not a NACp: checked, not taken. A multilateration position is not
  // the aircraft's, nor are its categories.
  const auto nic = e.Number("nic", 0.0, 11.0);
  const auto accuracy = e.Number(f.accuracy, 0.0, 11.0);
  if (!r.mlat) {
    if (nic) r.nic = static_cast<int>(*nic);
    if (accuracy && std::string_view(f.accuracy) == "nac_p") r.nac_p = static_cast<int>(*accuracy);
  }
  return r;
}

// Which schema the entries speak: readsb's field names, else dump1090's.
JsonSchema DetectSchema(const json& aircraft) {
  bool dump1090 = false;
  for (const json& a : aircraft) {
    if (!a.is_object()) continue;
    for (const char* key : {"alt_baro", "alt_geom", "gs", "baro_rate", "geom_rate", "nac_p"})
      if (a.contains(key)) return JsonSchema::kReadsb;
    for (const char* key : {"altitude", "speed", "vert_rate", "nucp"})
      dump1090 = dump1090 || a.contains(key);
  }
  return dump1090 ? JsonSchema::kDump1090 : JsonSchema::kReadsb;
}

}  // namespace

const char* JsonSchemaName(JsonSchema schema) {
  switch (schema) {
    case JsonSchema::kReadsb:
      return "readsb";
    case JsonSchema::kDump1090:
      return "dump1090-mutability";
    case JsonSchema::kAdsbxV2:
      return "adsbx-v2";
  }
  return "?";
}

Result<AircraftJson> ParseAircraftJson(std::string_view document) {
  const json doc =
      json::parse(document.begin(), document.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return Error{"aircraft.json: not a JSON document"};
  if (!doc.is_object()) return Error{"aircraft.json: not a JSON object"};
  AircraftJson out;
  const bool v2 = doc.contains("ac");
  const auto aircraft = doc.find(v2 ? "ac" : "aircraft");
  const auto now = doc.find("now");
  // v2 says `now` in ms. UNIX seconds up to about the year 2100: a stamp in
  // ns must fit in int64.
  const double scale = v2 ? 1e-3 : 1.0;
  if (now == doc.end() || !now->is_number() || !(now->get<double>() * scale >= 0.0) ||
      !(now->get<double>() * scale <= 4.1e9)) {
    return Error{std::string("aircraft.json: now: missing or not a time in ") +
                 (v2 ? "milliseconds" : "seconds")};
  }
  if (aircraft == doc.end() || !aircraft->is_array())
    return Error{std::string("aircraft.json: ") + (v2 ? "ac" : "aircraft") +
                 ": missing or not an array"};
  out.schema = v2 ? JsonSchema::kAdsbxV2 : DetectSchema(*aircraft);
  const Fields& fields = out.schema == JsonSchema::kDump1090 ? kDump1090Fields : kReadsbFields;
  const double now_s = now->get<double>() * scale;
  out.now_ns = SecondsToNs(now_s);
  for (const json& a : *aircraft) {
    auto one = ParseOne(a, now_s, fields, out.unusable);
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
