#pragma once

// The simulated radar the tracking tests scan with: 10 Hz and σ = 2 m per
// coordinate (the demo's radar), its name, site and range given; each test
// sets the detection probability, clutter and latency it is about.

#include <string>
#include <utility>

#include "wellclear/sim/radar.hpp"

namespace wellclear::sim {

inline RadarParams Sigma2Radar(std::string sensor_id, Vec2 site, double range_m) {
  RadarParams p;
  p.sensor_id = std::move(sensor_id);
  p.site_position = site;
  p.range_m = range_m;
  p.update_period_s = 0.1;
  p.position_sigma_m = 2.0;
  return p;
}

}  // namespace wellclear::sim
