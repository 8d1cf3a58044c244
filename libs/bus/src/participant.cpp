#include "wellclear/bus/participant.hpp"

#include <thread>
#include <utility>

#include "wellclear/bus/error.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::bus {

Participant::Participant(dds_domainid_t domain)
    : handle_(CheckEntity(
          dds_create_participant(domain, nullptr, nullptr),
          "create participant on domain " +
              (domain == DDS_DOMAIN_DEFAULT ? std::string("default") : std::to_string(domain)))),
      alive_(std::make_shared<int>(0)) {}

Participant::~Participant() { Reset(); }

Participant::Participant(Participant&& other) noexcept
    : handle_(std::exchange(other.handle_, 0)), alive_(std::move(other.alive_)) {}

Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    Reset();
    handle_ = std::exchange(other.handle_, 0);
    alive_ = std::move(other.alive_);
  }
  return *this;
}

void Participant::Reset() {
  // Children first learn that they are gone, then Cyclone deletes them.
  alive_.reset();
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

ChildEntity::ChildEntity(const Participant& owner, dds_entity_t handle,
                         const std::string& operation)
    : handle_(CheckEntity(handle, operation)), owner_(owner.lifetime()) {}

ChildEntity::~ChildEntity() { Release(); }

ChildEntity::ChildEntity(ChildEntity&& other) noexcept
    : handle_(std::exchange(other.handle_, 0)), owner_(std::move(other.owner_)) {}

ChildEntity& ChildEntity::operator=(ChildEntity&& other) noexcept {
  if (this != &other) {
    Release();
    handle_ = std::exchange(other.handle_, 0);
    owner_ = std::move(other.owner_);
  }
  return *this;
}

void ChildEntity::Release() {
  if (alive()) dds_delete(handle_);
  handle_ = 0;
  owner_.reset();
}

bool PollUntil(const std::function<bool()>& done, std::chrono::nanoseconds timeout) {
  const std::int64_t deadline_ns = MonotonicNowNs() + timeout.count();
  while (!done()) {
    if (MonotonicNowNs() >= deadline_ns) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace wellclear::bus
