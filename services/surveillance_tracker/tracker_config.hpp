#pragma once

// wellclear-tracker's configuration file (idl/proto/wellclear/tracker.proto),
// validated with file, line and field.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "feed_options.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/core/sectors.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::surveillance {

struct TrackerOptions {
  std::string service_id = "tracker";
  double publish_rate_hz = 10.0;
  tracking::TrackerConfig tracker;
  double vehicle_report_max_age_s = 2.0;  ///< older vehicle states are not fused
  bool publish_tentative = false;
  std::uint32_t domain_id = 0;
  FeedOptions feeds;      ///< SBS-1, aircraft.json and capture feeds
  bool dds_plots = true;  ///< take wellclear/plot as well
  /// Also run a cycle as soon as DDS plots arrive (latency measurements).
  bool publish_on_plot = true;
  /// DDS plots taken, and their tracks published, on Cyclone's receive thread.
  bool receive_in_listener = true;
  /// Plots younger than this wait for a later cycle (sensors of different
  /// latencies); 0 = every plot at the next cycle.
  double reorder_window_s = 0.0;
  /// Airspace sectors; none: the default partition.
  std::optional<SectorSettings> sectors;
  /// DDS plots of these sensors only (Plot.sensor_id); empty: every sensor.
  std::vector<std::string> plot_sensors;
  /// A shard (`--sectors i0:i1,j0:j1`, needs `sectors`): publishes a track
  /// while it is in the block, deletes it on the bus when it leaves; track
  /// ids "<service_id>/<n>".
  std::optional<SectorBlock> shard;
};

/// Loads and validates the file; every problem at once, one
/// "FILE:LINE: FIELD: message" per line.
Result<TrackerOptions> LoadTrackerConfig(const std::string& path);

/// The same for text in memory; `source` names it in messages.
Result<TrackerOptions> ParseTrackerConfig(const std::string& text, const std::string& source);

}  // namespace wellclear::surveillance
