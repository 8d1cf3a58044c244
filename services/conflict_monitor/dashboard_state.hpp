#pragma once

// What the HTTP threads serve, shared with the service loop: the snapshot
// (built once per cycle and kept as its JSON text), the bounded history of
// lifecycle events, the metrics, the active alerts and their
// acknowledgements. Every access takes one mutex; the
// loop publishes, request handlers copy out.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "alert_history.hpp"
#include "metrics.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/monitor/monitor.hpp"

namespace wellclear::conflict_monitor {

/// One lifecycle event as /api/alerts prints it.
struct StoredEvent {
  StampNs stamp_ns = 0;
  std::string json;
};

/// An operator's acknowledgement of an active alert.
struct Acknowledgement {
  std::string by;
  StampNs stamp_ns = 0;
  StampNs begin_ns = 0;  ///< of the encounter acknowledged (a new one is not)
};

/// A pair of ids, first < second.
using PairKey = std::pair<std::string, std::string>;

/// The key of the pair `a`/`b`, in either order.
inline PairKey PairOf(const std::string& a, const std::string& b) {
  return a < b ? PairKey{a, b} : PairKey{b, a};
}

class DashboardState {
 public:
  /// Keeps the last `event_history` events.
  explicit DashboardState(std::size_t event_history);

  /// One cycle's output: the snapshot at `stamp_ns`, the events of the
  /// cycle (oldest first) and the metrics.
  void Publish(StampNs stamp_ns, std::string snapshot_json, std::vector<StoredEvent> events,
               const MonitorMetrics& metrics);
  /// The encounters active after this cycle; acknowledgements of any other
  /// (ended, or a new encounter of the pair) are forgotten.
  void SetActive(std::map<PairKey, monitor::Encounter> active);

  /// Acknowledges the active alert of `first`/`second` (either order) by
  /// `by` at `now`: its history row (event ACK), or an Error when the pair
  /// has no active alert.
  Result<HistoryEvent> Acknowledge(const std::string& first, const std::string& second,
                                   const std::string& by, StampNs now);
  /// The acknowledgements of active alerts.
  [[nodiscard]] std::map<PairKey, Acknowledgement> Acknowledgements() const;

  /// The run's verdict document (/api/verdict), replaced each cycle.
  void PublishVerdict(std::string verdict_json);
  [[nodiscard]] std::string Verdict() const;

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
  std::string verdict_ = "{}";
  std::deque<StoredEvent> events_;
  std::map<PairKey, monitor::Encounter> active_;
  std::map<PairKey, Acknowledgement> acks_;
  MonitorMetrics metrics_;
  std::uint64_t bad_requests_ = 0;
};

}  // namespace wellclear::conflict_monitor
