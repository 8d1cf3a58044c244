// The monitor's alert history without DDS: the SQLite writer and its
// queries (100,000 events), retention, a database that is not one or is
// locked by another process, the /api/history and /api/ack parameters, the
// CSV, and acknowledgements in the dashboard state.
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "alert_history.hpp"
#include "dashboard_server.hpp"
#include "dashboard_state.hpp"
#include "temp_dir.hpp"

namespace wellclear::conflict_monitor {
namespace {

using namespace std::chrono_literals;
using integration::TempDir;

struct Logged {
  std::ostringstream text;
  std::shared_ptr<spdlog::logger> log = std::make_shared<spdlog::logger>(
      "history", std::make_shared<spdlog::sinks::ostream_sink_mt>(text));
};

HistoryEvent Event(StampNs t, const std::string& first, const std::string& second,
                   const std::string& kind = "BEGIN", AlertLevel level = AlertLevel::kWarning) {
  HistoryEvent e;
  e.stamp_ns = t;
  e.event = kind;
  e.first_id = first;
  e.second_id = second;
  e.level = level;
  e.worst_level = level;
  e.since_ns = t;
  e.begin_ns = t;
  e.min_distance_m = 4.5;
  e.min_distance_ns = t;
  e.distance_m = 4.5;
  return e;
}

HistoryOptions At(const TempDir& dir) {
  HistoryOptions o;
  o.path = dir.Path("alerts.sqlite");
  return o;
}

std::vector<HistoryEvent> Rows(const AlertHistory& h, HistoryQuery q = {}) {
  q.limit = 100'000;
  Result<std::vector<HistoryEvent>> r = h.Query(q);
  EXPECT_TRUE(r) << r.error().message;
  return r ? r.value() : std::vector<HistoryEvent>{};
}

long MaxRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(AlertHistory, HundredThousandEventsWrittenAndQueried) {
  const TempDir dir("history_test");
  Logged logged;
  const long rss_before = MaxRssKb();
  AlertHistory h(At(dir), logged.log);
  constexpr int kEvents = 100'000;
  constexpr StampNs kStep = 1'000'000;  // 1 ms apart
  for (int i = 0; i < kEvents; ++i) {
    h.Append(Event(i * kStep, "trk-" + std::to_string(i % 100), "uav-" + std::to_string(i % 7),
                   i % 2 == 0 ? "BEGIN" : "END",
                   i % 10 == 0 ? AlertLevel::kConflict : AlertLevel::kAdvisory));
  }
  ASSERT_TRUE(h.WaitCommitted(60s));
  const HistoryHealth health = h.health();
  EXPECT_TRUE(health.ok) << health.error;
  EXPECT_EQ(health.written, static_cast<std::uint64_t>(kEvents));
  EXPECT_EQ(health.pending, 0U);
  EXPECT_EQ(health.dropped, 0U);

  // All of them, in time order, each field back as written.
  const std::vector<HistoryEvent> all = Rows(h);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(kEvents));
  for (std::size_t i = 0; i < all.size(); i += 9973) {
    EXPECT_EQ(all[i].stamp_ns, static_cast<StampNs>(i) * kStep);
    EXPECT_EQ(all[i].first_id, "trk-" + std::to_string(i % 100));
    EXPECT_EQ(all[i].event, i % 2 == 0 ? "BEGIN" : "END");
    EXPECT_EQ(all[i].min_distance_m, 4.5);
  }
  // A window, an id (either member), a level, a limit, newest first.
  HistoryQuery window;
  window.from_ns = 1000 * kStep;
  window.to_ns = 1999 * kStep;
  EXPECT_EQ(Rows(h, window).size(), 1000U);
  HistoryQuery by_id;
  by_id.id = "uav-3";
  const std::vector<HistoryEvent> uav3 = Rows(h, by_id);
  EXPECT_EQ(uav3.size(), static_cast<std::size_t>((kEvents + 3) / 7));
  for (const HistoryEvent& e : uav3) EXPECT_EQ(e.second_id, "uav-3");
  by_id.id = "trk-42";
  EXPECT_EQ(Rows(h, by_id).size(), static_cast<std::size_t>(kEvents / 100));
  HistoryQuery conflicts;
  conflicts.level = AlertLevel::kConflict;
  EXPECT_EQ(Rows(h, conflicts).size(), static_cast<std::size_t>(kEvents / 10));
  HistoryQuery newest;
  newest.newest_first = true;
  newest.limit = 5;
  const Result<std::vector<HistoryEvent>> five = h.Query(newest);
  ASSERT_TRUE(five);
  ASSERT_EQ(five.value().size(), 6U);  // one more than the limit: cut
  EXPECT_EQ(five.value()[0].stamp_ns, (kEvents - 1) * kStep);
  const nlohmann::json doc = nlohmann::json::parse(HistoryJson(five.value(), newest));
  EXPECT_EQ(doc["count"], 5);
  EXPECT_EQ(doc["truncated"], true);
  EXPECT_EQ(doc["events"][0]["stamp_ns"], (kEvents - 1) * kStep);
  // Memory: the writer keeps no copy of what it committed.
  const long rss_growth_kb = MaxRssKb() - rss_before;
  RecordProperty("max_rss_growth_kb", static_cast<int>(rss_growth_kb));
  EXPECT_LT(rss_growth_kb, 512 * 1024) << "the history held " << rss_growth_kb << " kB";
}

TEST(AlertHistory, ReopenedTheEventsAreStillThereAndNewOnesFollow) {
  const TempDir dir("history_test");
  Logged logged;
  {
    AlertHistory h(At(dir), logged.log);
    h.Append(Event(10, "a", "b"));
    h.Append(Event(20, "a", "b", "END", AlertLevel::kClear));
  }  // the destructor commits what is queued
  AlertHistory again(At(dir), logged.log);
  again.Append(Event(30, "a", "c"));
  ASSERT_TRUE(again.WaitCommitted(10s));
  const std::vector<HistoryEvent> rows = Rows(again);
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[1].event, "END");
  EXPECT_EQ(rows[1].level, AlertLevel::kClear);
  EXPECT_LT(rows[0].id, rows[2].id);
}

TEST(AlertHistory, RetentionByAgeAndByCount) {
  const TempDir dir("history_test");
  Logged logged;
  HistoryOptions by_count = At(dir);
  by_count.max_events = 50;
  {
    AlertHistory h(by_count, logged.log);
    for (int i = 0; i < 200; ++i) h.Append(Event(i, "a", "b"));
  }  // retention runs at the first commit; the next open runs it again
  {
    AlertHistory h(by_count, logged.log);
    h.Append(Event(1000, "a", "b"));
    ASSERT_TRUE(h.WaitCommitted(10s));
    const std::vector<HistoryEvent> rows = Rows(h);
    ASSERT_EQ(rows.size(), 50U);
    EXPECT_EQ(rows.back().stamp_ns, 1000);
    EXPECT_EQ(rows.front().stamp_ns, 151);  // the newest 50 of 201
  }
  const TempDir dir2("history_test");
  HistoryOptions by_age = At(dir2);
  by_age.retention_s = 10.0;
  {
    AlertHistory h(by_age, logged.log);
    h.Append(Event(1'000'000'000, "a", "b"));   // 1 s
    h.Append(Event(5'000'000'000, "a", "b"));   // 5 s
    h.Append(Event(20'000'000'000, "a", "b"));  // 20 s: 1 s and 5 s are older than 10 s
  }
  AlertHistory h(by_age, logged.log);
  const std::vector<HistoryEvent> rows = Rows(h);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].stamp_ns, 20'000'000'000);
  EXPECT_EQ(h.health().deleted, 0U);  // deleted by the first instance
}

TEST(AlertHistory, AFileThatIsNotADatabaseIsAClearErrorAndNothingCrashes) {
  const TempDir dir("history_test");
  std::ofstream(dir.Path("alerts.sqlite")) << std::string(4096, 'x');
  Logged logged;
  AlertHistory h(At(dir), logged.log);
  h.Append(Event(1, "a", "b"));
  const HistoryHealth health = h.health();
  EXPECT_FALSE(health.ok);
  EXPECT_NE(health.error.find("alerts.sqlite"), std::string::npos) << health.error;
  EXPECT_NE(health.error.find("not a database"), std::string::npos) << health.error;
  EXPECT_NE(logged.text.str().find("not a database"), std::string::npos) << logged.text.str();
  const Result<std::vector<HistoryEvent>> q = h.Query({});
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("not a database"), std::string::npos) << q.error().message;
  EXPECT_FALSE(h.WaitCommitted(300ms));  // the event waits, nothing written
  EXPECT_EQ(h.health().pending, 1U);
}

TEST(AlertHistory, ALockedDatabaseHoldsTheEventsUntilItIsFree) {
  const TempDir dir("history_test");
  Logged logged;
  AlertHistory h(At(dir), logged.log);
  h.Append(Event(1, "a", "b"));
  ASSERT_TRUE(h.WaitCommitted(10s));

  // Another process (here: connection) takes the write lock and keeps it.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(dir.Path("alerts.sqlite").c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  h.Append(Event(2, "a", "b"));
  h.Append(Event(3, "a", "b"));
  EXPECT_FALSE(h.WaitCommitted(1500ms));
  const HistoryHealth locked = h.health();
  EXPECT_FALSE(locked.ok);
  EXPECT_NE(locked.error.find("locked"), std::string::npos) << locked.error;
  EXPECT_EQ(locked.pending, 2U);
  // Queries still read (WAL) while the writer waits.
  EXPECT_EQ(Rows(h).size(), 1U);

  ASSERT_EQ(sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  ASSERT_TRUE(h.WaitCommitted(10s));
  EXPECT_TRUE(h.health().ok);
  EXPECT_EQ(Rows(h).size(), 3U);
  EXPECT_NE(logged.text.str().find("writable again"), std::string::npos) << logged.text.str();
}

TEST(HistoryQuery, ParametersAreValidatedByName) {
  const Result<HistoryQuery> q = ParseHistoryQuery({{"from", "5"},
                                                    {"to", "9"},
                                                    {"id", "uav-1"},
                                                    {"level", "CONFLICT"},
                                                    {"limit", "20"},
                                                    {"order", "desc"}});
  ASSERT_TRUE(q) << q.error().message;
  EXPECT_EQ(q.value().from_ns, 5);
  EXPECT_EQ(q.value().to_ns, 9);
  EXPECT_EQ(q.value().id, "uav-1");
  EXPECT_EQ(q.value().level, AlertLevel::kConflict);
  EXPECT_EQ(q.value().limit, 20U);
  EXPECT_TRUE(q.value().newest_first);
  EXPECT_EQ(ParseHistoryQuery({}).value().limit, 1000U);
  const std::vector<std::pair<web::QueryParams, std::string>> bad = {
      {{{"from", "abc"}}, "from: "},
      {{{"to", "-1"}}, "to: "},
      {{{"level", "RED"}}, "level: "},
      {{{"limit", "0"}}, "limit: "},
      {{{"limit", "100001"}}, "limit: "},
      {{{"order", "up"}}, "order: "},
      {{{"until", "1"}}, "'until'"},
      {{{"id", ""}}, "id: "},
      {{{"from", "9"}, {"to", "5"}}, "from: "},
      {{{"id", "a"}, {"id", "b"}}, "id: "},
  };
  for (const auto& [params, expected] : bad) {
    const Result<HistoryQuery> r = ParseHistoryQuery(params);
    ASSERT_FALSE(r) << expected;
    EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
  }
}

TEST(HistoryCsv, OneHeaderLineAndQuotedFields) {
  HistoryEvent e = Event(7, "trk,1", "uav \"x\"", "ACK");
  e.acknowledged_by = "alice";
  const std::string csv = HistoryCsv({e});
  std::istringstream lines(csv);
  std::string header;
  std::string row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header.rfind("id,stamp_ns,event,first_id,second_id,level,", 0), 0U) << header;
  EXPECT_NE(row.find(",\"trk,1\",\"uav \"\"x\"\"\",WARNING,"), std::string::npos) << row;
  EXPECT_EQ(row.substr(row.size() - 6), ",alice");
}

TEST(Acknowledgement, OnlyAnActiveAlertAndOnlyItsEncounter) {
  DashboardState state(10);
  monitor::Encounter e;
  e.alert.first_id = "t-1";
  e.alert.second_id = "uav-1";
  e.alert.level = AlertLevel::kConflict;
  e.begin_ns = 100;
  state.SetActive({{{"t-1", "uav-1"}, e}});
  EXPECT_FALSE(state.Acknowledge("t-2", "uav-1", "bob", 150));
  const Result<HistoryEvent> ack = state.Acknowledge("uav-1", "t-1", "alice", 200);  // any order
  ASSERT_TRUE(ack) << ack.error().message;
  EXPECT_EQ(ack.value().event, "ACK");
  EXPECT_EQ(ack.value().acknowledged_by, "alice");
  EXPECT_EQ(ack.value().stamp_ns, 200);
  EXPECT_EQ(ack.value().level, AlertLevel::kConflict);
  ASSERT_EQ(state.Acknowledgements().size(), 1U);
  EXPECT_EQ(state.Acknowledgements().begin()->second.by, "alice");
  // The pair's next encounter is not acknowledged.
  e.begin_ns = 900;
  state.SetActive({{{"t-1", "uav-1"}, e}});
  EXPECT_TRUE(state.Acknowledgements().empty());
  state.SetActive({});
  EXPECT_FALSE(state.Acknowledge("t-1", "uav-1", "alice", 1000));
}

TEST(AckQuery, FirstSecondAndByAreRequired) {
  const Result<AckRequest> a = ParseAckQuery({{"first", "a"}, {"second", "b"}, {"by", "ops 1"}});
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a.value().by, "ops 1");
  EXPECT_FALSE(ParseAckQuery({{"first", "a"}, {"second", "b"}}));
  EXPECT_FALSE(ParseAckQuery({{"first", "a"}, {"second", "b"}, {"by", std::string(65, 'x')}}));
  EXPECT_FALSE(ParseAckQuery({{"first", "a"}, {"second", "b"}, {"by", "x\ny"}}));
  const Result<AckRequest> extra =
      ParseAckQuery({{"first", "a"}, {"second", "b"}, {"by", "c"}, {"level", "x"}});
  ASSERT_FALSE(extra);
  EXPECT_NE(extra.error().message.find("'level'"), std::string::npos);
}

}  // namespace
}  // namespace wellclear::conflict_monitor
