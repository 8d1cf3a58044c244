#pragma once

/// One vocabulary for checking numbers that come from outside (config files,
/// scenarios, law parameters, received samples): one Issue type and one
/// definition per check. Every check rejects NaN and ±∞, so "positive" means
/// the same everywhere: finite and > 0.
///
/// Each check returns the Issue when the value fails, nothing when it passes.
/// The pass path is inline and allocates nothing (the bus checks every
/// received sample); `why` is the reason text of the message, with a default
/// per check, for callers whose wording users already know.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace wellclear {

/// One problem of one input value.
struct Issue {
  std::string field;    ///< the field's name or path, e.g. "gain_l", "position.x"
  std::string value;    ///< the value as messages show it (FormatNumber), e.g. "nan"
  std::string message;  ///< "field = value: why", e.g. "gain_l = 0: must be > 0"

  bool operator==(const Issue&) const = default;
};

/// The Issue "field = value: why" (value written by FormatNumber).
Issue MakeIssue(std::string_view field, double value, std::string_view why);

/// The predicates behind the checks, for code that needs only the answer.
inline bool IsFinite(double value) { return std::isfinite(value); }
inline bool IsPositive(double value) { return value > 0.0 && std::isfinite(value); }
inline bool IsNonNegative(double value) { return value >= 0.0 && std::isfinite(value); }
/// Finite and above `bound` (strictly).
inline bool IsAbove(double value, double bound) { return value > bound && std::isfinite(value); }
/// Finite and in [lo, hi]; with `lo_open`, in (lo, hi].
inline bool IsInRange(double value, double lo, double hi, bool lo_open = false) {
  return (lo_open ? value > lo : value >= lo) && value <= hi && std::isfinite(value);
}

inline std::optional<Issue> CheckFinite(std::string_view field, double value,
                                        std::string_view why = "must be finite") {
  if (IsFinite(value)) return std::nullopt;
  return MakeIssue(field, value, why);
}

inline std::optional<Issue> CheckPositive(std::string_view field, double value,
                                          std::string_view why = "must be > 0") {
  if (IsPositive(value)) return std::nullopt;
  return MakeIssue(field, value, why);
}

inline std::optional<Issue> CheckNonNegative(std::string_view field, double value,
                                             std::string_view why = "must be >= 0") {
  if (IsNonNegative(value)) return std::nullopt;
  return MakeIssue(field, value, why);
}

/// A required text (an id, a host name): "field: why" when it is empty.
inline std::optional<Issue> CheckNotEmpty(std::string_view field, std::string_view text,
                                          std::string_view why = "must not be empty") {
  if (!text.empty()) return std::nullopt;
  return Issue{std::string(field), {}, std::string(field) + ": " + std::string(why)};
}

/// Finite and > bound; the default reason is "must be > BOUND".
std::optional<Issue> CheckAbove(std::string_view field, double value, double bound,
                                std::string_view why = {});

/// Finite and in [lo, hi] ((lo, hi] with `lo_open`); the default reason is
/// "must be in [LO, HI]".
std::optional<Issue> CheckRange(std::string_view field, double value, double lo, double hi,
                                std::string_view why = {}, bool lo_open = false);

}  // namespace wellclear
