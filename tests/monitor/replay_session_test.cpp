// The browser replay's session without a browser or DDS: a recording
// written here (uav1 along x at 10 m/s, sampled every 100 ms; a track 3 m
// off its path; one recorded alert from 2 s to 4 s), then seeks, the
// recorded and the recomputed alerts, play at a speed, the end, and the
// /api/replay control's parameters.
#include "replay_session.hpp"

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.hpp"

#include "wellclear/record/log_file.hpp"

namespace wellclear::conflict_monitor {
namespace {

using integration::TempDir;
constexpr StampNs kStart = 1'800'000'000'000'000'000;
constexpr StampNs kSecond = 1'000'000'000;

std::string WriteRecording(const TempDir& dir) {
  const std::string path = dir.Path("replay.wcr");
  Result<record::LogWriter> w = record::LogWriter::Create(path, {});
  EXPECT_TRUE(w) << w.error().message;
  Mission mission;
  mission.vehicle_id = "uav1";
  mission.waypoints = {Vec2(100, 0)};
  (void)w.value().Append({"wellclear/mission", kStart, mission});
  for (int i = 0; i <= 100; ++i) {  // 10 s
    const StampNs t = kStart + i * kSecond / 10;
    VehicleState v;
    v.vehicle_id = "uav1";
    v.stamp_ns = t;
    v.position = Vec2(i, 0);  // 10 m/s
    v.velocity = Vec2(10, 0);
    v.mode = VehicleMode::kEnRoute;
    v.max_speed_mps = 10;
    v.gain_l = 1;
    v.safety_radius_m = 5;
    v.avoidance_radius_m = 15;
    (void)w.value().Append({"wellclear/vehicle_state", t, v});
    Track track;
    track.track_id = "T1";
    track.stamp_ns = t;
    track.position = Vec2(50, 3);
    track.radius_m = 1;
    track.status = TrackStatus::kConfirmed;
    track.quality = 1;
    (void)w.value().Append({"wellclear/track", t, track});
    if (i >= 20 && i <= 40 && i % 10 == 0) {  // as recorded: 2 s to 4 s
      ConflictAlert a;
      a.first_id = "T1";
      a.second_id = "uav1";
      a.level = i == 40 ? AlertLevel::kClear : AlertLevel::kWarning;
      a.distance_m = 50.0 - i;
      a.since_ns = kStart + 2 * kSecond;
      a.stamp_ns = t;
      (void)w.value().Append({"wellclear/conflict", t, a});
    }
  }
  EXPECT_TRUE(w.value().Flush());
  return path;
}

struct Fixture {
  TempDir dir{"replay_session_test"};
  MonitorOptions options;
  spdlog::logger log{"replay", std::make_shared<spdlog::sinks::null_sink_mt>()};
  std::unique_ptr<ReplaySession> session;
  DashboardState dashboard{10};

  Fixture() {
    Result<std::unique_ptr<ReplaySession>> s =
        ReplaySession::Open(options, WriteRecording(dir), log);
    EXPECT_TRUE(s) << s.error().message;
    if (s) session = std::move(s).value();
  }
  nlohmann::json Snapshot(std::int64_t elapsed_ns = 0) {
    EXPECT_TRUE(session->Tick(elapsed_ns, dashboard));
    return nlohmann::json::parse(dashboard.Snapshot());
  }
  ReplayState Seek(StampNs t, std::optional<bool> recomputed = std::nullopt) {
    ReplayControl c;
    c.play = false;
    c.seek_ns = t;
    c.recomputed = recomputed;
    Result<ReplayState> s = session->Apply(c);
    EXPECT_TRUE(s) << s.error().message;
    return s ? s.value() : ReplayState{};
  }
};

double X(const nlohmann::json& snapshot, const std::string& id) {
  for (const nlohmann::json& v : snapshot["vehicles"]) {
    if (v["vehicle_id"] == id) return v["position"]["x"].get<double>();
  }
  return -1.0;
}

TEST(ReplaySession, TheSpanAndTheFirstInstant) {
  Fixture f;
  ASSERT_TRUE(f.session);
  const ReplayState s = f.session->state();
  EXPECT_EQ(s.start_ns, kStart);
  EXPECT_EQ(s.end_ns, kStart + 10 * kSecond);
  EXPECT_EQ(s.entries, 1U + 101U * 2U + 3U);
  EXPECT_EQ(s.position_ns, kStart);
  EXPECT_TRUE(s.playing);
  const nlohmann::json snap = f.Snapshot();
  EXPECT_EQ(X(snap, "uav1"), 0.0);
  EXPECT_EQ(snap["missions"].size(), 1U);
  EXPECT_EQ(snap["replay"]["position_ns"], kStart);
}

TEST(ReplaySession, ASeekShowsWhatWasRecordedByThen) {
  Fixture f;
  ASSERT_TRUE(f.session);
  f.Seek(kStart + 3 * kSecond + kSecond / 20);  // 3.05 s: the sample of 3.0 s
  nlohmann::json snap = f.Snapshot();
  EXPECT_EQ(X(snap, "uav1"), 30.0);
  ASSERT_EQ(snap["alerts"].size(), 1U);  // the recorded WARNING of 2 s and 3 s
  EXPECT_EQ(snap["alerts"][0]["level"], "WARNING");
  EXPECT_EQ(snap["alerts"][0]["begin_ns"], kStart + 2 * kSecond);
  EXPECT_EQ(snap["missions"].size(), 1U);  // published once, at the start
  // Backwards, then past the CLEAR: the alert is over, in the recent list.
  f.Seek(kStart + kSecond);
  EXPECT_EQ(X(f.Snapshot(), "uav1"), 10.0);
  EXPECT_TRUE(f.Snapshot()["alerts"].empty());
  f.Seek(kStart + 5 * kSecond);
  snap = f.Snapshot();
  EXPECT_EQ(X(snap, "uav1"), 50.0);
  EXPECT_TRUE(snap["alerts"].empty());
  ASSERT_EQ(snap["recent"].size(), 1U);  // the warm-up (2 + 1 + 1 s) held its BEGIN
  EXPECT_EQ(snap["recent"][0]["worst_level"], "WARNING");
  EXPECT_EQ(snap["recent"][0]["end_ns"], kStart + 4 * kSecond);
  // Recomputed: the monitor's own evaluation has the pair (3 m from the
  // track now).
  f.Seek(kStart + 5 * kSecond, true);
  snap = f.Snapshot();
  ASSERT_FALSE(snap["alerts"].empty());
  EXPECT_EQ(snap["alerts"][0]["second_id"], "uav1");
  EXPECT_EQ(snap["replay"]["alerts"], "recomputed");
}

TEST(ReplaySession, PlaysAtItsSpeedAndStopsAtTheEnd) {
  Fixture f;
  ASSERT_TRUE(f.session);
  ReplayControl c;
  c.speed = 4.0;
  ASSERT_TRUE(f.session->Apply(c));
  const nlohmann::json snap = f.Snapshot(kSecond / 2);  // 0.5 s of wall time × 4
  EXPECT_EQ(snap["replay"]["position_ns"], kStart + 2 * kSecond);
  EXPECT_EQ(X(snap, "uav1"), 20.0);
  (void)f.Snapshot(10 * kSecond);
  const ReplayState end = f.session->state();
  EXPECT_EQ(end.position_ns, end.end_ns);
  EXPECT_FALSE(end.playing);
  // Play at the end: from the start again.
  ReplayControl play;
  play.play = true;
  ASSERT_TRUE(f.session->Apply(play));
  EXPECT_EQ(f.session->state().position_ns, kStart);
  // A seek is clamped to the recording.
  EXPECT_EQ(f.Seek(kStart + 99 * kSecond).position_ns, kStart + 10 * kSecond);
}

TEST(ReplaySession, AFileThatIsNotARecordingIsAnError) {
  const TempDir dir("replay_session_test");
  const std::string path = dir.File("x.wcr", "not a recording").string();
  MonitorOptions options;
  spdlog::logger log{"replay", std::make_shared<spdlog::sinks::null_sink_mt>()};
  const Result<std::unique_ptr<ReplaySession>> s = ReplaySession::Open(options, path, log);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("x.wcr"), std::string::npos) << s.error().message;
}

TEST(ReplayControl, ParametersAreValidatedByName) {
  const Result<ReplayControl> c = ParseReplayControl(
      {{"play", "0"}, {"speed", "0.25"}, {"seek", "123"}, {"alerts", "recomputed"}});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c.value().play, false);
  EXPECT_EQ(c.value().speed, 0.25);
  EXPECT_EQ(c.value().seek_ns, 123);
  EXPECT_EQ(c.value().recomputed, true);
  const std::vector<std::pair<web::QueryParams, std::string>> bad = {
      {{{"play", "yes"}}, "play: "},  {{{"speed", "0.2"}}, "speed: "},
      {{{"speed", "21"}}, "speed: "}, {{{"speed", "fast"}}, "speed: "},
      {{{"seek", "-1"}}, "seek: "},   {{{"alerts", "both"}}, "alerts: "},
      {{{"rate", "2"}}, "'rate'"},    {{{"play", "1"}, {"play", "0"}}, "play: given more"},
  };
  for (const auto& [params, expected] : bad) {
    const Result<ReplayControl> r = ParseReplayControl(params);
    ASSERT_FALSE(r) << expected;
    EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace wellclear::conflict_monitor
