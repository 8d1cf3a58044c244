// wellclear-topic as real processes on the loopback configuration: what one
// process publishes another echoes, field for field, for every topic; a
// mission reaches a reader that starts after it was published (transient
// local); a rejected sample never reaches echo; list counts writers and
// readers; bad input exits 2 with one message naming the field.
//
// Every process runs on this binary's own domain (WELLCLEAR_TEST_DOMAIN), so
// nothing else on the host sees these samples or disturbs these counts.

#include <chrono>
#include <csignal>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../bus/test_messages.hpp"
#include "subprocess.hpp"

#include "wellclear/bus/json.hpp"
#include "wellclear/bus/topics.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::integration {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

/// wellclear-topic on this test's domain with `args` after the domain.
std::vector<std::string> Tool(std::vector<std::string> args) {
  std::vector<std::string> argv = {WELLCLEAR_TOPIC_EXE, "--domain",
                                   std::to_string(bus::testing::TestDomain())};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

/// Publishes `sample` on `topic` in one process and echoes it in another;
/// returns the echoed line.
std::string PubToEcho(const std::string& topic, const std::string& sample) {
  Subprocess echo(Tool({"echo", topic, "--count", "1", "--timeout", "20"}));
  // Repeated, so that best-effort topics deliver once discovery completed.
  Subprocess pub(Tool({"pub", topic, "--json", sample, "--rate", "20", "--count", "300"}));
  const std::optional<std::string> line = echo.ReadLine(20s);
  EXPECT_TRUE(line.has_value()) << "echo printed nothing; stderr:\n"
                                << echo.err() << "\npub stderr:\n"
                                << pub.err();
  EXPECT_EQ(echo.Wait(5s), 0) << echo.err();
  // SIGTERM stops pub cleanly, with exit code 0.
  pub.Signal(SIGTERM);
  EXPECT_EQ(pub.Wait(5s), 0) << pub.err();
  return line.value_or("");
}

template <typename T>
class PubEcho : public ::testing::Test {};

TYPED_TEST_SUITE(PubEcho, bus::testing::AllTopicTypes);

TYPED_TEST(PubEcho, EchoPrintsEveryFieldThatPubSent) {
  // Given a sample with every field set, as JSON
  const std::string sample = bus::ToJson(bus::testing::Full<TypeParam>()).dump();
  // When one process publishes it and another echoes the topic
  const std::string line = PubToEcho(std::string(bus::TopicTraits<TypeParam>::kShortName), sample);
  // Then echo printed exactly that sample, fields in IDL order
  EXPECT_EQ(line, sample);
}

TEST(Pub, AbsentOrZeroStampMeansNowAtEachPublication) {
  const StampNs before = WallClockNowNs();
  const std::string line = PubToEcho("truth", R"({"object_id": "bird-1", "radius_m": 1.5})");
  const StampNs after = WallClockNowNs();
  const json j = json::parse(line);
  EXPECT_EQ(j["object_id"], "bird-1");
  EXPECT_GE(j["stamp_ns"].get<StampNs>(), before);
  EXPECT_LE(j["stamp_ns"].get<StampNs>(), after);
}

TEST(TransientLocal, AMissionPublishedBeforeItsReaderStartsIsReceived) {
  // Given a mission published while nobody reads it, its writer kept alive
  const std::string mission =
      R"({"vehicle_id": "late-uav", "stamp_ns": 5, "waypoints": [{"x": 10, "y": 20}], "revision": 3})";
  Subprocess pub(
      Tool({"pub", "mission", "--json", mission, "--wait-match", "0", "--linger", "30"}));
  ASSERT_TRUE(pub.WaitForStderr("keeping the writer", 15s)) << pub.err();
  // When a reader starts afterwards
  Subprocess echo(Tool({"echo", "mission", "--count", "1", "--timeout", "15"}));
  const std::optional<std::string> line = echo.ReadLine(15s);
  // Then it receives the mission
  ASSERT_TRUE(line.has_value()) << echo.err();
  const json j = json::parse(*line);
  EXPECT_EQ(j["vehicle_id"], "late-uav");
  EXPECT_EQ(j["revision"], 3);
  EXPECT_EQ(j["waypoints"], json::parse(R"([{"x": 10.0, "y": 20.0}])"));
  EXPECT_EQ(echo.Wait(5s), 0);
  pub.Signal(SIGINT);
  EXPECT_EQ(pub.Wait(5s), 0) << pub.err();
}

TEST(Validation, ARejectedSampleNeverReachesEcho) {
  Subprocess echo(Tool({"echo", "vehicle_state", "--count", "1", "--timeout", "30"}));
  // Given a NaN position published for 1.5 s while echo listens
  const Completed bad =
      RunToCompletion(Tool({"pub", "vehicle_state", "--allow-invalid", "--wait-match", "10",
                            "--rate", "20", "--count", "30", "--json",
                            R"({"vehicle_id": "bad", "position": {"x": "nan", "y": 0}})"}),
                      20s);
  ASSERT_EQ(bad.exit_code, 0) << bad.err;
  // Then echo rejected it (and logged why on stderr) and printed nothing
  EXPECT_TRUE(echo.WaitForStderr("rejected a sample (non_finite): position.x = nan", 5s))
      << echo.err();
  EXPECT_EQ(echo.out(), "");
  // And a valid sample published after it is the first thing echo prints
  Subprocess good(Tool({"pub", "vehicle_state", "--rate", "20", "--count", "300", "--json",
                        R"({"vehicle_id": "good", "position": {"x": 1, "y": 2}})"}));
  const std::optional<std::string> line = echo.ReadLine(20s);
  ASSERT_TRUE(line.has_value()) << echo.err();
  EXPECT_EQ(json::parse(*line)["vehicle_id"], "good");
  EXPECT_EQ(echo.Wait(5s), 0);
}

TEST(Echo, ExitsZeroAtTheTimeoutWhenNothingArrives) {
  const auto start = std::chrono::steady_clock::now();
  const Completed c = RunToCompletion(Tool({"echo", "conflict", "--timeout", "1"}), 15s);
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "");
  EXPECT_GE(took, 1s);
  EXPECT_LT(took, 10s);
}

/// The WRITERS and READERS columns of `topic` in list's table.
std::pair<int, int> Counts(const std::string& table, const std::string& topic) {
  std::istringstream lines(table);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string name;
    std::string type;
    int writers = -1;
    int readers = -1;
    if (words >> name >> type >> writers >> readers && name == topic) return {writers, readers};
  }
  return {-1, -1};
}

TEST(List, CountsTheWritersAndReadersOfEachTopic) {
  // Given one echo (a reader) and one pub (a writer) of wellclear/track
  Subprocess echo(Tool({"echo", "track", "--timeout", "30"}));
  Subprocess pub(Tool({"pub", "track", "--rate", "5", "--count", "0", "--json",
                       R"({"track_id": "t-1", "radius_m": 10})"}));
  ASSERT_TRUE(echo.ReadLine(15s).has_value()) << echo.err();  // they discovered each other
  // When list runs
  const Completed list = RunToCompletion(Tool({"list", "--wait", "3"}), 15s);
  ASSERT_EQ(list.exit_code, 0) << list.err;
  // Then it shows every topic, and exactly those two endpoints
  EXPECT_EQ(Counts(list.out, "wellclear/track"), std::make_pair(1, 1)) << list.out;
  EXPECT_EQ(Counts(list.out, "wellclear/mission"), std::make_pair(0, 0)) << list.out;
  bus::ForEachTopic([&](auto tag) {
    const std::string name = bus::TopicTraits<typename decltype(tag)::type>::kName;
    EXPECT_NE(Counts(list.out, name).first, -1) << name << " missing:\n" << list.out;
  });
  EXPECT_NE(list.out.find("wellclear::Track"), std::string::npos) << list.out;
}

// --- errors ---------------------------------------------------------------------

struct BadPub {
  std::vector<std::string> args;
  std::string message;  // expected on stderr
};

class PubRejectsBadInput : public ::testing::TestWithParam<BadPub> {};

TEST_P(PubRejectsBadInput, WithExitCode2AndOneMessageNamingTheProblem) {
  std::vector<std::string> args = {"pub"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const Completed c = RunToCompletion(Tool(args), 15s);
  EXPECT_EQ(c.exit_code, 2) << c.err;
  EXPECT_NE(c.err.find(GetParam().message), std::string::npos) << c.err;
  EXPECT_EQ(c.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PubRejectsBadInput,
    ::testing::Values(
        BadPub{{"mission", "--json", R"({"vehicle_id": "a", "waypoint": []})"},
               "mission: unknown field 'waypoint' (fields: vehicle_id, stamp_ns, waypoints, "
               "speed_limit_mps, revision)"},
        BadPub{{"mission", "--json", R"({"vehicle_id": "a", "speed_limit_mps": "fast"})"},
               "mission.speed_limit_mps: expected a number, got \"fast\""},
        BadPub{{"track", "--json", R"({"track_id": "t", "position": {"x": 1, "y": "2"}})"},
               "track.position.y: expected a number, got \"2\""},
        BadPub{{"mission", "--json", "{vehicle_id: a}"}, "--json is not valid JSON"},
        BadPub{{"vehicle_state", "--json", R"({"vehicle_id": "a", "velocity": {"x": 500}})"},
               "vehicle_state.velocity = (500, 0): speed 500 m/s, more than 400 m/s "
               "(speed_out_of_range"},
        BadPub{{"plot", "--json", R"({"position": {"x": 1}})"},
               "plot.sensor_id is empty (empty_id"},
        BadPub{{"missions", "--json", "{}"}, "missions not in"},
        BadPub{{"mission"}, "--json is required"}));

}  // namespace
}  // namespace wellclear::integration
