// The reference law (tests/avoidance/law_reference.hpp) compiled on its own,
// as the library's ComputeCommand is: inlined into the benchmark's loop it
// would see the benchmark's constant parameters and fold them, which the
// library cannot, and the baseline would not be the same kind of call.
#include "law_reference.hpp"

namespace wellclear::avoidance::reference {

void ComputeCommandOutOfLine(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law,
                             CommandResult& out) {
  reference::ComputeCommand(filtered_position, waypoint, obstacles, vehicle, law, out);
}

}  // namespace wellclear::avoidance::reference
