#pragma once

// The geodetic origin of the local frame as configuration files carry it
// (GeodeticOrigin of idl/proto/wellclear/scenario.proto).

#include <vector>

#include "wellclear/core/checks.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/scenario.pb.h"

namespace wellclear::config {

/// What is wrong with `origin`: non-finite values, latitude outside
/// −90…90, longitude outside −180…180, height outside ±100 km; each issue's
/// field is latitude_deg, longitude_deg or height_m, its message e.g.
/// "latitude_deg = 91: must be -90 to 90".
std::vector<Issue> CheckOrigin(const GeodeticOrigin& origin);

inline geo::Geodetic ToGeodetic(const GeodeticOrigin& origin) {
  return {origin.latitude_deg(), origin.longitude_deg(), origin.height_m()};
}

}  // namespace wellclear::config
