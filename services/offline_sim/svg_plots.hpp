#pragma once

// The paper's two kinds of figure as SVG: positions at several instants
// (its Figs. 8, 9, 11–13, 16) and filtered distances against time (Figs. 10,
// 14, 17).

#include <string>
#include <vector>

#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim_app {

/// Paths of every vehicle, waypoints, and at a few instants the obstacles
/// (and the combined obstacle, when combining is on) with each vehicle's
/// safety (solid) and avoidance (dashed) circles around ξ.
std::string TrajectorySvg(const sim::Scenario& scenario, const std::vector<sim::Snapshot>& samples);

/// ‖ξ − p_wp‖ and the smallest ‖ξ − ξ_k‖ − r_k (obstacles) and
/// ‖ξ − ξ_j‖ − r_s,j (other vehicles) against time, with the safety radius
/// drawn; one line per vehicle up to six vehicles, else the worst case over
/// all of them.
std::string DistanceSvg(const sim::Scenario& scenario, const std::vector<sim::Snapshot>& samples);

}  // namespace wellclear::sim_app
