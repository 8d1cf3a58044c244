#include "replay_app.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "topic_selection.hpp"

#include "wellclear/bus/json.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/sectored.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/topics.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/record/log_file.hpp"
#include "wellclear/service/schedule.hpp"

namespace wellclear::recorder {
namespace {

using std::chrono::nanoseconds;

/// ServiceStatus.kind of the replay.
constexpr const char* kReplayKind = "replay";
/// Pause after the writers matched their readers, before the first sample.
constexpr std::chrono::milliseconds kReaderMatchSettle{300};

/// Reads `file` entry by entry, calling `each(index, entry)` for those of
/// the selected topics; an entry whose topic name does not match its
/// sample type is damage. Stops early when `each` returns false. Returns
/// the reader (for its summary) or the first error.
template <typename F>
Result<record::LogReader> ForEachEntry(const std::string& file, const TopicSelection& selection,
                                       F&& each) {
  Result<record::LogReader> opened = record::LogReader::Open(file);
  if (!opened) return opened.error();
  record::LogReader& reader = opened.value();
  for (;;) {
    Result<std::optional<record::RecordedEntry>> next = reader.Next();
    if (!next) return next.error();
    if (!next.value()) break;
    record::RecordedEntry& entry = *next.value();
    if (entry.topic != TopicName(entry.sample)) {
      return Error{file + ": entry " + std::to_string(reader.entries_read() - 1) + ": topic '" +
                   entry.topic + "' holds a " + std::string(ShortName(entry.sample)) + " sample"};
    }
    if (selection.Contains(entry.sample) && !each(std::move(entry))) break;
  }
  return opened;
}

void ReportEnd(const std::string& file, const record::LogReader& reader, spdlog::logger& log) {
  if (reader.truncated()) {
    log.warn("{}: {} (the recorder stopped in the middle of {}; the rest is ignored)", file,
             reader.Summary(), reader.format_version() >= 2 ? "a chunk" : "an entry");
  } else {
    log.debug("{}: {}", file, reader.Summary());
  }
}

/// One optional writer per topic type, created for the topics a file holds.
template <typename Tuple>
struct WritersOf;
template <typename... T>
struct WritersOf<std::tuple<T...>> {
  using type = std::tuple<std::optional<bus::Writer<T>>...>;
};
using Writers = WritersOf<bus::TopicTypes>::type;

/// Waits until `writer` (if any) has a reader, at most until `deadline_ns`
/// (monotonic): readers must discover the writers before the first sample,
/// or best-effort topics lose it.
template <typename T>
void WaitForReader(const std::optional<bus::Writer<T>>& writer, std::int64_t deadline_ns,
                   spdlog::logger& log) {
  if (!writer || bus::ShutdownSignals::requested()) return;
  const std::int64_t left_ns = std::max<std::int64_t>(deadline_ns - MonotonicNowNs(), 0);
  if (!writer->WaitForReaders(1, nanoseconds(left_ns))) {
    log.info("no reader of {} yet; replaying anyway", bus::TopicTraits<T>::kName);
  }
}

/// Waits until reliable readers of `writer` (if any) acknowledged everything.
template <typename T>
void WaitForAcks(const std::optional<bus::Writer<T>>& writer, spdlog::logger& log) {
  if (!writer || bus::TopicTraits<T>::WriterQos().reliability != bus::Reliability::kReliable) {
    return;
  }
  if (const Result<void> r = writer->WaitForAcks(std::chrono::seconds(2)); !r) {
    log.warn("{}", r.error().message);
  }
}

}  // namespace

Result<void> PrintRecording(const ReplayOptions& o, std::ostream& out, spdlog::logger& log) {
  const TopicSelection selection(o.topics);
  const Result<record::LogReader> reader =
      ForEachEntry(o.file, selection, [&](record::RecordedEntry&& entry) {
        nlohmann::ordered_json line;
        line["topic"] = entry.topic;
        line["receive_time_ns"] = entry.receive_time_ns;
        line["sample"] = std::visit([](const auto& m) { return bus::ToJson(m); }, entry.sample);
        out << line.dump() << '\n';
        return static_cast<bool>(out);
      });
  out.flush();
  if (!reader) return reader.error();
  ReportEnd(o.file, reader.value(), log);
  return {};
}

namespace {

/// "2026-12-24T22:40:00.123Z".
std::string UtcTime(StampNs ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / kNsPerSecond);
  std::tm tm{};
  if (::gmtime_r(&seconds, &tm) == nullptr) return std::to_string(ns) + " ns";
  std::array<char, 32> text{};
  const std::size_t n = std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", std::string_view(text.data(), n),
                     (ns % kNsPerSecond) / 1'000'000);
}

}  // namespace

Result<void> PrintInfo(const ReplayOptions& o, std::ostream& out) {
  std::map<std::string_view, std::uint64_t> per_topic;
  std::uint64_t total = 0;
  StampNs min_ns = 0;
  StampNs max_ns = 0;
  const Result<record::LogReader> read =
      ForEachEntry(o.file, TopicSelection({}), [&](record::RecordedEntry&& entry) {
        const StampNs t = entry.receive_time_ns;
        min_ns = total == 0 ? t : std::min(min_ns, t);
        max_ns = total == 0 ? t : std::max(max_ns, t);
        ++total;
        ++per_topic[ShortName(entry.sample)];
        return true;
      });
  if (!read) return read.error();
  const record::LogReader& reader = read.value();
  const record::RecordingHeader& h = reader.header();
  std::error_code no_size;
  const std::uintmax_t file_bytes = std::filesystem::file_size(o.file, no_size);
  const bool chunked = reader.format_version() >= 2;

  out << "file: " << o.file << '\n';
  out << "format version: " << reader.format_version() << '\n';
  out << "started: " << UtcTime(h.start_time_ns) << '\n';
  out << "origin: "
      << (h.origin ? fmt::format("{}, {}, {} m", h.origin->latitude_deg, h.origin->longitude_deg,
                                 h.origin->height_m)
                   : std::string("unset"))
      << '\n';
  out << "description: " << h.description << '\n';
  out << "entries: " << total << '\n';
  for (const std::string& name : AllTopicShortNames()) {
    const auto count = per_topic.find(name);
    out << fmt::format("  {:<14} {}\n", name, count == per_topic.end() ? 0 : count->second);
  }
  if (total > 0) {
    out << fmt::format("time span: {} to {}, {:.3f} s\n", UtcTime(min_ns), UtcTime(max_ns),
                       NsToSeconds(max_ns - min_ns));
  } else {
    out << "time span: none\n";
  }
  std::uint64_t raw = 0;
  std::uint64_t packed = 0;
  for (const record::ChunkInfo& c : reader.chunks()) {
    raw += c.uncompressed_bytes;
    packed += c.compressed_bytes;
  }
  if (chunked) {
    out << "chunks: " << reader.chunks().size() << '\n';
    out << fmt::format("entry bytes: {} uncompressed, {} compressed ({:.1f}x)\n", raw, packed,
                       packed > 0 ? static_cast<double>(raw) / static_cast<double>(packed) : 0.0);
  } else {
    out << "chunks: none (format 1 is neither chunked nor compressed)\n";
  }
  out << "file bytes: " << file_bytes << '\n';
  out << "truncated: "
      << (reader.truncated() ? std::string("yes, the bytes after the last whole ") +
                                   (chunked ? "chunk" : "entry") + " are ignored"
                             : std::string("no"))
      << '\n';
  out.flush();
  if (!out) return Error{"cannot write the information on " + o.file};
  return {};
}

namespace {

// What the first pass found: the whole file parses, and which topics it holds.
struct FileSummary {
  std::map<std::string_view, std::uint64_t> per_topic;
  std::uint64_t total = 0;
  StampNs first_ns = 0;
  StampNs last_ns = 0;
};

Result<FileSummary> ScanFile(const ReplayOptions& o, const TopicSelection& selection,
                             spdlog::logger& log) {
  FileSummary f;
  const Result<record::LogReader> scanned =
      ForEachEntry(o.file, selection, [&](record::RecordedEntry&& entry) {
        if (f.total++ == 0) f.first_ns = entry.receive_time_ns;
        f.last_ns = entry.receive_time_ns;
        ++f.per_topic[ShortName(entry.sample)];
        return true;
      });
  if (!scanned) return scanned.error();
  ReportEnd(o.file, scanned.value(), log);
  return f;
}

// The replay's bus side: a writer per recorded topic, status, waitset, signals.
struct ReplaySession {
  ReplaySession(const ReplayOptions& o, const FileSummary& f)
      : participant(o.domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(o.domain)),
        status(participant, "replay-" + std::to_string(::getpid()), kReplayKind),
        waitset(participant),
        signals(waitset) {
    bus::ForEachTopic([&](auto tag) {
      using T = typename decltype(tag)::type;
      const auto count = f.per_topic.find(bus::TopicTraits<T>::kShortName);
      if (count == f.per_topic.end()) return;
      if constexpr (bus::kSectoredTopic<T>) {
        if (o.sectors) {
          std::get<std::optional<bus::SectoredWriter<T>>>(sectored).emplace(
              participant, o.sectors->grid(), o.sectors->reach_m, bus::AirspaceKey<T>());
          topics += fmt::format("{}{} {} (sectors)", topics.empty() ? "" : ", ",
                                bus::TopicTraits<T>::kShortName, count->second);
          return;
        }
      }
      auto& writer = std::get<std::optional<bus::Writer<T>>>(writers);
      writer.emplace(participant, bus::TopicTraits<T>::WriterQos());
      status.Watch(*writer);
      topics += fmt::format("{}{} {}", topics.empty() ? "" : ", ", bus::TopicTraits<T>::kShortName,
                            count->second);
    });
  }

  // Waits for a reader of every writer, then lets the readers match too.
  void WaitForReaders(const ReplayOptions& o, spdlog::logger& log) const {
    const std::int64_t match_deadline_ns = MonotonicNowNs() + SecondsToNs(o.wait_match_s);
    std::apply([&](auto&... writer) { (WaitForReader(writer, match_deadline_ns, log), ...); },
               writers);
    // A writer matches a reader before the reader has matched the writer, and
    // until it has, the reader drops what the writer sends (without this pause
    // record_replay_integration_test lost the first sample in one run of six).
    if (o.wait_match_s > 0) (void)waitset.Wait(kReaderMatchSettle);
  }

  const bus::Participant participant;
  bus::StatusPublisher status;
  Writers writers;
  /// With sectors, the airspace topics' writers instead of theirs in `writers`.
  std::tuple<std::optional<bus::SectoredWriter<Track>>,
             std::optional<bus::SectoredWriter<VehicleState>>>
      sectored;
  std::string topics;  ///< "short_name count, ..." for the log
  const bus::WaitSet waitset;
  const bus::ShutdownSignals signals;
};

// Publishes the file's entries at their recorded pace, pass after pass.
class Replayer {
 public:
  Replayer(const ReplayOptions& o, const FileSummary& f, ReplaySession& session,
           spdlog::logger& log)
      : o_(o),
        f_(f),
        session_(session),
        log_(log),
        progress_(SecondsToNs(o.progress_interval_s),
                  MonotonicNowNs() + SecondsToNs(o.progress_interval_s)),
        heartbeat_(kNsPerSecond, MonotonicNowNs() + kNsPerSecond) {}

  Result<void> Pass(const TopicSelection& selection, int pass) {
    const std::int64_t start_ns = MonotonicNowNs();
    Result<void> failed;
    const Result<record::LogReader> replayed =
        ForEachEntry(o_.file, selection, [&](record::RecordedEntry&& entry) {
          if (!WaitFor(entry, start_ns)) return false;
          failed = Publish(std::move(entry));
          if (!failed) return false;
          Report(pass);
          return true;
        });
    if (!replayed) return replayed.error();
    return failed;
  }

  [[nodiscard]] std::uint64_t published() const { return published_; }

 private:
  // Sleeps until the entry is due; false on SIGINT/SIGTERM.
  bool WaitFor(const record::RecordedEntry& entry, std::int64_t start_ns) const {
    const auto offset_ns = static_cast<std::int64_t>(
        static_cast<double>(entry.receive_time_ns - f_.first_ns) / o_.rate);
    const std::int64_t due_ns = start_ns + std::max<std::int64_t>(offset_ns, 0);
    for (std::int64_t now = MonotonicNowNs(); now < due_ns; now = MonotonicNowNs()) {
      (void)session_.waitset.Wait(nanoseconds(due_ns - now));  // returns early on SIGINT/SIGTERM
      if (bus::ShutdownSignals::requested()) return false;
    }
    return true;
  }

  Result<void> Publish(record::RecordedEntry&& entry) {
    if (o_.restamp) record::ShiftStamps(entry.sample, WallClockNowNs() - entry.receive_time_ns);
    Result<void> written;
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (bus::kSectoredTopic<T>) {
            auto& cells = std::get<std::optional<bus::SectoredWriter<T>>>(session_.sectored);
            if (cells) {
              written = cells->Write(m, m.position);
              if constexpr (std::is_same_v<T, Track>) {
                // A track that ended leaves every cell, as the tracker's does.
                if (written && m.status == TrackStatus::kDeleted) written = cells->Dispose(m);
              }
              return;
            }
          }
          written = std::get<std::optional<bus::Writer<T>>>(session_.writers)->Write(m);
        },
        entry.sample);
    if (written) ++published_;
    return written;
  }

  void Report(int pass) {
    const std::int64_t now_ns = MonotonicNowNs();
    if (progress_.Due(now_ns)) {
      log_.info("pass {}: {} of {} entries", pass + 1,
                published_ - static_cast<std::uint64_t>(pass) * f_.total, f_.total);
      progress_.Advance(now_ns);
    }
    if (heartbeat_.Due(now_ns)) {
      session_.status.SetCounter("entries", static_cast<std::int64_t>(published_));
      (void)session_.status.Publish();
      heartbeat_.Advance(now_ns);
    }
  }

  const ReplayOptions& o_;
  const FileSummary& f_;
  ReplaySession& session_;
  spdlog::logger& log_;
  service::Schedule progress_;
  service::Schedule heartbeat_;
  std::uint64_t published_ = 0;
};

}  // namespace

Result<void> RunReplay(const ReplayOptions& o, spdlog::logger& log) {
  const TopicSelection selection(o.topics);
  const Result<FileSummary> scanned = ScanFile(o, selection, log);
  if (!scanned) return scanned.error();
  const FileSummary& f = scanned.value();
  if (f.total == 0) {
    log.warn("{}: nothing to replay on the selected topics", o.file);
    return {};
  }
  ReplaySession session(o, f);
  log.info("replaying {} entries ({}) over {:.1f} s of recording at rate {}{}{}", f.total,
           session.topics, NsToSeconds(f.last_ns - f.first_ns), o.rate, o.loop ? ", looping" : "",
           o.restamp ? ", restamped" : "");
  session.WaitForReaders(o, log);
  session.status.SetState(ServiceState::kRunning);
  (void)session.status.Publish();

  Replayer replayer(o, f, session, log);
  for (int pass = 0; pass == 0 || (o.loop && !bus::ShutdownSignals::requested()); ++pass) {
    if (const Result<void> r = replayer.Pass(selection, pass); !r) return r;
  }
  std::apply([&](auto&... writer) { (WaitForAcks(writer, log), ...); }, session.writers);
  session.status.SetState(ServiceState::kStopping);
  (void)session.status.Publish();
  log.info("published {} entries{}", replayer.published(),
           bus::ShutdownSignals::requested() ? " (interrupted)" : "");
  return {};
}

}  // namespace wellclear::recorder
