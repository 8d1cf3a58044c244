#include "wellclear/core/result.hpp"

#include <gtest/gtest.h>
#include <string>
#include <variant>

namespace wellclear {
namespace {

Result<int> ParsePositive(int x) {
  if (x <= 0) return Error{"x = " + std::to_string(x) + ": must be > 0"};
  return x;
}

TEST(Result, CarriesTheValueWhenOk) {
  const Result<int> r = ParsePositive(3);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), 3);
}

TEST(Result, CarriesTheMessageWhenNot) {
  const Result<int> r = ParsePositive(-2);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "x = -2: must be > 0");
  EXPECT_THROW((void)r.value(), std::bad_variant_access);
}

TEST(Result, VoidResultDefaultsToOk) {
  Result<void> ok;
  EXPECT_TRUE(ok.ok());
  Result<void> bad = Error{"nope"};
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "nope");
}

}  // namespace
}  // namespace wellclear
