#include "wellclear/feeds/capture.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace wellclear::feeds {

Result<std::optional<CaptureLine>> ParseCaptureLine(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos || text[first] == '#') return std::optional<CaptureLine>{};
  const std::size_t space = text.find(' ');
  const std::string_view stamp = text.substr(0, space);
  auto bad = [&](const char* why) {
    return Error{"receive time '" + std::string(stamp.substr(0, 40)) + "': " + why};
  };
  if (space == std::string_view::npos) return bad("no space between the time and the line");

  // Whole seconds, then up to nine decimals: exact nanoseconds, no double.
  const std::size_t dot = stamp.find('.');
  const std::string_view whole = stamp.substr(0, dot);
  std::int64_t seconds = 0;
  const auto [end, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
  if (ec != std::errc() || end != whole.data() + whole.size() || seconds < 0)
    return bad("expected UNIX seconds like 1765756862.123456");
  std::int64_t nanos = 0;
  if (dot != std::string_view::npos) {
    const std::string_view fraction = stamp.substr(dot + 1);
    if (fraction.empty() || fraction.size() > 9) return bad("1 to 9 decimals after the point");
    for (std::size_t i = 0; i < 9; ++i) {
      const char c = i < fraction.size() ? fraction[i] : '0';
      if (std::isdigit(static_cast<unsigned char>(c)) == 0) return bad("decimals must be digits");
      nanos = nanos * 10 + (c - '0');
    }
  }
  if (seconds > (INT64_MAX - nanos) / 1'000'000'000) return bad("too large");
  return std::optional<CaptureLine>(
      CaptureLine{seconds * 1'000'000'000 + nanos, text.substr(space + 1)});
}

std::string FormatCaptureLine(StampNs receive_ns, std::string_view sbs_line) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%lld.%09lld",
                static_cast<long long>(receive_ns / 1'000'000'000),
                static_cast<long long>(receive_ns % 1'000'000'000));
  std::string out(stamp);
  out += ' ';
  out += sbs_line;
  return out;
}

StampNs CaptureDueNs(StampNs receive_ns, StampNs first_receive_ns, StampNs start_ns, double speed) {
  return start_ns + static_cast<StampNs>(
                        std::llround(static_cast<double>(receive_ns - first_receive_ns) / speed));
}

}  // namespace wellclear::feeds
