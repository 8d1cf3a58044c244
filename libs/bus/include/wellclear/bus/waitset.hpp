#pragma once

#include <chrono>
#include <csignal>

#include "wellclear/bus/participant.hpp"
#include "wellclear/core/result.hpp"

namespace wellclear::bus {

/// A DDS waitset with its own guard condition (move-only): Wait() returns
/// when an attached reader has samples, when Trigger() was called, or at the
/// timeout. The trigger is sticky — made for shutdown.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);

  /// Attaches a condition, e.g. Reader<T>::condition().
  void Attach(dds_entity_t condition);

  /// Number of triggered conditions (the guard counts), 0 at the timeout.
  Result<int> Wait(std::chrono::nanoseconds timeout) const;

  /// Sets the guard condition. Only calls dds_set_guardcondition, which is
  /// what Cyclone's own examples call from a SIGINT handler.
  void Trigger() const;
  [[nodiscard]] bool triggered() const;
  [[nodiscard]] dds_entity_t guard() const { return guard_.handle(); }

 private:
  ChildEntity waitset_;
  ChildEntity guard_;
};

/// While alive, SIGINT and SIGTERM trigger one waitset's guard condition —
/// the handler does nothing else — so a service loop blocked in Wait()
/// returns and shuts down cleanly. Restores the previous handlers on
/// destruction. One instance per process at a time.
class ShutdownSignals {
 public:
  explicit ShutdownSignals(const WaitSet& waitset);
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  /// Whether a signal arrived since construction.
  [[nodiscard]] static bool requested();

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace wellclear::bus
