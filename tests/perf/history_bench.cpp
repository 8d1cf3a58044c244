// The monitor's alert history (issue 25): /api/history over 1,000,000
// events answers a one-hour window with the default limit (1,000) — the
// query and its JSON — against the same window read without the time index
// (a full scan), the baseline. The database is built once, in /tmp, by the
// monitor's own writer: ten days of events, one every 0.864 s.
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <benchmark/benchmark.h>
#include <filesystem>
#include <iostream>

#include "alert_history.hpp"

namespace wellclear::conflict_monitor {
namespace {

constexpr int kEvents = 1'000'000;
constexpr StampNs kStep = 864'000'000;  // 10 days / 1,000,000
constexpr StampNs kHour = 3'600'000'000'000;

struct Fixture {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("history_bench_" + std::to_string(::getpid()));
  std::unique_ptr<AlertHistory> history;

  Fixture() {
    std::filesystem::create_directories(dir);
    HistoryOptions o;
    o.path = (dir / "alerts.sqlite").string();
    history = std::make_unique<AlertHistory>(
        o,
        std::make_shared<spdlog::logger>("bench", std::make_shared<spdlog::sinks::null_sink_mt>()));
    std::cerr << "history_bench: writing " << kEvents << " events to " << o.path << "\n";
    for (int i = 0; i < kEvents; ++i) {
      HistoryEvent e;
      e.stamp_ns = i * kStep;
      e.event = i % 2 == 0 ? "BEGIN" : "END";
      e.first_id = "trk-" + std::to_string(i % 997);
      e.second_id = "uav-" + std::to_string(i % 31);
      e.level = AlertLevel::kWarning;
      e.worst_level = AlertLevel::kWarning;
      e.begin_ns = e.stamp_ns;
      e.min_distance_m = 7.5;
      history->Append(std::move(e));
      if (i % 100'000 == 99'999) (void)history->WaitCommitted(std::chrono::minutes(1));
    }
    (void)history->WaitCommitted(std::chrono::minutes(1));
  }
  ~Fixture() {
    history.reset();
    std::filesystem::remove_all(dir);
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

// A one-hour window in the middle of the ten days, default limit, as JSON.
void BM_HistoryHourWindow(benchmark::State& state) {
  Fixture& f = Shared();
  HistoryQuery q;
  q.from_ns = 5 * 24 * kHour;
  q.to_ns = q.from_ns + kHour;
  std::size_t rows = 0;
  for (auto _ : state) {
    const Result<std::vector<HistoryEvent>> r = f.history->Query(q);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    rows = std::min(r.value().size(), q.limit);
    benchmark::DoNotOptimize(HistoryJson(r.value(), q));
  }
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_HistoryHourWindow)->Unit(benchmark::kMillisecond);

// The baseline: the same window read without the index (every row looked at).
void BM_HistoryHourWindowNoIndex(benchmark::State& state) {
  Fixture& f = Shared();
  sqlite3* db = nullptr;
  sqlite3_open_v2(f.history->path().c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT * FROM events NOT INDEXED WHERE stamp_ns >= ?1 AND stamp_ns <= ?2 "
                     "ORDER BY stamp_ns, id LIMIT 1001",
                     -1, &s, nullptr);
  const StampNs from = 5 * 24 * kHour;
  std::size_t rows = 0;
  for (auto _ : state) {
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, from);
    sqlite3_bind_int64(s, 2, from + kHour);
    rows = 0;
    while (sqlite3_step(s) == SQLITE_ROW) ++rows;
  }
  state.counters["rows"] = static_cast<double>(rows);
  sqlite3_finalize(s);
  sqlite3_close(db);
}
BENCHMARK(BM_HistoryHourWindowNoIndex)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wellclear::conflict_monitor

BENCHMARK_MAIN();
