#include "record_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "topic_selection.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/sectored.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/topics.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/record/log_file.hpp"
#include "wellclear/service/schedule.hpp"

namespace wellclear::recorder {
namespace {

using std::chrono::nanoseconds;

/// ServiceStatus.kind of the recorder.

/// One subscribed topic: its reader, and how many entries it gave.
class TopicRecorder {
 public:
  virtual ~TopicRecorder() = default;
  /// Appends everything waiting to `file`, stamped `receive_time_ns`.
  virtual Result<void> Drain(record::LogWriter& file, StampNs receive_time_ns) = 0;
  [[nodiscard]] virtual dds_entity_t condition() const = 0;
  [[nodiscard]] virtual std::string_view short_name() const = 0;
  [[nodiscard]] std::uint64_t entries() const { return entries_; }

 protected:
  std::uint64_t entries_ = 0;
};

template <typename T>
class TopicRecorderOf final : public TopicRecorder {
 public:
  /// Records every valid sample except those `ignore` holds true for.
  TopicRecorderOf(const bus::Participant& participant, bus::StatusPublisher& status,
                  bus::ReaderOptions reader_options, std::function<bool(const T&)> ignore,
                  bool every_sector)
      : reader_(participant, bus::WholeAirspaceQos<T>(every_sector), std::move(reader_options)),
        ignore_(std::move(ignore)) {
    status.Watch(reader_);
  }

  Result<void> Drain(record::LogWriter& file, StampNs receive_time_ns) override {
    Result<void> written;
    const Result<std::size_t> taken = reader_.TakeAll([&](T&& message) {
      if (!written || ignore_(message)) return;  // a failed file drops the rest
      written = file.Append({bus::TopicTraits<T>::kName, receive_time_ns, std::move(message)});
      if (written) ++entries_;
    });
    if (!taken) return taken.error();
    return written;
  }
  [[nodiscard]] dds_entity_t condition() const override { return reader_.condition(); }
  [[nodiscard]] std::string_view short_name() const override {
    return bus::TopicTraits<T>::kShortName;
  }

 private:
  bus::Reader<T> reader_;
  std::function<bool(const T&)> ignore_;
};

std::string Counts(const std::vector<std::unique_ptr<TopicRecorder>>& topics) {
  std::string text;
  for (const auto& t : topics) {
    text += (text.empty() ? "" : ", ") + std::string(t->short_name()) + " " +
            std::to_string(t->entries());
  }
  return text;
}

using Topics = std::vector<std::unique_ptr<TopicRecorder>>;

// One reader per selected topic, watched by `status` (in every sector too
// with `every_sector`).
Topics SubscribeTopics(const bus::Participant& participant, bus::StatusPublisher& status,
                       const TopicSelection& selection, const std::string& service_id,
                       bool every_sector) {
  Topics topics;
  bus::ReaderOptions reader_options;
  reader_options.logger = spdlog::default_logger();
  bus::ForEachTopic([&](auto tag) {
    using T = typename decltype(tag)::type;
    if (!selection.Contains(bus::TopicTraits<T>::kShortName)) return;
    // The recorder's own status is not part of what it records.
    std::function<bool(const T&)> ignore = [](const T&) { return false; };
    if constexpr (std::is_same_v<T, ServiceStatus>) {
      ignore = [service_id](const ServiceStatus& s) { return s.service_id == service_id; };
    }
    if constexpr (bus::kSectoredTopic<T>) {
      // In every sector, an object near a cell border arrives once per cell
      // it is written into: a sample equal to the last one recorded of its
      // object is that copy.
      if (every_sector) {
        auto last = std::make_shared<std::map<std::string, T>>();
        ignore = [last](const T& m) {
          const auto [it, inserted] = last->try_emplace(m.*bus::AirspaceKey<T>(), m);
          if (inserted) return false;
          if (it->second == m) return true;
          it->second = m;
          return false;
        };
      }
    }
    topics.push_back(std::make_unique<TopicRecorderOf<T>>(participant, status, reader_options,
                                                          std::move(ignore), every_sector));
  });
  return topics;
}

void LogStart(const RecordOptions& o, const Topics& topics, spdlog::logger& log) {
  std::string names;
  for (const auto& t : topics) names += (names.empty() ? "" : ",") + std::string(t->short_name());
  std::string extra;
  if (o.duration_s > 0) extra += fmt::format(" for {} s", o.duration_s);
  if (o.origin) {
    extra += fmt::format(", origin {},{},{}", o.origin->latitude_deg, o.origin->longitude_deg,
                         o.origin->height_m);
  }
  log.info("recording {} to {}{}", names, o.out, extra);
}

// The recorder's bus side: participant, status, readers, waitset, signals.
struct RecordSession {
  explicit RecordSession(const RecordOptions& o)
      : participant(o.domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(o.domain)),
        service_id("recorder-" + std::to_string(::getpid())),
        status(participant, service_id, service_kind::kRecorder),
        topics(SubscribeTopics(participant, status, TopicSelection(o.topics), service_id,
                               o.every_sector)),
        waitset(participant),
        signals(waitset) {
    for (const auto& t : topics) waitset.Attach(t->condition());
  }

  const bus::Participant participant;
  const std::string service_id;
  bus::StatusPublisher status;
  Topics topics;
  bus::WaitSet waitset;
  const bus::ShutdownSignals signals;
};

// Records until the end instant or SIGINT/SIGTERM, flushing, logging
// progress and publishing the status each on its schedule.
Result<void> RecordUntil(std::int64_t start_ns, std::int64_t end_ns, const RecordOptions& o,
                         RecordSession& session, record::LogWriter& file, spdlog::logger& log) {
  service::Schedule flush(SecondsToNs(o.flush_interval_s),
                          start_ns + SecondsToNs(o.flush_interval_s));
  service::Schedule progress(SecondsToNs(o.progress_interval_s),
                             start_ns + SecondsToNs(o.progress_interval_s));
  service::Schedule heartbeat(kNsPerSecond, start_ns);
  for (;;) {
    const std::int64_t now_ns = MonotonicNowNs();
    if (now_ns >= end_ns || bus::ShutdownSignals::requested()) return {};
    const std::int64_t wake_ns = std::min({end_ns, flush.next(), heartbeat.next()});
    if (const Result<int> r =
            session.waitset.Wait(nanoseconds(std::max<std::int64_t>(wake_ns - now_ns, 0)));
        !r) {
      return r.error();
    }
    const StampNs received_ns = WallClockNowNs();
    for (const auto& t : session.topics) {
      if (const Result<void> r = t->Drain(file, received_ns); !r) return r.error();
    }
    const std::int64_t after_ns = MonotonicNowNs();
    if (flush.Due(after_ns)) {
      if (const Result<void> r = file.Flush(); !r) return r.error();
      flush.Advance(after_ns);
    }
    if (progress.Due(after_ns)) {
      log.info("{} entries ({}), {} bytes", file.entries_written(), Counts(session.topics),
               file.bytes_written());
      progress.Advance(after_ns);
    }
    if (heartbeat.Due(after_ns)) {
      session.status.SetCounter("entries", static_cast<std::int64_t>(file.entries_written()));
      session.status.SetCounter("bytes", static_cast<std::int64_t>(file.bytes_written()));
      if (const Result<void> w = session.status.Publish(); !w) log.warn("{}", w.error().message);
      heartbeat.Advance(after_ns);
    }
  }
}

}  // namespace

Result<void> RunRecord(const RecordOptions& o, spdlog::logger& log) {
  record::RecordingHeader header;
  header.origin = o.origin;
  header.description = o.description;
  header.start_time_ns = WallClockNowNs();
  Result<record::LogWriter> created = record::LogWriter::Create(o.out, header, o.compression_level);
  if (!created) return created.error();
  record::LogWriter& file = created.value();

  RecordSession session(o);
  LogStart(o, session.topics, log);
  session.status.SetState(ServiceState::kRunning);
  const std::int64_t start_ns = MonotonicNowNs();
  const std::int64_t end_ns = o.duration_s > 0 ? start_ns + SecondsToNs(o.duration_s) : INT64_MAX;
  if (const Result<void> r = RecordUntil(start_ns, end_ns, o, session, file, log); !r) return r;
  if (const Result<void> r = file.Flush(); !r) return r.error();
  session.status.SetState(ServiceState::kStopping);
  (void)session.status.Publish();
  log.info("recorded {} entries ({}) in {:.1f} s, {} bytes ({} before compression), to {}",
           file.entries_written(), Counts(session.topics), NsToSeconds(MonotonicNowNs() - start_ns),
           file.bytes_written(), file.uncompressed_bytes(), o.out);
  return {};
}

}  // namespace wellclear::recorder
