#include "wellclear/service/runtime.hpp"

#include <algorithm>
#include <chrono>

namespace wellclear::service {

Runtime::Runtime(std::uint32_t domain_id, std::string service_id, std::string kind,
                 std::shared_ptr<spdlog::logger> logger)
    : log_(std::move(logger)),
      participant_(static_cast<dds_domainid_t>(domain_id)),
      waitset_(participant_),
      signals_(waitset_),
      status_(participant_, std::move(service_id), std::move(kind)),
      cycle_{WallClockNowNs(), MonotonicNowNs(), false} {}

void Runtime::Dispatch() {
  for (std::function<void()>& take : dispatchers_) take();
}

void Runtime::Heartbeat(const LoopHandlers& handlers, const Cycle& cycle) {
  if (handlers.on_status) handlers.on_status(status_, cycle);
  if (auto w = status_.Publish(cycle.now); !w) log_->warn("{}", w.error().message);
}

void Runtime::Run(const LoopHandlers& handlers) {
  const std::int64_t start = MonotonicNowNs();
  const bool periodic = handlers.period_ns > 0;
  Schedule tick(periodic ? handlers.period_ns : kStatusPeriodNs, start);
  Schedule heartbeat(kStatusPeriodNs, start);
  while (!bus::ShutdownSignals::requested()) {
    std::int64_t wake = periodic ? tick.next() : heartbeat.next();
    if (handlers.next_deadline) wake = std::min(wake, handlers.next_deadline());
    Cycle& cycle = cycle_;
    cycle.data_woke = false;
    const std::int64_t wait_ns = wake - MonotonicNowNs();
    if (wait_ns > 0) {
      const Result<int> woke = waitset_.Wait(std::chrono::nanoseconds(wait_ns));
      if (!woke) log_->warn("{}", woke.error().message);
      if (waitset_.triggered()) break;
      cycle.data_woke = woke && woke.value() > 0;
    }
    cycle.now = WallClockNowNs();
    cycle.mono_ns = MonotonicNowNs();
    Dispatch();
    const bool tick_due = !periodic || cycle.data_woke || tick.Due(cycle.mono_ns);
    if (tick_due && handlers.on_tick) handlers.on_tick(cycle);
    const std::int64_t mono = MonotonicNowNs();
    if (heartbeat.Due(mono)) {
      Heartbeat(handlers, cycle);
      heartbeat.Advance(mono);
    }
    if (periodic && tick_due && !cycle.data_woke) tick.Advance(mono);
  }
  if (handlers.on_stop) handlers.on_stop();
  status_.SetState(ServiceState::kStopping);
  (void)status_.Publish();
}

}  // namespace wellclear::service
