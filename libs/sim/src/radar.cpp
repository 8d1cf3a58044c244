#include "wellclear/sim/radar.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "wellclear/core/format.hpp"

namespace wellclear::sim {
namespace {}  // namespace

std::vector<Finding> CheckRadarParams(const RadarParams& p) {
  std::vector<Finding> out;
  auto require = [&](bool ok, const char* field, double value, const char* why) {
    if (!ok) {
      out.push_back(
          {Finding::Severity::kError,
           {{field, -1}},
           "radar '" + p.sensor_id + "': " + field + " = " + FormatNumber(value) + ": " + why});
    }
  };
  require(p.site_position.allFinite(), "site_position", p.site_position.norm(), "must be finite");
  require(p.range_m > 0.0 && std::isfinite(p.range_m), "range_m", p.range_m, "must be > 0");
  require(p.update_period_s > 0.0 && std::isfinite(p.update_period_s), "update_period_s",
          p.update_period_s, "must be > 0");
  require(p.position_sigma_m >= 0.0 && std::isfinite(p.position_sigma_m), "position_sigma_m",
          p.position_sigma_m, "must be >= 0");
  require(p.detection_probability >= 0.0 && p.detection_probability <= 1.0, "detection_probability",
          p.detection_probability, "must be in [0, 1]");
  require(p.false_plots_per_scan >= 0.0 && std::isfinite(p.false_plots_per_scan),
          "false_plots_per_scan", p.false_plots_per_scan, "must be >= 0");
  require(p.latency_s >= 0.0 && std::isfinite(p.latency_s), "latency_s", p.latency_s,
          "must be >= 0");
  require(p.transponder_probability >= 0.0 && p.transponder_probability <= 1.0,
          "transponder_probability", p.transponder_probability, "must be in [0, 1]");
  if (p.transponder_sigma_m) {
    require(*p.transponder_sigma_m >= 0.0 && std::isfinite(*p.transponder_sigma_m),
            "transponder_sigma_m", *p.transponder_sigma_m, "must be >= 0");
  }
  return out;
}

RadarModel::RadarModel(RadarParams params, std::uint64_t seed)
    : params_(std::move(params)), random_(seed) {
  for (const Finding& f : CheckRadarParams(params_)) {
    throw std::invalid_argument("RadarModel: " + f.message);
  }
}

std::int64_t RadarModel::Poisson(double mean) {
  // Knuth's product of uniforms, in chunks of mean ≤ 256 so e^−mean stays
  // representable (a sum of independent Poisson variates is Poisson).
  std::int64_t count = 0;
  while (mean > 0.0) {
    const double chunk = std::min(mean, 256.0);
    mean -= chunk;
    const double limit = std::exp(-chunk);
    double product = random_.Uniform();
    while (product > limit) {
      ++count;
      product *= random_.Uniform();
    }
  }
  return count;
}

bool RadarModel::Covers(const Vec2& position) const {
  return (position - params_.site_position).squaredNorm() <= params_.range_m * params_.range_m;
}

StampNs RadarModel::ScanStampNs(StampNs first_stamp_ns, std::int64_t k) const {
  return first_stamp_ns + SecondsToNs(params_.update_period_s * static_cast<double>(k));
}

RadarScan RadarModel::Scan(StampNs stamp_ns, std::span<const RadarTarget> targets) {
  RadarScan scan;
  scan.stamp_ns = stamp_ns;
  scan.delivery_stamp_ns = stamp_ns + SecondsToNs(params_.latency_s);
  const double sigma = params_.position_sigma_m;
  const double sigma_t = params_.transponder_sigma_m.value_or(sigma);
  auto plot = [&](const Vec2& position, double s) {
    RadarPlot p;
    p.sensor_id = params_.sensor_id;
    p.stamp_ns = stamp_ns;
    p.position = position;
    p.covariance = Mat2::Identity() * (s * s);
    return p;
  };
  for (const RadarTarget& target : targets) {
    if (!Covers(target.position)) continue;
    // Both draws are made for every covered target so that one target's
    // outcome does not shift the random stream of the next.
    const bool detected = random_.Uniform() < params_.detection_probability;
    const Vec2 noise(random_.Normal(), random_.Normal());
    if (detected) {
      RadarPlot p = plot(target.position + sigma * noise, sigma);
      p.category = target.category;
      p.object_id = target.object_id;
      scan.plots.push_back(std::move(p));
    }
    if (target.transponder_id.empty()) continue;
    const bool replied = random_.Uniform() < params_.transponder_probability;
    const Vec2 noise_t(random_.Normal(), random_.Normal());
    if (replied) {
      RadarPlot p = plot(target.position + sigma_t * noise_t, sigma_t);
      p.external_id = target.transponder_id;
      p.callsign = target.callsign;
      p.altitude_m = target.altitude_m;
      // A transponder that says nothing of what carries it: manned traffic.
      p.category = target.category == ObjectCategory::kUnknown ? ObjectCategory::kMannedAircraft
                                                               : target.category;
      p.object_id = target.object_id;
      scan.plots.push_back(std::move(p));
    }
  }
  const std::int64_t false_plots = Poisson(params_.false_plots_per_scan);
  for (std::int64_t k = 0; k < false_plots; ++k) {
    // Uniform over the disc: r = R √u, θ uniform (the area grows as r²).
    const double r = params_.range_m * std::sqrt(random_.Uniform());
    const double theta = 2.0 * std::numbers::pi * random_.Uniform();
    scan.plots.push_back(
        plot(params_.site_position + r * Vec2(std::cos(theta), std::sin(theta)), sigma));
  }
  // Fisher–Yates, so the order of the plots says nothing about the truth.
  for (std::size_t i = scan.plots.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(random_.Uniform() * static_cast<double>(i));
    std::swap(scan.plots[i - 1], scan.plots[std::min(j, i - 1)]);
  }
  return scan;
}

}  // namespace wellclear::sim
