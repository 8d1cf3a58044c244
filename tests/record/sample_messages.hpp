#pragma once

// One message of every topic type with every field set to a value other
// than its default, so that a conversion that drops a field cannot pass a
// round trip.

#include <vector>

#include "wellclear/record/entry.hpp"

namespace wellclear::record::testing {

VehicleState SampleVehicleState();
Mission SampleMission();
Plot SamplePlot();
Track SampleTrack();
ConflictAlert SampleConflictAlert();
TruthState SampleTruthState();
ServiceStatus SampleServiceStatus();

/// One entry per topic type, in the order of Sample's alternatives, with
/// increasing receive times.
std::vector<RecordedEntry> SampleEntries();

}  // namespace wellclear::record::testing
