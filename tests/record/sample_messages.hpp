#pragma once

// A recording's entries: one message of every topic type with every field
// set to a value other than its default (tests/bus/test_messages.hpp), so
// that a conversion that drops a field cannot pass a round trip.

#include <vector>

#include "wellclear/record/entry.hpp"

namespace wellclear::record::testing {

/// One entry per topic type, in the order of Sample's alternatives, with
/// increasing receive times.
std::vector<RecordedEntry> SampleEntries();

}  // namespace wellclear::record::testing
