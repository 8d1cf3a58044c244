#pragma once

// A recorded SBS-1 feed: one line per message, its receive time first,
//
//   1765756862.123456 MSG,3,1,1,4CA2D6,1,2026/12/15,00:01:02.123,...
//
// (UNIX seconds with up to nine decimals, one space, the line as the
// receiver sent it). Blank lines and lines starting with '#' are comments.
// wellclear-tracker replays a capture at real speed or faster (the
// `capture { file speed }` feed); `FormatCaptureLine` writes one.

#include <optional>
#include <string>
#include <string_view>

#include "wellclear/core/result.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::feeds {

struct CaptureLine {
  StampNs receive_ns = 0;
  std::string_view sbs;  ///< the SBS-1 line, a view into the parsed text
};

/// One line of a capture file: a CaptureLine, nothing for a comment, or an
/// Error naming what is wrong with the time.
Result<std::optional<CaptureLine>> ParseCaptureLine(std::string_view text);

/// "SECONDS.NANOS LINE", the inverse of ParseCaptureLine.
std::string FormatCaptureLine(StampNs receive_ns, std::string_view sbs_line);

/// When a captured line is due when played `speed` times faster than it was
/// recorded, starting at `start_ns` with the capture's first line at
/// `first_receive_ns`: start + (receive − first) / speed.
StampNs CaptureDueNs(StampNs receive_ns, StampNs first_receive_ns, StampNs start_ns, double speed);

}  // namespace wellclear::feeds
