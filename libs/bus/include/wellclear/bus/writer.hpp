#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "wellclear/bus/error.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/qos.hpp"
#include "wellclear/bus/samples.hpp"
#include "wellclear/bus/topic.hpp"
#include "wellclear/core/result.hpp"

namespace wellclear::bus {

/// Publishes messages of type T on its topic (move-only). Writers do not
/// validate: validation happens where samples are received.
template <typename T>
class Writer {
 public:
  explicit Writer(const Participant& participant,
                  const QosProfile& qos = TopicTraits<T>::WriterQos())
      : topic_(participant),
        writer_(
            participant,
            dds_create_writer(participant.handle(), topic_.handle(), DdsQos(qos).get(), nullptr),
            std::string("create writer on ") + TopicTraits<T>::kName) {}

  /// Publishes `message`; an Error names the topic and Cyclone's reason.
  Result<void> Write(const T& message) {
    if (!writer_.alive()) return Gone();
    const OwnedSample<T> sample(message);
    const dds_return_t rc = dds_write(writer_.handle(), &sample.get());
    if (rc < 0) return Error{DdsMessage(std::string("write ") + TopicTraits<T>::kName, rc)};
    ++written_;
    return {};
  }

  /// Disposes the instance whose key fields `message` carries.
  Result<void> Dispose(const T& message) { return OnInstance(dds_dispose, "dispose", message); }

  /// Stops writing the instance of `message`'s key without disposing it:
  /// another writer may go on with it (a monitor shard handing an alert
  /// over); when none does, readers see it NOT_ALIVE_NO_WRITERS.
  Result<void> Unregister(const T& message) {
    return OnInstance(dds_unregister_instance, "unregister", message);
  }

  /// Waits until every matched reliable reader acknowledged what was written.
  Result<void> WaitForAcks(std::chrono::nanoseconds timeout) const {
    if (!writer_.alive()) return Gone();
    const dds_return_t rc = dds_wait_for_acks(writer_.handle(), timeout.count());
    if (rc < 0) {
      return Error{DdsMessage(std::string("wait for acks on ") + TopicTraits<T>::kName, rc)};
    }
    return {};
  }

  /// Readers currently matched (remote and local).
  [[nodiscard]] std::uint32_t matched_readers() const {
    dds_publication_matched_status_t status{};
    if (!writer_.alive() || dds_get_publication_matched_status(writer_.handle(), &status) < 0) {
      return 0;
    }
    return status.current_count;
  }

  /// Polls until at least `count` readers match; returns whether they did
  /// within `timeout`.
  [[nodiscard]] bool WaitForReaders(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return PollUntil([&] { return matched_readers() >= count; }, timeout);
  }

  [[nodiscard]] std::uint64_t written() const { return written_; }
  [[nodiscard]] dds_entity_t handle() const { return writer_.handle(); }

 private:
  // `op` (dds_dispose, dds_unregister_instance) on the instance of `message`.
  Result<void> OnInstance(dds_return_t (*op)(dds_entity_t, const void*), const char* what,
                          const T& message) {
    if (!writer_.alive()) return Gone();
    const OwnedSample<T> sample(message);
    const dds_return_t rc = op(writer_.handle(), &sample.get());
    if (rc < 0) return Error{DdsMessage(std::string(what) + " " + TopicTraits<T>::kName, rc)};
    return {};
  }

  static Error Gone() {
    return Error{std::string(TopicTraits<T>::kName) + ": writer was deleted with its participant"};
  }

  Topic<T> topic_;
  ChildEntity writer_;
  std::uint64_t written_ = 0;
};

}  // namespace wellclear::bus
