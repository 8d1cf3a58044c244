#include "wellclear/bus/waitset.hpp"

#include <atomic>
#include <stdexcept>

#include "wellclear/bus/error.hpp"

namespace wellclear::bus {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(participant, dds_create_waitset(participant.handle()), "create waitset"),
      guard_(participant, dds_create_guardcondition(participant.handle()),
             "create guard condition") {
  Attach(guard_.handle());
}

void WaitSet::Attach(dds_entity_t condition) {
  CheckReturn(dds_waitset_attach(waitset_.handle(), condition, condition),
              "attach condition to waitset");
}

Result<int> WaitSet::Wait(std::chrono::nanoseconds timeout) const {
  const dds_return_t rc = dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count());
  if (rc < 0) return Error{DdsMessage("wait on waitset", rc)};
  return static_cast<int>(rc);
}

void WaitSet::Trigger() const { dds_set_guardcondition(guard_.handle(), true); }

bool WaitSet::triggered() const {
  bool value = false;
  return dds_read_guardcondition(guard_.handle(), &value) == DDS_RETCODE_OK && value;
}

namespace {

std::atomic<dds_entity_t> g_guard{0};
volatile std::sig_atomic_t g_requested = 0;
std::atomic<bool> g_installed{false};

extern "C" void OnShutdownSignal(int /*signal*/) {
  g_requested = 1;
  const dds_entity_t guard = g_guard.load();
  if (guard > 0) dds_set_guardcondition(guard, true);
}

}  // namespace

ShutdownSignals::ShutdownSignals(const WaitSet& waitset) {
  if (g_installed.exchange(true)) throw std::logic_error("ShutdownSignals: already installed");
  g_requested = 0;
  g_guard.store(waitset.guard());
  struct sigaction action {};
  action.sa_handler = OnShutdownSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

ShutdownSignals::~ShutdownSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  g_guard.store(0);
  g_installed.store(false);
}

bool ShutdownSignals::requested() { return g_requested != 0; }

}  // namespace wellclear::bus
