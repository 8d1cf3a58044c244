#pragma once

#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/logger.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "wellclear/bus/cdr.hpp"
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

  using Sample = typename TopicTraits<T>::Sample;
  /// Which samples the reader keeps, on the IDL sample as received.
  using Filter = std::function<bool(const Sample&)>;

  /// With a `filter`, samples it refuses never enter the reader: a Cyclone
  /// topic filter on the reader's own topic, evaluated as they arrive, so
  /// they neither wake it nor are taken or counted (an agent reading only
  /// the tracker's ServiceStatus among every service's).
  explicit Reader(const Participant& participant,
                  const QosProfile& qos = TopicTraits<T>::ReaderQos(), ReaderOptions options = {},
                  Filter filter = {})
      : filter_(filter ? std::make_unique<Filter>(std::move(filter)) : nullptr),
        topic_(participant),
        reader_(participant,
                (SetFilter(), dds_create_reader(participant.handle(), topic_.handle(),
                                                DdsQos(qos).get(), nullptr)),
                std::string("create reader on ") + TopicTraits<T>::kName),
        condition_(participant, dds_create_readcondition(reader_.handle(), DDS_ANY_STATE),
                   std::string("create read condition on ") + TopicTraits<T>::kName),
        rejections_(TopicTraits<T>::kName, std::move(options.logger), options.log_interval) {}

  /// Takes up to kMaxBatch samples: returns the valid ones in arrival order;
  /// rejected ones are counted and logged; dispose/unregister notices
  /// (samples without data) are skipped.
  Result<std::vector<T>> Take() {
    std::vector<T> accepted;
    Result<std::size_t> n = TakeBatch([&](T& message) { accepted.push_back(std::move(message)); });
    if (!n) return n.error();
    return accepted;
  }

  /// Takes everything waiting, batch by batch (at most `max_batches` of
  /// kMaxBatch, so a flood cannot hold a control loop), handing each valid
  /// message to `handle`. Returns how many were handled, or the take error
  /// (messages handled before it stay handled). A handler taking `const T&`
  /// (or `T&`) gets the reader's reused buffer — no allocation per sample
  /// once the buffers have grown; one taking `T&&` may keep the message.
  template <typename F>
  Result<std::size_t> TakeAll(F&& handle, int max_batches = 64) {
    std::size_t handled = 0;
    for (int batch = 0; batch < max_batches; ++batch) {
      std::size_t taken = 0;
      Result<std::size_t> n = TakeBatch(
          [&](T& message) {
            if constexpr (std::is_invocable_v<F&, T&&>) {
              handle(std::move(message));
            } else {
              handle(message);
            }
          },
          &taken);
      if (!n) return n.error();
      handled += n.value();
      if (taken < kMaxBatch) break;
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
  /// Of those, the ones cdr::FromCdrInto did not decode (Cyclone's
  /// deserialiser did): 0 for every sample our own writers wrote.
  [[nodiscard]] std::uint64_t decoded_by_cyclone() const { return decoded_by_cyclone_; }
  [[nodiscard]] const RejectionLog& rejections() const { return rejections_; }
  /// Triggers while samples are waiting (attach it to a WaitSet).
  [[nodiscard]] dds_entity_t condition() const { return condition_.handle(); }
  [[nodiscard]] dds_entity_t handle() const { return reader_.handle(); }

 private:
  static bool Admit(const void* sample, void* filter) {
    return (*static_cast<const Filter*>(filter))(*static_cast<const Sample*>(sample));
  }
  void SetFilter() {
    if (!filter_) return;
    dds_topic_filter f{};
    f.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    f.f.sample_arg = &Reader::Admit;
    f.arg = filter_.get();
    CheckReturn(dds_set_topic_filter_extended(topic_.handle(), &f),
                std::string("set a filter on ") + TopicTraits<T>::kName);
  }

  // One take of up to kMaxBatch samples; each valid message, converted into
  // the reused buffer_, goes to `handle(T&)`. Returns how many were handled;
  // `taken` (if given) counts every sample Cyclone returned.
  template <typename F>
  Result<std::size_t> TakeBatch(F&& handle, std::size_t* taken = nullptr) {
    if (!reader_.alive()) {
      return Error{std::string(TopicTraits<T>::kName) +
                   ": reader was deleted with its participant"};
    }
    std::array<dds_sample_info_t, kMaxBatch> infos{};
    std::size_t handled = 0;
    std::int64_t now_ns = 0;
    // Decodable types: the serialised samples, decoded once into buffer_
    // (cdr.hpp). The others: into the reader's own samples, not loans, so
    // that Cyclone's deserialiser reuses their strings' memory instead of
    // allocating and freeing each, then converted.
    SerialisedBatch batch;
    const dds_return_t n = cdr::kDecodable<T>
                               ? dds_takecdr(reader_.handle(), batch.serdata.data(), kMaxBatch,
                                             infos.data(), DDS_ANY_STATE)
                               : dds_take(reader_.handle(), samples_->pointers.data(), infos.data(),
                                          kMaxBatch, kMaxBatch);
    if (n < 0) return Error{DdsMessage(std::string("take ") + TopicTraits<T>::kName, n)};
    if constexpr (cdr::kDecodable<T>) batch.n = n;
    if (taken != nullptr) *taken = static_cast<std::size_t>(n);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!infos[k].valid_data) continue;
      if constexpr (cdr::kDecodable<T>) {
        if (!Decode(*batch.serdata[k], buffer_)) continue;
      } else {
        FromSampleInto<T>(samples_->samples[k], buffer_);
      }
      ++received_;
      if (auto rejection = Validate(buffer_)) {
        if (now_ns == 0) now_ns = MonotonicNowNs();
        rejections_.Record(*rejection, now_ns);
        continue;
      }
      handle(buffer_);
      ++handled;
    }
    return handled;
  }

  // Serialised samples of one dds_takecdr, released with the batch.
  struct SerialisedBatch {
    std::array<ddsi_serdata*, kMaxBatch> serdata{};
    dds_return_t n = 0;
    SerialisedBatch() = default;
    ~SerialisedBatch() {
      for (dds_return_t i = 0; i < n; ++i) ddsi_serdata_unref(serdata[static_cast<std::size_t>(i)]);
    }
    SerialisedBatch(const SerialisedBatch&) = delete;
    SerialisedBatch& operator=(const SerialisedBatch&) = delete;
  };

  // One serialised sample into `message`: decoded here, or by Cyclone's
  // deserialiser (into samples_) when cdr::FromCdrInto does not take it.
  // False only when neither can.
  bool Decode(ddsi_serdata& serdata, T& message) {
    const std::uint32_t size = ddsi_serdata_size(&serdata);
    ddsrt_iovec_t bytes{};
    ddsi_serdata* ref = ddsi_serdata_to_ser_ref(&serdata, 0, size, &bytes);
    const bool decoded =
        cdr::FromCdrInto(std::span<const unsigned char>(
                             static_cast<const unsigned char*>(bytes.iov_base), bytes.iov_len),
                         message);
    ddsi_serdata_to_ser_unref(ref, &bytes);
    if (decoded) return true;
    ++decoded_by_cyclone_;
    Sample& sample = samples_->samples[0];
    if (!ddsi_serdata_to_sample(&serdata, &sample, nullptr, nullptr)) return false;
    FromSampleInto<T>(sample, message);
    return true;
  }

  std::unique_ptr<Filter> filter_;  // its address is the Cyclone filter's argument
  Topic<T> topic_;
  ChildEntity reader_;
  ChildEntity condition_;
  RejectionLog rejections_;
  std::uint64_t received_ = 0;
  std::uint64_t decoded_by_cyclone_ = 0;
  // Cyclone's deserialiser fills these: every sample of a type cdr.hpp does
  // not decode, and any sample it refuses (into the first).
  std::unique_ptr<SampleBuffers<T, kMaxBatch>> samples_ =
      std::make_unique<SampleBuffers<T, kMaxBatch>>();
  T buffer_;  // the message being handled, its capacity reused
};

/// Reader::TakeAll (or SectoredReader::TakeAll) in a service loop: a take
/// error is logged as a warning, not fatal (the next cycle tries again).
template <typename AnyReader, typename F>
void TakeAllOrWarn(AnyReader& reader, spdlog::logger& log, F&& handle) {
  if (auto taken = reader.TakeAll(std::forward<F>(handle)); !taken)
    log.warn("{}", taken.error().message);
}

}  // namespace wellclear::bus
