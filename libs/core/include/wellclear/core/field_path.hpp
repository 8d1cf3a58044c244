#pragma once

#include <string>
#include <vector>

namespace wellclear {

/// Where a value sits in a configuration or scenario: a chain of (field,
/// index) steps from the top message, index −1 for a singular field — e.g.
/// {{"vehicles", 2}, {"waypoints", 0}}. Pure checks report findings with a
/// FieldPath; libs/config maps it to the line of the file it came from.
struct FieldStep {
  std::string field;
  int index = -1;
};
using FieldPath = std::vector<FieldStep>;

/// "vehicles[2].waypoints[0]".
inline std::string FieldPathString(const FieldPath& path) {
  std::string out;
  for (const FieldStep& step : path) {
    if (!out.empty()) out += '.';
    out += step.field;
    if (step.index >= 0) out += "[" + std::to_string(step.index) + "]";
  }
  return out;
}

}  // namespace wellclear
