#pragma once

// The run's verdict, /api/verdict: what `deploy/demo.sh --duration` checks
// at its end, kept live by the monitor so that a container (docker compose
// run --rm verdict) or a script can ask it — every vehicle ARRIVED and no
// ConflictAlert sample of this monitor was CONFLICT or COLLISION.
//
// PENDING while a vehicle is still on its way, FAIL as soon as a CONFLICT
// or COLLISION sample was published (nothing can undo it), PASS once every
// vehicle arrived without one. The vehicles are those with a Mission and
// those heard on vehicle_state.

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "wellclear/core/messages.hpp"

namespace wellclear::conflict_monitor {

/// What the monitor counts for the verdict while it runs.
struct VerdictCounts {
  std::int64_t encounters_began = 0;
  /// Encounters ended, by their worst level (CLEAR unused).
  std::array<std::int64_t, kAlertLevelNames.size()> ended_by_worst{};
  /// ConflictAlert samples published, by level (refreshes included, as a
  /// reader of wellclear/conflict counts them).
  std::array<std::int64_t, kAlertLevelNames.size()> samples_by_level{};

  void CountSample(AlertLevel level);
  void CountEnd(AlertLevel worst);
};

enum class Verdict { kPending, kPass, kFail };
inline constexpr std::array<std::string_view, 3> kVerdictNames = {"PENDING", "PASS", "FAIL"};

/// Each vehicle's last mode; nullopt for a vehicle with a Mission that was
/// never heard.
using VehicleModes = std::map<std::string, std::optional<VehicleMode>>;

Verdict Judge(const VehicleModes& vehicles, const VerdictCounts& counts);

/// {"verdict", "line", "elapsed_s", "vehicles", "arrived", "not_arrived",
///  "encounters_began", "encounters_ended" {level: n}, "conflict_samples",
///  "collision_samples"}; "line" is demo.sh's verdict line, e.g.
/// "PASS after 95 s: 6/6 vehicles arrived, encounters ended ADVISORY 3,
/// WARNING 1; CONFLICT samples 0, COLLISION samples 0".
nlohmann::ordered_json VerdictJson(const VehicleModes& vehicles, const VerdictCounts& counts,
                                   double elapsed_s);

}  // namespace wellclear::conflict_monitor
