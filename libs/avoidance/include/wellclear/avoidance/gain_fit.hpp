#pragma once

// The model's gain l (v' = −l (v − v_c), paper eq. (1)) fitted to a real
// vehicle's log: commanded and measured horizontal velocity over time. A
// vehicle's velocity loop is rarely first order; the fit gives the l whose
// response is closest, in least squares over the log, through the exact
// discretisation (vehicle_model.hpp) between consecutive samples, the
// command held from each sample to the next. With a delay d the command
// seen at t is the one logged at t − d. A step in the command (hover, then
// full speed) makes the best log.

#include <cstddef>
#include <span>

#include "wellclear/core/result.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

struct VelocitySample {
  double time_s = 0.0;           ///< increasing
  Vec2 command = Vec2::Zero();   ///< v_c, m/s (the setpoint sent)
  Vec2 velocity = Vec2::Zero();  ///< v, m/s (the vehicle's estimate)
};

struct GainFit {
  double gain_l = 0.0;    ///< 1/s
  double delay_s = 0.0;   ///< the command's delay assumed
  double rms_mps = 0.0;   ///< RMS of the one-step velocity residual
  std::size_t pairs = 0;  ///< consecutive sample pairs used
};

/// l for a given delay, searched in [0.01, 100] 1/s. An Error when fewer
/// than 10 pairs are usable (0 < Δt ≤ 1 s, a command known at t − d) or
/// the command never differs from the velocity (nothing to fit).
Result<GainFit> FitGain(std::span<const VelocitySample> samples, double delay_s = 0.0);

/// The delay (0 to max_delay_s, 5 ms grid) and l with the smallest residual.
Result<GainFit> FitGainAndDelay(std::span<const VelocitySample> samples, double max_delay_s);

}  // namespace wellclear::avoidance
