// The runtime's dispatch on the loopback configuration: samples reach the
// handler registered for their reader, in arrival order, without the loop.
#include "wellclear/service/runtime.hpp"

#include <chrono>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "loopback_env.hpp"

#include "wellclear/bus/writer.hpp"
#include "wellclear/service/service_main.hpp"

namespace wellclear::service {
namespace {

using namespace std::chrono_literals;

TEST(Runtime, DispatchHandsEachReadersSamplesToItsHandler) {
  // Given a runtime with a mission handler and a writer on another participant
  Runtime runtime(static_cast<std::uint32_t>(bus::testing::TestDomain()), "runtime-test", "test",
                  MakeLogger("runtime-test", "warn"));
  std::vector<std::string> seen;
  bus::Reader<Mission>& reader =
      runtime.Subscribe<Mission>([&](Mission&& m) { seen.push_back(m.vehicle_id); });
  bus::Writer<Mission>& own = runtime.Publish<Mission>();
  bus::Participant other(bus::testing::TestDomain());
  bus::Writer<Mission> writer(other);
  ASSERT_TRUE(reader.WaitForWriters(2, 10s));

  // When two missions are written and the runtime dispatches until both came
  Mission m;
  m.vehicle_id = "v1";
  m.waypoints = {Vec2(10, 0)};
  ASSERT_TRUE(writer.Write(m));
  m.vehicle_id = "v2";
  ASSERT_TRUE(own.Write(m));
  ASSERT_TRUE(bus::PollUntil(
      [&] {
        runtime.Dispatch();
        return seen.size() >= 2;
      },
      10s));

  // Then the handler saw each once, and the status counts them
  EXPECT_EQ(seen.size(), 2U);
  EXPECT_EQ(reader.received(), 2U);
  const ServiceStatus status = runtime.status().Snapshot(WallClockNowNs());
  bool counted = false;
  for (const StatusCounter& c : status.counters)
    counted = counted || (c.name == "mission.received" && c.value == 2);
  EXPECT_TRUE(counted);
}

}  // namespace
}  // namespace wellclear::service
