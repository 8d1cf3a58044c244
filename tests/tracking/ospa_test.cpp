// OSPA (Schuhmacher et al. 2008) on sets whose value is known by hand.
#include "wellclear/tracking/ospa.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace wellclear::tracking {
namespace {

TEST(Ospa, EmptySetsAreZeroAndOneEmptySetIsTheCutoff) {
  const std::vector<Vec2> none;
  const std::vector<Vec2> two = {Vec2(0, 0), Vec2(5, 5)};
  EXPECT_EQ(Ospa(none, none, 10.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(Ospa(none, two, 10.0, 2.0), 10.0);
  EXPECT_DOUBLE_EQ(Ospa(two, none, 10.0, 1.0), 10.0);
}

// X = {(0,0)}, Y = {(3,0), (100,0)}, c = 10: (0,0) pairs with (3,0), the far
// one is a cardinality error costing c. p = 2: √((3² + 10²)/2) = √54.5;
// p = 1: (3 + 10)/2 = 6.5. Symmetric in its arguments.
TEST(Ospa, MatchesTheHandComputation) {
  const std::vector<Vec2> x = {Vec2(0, 0)};
  const std::vector<Vec2> y = {Vec2(100, 0), Vec2(3, 0)};
  EXPECT_NEAR(Ospa(x, y, 10.0, 2.0), std::sqrt(54.5), 1e-12);
  EXPECT_NEAR(Ospa(y, x, 10.0, 2.0), std::sqrt(54.5), 1e-12);
  EXPECT_NEAR(Ospa(x, y, 10.0, 1.0), 6.5, 1e-12);
}

// Equal cardinality: the optimal pairing, not the order given.
TEST(Ospa, UsesTheOptimalPairing) {
  const std::vector<Vec2> x = {Vec2(0, 0), Vec2(10, 0)};
  const std::vector<Vec2> y = {Vec2(11, 0), Vec2(1, 0)};
  EXPECT_NEAR(Ospa(x, y, 100.0, 2.0), 1.0, 1e-12);
  const std::vector<Vec2> far = {Vec2(500, 0), Vec2(1, 0)};
  EXPECT_NEAR(Ospa(x, far, 5.0, 1.0), (1.0 + 5.0) / 2.0, 1e-12);  // cut off at c
}

TEST(Ospa, BadParametersAreABrokenPrecondition) {
  const std::vector<Vec2> x = {Vec2(0, 0)};
  EXPECT_THROW(Ospa(x, x, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(Ospa(x, x, 10.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace wellclear::tracking
