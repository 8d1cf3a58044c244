#pragma once

// What the HTTP threads serve, shared with the service loop: the snapshot
// (built once per cycle and kept as its JSON text), the bounded history of
// lifecycle events, and the metrics. Every access takes one mutex; the
// loop publishes, request handlers copy out.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "metrics.hpp"

#include "wellclear/core/time.hpp"

namespace wellclear::conflict_monitor {

/// One lifecycle event as /api/alerts prints it.
struct StoredEvent {
  StampNs stamp_ns = 0;
  std::string json;
};

class DashboardState {
 public:
  /// Keeps the last `event_history` events.
  explicit DashboardState(std::size_t event_history);

  /// One cycle's output: the snapshot at `stamp_ns`, the events of the
  /// cycle (oldest first) and the metrics.
  void Publish(StampNs stamp_ns, std::string snapshot_json, std::vector<StoredEvent> events,
               const MonitorMetrics& metrics);

  /// The latest snapshot ("{}" before the first cycle).
  [[nodiscard]] std::string Snapshot() const;
  /// The /api/alerts document: every event with stamp_ns > `since`.
  [[nodiscard]] std::string AlertsSince(StampNs since) const;
  [[nodiscard]] std::string MetricsText() const;
  /// Counts a request answered with 400.
  void CountBadRequest();

 private:
  mutable std::mutex mutex_;
  std::size_t event_history_;
  StampNs stamp_ns_ = 0;
  std::string snapshot_ = "{}";
  std::deque<StoredEvent> events_;
  MonitorMetrics metrics_;
  std::uint64_t bad_requests_ = 0;
};

}  // namespace wellclear::conflict_monitor
