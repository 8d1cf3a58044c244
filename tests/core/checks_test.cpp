// The one validation vocabulary: what each check accepts, and the Issue it
// returns. Infinity and NaN fail every check.

#include "wellclear/core/checks.hpp"

#include <gtest/gtest.h>
#include <limits>

namespace wellclear {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Checks, AnIssueNamesTheFieldAndTheValue) {
  // Given a value that fails
  const std::optional<Issue> issue = CheckPositive("gain_l", 0.0);
  // Then the issue carries the field, the value as text and the message
  ASSERT_TRUE(issue.has_value());
  EXPECT_EQ(issue->field, "gain_l");
  EXPECT_EQ(issue->value, "0");
  EXPECT_EQ(issue->message, "gain_l = 0: must be > 0");
}

TEST(Checks, TheReasonTextCanBeTheCallersOwn) {
  EXPECT_EQ(CheckPositive("radius_m", -1.5, "missing or not > 0")->message,
            "radius_m = -1.5: missing or not > 0");
  EXPECT_EQ(CheckNonNegative("q", -1.0, "must be ≥ 0")->message, "q = -1: must be ≥ 0");
}

TEST(Checks, PositiveIsFiniteAndAboveZero) {
  EXPECT_FALSE(CheckPositive("x", 1e-300).has_value());
  EXPECT_FALSE(CheckPositive("x", 7.5).has_value());
  EXPECT_TRUE(CheckPositive("x", 0.0).has_value());
  EXPECT_TRUE(CheckPositive("x", -0.0).has_value());
  EXPECT_TRUE(CheckPositive("x", -3.0).has_value());
  EXPECT_TRUE(CheckPositive("x", kInf).has_value());
  EXPECT_TRUE(CheckPositive("x", kNan).has_value());
  EXPECT_EQ(CheckPositive("x", kInf)->message, "x = inf: must be > 0");
}

TEST(Checks, NonNegativeIsFiniteAndAtLeastZero) {
  EXPECT_FALSE(CheckNonNegative("x", 0.0).has_value());
  EXPECT_FALSE(CheckNonNegative("x", 2.0).has_value());
  EXPECT_TRUE(CheckNonNegative("x", -1e-12).has_value());
  EXPECT_TRUE(CheckNonNegative("x", kInf).has_value());
  EXPECT_TRUE(CheckNonNegative("x", kNan).has_value());
  EXPECT_EQ(CheckNonNegative("x", -2.0)->message, "x = -2: must be >= 0");
}

TEST(Checks, FiniteRejectsOnlyNanAndInfinity) {
  EXPECT_FALSE(CheckFinite("x", -1e300).has_value());
  EXPECT_TRUE(CheckFinite("x", -kInf).has_value());
  EXPECT_EQ(CheckFinite("x", kNan, "not a finite number")->message, "x = nan: not a finite number");
}

TEST(Checks, AboveIsStrictAndFinite) {
  EXPECT_FALSE(CheckAbove("gamma", 1.2, 1.0).has_value());
  EXPECT_TRUE(CheckAbove("gamma", 1.0, 1.0).has_value());
  EXPECT_TRUE(CheckAbove("gamma", kInf, 1.0).has_value());
  EXPECT_EQ(CheckAbove("gamma", 0.9, 1.0)->message, "gamma = 0.9: must be > 1");
}

TEST(Checks, RangeIsClosedUnlessTheLowEndIsOpen) {
  EXPECT_FALSE(CheckRange("p", 0.0, 0.0, 1.0).has_value());
  EXPECT_FALSE(CheckRange("p", 1.0, 0.0, 1.0).has_value());
  EXPECT_TRUE(CheckRange("p", 1.5, 0.0, 1.0).has_value());
  EXPECT_TRUE(CheckRange("p", kNan, 0.0, 1.0).has_value());
  EXPECT_TRUE(CheckRange("p", kInf, 0.0, kInf).has_value());
  EXPECT_EQ(CheckRange("p", 1.5, 0.0, 1.0)->message, "p = 1.5: must be in [0, 1]");
  // (lo, hi]
  EXPECT_TRUE(CheckRange("e", 0.0, 0.0, 2.0, {}, true).has_value());
  EXPECT_FALSE(CheckRange("e", 2.0, 0.0, 2.0, {}, true).has_value());
  EXPECT_EQ(CheckRange("e", 3.0, 0.0, 2.0, {}, true)->message, "e = 3: must be in (0, 2]");
}

TEST(Checks, NotEmptyNamesTheMissingField) {
  EXPECT_FALSE(CheckNotEmpty("service_id", "monitor").has_value());
  EXPECT_EQ(CheckNotEmpty("service_id", "")->message, "service_id: must not be empty");
  EXPECT_EQ(CheckNotEmpty("host", "", "missing")->message, "host: missing");
}

}  // namespace
}  // namespace wellclear
