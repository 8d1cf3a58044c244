#include "wellclear/core/checks.hpp"

#include "wellclear/core/format.hpp"

namespace wellclear {

Issue MakeIssue(std::string_view field, double value, std::string_view why) {
  Issue issue{std::string(field), FormatNumber(value), {}};
  issue.message = issue.field + " = " + issue.value + ": " + std::string(why);
  return issue;
}

std::optional<Issue> CheckAbove(std::string_view field, double value, double bound,
                                std::string_view why) {
  if (IsAbove(value, bound)) return std::nullopt;
  if (!why.empty()) return MakeIssue(field, value, why);
  return MakeIssue(field, value, "must be > " + FormatNumber(bound));
}

std::optional<Issue> CheckRange(std::string_view field, double value, double lo, double hi,
                                std::string_view why, bool lo_open) {
  if (IsInRange(value, lo, hi, lo_open)) return std::nullopt;
  if (!why.empty()) return MakeIssue(field, value, why);
  return MakeIssue(field, value,
                   "must be in " + std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
                       FormatNumber(hi) + "]");
}

}  // namespace wellclear
