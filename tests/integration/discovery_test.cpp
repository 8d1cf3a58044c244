// 30 participants in separate processes on one host, all on the loopback
// configuration: they all discover each other within 10 s (ParticipantIndex
// auto with MaxAutoParticipantIndex 120 makes room for them), list and echo
// see their ServiceStatus, and a killed one is dropped by all others once
// its 2 s participant lease runs out.

#include <algorithm>
#include <chrono>
#include <csignal>
#include <gtest/gtest.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "subprocess.hpp"

namespace wellclear::integration {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kPeers = 30;

// The bound. Sanitizer builds (the asan preset) run every process
// several times slower — on the 2-core development machine 30 of them need
// about 11 s — so there the bound is looser; the ci build checks 10 s.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::chrono::seconds kDiscoveryBound{30};
#else
constexpr std::chrono::seconds kDiscoveryBound{10};
#endif

std::string Domain() { return std::to_string(bus::testing::TestDomain()); }

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Reads each peer's lines until `done(line)` held once for every peer in
/// `which`, or the deadline; returns when each did, in s since `start` (-1 =
/// never).
template <typename Done>
std::vector<double> AwaitEach(std::vector<std::unique_ptr<Subprocess>>& peers,
                              const std::vector<int>& which, Clock::time_point start,
                              Clock::time_point deadline, Done done) {
  std::vector<double> at(peers.size(), -1.0);
  std::size_t remaining = which.size();
  while (remaining > 0 && Clock::now() < deadline) {
    for (int i : which) {
      if (at[static_cast<std::size_t>(i)] >= 0) continue;
      while (const auto line = peers[static_cast<std::size_t>(i)]->ReadLine(1ms)) {
        if (done(json::parse(*line))) {
          at[static_cast<std::size_t>(i)] = SecondsSince(start);
          --remaining;
          break;
        }
      }
    }
  }
  return at;
}

TEST(Discovery, ThirtyProcessesDiscoverEachOtherWithinTenSeconds) {
  // Given 30 processes started one after the other, each with a participant,
  // a ServiceStatus writer and a ServiceStatus reader
  const Clock::time_point start = Clock::now();
  std::vector<std::unique_ptr<Subprocess>> peers;
  peers.reserve(kPeers);
  for (int i = 0; i < kPeers; ++i) {
    peers.push_back(std::make_unique<Subprocess>(std::vector<std::string>{
        BUS_PEER_EXE, "--domain", Domain(), "--id", "peer-" + std::to_string(i), "--expect",
        std::to_string(kPeers), "--max-run", "90"}));
  }
  const double spawned_s = SecondsSince(start);
  std::vector<int> all(kPeers);
  for (int i = 0; i < kPeers; ++i) all[static_cast<std::size_t>(i)] = i;

  // When each reports that its writer and reader matched all 30 (itself too)
  const std::vector<double> discovered =
      AwaitEach(peers, all, start, start + kDiscoveryBound + 10s,
                [](const json& j) { return j["event"] == "discovered"; });

  // Then every one did, within 10 s of the first start
  const double last = *std::max_element(discovered.begin(), discovered.end());
  const double first = *std::min_element(discovered.begin(), discovered.end());
  std::cout << "spawned " << kPeers << " processes in " << spawned_s
            << " s; first discovered all at " << first << " s, last at " << last << " s\n";
  RecordProperty("all_discovered_s", std::to_string(last));
  for (int i = 0; i < kPeers; ++i) {
    EXPECT_GE(discovered[static_cast<std::size_t>(i)], 0.0)
        << "peer-" << i << " never matched all; stderr:\n"
        << peers[static_cast<std::size_t>(i)]->err();
  }
  ASSERT_GE(first, 0.0);
  EXPECT_LE(last, static_cast<double>(kDiscoveryBound.count()));

  // And list counts their 30 status writers and readers
  const Completed list =
      RunToCompletion({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "list", "--wait", "4"}, 20s);
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("wellclear/status         wellclear::ServiceStatus        30      30"),
            std::string::npos)
      << list.out;

  // And echo shows their status with the per-topic counters
  const Completed echo = RunToCompletion({WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "echo",
                                          "status", "--count", "1", "--timeout", "10"},
                                         20s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const json status = json::parse(echo.out);
  EXPECT_EQ(status["kind"], "bus_peer");
  EXPECT_EQ(status["state"], "RUNNING");
  bool has_matched = false;
  for (const json& c : status["counters"])
    has_matched = has_matched || c["name"] == "status.matched_writers";
  EXPECT_TRUE(has_matched) << status.dump();

  // When one is killed without a chance to say goodbye
  const Clock::time_point killed = Clock::now();
  peers[0]->Signal(SIGKILL);
  ASSERT_TRUE(peers[0]->Wait(5s).has_value());
  // Then all the others drop it when its 2 s participant lease expires
  std::vector<int> others(all.begin() + 1, all.end());
  const std::vector<double> dropped =
      AwaitEach(peers, others, killed, killed + 15s, [](const json& j) {
        return j["event"] == "changed" && j["writers"] == kPeers - 1 && j["readers"] == kPeers - 1;
      });
  double slowest = 0.0;
  for (int i : others) {
    EXPECT_GE(dropped[static_cast<std::size_t>(i)], 0.0) << "peer-" << i << " kept the dead peer";
    slowest = std::max(slowest, dropped[static_cast<std::size_t>(i)]);
  }
  std::cout << "a SIGKILLed peer was dropped by all " << kPeers - 1 << " others within " << slowest
            << " s\n";
  EXPECT_GE(slowest, 1.0);  // not before its lease could expire
  EXPECT_LE(slowest, 8.0);

  // And SIGTERM stops each remaining one cleanly
  for (int i : others) peers[static_cast<std::size_t>(i)]->Signal(SIGTERM);
  for (int i : others) {
    EXPECT_EQ(peers[static_cast<std::size_t>(i)]->Wait(10s), 0)
        << "peer-" << i << ": " << peers[static_cast<std::size_t>(i)]->err();
  }
}

}  // namespace
}  // namespace wellclear::integration
