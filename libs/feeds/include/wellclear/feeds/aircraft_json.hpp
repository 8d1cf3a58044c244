#pragma once

// The aircraft.json documents of the ADS-B decoders in use, one parser for
// every schema, detected per document:
//   - readsb, dump1090-fa, tar1090 ("readsb"): `now` (UNIX s), `aircraft[]`
//     with `hex`, `flight`, `alt_baro` (ft, or "ground") / `alt_geom`, `gs`
//     (kt), `track` (deg), `baro_rate` / `geom_rate` (ft/min), `lat`, `lon`,
//     `seen_pos` and `seen` (s before now), `nic`, `nac_p`; readsb's
//     `lastPosition {lat, lon, seen_pos}` when the current position is stale
//     (tar1090 / --json-reliability output);
//   - dump1090-mutability and the old dump1090 ("dump1090-mutability"):
//     `altitude` (ft, or "ground"), `speed` (kt), `track`, `vert_rate`,
//     `lat`, `lon`, `seen`, `seen_pos`;
//   - ADS-B Exchange v2 / airplanes.live API ("adsbx-v2"): `now` in ms and
//     `ac[]` with readsb's fields.
// The position time is now − seen_pos. Where it came from: readsb's `type`
// ("mlat") and the `mlat[]` every schema writes (naming "lat"/"lon") mark a
// multilateration result (AircraftReport::mlat); otherwise `nic` and
// `nac_p` go into the report. A field that is there but unusable
// (not a finite number, out of range) is counted by its name and taken as
// absent: an aircraft with no usable altitude is kept with an unknown one,
// one with no usable position is counted without position. Only an entry
// that is not an aircraft (no ICAO address: readsb's '~' addresses) or whose
// times cannot be trusted is refused.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {

enum class JsonSchema { kReadsb, kDump1090, kAdsbxV2 };
const char* JsonSchemaName(JsonSchema schema);  ///< "readsb", "dump1090-mutability", "adsbx-v2"

struct AircraftJson {
  JsonSchema schema = JsonSchema::kReadsb;
  StampNs now_ns = 0;
  std::vector<AircraftReport> reports;  ///< aircraft with a position
  std::vector<SbsError> refused;        ///< one per refused aircraft entry
  int without_position = 0;             ///< entries skipped for having none
  std::map<std::string, int> unusable;  ///< per field name: present but not usable
};

/// A document that is not JSON, or has no numeric `now` or no aircraft
/// array (`aircraft`, or `ac`), is an Error; entries are judged one by one.
Result<AircraftJson> ParseAircraftJson(std::string_view document);

}  // namespace wellclear::feeds
