#include "alert_history.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <utility>

#include "snapshot.hpp"

namespace wellclear::conflict_monitor {
namespace {

constexpr int kSchemaVersion = 1;
/// Retention runs this often (and at start).
constexpr std::chrono::seconds kRetentionInterval{10};
/// A failing database is retried this often.
constexpr std::chrono::seconds kRetryInterval{1};
constexpr std::size_t kMaxLimit = 100'000;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS events (
  id INTEGER PRIMARY KEY,
  stamp_ns INTEGER NOT NULL,
  event TEXT NOT NULL,
  first_id TEXT NOT NULL,
  second_id TEXT NOT NULL,
  level INTEGER NOT NULL,
  since_ns INTEGER NOT NULL,
  begin_ns INTEGER NOT NULL,
  end_ns INTEGER NOT NULL,
  worst_level INTEGER NOT NULL,
  min_distance_m REAL NOT NULL,
  min_distance_ns INTEGER NOT NULL,
  distance_m REAL NOT NULL,
  profile INTEGER NOT NULL,
  acknowledged_by TEXT NOT NULL DEFAULT ''
);
CREATE INDEX IF NOT EXISTS events_stamp ON events(stamp_ns);
CREATE INDEX IF NOT EXISTS events_first ON events(first_id, stamp_ns);
CREATE INDEX IF NOT EXISTS events_second ON events(second_id, stamp_ns);
)sql";

constexpr const char* kColumns =
    "id, stamp_ns, event, first_id, second_id, level, since_ns, begin_ns, end_ns, worst_level, "
    "min_distance_m, min_distance_ns, distance_m, profile, acknowledged_by";

template <typename Enum, std::size_t N>
Enum EnumAt(std::int64_t value, const std::array<std::string_view, N>& /*names*/) {
  return static_cast<Enum>(std::clamp<std::int64_t>(value, 0, static_cast<std::int64_t>(N) - 1));
}

std::string ProfileName(WellClearProfile p) {
  return std::string(kWellClearProfileNames[static_cast<std::size_t>(p)]);
}

}  // namespace

// One connection and its prepared statements.
struct AlertHistory::Db {
  sqlite3* db = nullptr;
  sqlite3_stmt* insert = nullptr;
  sqlite3_stmt* select_asc = nullptr;
  sqlite3_stmt* select_desc = nullptr;
  std::string path;

  ~Db() {
    for (sqlite3_stmt* s : {insert, select_asc, select_desc}) sqlite3_finalize(s);
    sqlite3_close(db);
  }

  [[nodiscard]] Error Fail(const std::string& doing) const {
    const int code = sqlite3_extended_errcode(db);
    return Error{"history: " + path + ": " + doing + ": " + sqlite3_errmsg(db) + " (" +
                 sqlite3_errstr(code) + ")"};
  }

  Result<void> Exec(const char* sql, const std::string& doing) const {
    if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return Fail(doing);
    return {};
  }

  Result<sqlite3_stmt*> Prepare(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      return Fail("preparing a statement");
    }
    return s;
  }

  static Result<std::unique_ptr<Db>> Open(const std::string& path, bool writer) {
    auto d = std::make_unique<Db>();
    d->path = path;
    const int flags = writer ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
    if (sqlite3_open_v2(path.c_str(), &d->db, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      return d->Fail("opening");
    }
    sqlite3_busy_timeout(d->db, 200);
    if (writer) {
      // WAL: queries read beside the writer; NORMAL: a commit survives the
      // process being killed (not a power cut), without an fsync each time.
      if (auto r =
              d->Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", "setting WAL mode");
          !r)
        return r.error();
      if (auto r = d->Exec(kSchema, "creating the tables"); !r) return r.error();
      const std::string version = "PRAGMA user_version=" + std::to_string(kSchemaVersion) + ";";
      if (auto r = d->Exec(version.c_str(), "setting the schema version"); !r) return r.error();
      Result<sqlite3_stmt*> insert =
          d->Prepare(std::string("INSERT INTO events (") + (kColumns + 4) +
                     ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
      if (!insert) return insert.error();
      d->insert = insert.value();
    } else {
      const std::string where = std::string("SELECT ") + kColumns +
                                " FROM events WHERE stamp_ns >= ?1 AND stamp_ns <= ?2 AND "
                                "(?3 = '' OR first_id = ?3 OR second_id = ?3) AND "
                                "worst_level >= ?4 ORDER BY ";
      Result<sqlite3_stmt*> asc = d->Prepare(where + "stamp_ns ASC, id ASC LIMIT ?5");
      if (!asc) return asc.error();
      d->select_asc = asc.value();
      Result<sqlite3_stmt*> desc = d->Prepare(where + "stamp_ns DESC, id DESC LIMIT ?5");
      if (!desc) return desc.error();
      d->select_desc = desc.value();
    }
    return d;
  }
};

HistoryEvent ToHistoryEvent(const monitor::AlertEvent& event) {
  const monitor::Encounter& e = event.encounter;
  HistoryEvent h;
  h.stamp_ns = e.alert.stamp_ns;
  h.event = std::string(monitor::kAlertEventNames[static_cast<std::size_t>(event.kind)]);
  h.first_id = e.alert.first_id;
  h.second_id = e.alert.second_id;
  h.level = e.alert.level;
  h.since_ns = e.alert.since_ns;
  h.begin_ns = e.begin_ns;
  h.end_ns = e.end_ns;
  h.worst_level = e.worst_level;
  h.min_distance_m = e.min_distance_m;
  h.min_distance_ns = e.min_distance_ns;
  h.distance_m = e.alert.distance_m;
  h.profile = e.alert.profile;
  return h;
}

Result<HistoryQuery> ParseHistoryQuery(const web::QueryParams& params) {
  HistoryQuery q;
  const Result<void> r = web::ForEachParam(
      params, {"from", "to", "id", "level", "limit", "order"},
      [&](const std::string& name, const std::string& value) -> Result<void> {
        if (name == "from" || name == "to") {
          const Result<StampNs> ns = web::ParseNanoseconds(name, value);
          if (!ns) return ns.error();
          (name == "from" ? q.from_ns : q.to_ns) = ns.value();
        } else if (name == "id") {
          if (value.empty()) return Error{"id: empty (leave it out for every pair)"};
          q.id = value;
        } else if (name == "level") {
          const auto* it = std::find(kAlertLevelNames.begin(), kAlertLevelNames.end(), value);
          if (it == kAlertLevelNames.end()) {
            return Error{"level: \"" + value +
                         "\" is not one of CLEAR, ADVISORY, WARNING, CONFLICT, COLLISION"};
          }
          q.level = static_cast<AlertLevel>(it - kAlertLevelNames.begin());
        } else if (name == "limit") {
          std::size_t limit = 0;
          const char* end = value.data() + value.size();
          const auto [ptr, ec] = std::from_chars(value.data(), end, limit);
          if (value.empty() || ec != std::errc() || ptr != end || limit < 1 || limit > kMaxLimit) {
            return Error{"limit: expected an integer from 1 to " + std::to_string(kMaxLimit) +
                         ", got \"" + value + "\""};
          }
          q.limit = limit;
        } else {  // order
          if (value != "asc" && value != "desc") {
            return Error{"order: expected asc or desc, got \"" + value + "\""};
          }
          q.newest_first = value == "desc";
        }
        return {};
      });
  if (!r) return r.error();
  if (q.from_ns > q.to_ns) return Error{"from: later than to"};
  return q;
}

namespace {

nlohmann::ordered_json EventRowJson(const HistoryEvent& e) {
  nlohmann::ordered_json j;
  j["id"] = e.id;
  j["stamp_ns"] = e.stamp_ns;
  j["event"] = e.event;
  j["first_id"] = e.first_id;
  j["second_id"] = e.second_id;
  j["level"] = LevelName(e.level);
  j["since_ns"] = e.since_ns;
  j["begin_ns"] = e.begin_ns;
  j["end_ns"] = e.end_ns == 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(e.end_ns);
  j["worst_level"] = LevelName(e.worst_level);
  j["min_distance_m"] = e.min_distance_m;
  j["min_distance_ns"] = e.min_distance_ns;
  j["distance_m"] = e.distance_m;
  j["profile"] = ProfileName(e.profile);
  if (!e.acknowledged_by.empty()) j["acknowledged_by"] = e.acknowledged_by;
  return j;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

std::string HistoryJson(const std::vector<HistoryEvent>& events, const HistoryQuery& query) {
  const bool truncated = events.size() > query.limit;
  const std::size_t n = std::min(events.size(), query.limit);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < n; ++i) rows.push_back(EventRowJson(events[i]));
  nlohmann::ordered_json j;
  j["events"] = std::move(rows);
  j["count"] = n;
  j["limit"] = query.limit;
  j["truncated"] = truncated;
  return j.dump();
}

std::string HistoryCsv(const std::vector<HistoryEvent>& events) {
  std::string out = std::string(kColumns) + "\n";
  out.erase(std::remove(out.begin(), out.end(), ' '), out.end());
  for (const HistoryEvent& e : events) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e.id, e.stamp_ns, e.event,
                       CsvField(e.first_id), CsvField(e.second_id), LevelName(e.level), e.since_ns,
                       e.begin_ns, e.end_ns, LevelName(e.worst_level), e.min_distance_m,
                       e.min_distance_ns, e.distance_m, ProfileName(e.profile),
                       CsvField(e.acknowledged_by));
  }
  return out;
}

AlertHistory::AlertHistory(HistoryOptions options, std::shared_ptr<spdlog::logger> log)
    : options_(std::move(options)), log_(std::move(log)) {
  if (const Result<void> r = EnsureOpen(); !r) {
    health_.ok = false;
    health_.error = r.error().message;
    log_->error("{} (alerts are still published; retrying every {} s)", r.error().message,
                kRetryInterval.count());
  } else {
    log_->info("history: {}", options_.path);
  }
  thread_ = std::thread([this] { WriterLoop(); });
}

AlertHistory::~AlertHistory() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void AlertHistory::Append(HistoryEvent event) {
  {
    const std::lock_guard lock(mutex_);
    ++appended_;
    if (queue_.size() >= kMaxPendingEvents) {
      queue_.pop_front();
      ++health_.dropped;
      ++committed_count_;
    }
    queue_.push_back(std::move(event));
  }
}

bool AlertHistory::WaitCommitted(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const std::uint64_t target = appended_;
  return committed_.wait_for(lock, timeout, [&] { return committed_count_ >= target; });
}

HistoryHealth AlertHistory::health() const {
  const std::lock_guard lock(mutex_);
  HistoryHealth h = health_;
  h.pending = queue_.size() + in_flight_;
  return h;
}

Result<void> AlertHistory::EnsureOpen() {
  if (writer_) return {};
  Result<std::unique_ptr<Db>> db = Db::Open(options_.path, true);
  if (!db) return db.error();
  writer_ = std::move(db).value();
  return {};
}

Result<void> AlertHistory::Commit(std::vector<HistoryEvent>& batch, StampNs newest_ns) {
  if (auto r = EnsureOpen(); !r) return r;
  Db& d = *writer_;
  if (auto r = d.Exec("BEGIN IMMEDIATE", "beginning a transaction"); !r) return r;
  auto rollback = [&](Error e) -> Result<void> {
    sqlite3_exec(d.db, "ROLLBACK", nullptr, nullptr, nullptr);
    return e;
  };
  for (const HistoryEvent& e : batch) {
    sqlite3_stmt* s = d.insert;
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, e.stamp_ns);
    sqlite3_bind_text(s, 2, e.event.c_str(), -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 3, e.first_id.c_str(), -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 4, e.second_id.c_str(), -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 5, static_cast<int>(e.level));
    sqlite3_bind_int64(s, 6, e.since_ns);
    sqlite3_bind_int64(s, 7, e.begin_ns);
    sqlite3_bind_int64(s, 8, e.end_ns);
    sqlite3_bind_int(s, 9, static_cast<int>(e.worst_level));
    sqlite3_bind_double(s, 10, e.min_distance_m);
    sqlite3_bind_int64(s, 11, e.min_distance_ns);
    sqlite3_bind_double(s, 12, e.distance_m);
    sqlite3_bind_int(s, 13, static_cast<int>(e.profile));
    sqlite3_bind_text(s, 14, e.acknowledged_by.c_str(), -1, SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) return rollback(d.Fail("writing an event"));
  }
  std::uint64_t deleted = 0;
  if (newest_ns > 0) {
    // Retention: by age (from the newest event's time), then by count.
    const auto age_ns = static_cast<StampNs>(options_.retention_s * 1e9);
    const std::string by_age =
        "DELETE FROM events WHERE stamp_ns < " + std::to_string(newest_ns - age_ns) + ";";
    if (auto r = d.Exec(by_age.c_str(), "deleting old events"); !r) return rollback(r.error());
    deleted += static_cast<std::uint64_t>(sqlite3_changes(d.db));
    const std::string by_count = "DELETE FROM events WHERE id <= (SELECT MAX(id) FROM events) - " +
                                 std::to_string(options_.max_events) + ";";
    if (auto r = d.Exec(by_count.c_str(), "deleting the oldest events"); !r)
      return rollback(r.error());
    deleted += static_cast<std::uint64_t>(sqlite3_changes(d.db));
  }
  if (auto r = d.Exec("COMMIT", "committing"); !r) return rollback(r.error());
  const std::lock_guard lock(mutex_);
  health_.deleted += deleted;
  return {};
}

void AlertHistory::WriterLoop() {
  using Clock = std::chrono::steady_clock;
  auto next_commit = Clock::now() + kCommitInterval;
  auto next_retention = Clock::now();
  StampNs newest_ns = 0;
  bool failing = !health_.ok;
  for (;;) {
    std::vector<HistoryEvent> batch;
    bool stopping = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, next_commit, [&] { return stopping_; });
      stopping = stopping_;
      batch.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
      queue_.clear();
      in_flight_ = batch.size();
    }
    for (const HistoryEvent& e : batch) newest_ns = std::max(newest_ns, e.stamp_ns);
    const bool retention = Clock::now() >= next_retention;
    Result<void> r;
    if (!batch.empty() || retention || failing) r = Commit(batch, retention ? newest_ns : 0);
    if (r) {
      if (retention) next_retention = Clock::now() + kRetentionInterval;
      const std::lock_guard lock(mutex_);
      if (failing) log_->info("history: {} writable again", options_.path);
      failing = false;
      health_.ok = true;
      health_.error.clear();
      health_.written += batch.size();
      committed_count_ += batch.size();
      in_flight_ = 0;
      next_commit = Clock::now() + kCommitInterval;
    } else {
      // Keep the events (oldest first, bounded) and try again later; a
      // database that never opens gives up at shutdown.
      writer_.reset();
      const std::lock_guard lock(mutex_);
      if (!failing || health_.error != r.error().message) {
        log_->error("{} (alerts are still published; {} event(s) wait, retrying every {} s)",
                    r.error().message, batch.size() + queue_.size(), kRetryInterval.count());
      }
      failing = true;
      in_flight_ = 0;
      health_.ok = false;
      health_.error = r.error().message;
      for (auto it = batch.rbegin(); it != batch.rend(); ++it) queue_.push_front(std::move(*it));
      while (queue_.size() > kMaxPendingEvents) {
        queue_.pop_front();
        ++health_.dropped;
        ++committed_count_;
      }
      next_commit = Clock::now() + kRetryInterval;
      if (stopping) {
        log_->error("history: shutting down with {} event(s) not written", queue_.size());
        health_.dropped += queue_.size();
        committed_count_ += queue_.size();
        queue_.clear();
      }
    }
    committed_.notify_all();
    if (stopping) {
      const std::lock_guard lock(mutex_);
      if (queue_.empty()) return;
    }
  }
}

Result<std::vector<HistoryEvent>> AlertHistory::Query(const HistoryQuery& query) const {
  const std::lock_guard lock(read_mutex_);
  if (!reader_) {
    Result<std::unique_ptr<Db>> db = Db::Open(options_.path, false);
    if (!db) return db.error();
    reader_ = std::move(db).value();
  }
  sqlite3_stmt* s = query.newest_first ? reader_->select_desc : reader_->select_asc;
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, query.from_ns);
  sqlite3_bind_int64(s, 2, query.to_ns);
  sqlite3_bind_text(s, 3, query.id.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s, 4, query.level ? static_cast<int>(*query.level) : 0);
  sqlite3_bind_int64(s, 5, static_cast<std::int64_t>(query.limit) + 1);
  std::vector<HistoryEvent> out;
  auto text = [s](int column) {
    const unsigned char* t = sqlite3_column_text(s, column);
    return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
  };
  int rc = SQLITE_OK;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    HistoryEvent e;
    e.id = sqlite3_column_int64(s, 0);
    e.stamp_ns = sqlite3_column_int64(s, 1);
    e.event = text(2);
    e.first_id = text(3);
    e.second_id = text(4);
    e.level = EnumAt<AlertLevel>(sqlite3_column_int64(s, 5), kAlertLevelNames);
    e.since_ns = sqlite3_column_int64(s, 6);
    e.begin_ns = sqlite3_column_int64(s, 7);
    e.end_ns = sqlite3_column_int64(s, 8);
    e.worst_level = EnumAt<AlertLevel>(sqlite3_column_int64(s, 9), kAlertLevelNames);
    e.min_distance_m = sqlite3_column_double(s, 10);
    e.min_distance_ns = sqlite3_column_int64(s, 11);
    e.distance_m = sqlite3_column_double(s, 12);
    e.profile = EnumAt<WellClearProfile>(sqlite3_column_int64(s, 13), kWellClearProfileNames);
    e.acknowledged_by = text(14);
    out.push_back(std::move(e));
  }
  if (rc != SQLITE_DONE) {
    Error e = reader_->Fail("querying");
    reader_.reset();  // reopened by the next query
    return e;
  }
  return out;
}

}  // namespace wellclear::conflict_monitor
