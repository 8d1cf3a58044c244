#include "wellclear/record/entry.hpp"

#include <type_traits>

namespace wellclear::record {

void ShiftStamps(Sample& sample, std::int64_t offset_ns) {
  std::visit(
      [offset_ns](auto& m) {
        using T = std::decay_t<decltype(m)>;
        m.stamp_ns += offset_ns;
        if constexpr (std::is_same_v<T, ConflictAlert>) m.since_ns += offset_ns;
        if constexpr (std::is_same_v<T, ServiceStatus>) m.start_stamp_ns += offset_ns;
      },
      sample);
}

}  // namespace wellclear::record
