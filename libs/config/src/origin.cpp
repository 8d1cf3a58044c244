#include "wellclear/config/origin.hpp"

#include <optional>
#include <string>
#include <utility>

#include "wellclear/core/checks.hpp"
#include "wellclear/core/format.hpp"

namespace wellclear::config {

std::vector<Issue> CheckOrigin(const GeodeticOrigin& origin) {
  std::vector<Issue> out;
  auto check = [&](const char* field, double value, double limit) {
    const std::string why = "must be " + FormatNumber(-limit) + " to " + FormatNumber(limit);
    if (std::optional<Issue> issue = CheckRange(field, value, -limit, limit, why))
      out.push_back(std::move(*issue));
  };
  check("latitude_deg", origin.latitude_deg(), 90.0);
  check("longitude_deg", origin.longitude_deg(), 180.0);
  check("height_m", origin.height_m(), 1e5);
  return out;
}

}  // namespace wellclear::config
