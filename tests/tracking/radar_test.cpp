// The simulated radar of libs/sim: determinism, coverage, and its
// statistics — detection probability, false plot rate and spread, noise —
// within bounds taken from their binomial / Poisson / χ² spread (4 σ).
#include "wellclear/sim/radar.hpp"

#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <optional>
#include <vector>

#include "test_radar.hpp"

namespace wellclear::sim {
namespace {

using ::testing::HasSubstr;

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

RadarParams Radar() {
  RadarParams p = Sigma2Radar("r1", Vec2(100.0, -200.0), 3000.0);
  p.detection_probability = 0.9;
  p.false_plots_per_scan = 5.0;
  p.latency_s = 0.25;
  return p;
}

std::vector<RadarTarget> Targets() {
  std::vector<RadarTarget> targets;
  targets.reserve(10);
  for (int i = 0; i < 10; ++i) {
    targets.push_back({"o" + std::to_string(i), Vec2(150.0 * i - 500.0, 80.0 * i), "", "", {}});
  }
  return targets;
}

TEST(Radar, SameSeedGivesTheSamePlotsAndAnotherSeedOthers) {
  RadarModel a(Radar(), 42);
  RadarModel b(Radar(), 42);
  RadarModel c(Radar(), 43);
  const std::vector<RadarTarget> targets = Targets();
  bool any_difference = false;
  for (int k = 0; k < 50; ++k) {
    const StampNs t = a.ScanStampNs(kT0, k);
    const RadarScan sa = a.Scan(t, targets);
    const RadarScan sb = b.Scan(t, targets);
    const RadarScan sc = c.Scan(t, targets);
    ASSERT_EQ(sa.plots.size(), sb.plots.size());
    for (std::size_t i = 0; i < sa.plots.size(); ++i) {
      EXPECT_EQ(sa.plots[i].position, sb.plots[i].position);  // bit for bit
      EXPECT_EQ(sa.plots[i].object_id, sb.plots[i].object_id);
    }
    if (sa.plots.size() != sc.plots.size() ||
        (!sa.plots.empty() && sa.plots[0].position != sc.plots[0].position)) {
      any_difference = true;
    }
  }
  EXPECT_TRUE(any_difference);
}

TEST(Radar, PlotsCarryTheMeasurementStampAndTheScanItsDeliveryTime) {
  RadarModel radar(Radar(), 1);
  const RadarScan scan = radar.Scan(kT0, Targets());
  EXPECT_EQ(scan.stamp_ns, kT0);
  EXPECT_EQ(scan.delivery_stamp_ns, kT0 + kNsPerSecond / 4);
  ASSERT_FALSE(scan.plots.empty());
  for (const RadarPlot& p : scan.plots) {
    EXPECT_EQ(p.stamp_ns, kT0);
    EXPECT_EQ(p.sensor_id, "r1");
    EXPECT_EQ(p.covariance, 4.0 * Mat2::Identity());
  }
  EXPECT_EQ(radar.ScanStampNs(kT0, 3), kT0 + 3 * kNsPerSecond / 10);
}

TEST(Radar, TargetsOutsideTheRangeAreNeverSeen) {
  RadarParams p = Radar();
  p.detection_probability = 1.0;
  p.false_plots_per_scan = 0.0;
  RadarModel radar(p, 3);
  const std::vector<RadarTarget> targets = {
      {"in", p.site_position + Vec2(2999.0, 0.0), "", "", {}},
      {"out", p.site_position + Vec2(0.0, 3001.0), "", "", {}}};
  for (int k = 0; k < 20; ++k) {
    const RadarScan scan = radar.Scan(radar.ScanStampNs(kT0, k), targets);
    ASSERT_EQ(scan.plots.size(), 1U);
    EXPECT_EQ(scan.plots[0].object_id, "in");
  }
}

// Over K = 4000 scans of 10 covered targets with Pd = 0.9 and λ = 5 false
// plots per scan:
// - detections ~ Binomial(n = 40000, 0.9): sd √(n Pd (1 − Pd)) = 60;
// - false plots ~ Poisson(K λ = 20000): sd √20000 ≈ 141; the per-scan count
//   has variance λ, its sample variance an sd of √((λ + 2λ²)/K) ≈ 0.117;
// - false plots uniform over the disc: r²/R² ~ U(0, 1), mean 1/2 with sd
//   √(1/12 / N) ≈ 0.002 for N ≈ 20000 plots; their mean offset from the
//   site is 0 with sd R/(2√N) ≈ 10.6 m per coordinate (E[x²] = R²/4 on a
//   uniform disc);
// - noise: the sample variance of N ≈ 2 · 36000 error coordinates has sd
//   σ² √(2/N) ≈ 0.021 m² around σ² = 4 m²; the noise is white (lag-one
//   products of one target's errors average 0 with sd σ²/√n).
// Each bound below is 4 sd.
TEST(Radar, DetectionFalsePlotAndNoiseStatisticsMatchTheModel) {
  const RadarParams p = Radar();
  RadarModel radar(p, 2024);
  const std::vector<RadarTarget> targets = Targets();
  for (const RadarTarget& t : targets) ASSERT_TRUE(radar.Covers(t.position));
  const int scans = 4000;
  long detections = 0;
  long false_plots = 0;
  double false_count_square_sum = 0.0;
  double radius_fraction_sum = 0.0;
  Vec2 false_sum = Vec2::Zero();
  double error_square_sum = 0.0;
  long errors = 0;
  // Lag-one products of one target's x errors over the scans where it was
  // detected twice in a row: the noise is white, so their mean is 0 with
  // sd σ²/√n.
  std::vector<std::optional<double>> last_error_x(targets.size());
  double lag_product_sum = 0.0;
  long lag_pairs = 0;
  for (int k = 0; k < scans; ++k) {
    const RadarScan scan = radar.Scan(radar.ScanStampNs(kT0, k), targets);
    long false_this_scan = 0;
    std::vector<std::optional<double>> error_x(targets.size());
    for (const RadarPlot& plot : scan.plots) {
      if (plot.object_id.empty()) {
        ++false_this_scan;
        const Vec2 offset = plot.position - p.site_position;
        radius_fraction_sum += offset.squaredNorm() / (p.range_m * p.range_m);
        false_sum += offset;
        EXPECT_LE(offset.norm(), p.range_m);
        continue;
      }
      ++detections;
      const int index = std::stoi(plot.object_id.substr(1));
      const Vec2 error = plot.position - targets[static_cast<std::size_t>(index)].position;
      error_square_sum += error.squaredNorm();
      errors += 2;
      error_x[static_cast<std::size_t>(index)] = error.x();
      if (const auto& last = last_error_x[static_cast<std::size_t>(index)]) {
        lag_product_sum += *last * error.x();
        ++lag_pairs;
      }
    }
    last_error_x = error_x;
    false_plots += false_this_scan;
    false_count_square_sum += static_cast<double>(false_this_scan * false_this_scan);
  }
  const double n = 10.0 * scans;
  EXPECT_NEAR(static_cast<double>(detections), 0.9 * n, 4.0 * std::sqrt(n * 0.9 * 0.1));
  const double lambda_total = p.false_plots_per_scan * scans;
  EXPECT_NEAR(static_cast<double>(false_plots), lambda_total, 4.0 * std::sqrt(lambda_total));
  const double mean_count = static_cast<double>(false_plots) / scans;
  const double variance = false_count_square_sum / scans - mean_count * mean_count;
  const double lambda = p.false_plots_per_scan;
  EXPECT_NEAR(variance, lambda, 4.0 * std::sqrt((lambda + 2.0 * lambda * lambda) / scans));
  const auto nf = static_cast<double>(false_plots);
  EXPECT_NEAR(radius_fraction_sum / nf, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / nf));
  EXPECT_NEAR(false_sum.x() / nf, 0.0, 4.0 * p.range_m / std::sqrt(4.0 * nf));
  EXPECT_NEAR(false_sum.y() / nf, 0.0, 4.0 * p.range_m / std::sqrt(4.0 * nf));
  const auto ne = static_cast<double>(errors);
  EXPECT_NEAR(error_square_sum / ne, 4.0, 4.0 * 4.0 * std::sqrt(2.0 / ne));
  const auto nl = static_cast<double>(lag_pairs);
  EXPECT_NEAR(lag_product_sum / nl, 0.0, 4.0 * 4.0 / std::sqrt(nl));
}

// Transponder targets also give identified reports (external_id, callsign,
// altitude, own σ); targets without one never do.
TEST(Radar, TransponderTargetsAlsoGiveIdentifiedReports) {
  RadarParams p = Radar();
  p.false_plots_per_scan = 0.0;
  p.detection_probability = 0.0;  // primary radar blind: only the replies
  p.transponder_sigma_m = 10.0;
  RadarModel radar(p, 5);
  const std::vector<RadarTarget> targets = {{"plane", Vec2(0.0, 0.0), "3c6444", "DLH4AB", 1200.0},
                                            {"bird", Vec2(50.0, 0.0), "", "", {}}};
  const RadarScan scan = radar.Scan(kT0, targets);
  ASSERT_EQ(scan.plots.size(), 1U);
  EXPECT_EQ(scan.plots[0].external_id, "3c6444");
  EXPECT_EQ(scan.plots[0].callsign, "DLH4AB");
  EXPECT_EQ(scan.plots[0].altitude_m, std::optional<double>(1200.0));
  EXPECT_EQ(scan.plots[0].covariance, 100.0 * Mat2::Identity());
  EXPECT_EQ(scan.plots[0].object_id, "plane");
}

TEST(Radar, BadParametersAreNamed) {
  RadarParams p = Radar();
  p.detection_probability = 1.5;
  p.range_m = 0.0;
  const std::vector<Finding> findings = CheckRadarParams(p);
  ASSERT_EQ(findings.size(), 2U);
  EXPECT_EQ(findings[0].path.at(0).field, "range_m");
  EXPECT_THAT(findings[1].message, HasSubstr("detection_probability = 1.5: must be in [0, 1]"));
  EXPECT_THROW(RadarModel(p, 1), std::invalid_argument);
}

}  // namespace
}  // namespace wellclear::sim
