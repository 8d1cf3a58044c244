// The one period/overrun policy, driven with explicit instants (no clock).
#include "wellclear/service/schedule.hpp"

#include <gtest/gtest.h>
#include <stdexcept>

namespace wellclear::service {
namespace {

TEST(Schedule, OnTimeCyclesKeepThePhase) {
  // Given a 100 ns period starting at 1000
  Schedule s(100, 1000);
  EXPECT_FALSE(s.Due(999));
  EXPECT_TRUE(s.Due(1000));
  // When each cycle runs a little late, within its period
  s.Advance(1030);
  // Then the next is still on the grid
  EXPECT_EQ(s.next(), 1100);
  EXPECT_FALSE(s.Due(1099));
  s.Advance(1199);
  EXPECT_EQ(s.next(), 1200);
}

TEST(Schedule, AnOverrunSkipsTheMissedCyclesInsteadOfBursting) {
  Schedule s(100, 1000);
  // When the cycle due at 1000 finishes at 1350 (three periods missed)
  s.Advance(1350);
  // Then the next is one period after that, not 1100, 1200, 1300 at once
  EXPECT_EQ(s.next(), 1450);
  EXPECT_FALSE(s.Due(1449));
  EXPECT_TRUE(s.Due(1450));
}

TEST(Schedule, ACycleThatEndsExactlyOnTheNextInstantKeepsIt) {
  Schedule s(100, 0);
  s.Advance(100);
  EXPECT_EQ(s.next(), 100);
  EXPECT_TRUE(s.Due(100));
}

TEST(Schedule, RejectsANonPositivePeriod) {
  EXPECT_THROW(Schedule(0, 0), std::invalid_argument);
  EXPECT_THROW(Schedule(-5, 0), std::invalid_argument);
}

TEST(Schedule, PeriodOfARateRoundsToTheNanosecond) {
  EXPECT_EQ(PeriodNs(4.0), 250'000'000);
  EXPECT_EQ(PeriodNs(3.0), 333'333'333);
}

}  // namespace
}  // namespace wellclear::service
