#pragma once

// The monitor's alert history: every lifecycle event (BEGIN, UPDATE, END)
// and every operator acknowledgement (ACK), appended to an SQLite database
// (WAL mode) by one writer thread that commits at least every
// kCommitInterval, so a killed monitor loses at most that much. Retention
// by age and by count runs in the same thread. Queries (the HTTP threads)
// read through their own connection, which WAL lets run beside the writer.
//
// A database that cannot be opened or written (not a database, locked,
// disk full) is an error in the log and in health(); events wait in a
// bounded queue and the writer retries, so alerts on DDS never wait for it.

#include <spdlog/logger.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "monitor_config.hpp"

#include "wellclear/core/messages.hpp"
#include "wellclear/core/result.hpp"
#include "wellclear/monitor/monitor.hpp"
#include "wellclear/web/http_server.hpp"

struct sqlite3;

namespace wellclear::conflict_monitor {

/// The writer commits at least this often.
inline constexpr std::chrono::milliseconds kCommitInterval{250};
/// Events waiting for a database that fails are kept up to this many; more
/// are dropped (and counted).
inline constexpr std::size_t kMaxPendingEvents = 100'000;

/// One row of the history.
struct HistoryEvent {
  std::int64_t id = 0;  ///< the row's id, set by queries
  StampNs stamp_ns = 0;
  std::string event;  ///< "BEGIN", "UPDATE", "END" or "ACK"
  std::string first_id;
  std::string second_id;
  AlertLevel level = AlertLevel::kClear;  ///< the pair's level then (END: CLEAR)
  StampNs since_ns = 0;                   ///< when the pair entered that level
  StampNs begin_ns = 0;                   ///< the encounter's BEGIN
  StampNs end_ns = 0;                     ///< its END; 0 while active
  AlertLevel worst_level = AlertLevel::kClear;
  double min_distance_m = 0.0;
  StampNs min_distance_ns = 0;  ///< when the minimum distance was measured
  double distance_m = 0.0;
  WellClearProfile profile = WellClearProfile::kPaper;
  std::string acknowledged_by;  ///< ACK only: who
};

/// The history row of a lifecycle event.
HistoryEvent ToHistoryEvent(const monitor::AlertEvent& event);

/// A query of /api/history.
struct HistoryQuery {
  StampNs from_ns = 0;
  StampNs to_ns = std::numeric_limits<StampNs>::max();
  std::string id;                   ///< either member of the pair; "" = any
  std::optional<AlertLevel> level;  ///< encounters that had reached at least this
  std::size_t limit = 1000;         ///< 1..100000
  bool newest_first = false;
};

/// Parameters from, to (ns, integers ≥ 0), id, level (an IDL level name),
/// limit (1..100000, default 1000), order (asc | desc). Anything else, a
/// repeated or malformed one is an Error naming the parameter.
Result<HistoryQuery> ParseHistoryQuery(const web::QueryParams& params);

/// {"events": [...], "count": n, "limit": l, "truncated": bool}.
std::string HistoryJson(const std::vector<HistoryEvent>& events, const HistoryQuery& query);
/// The same rows as CSV with a header line.
std::string HistoryCsv(const std::vector<HistoryEvent>& events);

/// What the status and /metrics show of the history.
struct HistoryHealth {
  bool ok = true;
  std::string error;          ///< the last failure; "" when ok
  std::uint64_t written = 0;  ///< events committed
  std::uint64_t pending = 0;  ///< queued, not yet committed
  std::uint64_t dropped = 0;  ///< lost to a full queue
  std::uint64_t deleted = 0;  ///< removed by retention
};

class AlertHistory {
 public:
  /// Opens (creates) the database and starts the writer. A database that
  /// cannot be opened is reported in health() and the log, and retried.
  AlertHistory(HistoryOptions options, std::shared_ptr<spdlog::logger> log);
  /// Commits what is queued and joins the writer.
  ~AlertHistory();
  AlertHistory(const AlertHistory&) = delete;
  AlertHistory& operator=(const AlertHistory&) = delete;

  /// Queues one event (never blocks on the database).
  void Append(HistoryEvent event);
  /// Blocks until everything appended before is committed or `timeout`
  /// passes; whether it was (tests, shutdown).
  bool WaitCommitted(std::chrono::milliseconds timeout);
  /// The rows of `query`, ordered by time, at most query.limit + 1 (one more
  /// than the limit tells the caller the answer was cut).
  [[nodiscard]] Result<std::vector<HistoryEvent>> Query(const HistoryQuery& query) const;
  [[nodiscard]] HistoryHealth health() const;
  [[nodiscard]] const std::string& path() const { return options_.path; }

 private:
  struct Db;
  void WriterLoop();
  Result<void> Commit(std::vector<HistoryEvent>& batch, StampNs newest_ns);
  Result<void> EnsureOpen();

  HistoryOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Db> writer_;  ///< the writer thread's connection
  mutable std::mutex read_mutex_;
  mutable std::unique_ptr<Db> reader_;  ///< the queries' connection, opened at first use

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable committed_;
  std::deque<HistoryEvent> queue_;
  std::size_t in_flight_ = 0;  ///< taken from the queue by the writer, not yet committed
  std::uint64_t appended_ = 0;
  std::uint64_t committed_count_ = 0;  ///< appended events committed or dropped
  bool stopping_ = false;
  HistoryHealth health_;
  std::thread thread_;
};

}  // namespace wellclear::conflict_monitor
