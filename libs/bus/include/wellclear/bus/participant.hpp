#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

namespace wellclear::bus {

/// A DDS domain participant (move-only). Cyclone reads its configuration
/// from CYCLONEDDS_URI; tests and scripts point that at
/// deploy/cyclonedds/loopback.xml (DESIGN.md §3, network rule).
///
/// Deleting the participant deletes every entity created from it (Cyclone's
/// rule). The ChildEntity handles of those entities notice it through
/// lifetime() and do not delete them a second time.
class Participant {
 public:
  /// Throws DdsError when Cyclone cannot create it (bad configuration, no
  /// free participant index, ...).
  explicit Participant(dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~Participant();
  Participant(Participant&& other) noexcept;
  Participant& operator=(Participant&& other) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] dds_entity_t handle() const { return handle_; }
  /// Expires when the participant is deleted.
  [[nodiscard]] std::weak_ptr<const void> lifetime() const { return alive_; }

  /// Deletes the participant and all its children now.
  void Reset();

 private:
  dds_entity_t handle_ = 0;
  std::shared_ptr<const void> alive_;
};

/// Owns one entity created from a Participant (topic, reader, writer,
/// condition, waitset): deletes it on destruction unless the participant
/// was deleted first, which already deleted it. Move-only.
class ChildEntity {
 public:
  ChildEntity() = default;
  /// Takes ownership of `handle`; throws DdsError naming `operation` when
  /// `handle` is a Cyclone error code.
  ChildEntity(const Participant& owner, dds_entity_t handle, const std::string& operation);
  ~ChildEntity();
  ChildEntity(ChildEntity&& other) noexcept;
  ChildEntity& operator=(ChildEntity&& other) noexcept;
  ChildEntity(const ChildEntity&) = delete;
  ChildEntity& operator=(const ChildEntity&) = delete;

  [[nodiscard]] dds_entity_t handle() const { return handle_; }
  /// False when moved from or deleted with its participant.
  [[nodiscard]] bool alive() const { return handle_ > 0 && !owner_.expired(); }

 private:
  void Release();

  dds_entity_t handle_ = 0;
  std::weak_ptr<const void> owner_;
};

/// Polls `done` every 10 ms until it holds; returns whether it did within
/// `timeout` (for matched-endpoint counts, which have no waitable event
/// here).
bool PollUntil(const std::function<bool()>& done, std::chrono::nanoseconds timeout);

}  // namespace wellclear::bus
