#include "wellclear/avoidance/gain_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wellclear::avoidance {
namespace {

constexpr double kMinGain = 0.01, kMaxGain = 100.0;
constexpr std::size_t kMinPairs = 10;
constexpr double kMaxStepS = 1.0;

// One step of the model to fit: v(t+h) − c = (v(t) − c) e^{−l h}.
struct Pair {
  Vec2 lag = Vec2::Zero();   // v(t) − c
  Vec2 next = Vec2::Zero();  // v(t+h) − c
  double step_s = 0.0;
};

double SumOfSquares(const std::vector<Pair>& pairs, double gain_l) {
  double sum = 0.0;
  for (const Pair& p : pairs) sum += (p.next - p.lag * std::exp(-gain_l * p.step_s)).squaredNorm();
  return sum;
}

}  // namespace

Result<GainFit> FitGain(std::span<const VelocitySample> samples, double delay_s) {
  std::vector<Pair> pairs;
  double excitation = 0.0;
  std::size_t command_index = 0;  // the last sample at or before t − d
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    const double seen_at = samples[i].time_s - delay_s;
    if (samples.front().time_s > seen_at) continue;
    while (command_index + 1 < samples.size() && samples[command_index + 1].time_s <= seen_at)
      ++command_index;
    const double h = samples[i + 1].time_s - samples[i].time_s;
    if (!(h > 0.0 && h <= kMaxStepS)) continue;
    const Vec2& c = samples[command_index].command;
    Pair p{samples[i].velocity - c, samples[i + 1].velocity - c, h};
    excitation += p.lag.squaredNorm();
    pairs.push_back(p);
  }
  if (pairs.size() < kMinPairs) {
    return Error{"only " + std::to_string(pairs.size()) +
                 " usable sample pair(s): need 10 or more, at most 1 s apart"};
  }
  if (excitation < 1e-12) {
    return Error{
        "the velocity always equals the command: nothing to fit (fly a step in the command)"};
  }
  // Golden-section search on log l: the residual of a first-order fit has
  // one minimum over l for any log with a response in it.
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = std::log(kMinGain), hi = std::log(kMaxGain);
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double fa = SumOfSquares(pairs, std::exp(a)), fb = SumOfSquares(pairs, std::exp(b));
  for (int iteration = 0; iteration < 100 && hi - lo > 1e-9; ++iteration) {
    if (fa < fb) {
      hi = b, b = a, fb = fa;
      a = hi - ratio * (hi - lo);
      fa = SumOfSquares(pairs, std::exp(a));
    } else {
      lo = a, a = b, fa = fb;
      b = lo + ratio * (hi - lo);
      fb = SumOfSquares(pairs, std::exp(b));
    }
  }
  const double gain = std::exp((lo + hi) / 2.0);
  return GainFit{gain, delay_s,
                 std::sqrt(SumOfSquares(pairs, gain) / (2.0 * static_cast<double>(pairs.size()))),
                 pairs.size()};
}

Result<GainFit> FitGainAndDelay(std::span<const VelocitySample> samples, double max_delay_s) {
  Result<GainFit> best = FitGain(samples, 0.0);
  if (!best) return best;
  for (int k = 1; k * 0.005 <= max_delay_s + 1e-12; ++k) {
    Result<GainFit> fit = FitGain(samples, k * 0.005);
    if (fit && fit.value().rms_mps < best.value().rms_mps) best = fit;
  }
  return best;
}

}  // namespace wellclear::avoidance
