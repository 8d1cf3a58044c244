#pragma once

#include <spdlog/logger.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/bus/error.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/qos.hpp"
#include "wellclear/bus/samples.hpp"
#include "wellclear/bus/topic.hpp"
#include "wellclear/bus/validation.hpp"
#include "wellclear/core/result.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::bus {

struct ReaderOptions {
  /// Where rejected samples are logged; spdlog's default logger when null.
  std::shared_ptr<spdlog::logger> logger;
  /// At most one line per rejection reason per interval (the first at once).
  std::chrono::nanoseconds log_interval = std::chrono::seconds(10);
};

/// Receives messages of type T (move-only). Every sample is validated at
/// this boundary: rejected ones are counted per reason and logged with rate
/// limiting, and never returned.
template <typename T>
class Reader {
 public:
  /// Most samples one Take returns.
  static constexpr std::size_t kMaxBatch = 64;

  explicit Reader(const Participant& participant,
                  const QosProfile& qos = TopicTraits<T>::ReaderQos(), ReaderOptions options = {})
      : topic_(participant),
        reader_(
            participant,
            dds_create_reader(participant.handle(), topic_.handle(), DdsQos(qos).get(), nullptr),
            std::string("create reader on ") + TopicTraits<T>::kName),
        condition_(participant, dds_create_readcondition(reader_.handle(), DDS_ANY_STATE),
                   std::string("create read condition on ") + TopicTraits<T>::kName),
        rejections_(TopicTraits<T>::kName, std::move(options.logger), options.log_interval) {}

  /// Takes up to kMaxBatch samples: returns the valid ones in arrival order;
  /// rejected ones are counted and logged; dispose/unregister notices
  /// (samples without data) are skipped.
  Result<std::vector<T>> Take() {
    if (!reader_.alive()) {
      return Error{std::string(TopicTraits<T>::kName) +
                   ": reader was deleted with its participant"};
    }
    std::array<void*, kMaxBatch> buffers{};  // all null: Cyclone lends its samples
    std::array<dds_sample_info_t, kMaxBatch> infos{};
    const dds_return_t n =
        dds_take(reader_.handle(), buffers.data(), infos.data(), kMaxBatch, kMaxBatch);
    if (n < 0) return Error{DdsMessage(std::string("take ") + TopicTraits<T>::kName, n)};
    const LoanReturn loan{reader_.handle(), buffers.data(), n};
    std::vector<T> accepted;
    accepted.reserve(static_cast<std::size_t>(n));
    const std::int64_t now_ns = MonotonicNowNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
      ++received_;
      T message = FromSample<T>(*static_cast<const Sample*>(buffers[static_cast<std::size_t>(i)]));
      if (auto rejection = Validate(message)) {
        rejections_.Record(*rejection, now_ns);
        continue;
      }
      accepted.push_back(std::move(message));
    }
    return accepted;
  }

  /// Takes everything waiting, batch by batch (at most `max_batches` of
  /// kMaxBatch, so a flood cannot hold a control loop), handing each valid
  /// message to `handle(T&&)`. Returns how many were handled, or the take
  /// error (messages handled before it stay handled).
  template <typename F>
  Result<std::size_t> TakeAll(F&& handle, int max_batches = 64) {
    std::size_t handled = 0;
    for (int batch = 0; batch < max_batches; ++batch) {
      Result<std::vector<T>> taken = Take();
      if (!taken) return taken.error();
      for (T& message : taken.value()) handle(std::move(message));
      handled += taken.value().size();
      if (taken.value().size() < kMaxBatch) break;
    }
    return handled;
  }

  /// Writers currently matched (remote and local).
  [[nodiscard]] std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t status{};
    if (!reader_.alive() || dds_get_subscription_matched_status(reader_.handle(), &status) < 0) {
      return 0;
    }
    return status.current_count;
  }

  /// Polls until at least `count` writers match; returns whether they did
  /// within `timeout`.
  [[nodiscard]] bool WaitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return PollUntil([&] { return matched_writers() >= count; }, timeout);
  }

  /// Valid samples taken, accepted or rejected.
  [[nodiscard]] std::uint64_t received() const { return received_; }
  [[nodiscard]] const RejectionLog& rejections() const { return rejections_; }
  /// Triggers while samples are waiting (attach it to a WaitSet).
  [[nodiscard]] dds_entity_t condition() const { return condition_.handle(); }
  [[nodiscard]] dds_entity_t handle() const { return reader_.handle(); }

 private:
  using Sample = typename TopicTraits<T>::Sample;

  struct LoanReturn {
    dds_entity_t reader;
    void** buffers;
    dds_return_t count;
    LoanReturn(dds_entity_t r, void** b, dds_return_t n) : reader(r), buffers(b), count(n) {}
    ~LoanReturn() {
      if (count > 0) dds_return_loan(reader, buffers, count);
    }
    LoanReturn(const LoanReturn&) = delete;
    LoanReturn& operator=(const LoanReturn&) = delete;
  };

  Topic<T> topic_;
  ChildEntity reader_;
  ChildEntity condition_;
  RejectionLog rejections_;
  std::uint64_t received_ = 0;
};

/// Reader::TakeAll in a service loop: a take error is logged as a warning,
/// not fatal (the next cycle tries again).
template <typename T, typename F>
void TakeAllOrWarn(Reader<T>& reader, spdlog::logger& log, F&& handle) {
  if (auto taken = reader.TakeAll(std::forward<F>(handle)); !taken)
    log.warn("{}", taken.error().message);
}

}  // namespace wellclear::bus
