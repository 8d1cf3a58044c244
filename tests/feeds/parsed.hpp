#pragma once

// The feeds tests' reading of one SBS-1 line that must parse: its message,
// or a test failure that names the line and why it was refused.

#include <gtest/gtest.h>
#include <string>
#include <variant>

#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {

inline SbsMessage Parsed(const std::string& line) {
  auto r = ParseSbsLine(line);
  if (auto* e = std::get_if<SbsError>(&r)) {
    ADD_FAILURE() << line << "\n  refused: " << e->message;
    return {};
  }
  return std::get<SbsMessage>(r);
}

}  // namespace wellclear::feeds
