#pragma once

// readsb / dump1090 `aircraft.json` (the HTTP "data/aircraft.json"
// document): `now` (UNIX seconds) and `aircraft[]` with `hex`, `flight`,
// `alt_baro` (ft, or "ground") / `alt_geom`, `gs` (kt), `track` (deg),
// `baro_rate` (ft/min), `lat`, `lon`, `seen_pos` and `seen` (s before now),
// and quality fields (`nic`, `nac_p`, `sil`, ...). The position time is
// now − seen_pos. Each aircraft is validated as an SBS-1 message is
// (sbs.hpp); a bad one is refused alone, the others kept.

#include <string_view>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {

struct AircraftJson {
  StampNs now_ns = 0;
  std::vector<AircraftReport> reports;  ///< aircraft with a position
  std::vector<SbsError> refused;        ///< one per refused aircraft entry
  int without_position = 0;             ///< entries skipped for having none
};

/// A document that is not JSON, or has no numeric `now` or no `aircraft`
/// array, is an Error; bad aircraft entries are refused one by one.
Result<AircraftJson> ParseAircraftJson(std::string_view document);

}  // namespace wellclear::feeds
