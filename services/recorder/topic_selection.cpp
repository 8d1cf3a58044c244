#include "topic_selection.hpp"

#include <tuple>
#include <type_traits>
#include <variant>

#include "wellclear/bus/topics.hpp"

namespace wellclear::recorder {
namespace {

template <typename Tuple>
struct VariantOf;
template <typename... T>
struct VariantOf<std::tuple<T...>> {
  using type = std::variant<T...>;
};
// A recording holds exactly the topic types, in the same order.
static_assert(std::is_same_v<record::Sample, VariantOf<bus::TopicTypes>::type>);

}  // namespace

std::vector<std::string> AllTopicShortNames() {
  std::vector<std::string> names;
  bus::ForEachTopic([&](auto tag) {
    names.emplace_back(bus::TopicTraits<typename decltype(tag)::type>::kShortName);
  });
  return names;
}

std::string TopicShortNameList() {
  std::string list;
  for (const std::string& name : AllTopicShortNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

TopicSelection::TopicSelection(const std::vector<std::string>& short_names) {
  const std::vector<std::string> all = AllTopicShortNames();
  const std::vector<std::string>& chosen = short_names.empty() ? all : short_names;
  names_.insert(chosen.begin(), chosen.end());
}

bool TopicSelection::Contains(std::string_view short_name) const {
  return names_.find(short_name) != names_.end();
}

bool TopicSelection::Contains(const record::Sample& sample) const {
  return Contains(ShortName(sample));
}

std::string_view ShortName(const record::Sample& sample) {
  return std::visit(
      [](const auto& m) { return bus::TopicTraits<std::decay_t<decltype(m)>>::kShortName; },
      sample);
}

std::string_view TopicName(const record::Sample& sample) {
  return std::visit(
      [](const auto& m) {
        return std::string_view(bus::TopicTraits<std::decay_t<decltype(m)>>::kName);
      },
      sample);
}

}  // namespace wellclear::recorder
