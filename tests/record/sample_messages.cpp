#include "sample_messages.hpp"

#include "../bus/test_messages.hpp"

namespace wellclear::record::testing {

std::vector<RecordedEntry> SampleEntries() {
  const StampNs t0 = 1'797'286'390'000'000'000;
  return {
      {"wellclear/vehicle_state", t0, bus::testing::FullVehicleState()},
      {"wellclear/mission", t0 + 1, bus::testing::FullMission()},
      {"wellclear/plot", t0 + 2, bus::testing::FullPlot()},
      {"wellclear/track", t0 + 3, bus::testing::FullTrack()},
      {"wellclear/conflict", t0 + 4, bus::testing::FullConflictAlert()},
      {"wellclear/truth", t0 + 5, bus::testing::FullTruthState()},
      {"wellclear/status", t0 + 6, bus::testing::FullServiceStatus()},
  };
}

}  // namespace wellclear::record::testing
