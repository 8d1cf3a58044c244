#include "verdict.hpp"

#include <cmath>
#include <vector>

namespace wellclear::conflict_monitor {
namespace {

std::size_t Index(AlertLevel level) {
  const auto i = static_cast<std::size_t>(level);
  return i < kAlertLevelNames.size() ? i : 0;
}

}  // namespace

void VerdictCounts::CountSample(AlertLevel level) { ++samples_by_level[Index(level)]; }

void VerdictCounts::CountEnd(AlertLevel worst) { ++ended_by_worst[Index(worst)]; }

Verdict Judge(const VehicleModes& vehicles, const VerdictCounts& counts) {
  if (counts.samples_by_level[Index(AlertLevel::kConflict)] > 0 ||
      counts.samples_by_level[Index(AlertLevel::kCollision)] > 0) {
    return Verdict::kFail;
  }
  if (vehicles.empty()) return Verdict::kPending;
  for (const auto& [id, mode] : vehicles) {
    if (mode != VehicleMode::kArrived) return Verdict::kPending;
  }
  return Verdict::kPass;
}

nlohmann::ordered_json VerdictJson(const VehicleModes& vehicles, const VerdictCounts& counts,
                                   double elapsed_s) {
  const Verdict verdict = Judge(vehicles, counts);
  std::vector<std::string> not_arrived;
  for (const auto& [id, mode] : vehicles) {
    if (mode != VehicleMode::kArrived) not_arrived.push_back(id);
  }
  const std::size_t arrived = vehicles.size() - not_arrived.size();
  const auto ended = [&](AlertLevel l) { return counts.ended_by_worst[Index(l)]; };
  const auto samples = [&](AlertLevel l) { return counts.samples_by_level[Index(l)]; };

  std::string line = std::string(kVerdictNames[static_cast<std::size_t>(verdict)]) + " after " +
                     std::to_string(std::lround(elapsed_s)) + " s: " + std::to_string(arrived) +
                     "/" + std::to_string(vehicles.size()) + " vehicles arrived";
  if (!not_arrived.empty()) {
    line += " (not:";
    for (const std::string& id : not_arrived) line += " " + id;
    line += ")";
  }
  line += ", encounters ended ADVISORY " + std::to_string(ended(AlertLevel::kAdvisory)) +
          ", WARNING " + std::to_string(ended(AlertLevel::kWarning));
  line += "; CONFLICT samples " + std::to_string(samples(AlertLevel::kConflict)) +
          ", COLLISION samples " + std::to_string(samples(AlertLevel::kCollision));

  nlohmann::ordered_json j;
  j["verdict"] = std::string(kVerdictNames[static_cast<std::size_t>(verdict)]);
  j["line"] = line;
  j["elapsed_s"] = elapsed_s;
  j["vehicles"] = vehicles.size();
  j["arrived"] = arrived;
  j["not_arrived"] = not_arrived;
  j["encounters_began"] = counts.encounters_began;
  nlohmann::ordered_json by_worst;
  for (std::size_t i = 1; i < kAlertLevelNames.size(); ++i) {
    by_worst[std::string(kAlertLevelNames[i])] = counts.ended_by_worst[i];
  }
  j["encounters_ended"] = std::move(by_worst);
  j["conflict_samples"] = samples(AlertLevel::kConflict);
  j["collision_samples"] = samples(AlertLevel::kCollision);
  return j;
}

}  // namespace wellclear::conflict_monitor
