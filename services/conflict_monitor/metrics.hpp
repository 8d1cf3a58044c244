#pragma once

// The monitor's /metrics page in the Prometheus text exposition format
// (version 0.0.4): HELP and TYPE lines, metric names prefixed
// wellclear_monitor_.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/core/messages.hpp"

namespace wellclear::conflict_monitor {

/// A Prometheus histogram with fixed upper bounds (the +Inf bucket implied).
class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);
  void Observe(double value);
  [[nodiscard]] const std::vector<double>& upper_bounds() const { return bounds_; }
  /// Per bucket (not cumulative), the last one for values above every bound.
  [[nodiscard]] const std::vector<std::uint64_t>& counts() const { return counts_; }
  [[nodiscard]] double sum() const { return sum_; }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  std::vector<double> bounds_;
  std::vector<std::uint64_t> counts_;
  double sum_ = 0.0;
  std::uint64_t count_ = 0;
};

/// Samples taken from one topic.
struct TopicSamples {
  std::string topic;  ///< short name ("vehicle_state")
  std::uint64_t received = 0;
  std::uint64_t rejected = 0;
};

/// Everything /metrics shows, copied out of the service loop.
struct MonitorMetrics {
  std::array<std::int64_t, 5> active_by_level{};  ///< encounters now, by current level
  std::array<std::int64_t, 5>
      reached_by_level{};  ///< encounters that were at each level (once each)
  std::uint64_t cycles = 0;
  std::uint64_t pairs_checked = 0;
  /// Cycle time in seconds, 0.1 ms … 100 ms.
  Histogram cycle_seconds{{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1}};
  std::vector<TopicSamples> samples;
  std::int64_t peers_alive = 0;
  std::int64_t vehicles_alive = 0;
  std::int64_t tracks = 0;
  std::int64_t truth_objects = 0;
  std::optional<double> true_min_clearance_m;
  std::int64_t true_losses_of_separation = 0;
  std::uint64_t alerts_published = 0;
  std::uint64_t http_bad_requests = 0;
  /// The alert history (absent: the monitor keeps none).
  struct History {
    bool ok = true;
    std::uint64_t written = 0;
    std::uint64_t pending = 0;
    std::uint64_t dropped = 0;
  };
  std::optional<History> history;
};

/// The exposition text.
std::string RenderMetrics(const MonitorMetrics& metrics);

}  // namespace wellclear::conflict_monitor
