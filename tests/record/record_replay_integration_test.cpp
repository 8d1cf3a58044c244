// wellclear-record and wellclear-replay as real processes on the loopback
// configuration, with real publishers (wellclear-agent, wellclear-topic pub,
// this process) and wellclear-topic echo as the replay's reader:
//   1. a recorder killed with SIGKILL leaves a file that reads up to its last
//      whole chunk, holding what the agent and the publishers sent;
//   2. a replay at --rate 2 delivers the same samples (stamps as recorded)
//      in half the recorded time;
//   3. the command line: --print dumps JSON lines, --info tells what the
//      killed recorder's file holds, bad files and bad flags are clear
//      errors;
//   4. a 20 s run with a forced conflict (two agents with avoidance off on
//      crossing routes, and wellclear-monitor), replayed into a fresh
//      monitor, gives the same alert sequence (pairs, levels, order).
// Every process runs on this binary's own domain (WELLCLEAR_TEST_DOMAIN).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/json.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/sectored.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/record/log_file.hpp"

namespace wellclear::integration {
namespace {

using bus::testing::Domain;

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::unique_ptr<Subprocess> StartRecorder(const std::string& file, const std::string& topics,
                                          std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {WELLCLEAR_RECORD_EXE, "--out", file, "--topics", topics,
                                   "--domain",           Domain()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto recorder = std::make_unique<Subprocess>(argv);
  EXPECT_TRUE(recorder->WaitForStderr("recording ", 10s)) << Logs(*recorder);
  return recorder;
}

struct Recording {
  record::RecordingHeader header;
  std::vector<record::RecordedEntry> entries;
  bool truncated = false;
};

Recording ReadRecording(const std::string& file) {
  Recording r;
  Result<record::LogReader> reader = record::LogReader::Open(file);
  EXPECT_TRUE(reader.ok()) << reader.error().message;
  if (!reader) return r;
  r.header = reader.value().header();
  for (;;) {
    Result<std::optional<record::RecordedEntry>> next = reader.value().Next();
    EXPECT_TRUE(next.ok()) << next.error().message;
    if (!next || !next.value()) break;
    r.entries.push_back(std::move(*next.value()));
  }
  r.truncated = reader.value().truncated();
  return r;
}

template <typename T>
std::vector<T> SamplesOf(const Recording& r) {
  std::vector<T> out;
  for (const record::RecordedEntry& e : r.entries) {
    if (const T* m = std::get_if<T>(&e.sample)) out.push_back(*m);
  }
  return out;
}

constexpr const char* kRockJson =
    R"({"track_id":"rock","source":"RADAR","position":{"x":50,"y":20},)"
    R"("radius_m":5,"status":"CONFIRMED","quality":1})";

// 1.
TEST(RecordReplayIntegration, KilledRecorderLeavesAReadableFileOfWhatWasPublished) {
  TempDir dir;
  const std::string file = dir.Path("run.wclog");
  auto recorder = StartRecorder(file, "vehicle_state,mission,track");
  std::ofstream(dir.Path("uav1.textproto"))
      << "id: \"uav1\"\nposition { x: 0 y: 0 }\nroute { x: 30 y: 0 }\n"
      << "max_speed_mps: 6\ngain_l: 5\nsafety_radius_m: 5\navoidance_radius_m: 7.5\n";
  Subprocess agent(
      {WELLCLEAR_AGENT_EXE, "--config", dir.Path("uav1.textproto"), "--domain", Domain()});
  const Completed mission = RunToCompletion(
      // Transient local: kept a moment for a reader discovered after the write.
      {WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "pub", "mission", "--linger", "1", "--json",
       R"({"vehicle_id":"uav9","waypoints":[{"x":1,"y":2},{"x":3,"y":4}],"revision":7})"},
      20s);
  ASSERT_EQ(mission.exit_code, 0) << mission.err;
  // Tracks from this process, once both the agent and the recorder read
  // them (a reliable, volatile writer sends nothing to readers it has not
  // matched yet).
  const bus::Participant participant(bus::testing::TestDomain());
  bus::Writer<Track> track_writer(participant);
  ASSERT_TRUE(track_writer.WaitForReaders(2, 10s)) << Logs(agent) << Logs(*recorder);
  // The writer has matched the readers; give the readers the moment they
  // need to match the writer too (until then they drop its samples).
  std::this_thread::sleep_for(500ms);
  Result<Track> rock = bus::FromJson<Track>(nlohmann::json::parse(kRockJson));
  ASSERT_TRUE(rock.ok()) << rock.error().message;
  for (int i = 0; i < 20; ++i) {
    rock.value().stamp_ns = WallClockNowNs();
    ASSERT_TRUE(track_writer.Write(rock.value()).ok());
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(track_writer.WaitForAcks(5s).ok());
  std::this_thread::sleep_for(500ms);  // the agent flies on; the recorder flushes
  recorder->Signal(SIGKILL);
  ASSERT_EQ(recorder->Wait(5s), 128 + SIGKILL);
  agent.Signal(SIGTERM);
  EXPECT_EQ(agent.Wait(10s), 0) << Logs(agent);

  const Recording r = ReadRecording(file);
  EXPECT_NE(r.header.description.find("wellclear-record --out " + file), std::string::npos)
      << r.header.description;
  EXPECT_FALSE(r.header.origin.has_value());
  ASSERT_FALSE(r.entries.empty());
  EXPECT_GE(r.entries.front().receive_time_ns, r.header.start_time_ns);
  for (std::size_t i = 1; i < r.entries.size(); ++i) {
    EXPECT_GE(r.entries[i].receive_time_ns, r.entries[i - 1].receive_time_ns) << i;
  }

  const auto states = SamplesOf<VehicleState>(r);
  // 20 Hz over the ≥ 2.5 s the publications took.
  EXPECT_GE(states.size(), 40U);
  for (const VehicleState& s : states) EXPECT_EQ(s.vehicle_id, "uav1");
  ASSERT_FALSE(states.empty());
  EXPECT_GT(states.back().position.x(), states.front().position.x());  // it flew

  const auto rocks = SamplesOf<Track>(r);
  ASSERT_EQ(rocks.size(), 20U);
  for (std::size_t i = 0; i < rocks.size(); ++i) {
    const Track& t = rocks[i];
    if (i > 0) {
      EXPECT_GT(t.stamp_ns, rocks[i - 1].stamp_ns);
    }
    EXPECT_EQ(t.track_id, "rock");
    EXPECT_EQ(t.position, Vec2(50.0, 20.0));
    EXPECT_EQ(t.status, TrackStatus::kConfirmed);
  }
  const auto missions = SamplesOf<Mission>(r);
  ASSERT_EQ(missions.size(), 1U);
  EXPECT_EQ(missions[0].vehicle_id, "uav9");
  EXPECT_EQ(missions[0].revision, 7U);
  EXPECT_EQ(missions[0].waypoints, (std::vector<Vec2>{{1.0, 2.0}, {3.0, 4.0}}));

  // The same file through --print: one JSON line per entry, the sample as
  // wellclear-topic echo prints it.
  const Completed print = RunToCompletion({WELLCLEAR_REPLAY_EXE, "--print", file}, 20s);
  ASSERT_EQ(print.exit_code, 0) << print.err;
  std::istringstream lines(print.out);
  std::size_t i = 0;
  for (std::string line; std::getline(lines, line); ++i) {
    ASSERT_LT(i, r.entries.size());
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
    const record::RecordedEntry& e = r.entries[i];
    EXPECT_EQ(j.at("topic"), e.topic);
    EXPECT_EQ(j.at("receive_time_ns").get<std::int64_t>(), e.receive_time_ns);
    EXPECT_EQ(j.at("sample").dump(),
              std::visit([](const auto& m) { return bus::ToJson(m).dump(); }, e.sample));
  }
  EXPECT_EQ(i, r.entries.size());

  // And through --info: the killed recorder's file in format 2, its entries
  // per topic as read above, whole chunks only.
  const Completed info = RunToCompletion({WELLCLEAR_REPLAY_EXE, "--info", file}, 20s);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto line_of = [&](const std::string& key) {
    const std::size_t at = info.out.find("\n" + key);
    return at == std::string::npos ? std::string("(no " + key + ")")
                                   : info.out.substr(at + 1, info.out.find('\n', at + 1) - at - 1);
  };
  EXPECT_EQ(line_of("format version:"), "format version: 2") << info.out;
  EXPECT_EQ(line_of("entries:"), "entries: " + std::to_string(r.entries.size())) << info.out;
  EXPECT_EQ(line_of("  vehicle_state"), "  vehicle_state  " + std::to_string(states.size()));
  EXPECT_EQ(line_of("  mission"), "  mission        1");
  EXPECT_EQ(line_of("  track"), "  track          20");
  EXPECT_EQ(line_of("  plot"), "  plot           0");
  const Result<record::LogReader> reader = record::LogReader::Open(file);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_GE(reader.value().chunks().size(), 10U);  // a chunk per flush, 200 ms
  EXPECT_EQ(line_of("chunks:"), "chunks: " + std::to_string(reader.value().chunks().size()));
  EXPECT_EQ(line_of("truncated:"), reader.value().truncated()
                                       ? "truncated: yes, the bytes after the last whole chunk "
                                         "are ignored"
                                       : "truncated: no");
  EXPECT_EQ(line_of("file bytes:"),
            "file bytes: " + std::to_string(std::filesystem::file_size(file)));
}

// 2.
TEST(RecordReplayIntegration, ReplayAtRateTwoDeliversTheSameSamplesInHalfTheTime) {
  TempDir dir;
  const std::string file = dir.Path("tracks.wclog");
  {
    auto recorder = StartRecorder(file, "track");
    const Completed pub =
        RunToCompletion({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "pub", "track", "--rate", "5",
                         "--count", "15", "--json", kRockJson},
                        30s);
    ASSERT_EQ(pub.exit_code, 0) << pub.err;
    std::this_thread::sleep_for(300ms);
    recorder->Signal(SIGINT);
    ASSERT_EQ(recorder->Wait(10s), 0) << Logs(*recorder);
    EXPECT_NE(recorder->err().find("recorded 15 entries (track 15)"), std::string::npos)
        << Logs(*recorder);
  }
  const Recording r = ReadRecording(file);
  EXPECT_FALSE(r.truncated);
  ASSERT_EQ(r.entries.size(), 15U);
  const double recorded_span_s =
      NsToSeconds(r.entries.back().receive_time_ns - r.entries.front().receive_time_ns);
  ASSERT_GT(recorded_span_s, 2.0);  // 14 periods of 200 ms

  Subprocess echo({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "--log-level", "debug", "echo",
                   "track", "--count", "15", "--timeout", "30"});
  ASSERT_TRUE(echo.WaitForStderr("echo: reading", 10s)) << Logs(echo);
  Subprocess replay(
      {WELLCLEAR_REPLAY_EXE, file, "--rate", "2", "--domain", Domain(), "--wait-match", "10"});
  std::vector<std::string> received;
  std::vector<std::chrono::steady_clock::time_point> arrival;
  while (received.size() < 15) {
    const std::optional<std::string> line = echo.ReadLine(20s);
    if (!line) break;
    received.push_back(*line);
    arrival.push_back(std::chrono::steady_clock::now());
  }
  ASSERT_EQ(received.size(), 15U) << Logs(echo) << Logs(replay);
  EXPECT_EQ(replay.Wait(20s), 0) << Logs(replay);
  for (std::size_t i = 0; i < received.size(); ++i) {
    // Same ids, values and stamps (kept as recorded), field for field.
    EXPECT_EQ(received[i], bus::ToJson(std::get<Track>(r.entries[i].sample)).dump()) << i;
  }
  const double replayed_span_s =
      std::chrono::duration<double>(arrival.back() - arrival.front()).count();
  // Half the recorded spacing; loose bounds for a busy 2-core machine.
  EXPECT_GT(replayed_span_s, 0.4 * recorded_span_s);
  EXPECT_LT(replayed_span_s, 0.6 * recorded_span_s);
  std::cout << "recorded span " << recorded_span_s << " s, replayed at rate 2 in "
            << replayed_span_s << " s\n";
}

// 3.
// Airspace sectors (docs/sectors.md): a track written into a sector's
// partition is recorded by `--sectors`, and not without it.
TEST(RecordReplayIntegration, WithSectorsTheRecorderReadsEverySectorAndTheReplayWritesIntoThem) {
  TempDir dir;
  auto every = StartRecorder(dir.Path("every.wclog"), "track", {"--sectors"});
  auto plain = StartRecorder(dir.Path("plain.wclog"), "track");
  const bus::Participant participant(bus::testing::TestDomain());
  bus::SectoredWriter<Track> writer(participant, SectorGrid(100), 10, &Track::track_id);
  Result<Track> rock = bus::FromJson<Track>(nlohmann::json::parse(kRockJson));
  ASSERT_TRUE(rock.ok()) << rock.error().message;
  // 5 m from the corner of four cells: written into each of the four.
  rock.value().position = Vec2(96, 97);
  rock.value().stamp_ns = WallClockNowNs();
  ASSERT_TRUE(
      writer.Write(rock.value(), rock.value().position).ok());  // creates the cells' writers
  ASSERT_EQ(writer.cell_writers(), 4U);
  ASSERT_TRUE(bus::PollUntil([&] { return writer.matched_readers() >= 4; }, 10s)) << Logs(*every);
  std::this_thread::sleep_for(500ms);  // the reader's side of the match
  for (int i = 0; i < 10; ++i) {
    rock.value().stamp_ns = WallClockNowNs();
    ASSERT_TRUE(writer.Write(rock.value(), rock.value().position).ok());
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(500ms);  // the recorders flush
  EXPECT_EQ(writer.matched_readers(), 4U) << "only the --sectors recorder reads the cells";
  for (auto* r : {every.get(), plain.get()}) {
    r->Signal(SIGINT);
    EXPECT_EQ(r->Wait(10s), 0) << Logs(*r);
  }
  // Each sample once, not once per cell (the recorder drops the copies).
  const std::size_t recorded = SamplesOf<Track>(ReadRecording(dir.Path("every.wclog"))).size();
  EXPECT_GE(recorded, 10U);
  EXPECT_LE(recorded, 11U);
  EXPECT_TRUE(SamplesOf<Track>(ReadRecording(dir.Path("plain.wclog"))).empty());

  // wellclear-replay --sectors writes them back into the cells: a reader of
  // sector/0/0 gets them, one of the default partition none.
  bus::Reader<Track> cell(participant, bus::InSector(bus::TopicTraits<Track>::ReaderQos(), {0, 0}));
  bus::Reader<Track> default_partition(participant);
  auto replay = std::make_unique<Subprocess>(
      std::vector<std::string>{WELLCLEAR_REPLAY_EXE, dir.Path("every.wclog"), "--domain", Domain(),
                               "--sectors", "100", "--sector-reach", "10", "--wait-match", "0"});
  std::size_t in_cell = 0, in_default = 0;
  const auto drain = [&] {
    if (auto t = cell.Take(); t.ok()) in_cell += t.value().size();
    if (auto t = default_partition.Take(); t.ok()) in_default += t.value().size();
  };
  ASSERT_TRUE(bus::PollUntil(
      [&] {
        drain();
        return replay->Wait(10ms).has_value();
      },
      20s))
      << Logs(*replay);
  std::this_thread::sleep_for(200ms);
  drain();
  EXPECT_NE(replay->err().find("track 1"), std::string::npos) << Logs(*replay);
  EXPECT_NE(replay->err().find("(sectors)"), std::string::npos) << Logs(*replay);
  // (The cell's writer is made at the first sample: the first may go before
  // the reader matched it.)
  EXPECT_GE(in_cell, 5U) << Logs(*replay);
  EXPECT_EQ(in_default, 0U);
}

TEST(RecordReplayIntegration, CommandLineErrorsAreClear) {
  TempDir dir;
  const std::string notes = dir.Path("notes.txt");
  std::ofstream(notes) << "not a recording\n";
  const Completed bad_file = RunToCompletion({WELLCLEAR_REPLAY_EXE, "--print", notes}, 10s);
  EXPECT_EQ(bad_file.exit_code, 1);
  EXPECT_NE(bad_file.err.find(notes + ": not a wellclear recording"), std::string::npos)
      << bad_file.err;

  const Completed excluded =
      RunToCompletion({WELLCLEAR_REPLAY_EXE, "--print", "--rate", "2", notes}, 10s);
  EXPECT_EQ(excluded.exit_code, 2);
  EXPECT_NE(excluded.err.find("wellclear-replay: "), std::string::npos) << excluded.err;

  const Completed info_excluded =
      RunToCompletion({WELLCLEAR_REPLAY_EXE, "--info", "--topics", "track", notes}, 10s);
  EXPECT_EQ(info_excluded.exit_code, 2);
  const Completed info_bad_file = RunToCompletion({WELLCLEAR_REPLAY_EXE, "--info", notes}, 10s);
  EXPECT_EQ(info_bad_file.exit_code, 1);
  EXPECT_NE(info_bad_file.err.find(notes + ": not a wellclear recording"), std::string::npos)
      << info_bad_file.err;

  const Completed bad_topic = RunToCompletion(
      {WELLCLEAR_RECORD_EXE, "--out", dir.Path("x.wclog"), "--topics", "track,planes"}, 10s);
  EXPECT_EQ(bad_topic.exit_code, 2);
  EXPECT_NE(bad_topic.err.find("planes"), std::string::npos) << bad_topic.err;

  const Completed bad_level = RunToCompletion(
      {WELLCLEAR_RECORD_EXE, "--out", dir.Path("x.wclog"), "--compression-level", "25"}, 10s);
  EXPECT_EQ(bad_level.exit_code, 2);
  EXPECT_NE(bad_level.err.find("--compression-level"), std::string::npos) << bad_level.err;

  const Completed bad_origin = RunToCompletion(
      {WELLCLEAR_RECORD_EXE, "--out", dir.Path("x.wclog"), "--origin", "95,0"}, 10s);
  EXPECT_EQ(bad_origin.exit_code, 2);
  EXPECT_NE(bad_origin.err.find("--origin"), std::string::npos) << bad_origin.err;

  const Completed unwritable =
      RunToCompletion({WELLCLEAR_RECORD_EXE, "--out", dir.Path("no/such/dir.wclog"), "--duration",
                       "1", "--domain", Domain()},
                      10s);
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(unwritable.err.find("cannot create"), std::string::npos) << unwritable.err;
}

// 4.
/// The level changes of the pairs in a stream of ConflictAlert JSON lines,
/// in order: "uav1/uav2 WARNING" each time a pair's level differs from the
/// one before (the monitor republishes an unchanged alert every second).
std::vector<std::string> LevelChanges(const std::vector<std::string>& lines) {
  std::map<std::string, std::string> level_of;
  std::vector<std::string> changes;
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    const std::string pair = j.value("first_id", "") + "/" + j.value("second_id", "");
    const std::string level = j.value("level", "");
    if (level_of[pair] == level) continue;
    level_of[pair] = level;
    changes.push_back(pair);
    changes.back() += " " + level;
  }
  return changes;
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& i : items) text += (text.empty() ? "" : ", ") + i;
  return text;
}

/// Starts wellclear-monitor on this test's domain and a free port, and
/// waits until it serves.
std::unique_ptr<Subprocess> StartMonitor() {
  auto monitor = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_MONITOR_EXE, "--config",
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/monitor.textproto", "--domain", Domain(),
      "--http-port", "0"});
  EXPECT_TRUE(monitor->WaitForStderr("dashboard: http://127.0.0.1:", 20s)) << Logs(*monitor);
  return monitor;
}

/// `wellclear-topic echo conflict`, started and ready.
std::unique_ptr<Subprocess> StartConflictEcho() {
  auto echo = std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "--log-level", "debug", "echo", "conflict"});
  EXPECT_TRUE(echo->WaitForStderr("echo: reading", 10s)) << Logs(*echo);
  return echo;
}

/// Every line `echo` printed, after stopping it.
std::vector<std::string> StopAndCollect(Subprocess& echo) {
  std::vector<std::string> lines;
  while (auto line = echo.ReadLine(100ms)) lines.push_back(*line);
  echo.Signal(SIGINT);
  EXPECT_EQ(echo.Wait(10s), 0) << Logs(echo);
  while (auto line = echo.ReadLine(100ms)) lines.push_back(*line);
  return lines;
}

TEST(RecordReplayIntegration, ForcedConflictReplayedIntoAFreshMonitorGivesTheSameAlerts) {
  TempDir dir;
  const std::string file = dir.Path("conflict.wclog");
  const auto agent_config = [&](const std::string& id, const std::string& start,
                                const std::string& end) {
    std::string path = dir.Path(id + ".textproto");
    std::ofstream(path) << "id: \"" << id << "\"\nposition " << start << "\nroute " << end
                        << "\nmax_speed_mps: 3\ngain_l: 5\nsafety_radius_m: 5\n"
                        << "avoidance_radius_m: 7.5\navoidance_enabled: false\n";
    return path;
  };
  // Crossing at right angles through the origin at the same time, at 3 m/s.
  // On the way out each level ends when its condition fails for the hold
  // time, so a lower level shows only if its condition failed later than the
  // higher ones': CONFLICT fails at filtered distance 11 m, WARNING at true
  // distance 11 m (0.2 s later: ξ leads p), ADVISORY at filtered 13.5 m
  // (0.4 s after WARNING at 3 m/s, only 0.09 s at 6 m/s, where the two
  // monitors' 20 Hz cycles may order them differently).
  const std::string uav1 = agent_config("uav1", "{ x: -24 y: 0 }", "{ x: 24 y: 0 }");
  const std::string uav2 = agent_config("uav2", "{ x: 0 y: -24 }", "{ x: 0 y: 24 }");

  std::vector<std::string> original;
  {
    auto monitor = StartMonitor();
    auto recorder = StartRecorder(file, "vehicle_state,mission,track,truth,conflict");
    auto echo = StartConflictEcho();
    Subprocess a({WELLCLEAR_AGENT_EXE, "--config", uav1, "--domain", Domain()});
    Subprocess b({WELLCLEAR_AGENT_EXE, "--config", uav2, "--domain", Domain()});
    std::this_thread::sleep_for(20s);
    recorder->Signal(SIGINT);
    EXPECT_EQ(recorder->Wait(10s), 0) << Logs(*recorder);
    original = StopAndCollect(*echo);
    for (Subprocess* p : {&a, &b, monitor.get()}) p->Signal(SIGTERM);
    for (Subprocess* p : {&a, &b, monitor.get()}) EXPECT_EQ(p->Wait(10s), 0) << Logs(*p);
  }
  const std::vector<std::string> original_changes = LevelChanges(original);
  ASSERT_NE(std::find(original_changes.begin(), original_changes.end(), "uav1/uav2 CONFLICT"),
            original_changes.end())
      << Join(original_changes);
  ASSERT_EQ(original_changes.back(), "uav1/uav2 CLEAR") << Join(original_changes);

  // The recording holds the monitor's alerts too, in the same order.
  std::vector<std::string> recorded_alerts;
  for (const ConflictAlert& c : SamplesOf<ConflictAlert>(ReadRecording(file))) {
    recorded_alerts.push_back(bus::ToJson(c).dump());
  }
  EXPECT_EQ(LevelChanges(recorded_alerts), original_changes);

  // Replayed into a fresh monitor, inputs only (not the recorded alerts),
  // restamped so the monitor takes the states as fresh.
  auto monitor = StartMonitor();
  auto echo = StartConflictEcho();
  Subprocess replay({WELLCLEAR_REPLAY_EXE, file, "--topics", "vehicle_state,mission,track,truth",
                     "--restamp", "--domain", Domain(), "--wait-match", "10"});
  EXPECT_EQ(replay.Wait(60s), 0) << Logs(replay);
  const std::vector<std::string> replayed_changes = LevelChanges(StopAndCollect(*echo));
  monitor->Signal(SIGTERM);
  EXPECT_EQ(monitor->Wait(10s), 0) << Logs(*monitor);
  EXPECT_EQ(replayed_changes, original_changes)
      << "original: " << Join(original_changes) << "\nreplayed: " << Join(replayed_changes);
  std::cout << "alert sequence: " << Join(original_changes) << "\n";
}

}  // namespace
}  // namespace wellclear::integration
