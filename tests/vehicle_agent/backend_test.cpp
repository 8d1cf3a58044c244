// SimulatedBackend: the model of DESIGN.md §4 on wall-clock time.
#include "backend.hpp"

#include <gtest/gtest.h>

namespace wellclear::agent {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;  // an epoch time, ns

TEST(SimulatedBackend, HoldsTheCommandAndIntegratesExactly) {
  SimulatedBackend b({Vec2::Zero(), Vec2::Zero()}, 5.0, kT0);
  b.Command(Vec2(6.0, 0.0), kT0);
  const avoidance::Kinematics after = b.Read(kT0 + 2 * kNsPerSecond).value();
  const avoidance::Kinematics expected =
      avoidance::StepExact({Vec2::Zero(), Vec2::Zero()}, Vec2(6.0, 0.0), 5.0, 2.0);
  EXPECT_NEAR((after.position - expected.position).norm(), 0.0, 1e-9);
  EXPECT_NEAR((after.velocity - expected.velocity).norm(), 0.0, 1e-9);
  // Time running backwards changes nothing.
  EXPECT_EQ(b.Read(kT0).value().position, after.position);
}

}  // namespace
}  // namespace wellclear::agent
