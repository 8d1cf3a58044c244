#include "wellclear/config/origin.hpp"

#include <cmath>

#include "wellclear/core/format.hpp"

namespace wellclear::config {

std::vector<OriginIssue> CheckOrigin(const GeodeticOrigin& origin) {
  std::vector<OriginIssue> out;
  auto check = [&](const char* field, double value, double limit) {
    if (!std::isfinite(value) || std::abs(value) > limit) {
      out.push_back({field, std::string(field) + " = " + FormatNumber(value) + ": must be " +
                                FormatNumber(-limit) + " to " + FormatNumber(limit)});
    }
  };
  check("latitude_deg", origin.latitude_deg(), 90.0);
  check("longitude_deg", origin.longitude_deg(), 180.0);
  check("height_m", origin.height_m(), 1e5);
  return out;
}

}  // namespace wellclear::config
