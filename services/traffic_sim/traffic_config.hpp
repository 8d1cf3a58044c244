#pragma once

// wellclear-traffic's configuration file (idl/proto/wellclear/traffic.proto)
// and its command-line overrides, validated with file, line and field.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/sim/scenario.hpp"

namespace wellclear::traffic {

struct RadarOptions {
  sim::RadarParams params;
  bool sees_vehicles = true;  ///< also detect the vehicles of vehicle_state
};

struct TrafficOptions {
  std::string service_id = "traffic";
  std::string scenario_path;  ///< as resolved (relative to the config file's folder)
  sim::Scenario scenario;     ///< only its obstacles are run
  std::vector<RadarOptions> radars;
  std::uint64_t seed = 1;
  double truth_rate_hz = 10.0;
  double motion_step_s = 0.02;
  std::uint32_t domain_id = 0;
};

struct TrafficOverrides {
  std::optional<std::string> scenario;  ///< path as given (relative to the working directory)
  std::optional<std::uint64_t> seed;
};

/// Loads and validates the file and the scenario it names, applies the
/// overrides. Every problem comes back at once, one "FILE:LINE: FIELD:
/// message" per line; scenario warnings go to `warnings`.
Result<TrafficOptions> LoadTrafficConfig(const std::string& path, const TrafficOverrides& overrides,
                                         std::vector<std::string>* warnings = nullptr);

}  // namespace wellclear::traffic
