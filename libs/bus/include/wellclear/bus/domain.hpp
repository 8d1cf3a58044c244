#pragma once

/// The library types that travel as wire messages, mapped in one place:
/// the simulator's radar plot and the tracker's plot and track on one side,
/// the messages of wellclear/core/messages.hpp (the IDL's Plot and Track) on
/// the other. The services call these; nothing else writes the mapping.

#include "wellclear/core/messages.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::bus {

/// Simulated radar plot → bus Plot. The truth label (object_id) and the
/// callsign are not part of the Plot topic and stay behind; an unknown
/// altitude is has_altitude = false, altitude_m = 0.
Plot ToBusPlot(const sim::RadarPlot& plot);

/// Bus Plot → tracker plot: ADSB when it carries an external_id, else RADAR;
/// no radius (the tracker's defaults by source apply).
tracking::Plot FromBusPlot(const Plot& plot);

/// Tracker track → bus Track; an unknown altitude is sent as 0 m.
Track ToBusTrack(const tracking::Track& track);

}  // namespace wellclear::bus
