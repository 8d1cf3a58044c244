#include "dashboard_state.hpp"

#include <algorithm>
#include <utility>

namespace wellclear::conflict_monitor {

DashboardState::DashboardState(std::size_t event_history) : event_history_(event_history) {}

void DashboardState::Publish(StampNs stamp_ns, std::string snapshot_json,
                             std::vector<StoredEvent> events, const MonitorMetrics& metrics) {
  const std::lock_guard lock(mutex_);
  stamp_ns_ = stamp_ns;
  snapshot_ = std::move(snapshot_json);
  for (StoredEvent& e : events) events_.push_back(std::move(e));
  while (events_.size() > event_history_) events_.pop_front();
  metrics_ = metrics;
}

void DashboardState::SetActive(std::map<PairKey, monitor::Encounter> active) {
  const std::lock_guard lock(mutex_);
  active_ = std::move(active);
  std::erase_if(acks_, [&](const auto& entry) {
    const auto it = active_.find(entry.first);
    return it == active_.end() || it->second.begin_ns != entry.second.begin_ns;
  });
}

Result<HistoryEvent> DashboardState::Acknowledge(const std::string& first,
                                                 const std::string& second, const std::string& by,
                                                 StampNs now) {
  const PairKey key = PairOf(first, second);
  const std::lock_guard lock(mutex_);
  const auto it = active_.find(key);
  if (it == active_.end()) {
    return Error{"no active alert between '" + key.first + "' and '" + key.second + "'"};
  }
  acks_[key] = {by, now, it->second.begin_ns};
  HistoryEvent e = ToHistoryEvent({monitor::AlertEventKind::kUpdate, it->second});
  e.event = "ACK";
  e.stamp_ns = now;
  e.acknowledged_by = by;
  return e;
}

std::map<PairKey, Acknowledgement> DashboardState::Acknowledgements() const {
  const std::lock_guard lock(mutex_);
  return acks_;
}

std::string DashboardState::Snapshot() const {
  const std::lock_guard lock(mutex_);
  return snapshot_;
}

void DashboardState::PublishVerdict(std::string verdict_json) {
  const std::lock_guard lock(mutex_);
  verdict_ = std::move(verdict_json);
}

std::string DashboardState::Verdict() const {
  const std::lock_guard lock(mutex_);
  return verdict_;
}

std::string DashboardState::AlertsSince(StampNs since) const {
  const std::lock_guard lock(mutex_);
  // Events are in time order: skip to the first one after `since`.
  const auto first =
      std::upper_bound(events_.begin(), events_.end(), since,
                       [](StampNs t, const StoredEvent& e) { return t < e.stamp_ns; });
  std::string out = "{\"stamp_ns\":" + std::to_string(stamp_ns_) + ",\"events\":[";
  for (auto it = first; it != events_.end(); ++it) {
    if (it != first) out += ',';
    out += it->json;
  }
  out += "]}";
  return out;
}

std::string DashboardState::MetricsText() const {
  MonitorMetrics copy;
  {
    const std::lock_guard lock(mutex_);
    copy = metrics_;
    copy.http_bad_requests = bad_requests_;
  }
  return RenderMetrics(copy);
}

void DashboardState::CountBadRequest() {
  const std::lock_guard lock(mutex_);
  ++bad_requests_;
}

}  // namespace wellclear::conflict_monitor
