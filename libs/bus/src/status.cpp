#include "wellclear/bus/status.hpp"

#include <algorithm>
#include <utility>

namespace wellclear::bus {

StatusPublisher::StatusPublisher(const Participant& participant, std::string service_id,
                                 std::string kind, std::chrono::nanoseconds lease)
    : writer_(participant, qos::StatusWriter(lease)) {
  status_.service_id = std::move(service_id);
  status_.kind = std::move(kind);
  status_.state = ServiceState::kStarting;
  status_.start_stamp_ns = WallClockNowNs();
}

StatusPublisher::~StatusPublisher() {
  // Moved-from publishers have no writer; failures here have no one to tell.
  if (writer_.handle() > 0) (void)writer_.Dispose(status_);
}

void StatusPublisher::SetState(ServiceState state, std::string detail) {
  status_.state = state;
  status_.detail = std::move(detail);
}

void StatusPublisher::SetCounter(const std::string& name, std::int64_t value) {
  auto it = std::find_if(status_.counters.begin(), status_.counters.end(),
                         [&](const StatusCounter& c) { return c.name == name; });
  if (it == status_.counters.end()) {
    status_.counters.push_back({name, value});
  } else {
    it->value = value;
  }
}

ServiceStatus StatusPublisher::Snapshot(StampNs now) const {
  ServiceStatus s = status_;
  s.stamp_ns = now;
  std::vector<StatusCounter> counters;
  for (const auto& source : sources_) source(counters);
  counters.insert(counters.end(), status_.counters.begin(), status_.counters.end());
  s.counters = std::move(counters);
  return s;
}

Result<void> StatusPublisher::Publish(StampNs now) { return writer_.Write(Snapshot(now)); }

void StatusPublisher::AppendRejections(const std::string& topic, const RejectionLog& rejections,
                                       std::vector<StatusCounter>& out) {
  out.push_back({topic + ".rejected", static_cast<std::int64_t>(rejections.total())});
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    const auto reason = static_cast<RejectReason>(i);
    if (rejections.count(reason) == 0) continue;
    out.push_back({topic + ".rejected." + std::string(ReasonName(reason)),
                   static_cast<std::int64_t>(rejections.count(reason))});
  }
}

}  // namespace wellclear::bus
