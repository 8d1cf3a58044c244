#pragma once

// Which topics wellclear-record and wellclear-replay handle: `--topics
// vehicle_state,track,...` (the short names `wellclear-topic` takes).

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/record/entry.hpp"

namespace wellclear::recorder {

/// The short names of the seven topics, in the order of DESIGN.md §3.
std::vector<std::string> AllTopicShortNames();

/// "vehicle_state, mission, ..." for help texts.
std::string TopicShortNameList();

/// A set of topics; empty `short_names` selects all of them. Names must be
/// from AllTopicShortNames() (the command line checks them).
class TopicSelection {
 public:
  explicit TopicSelection(const std::vector<std::string>& short_names);

  [[nodiscard]] bool Contains(std::string_view short_name) const;
  [[nodiscard]] bool Contains(const record::Sample& sample) const;

 private:
  std::set<std::string, std::less<>> names_;
};

/// The short name of the sample's topic ("track" for a Track).
std::string_view ShortName(const record::Sample& sample);
/// The DDS topic name of the sample's topic ("wellclear/track").
std::string_view TopicName(const record::Sample& sample);

}  // namespace wellclear::recorder
