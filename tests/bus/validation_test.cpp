// Boundary validation: each bad case is rejected with its reason and a
// message naming the field; the rejection log counts per reason and rate
// limits its lines.

#include "wellclear/bus/validation.hpp"

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "test_messages.hpp"

namespace wellclear::bus {
namespace {

using testing::FullConflictAlert;
using testing::FullMission;
using testing::FullPlot;
using testing::FullServiceStatus;
using testing::FullTrack;
using testing::FullTruthState;
using testing::FullVehicleState;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename T>
void ExpectRejected(const T& m, RejectReason reason, const std::string& field) {
  const std::optional<Rejection> r = Validate(m);
  ASSERT_TRUE(r.has_value()) << "expected " << ReasonName(reason) << " for " << field;
  EXPECT_EQ(r->reason, reason) << r->message;
  EXPECT_EQ(r->message.rfind(field, 0), 0u)
      << "message should start with the field: " << r->message;
}

TEST(Validate, AcceptsTheFullMessages) {
  EXPECT_FALSE(Validate(FullVehicleState()));
  EXPECT_FALSE(Validate(FullMission()));
  EXPECT_FALSE(Validate(FullPlot()));
  EXPECT_FALSE(Validate(FullTrack()));
  EXPECT_FALSE(Validate(FullConflictAlert()));
  EXPECT_FALSE(Validate(FullTruthState()));
  EXPECT_FALSE(Validate(FullServiceStatus()));
}

TEST(Validate, RejectsNonFiniteNumbersInEveryKindOfField) {
  VehicleState v = FullVehicleState();
  v.position.x() = kNan;
  ExpectRejected(v, RejectReason::kNonFinite, "position.x");
  v = FullVehicleState();
  v.gain_l = kInf;
  ExpectRejected(v, RejectReason::kNonFinite, "gain_l");
  v = FullVehicleState();
  v.nearest_clearance_m = -kInf;
  ExpectRejected(v, RejectReason::kNonFinite, "nearest_clearance_m");

  Mission m = FullMission();
  m.waypoints[1].y() = kNan;
  ExpectRejected(m, RejectReason::kNonFinite, "waypoints[1].y");

  Track t = FullTrack();
  t.position_covariance(1, 0) = kNan;
  ExpectRejected(t, RejectReason::kNonFinite, "position_covariance[1][0]");

  ConflictAlert c = FullConflictAlert();
  c.time_to_cpa_s = kInf;
  ExpectRejected(c, RejectReason::kNonFinite, "time_to_cpa_s");

  const Rejection r = *Validate([] {
    VehicleState s = FullVehicleState();
    s.position.x() = kNan;
    return s;
  }());
  EXPECT_EQ(r.message, "position.x = nan: not a finite number");
}

TEST(Validate, RejectsEmptyIds) {
  VehicleState v = FullVehicleState();
  v.vehicle_id.clear();
  ExpectRejected(v, RejectReason::kEmptyId, "vehicle_id");
  Mission m = FullMission();
  m.vehicle_id.clear();
  ExpectRejected(m, RejectReason::kEmptyId, "vehicle_id");
  Plot p = FullPlot();
  p.sensor_id.clear();
  ExpectRejected(p, RejectReason::kEmptyId, "sensor_id");
  Track t = FullTrack();
  t.track_id.clear();
  ExpectRejected(t, RejectReason::kEmptyId, "track_id");
  ConflictAlert c = FullConflictAlert();
  c.second_id.clear();
  ExpectRejected(c, RejectReason::kEmptyId, "second_id");
  TruthState s = FullTruthState();
  s.object_id.clear();
  ExpectRejected(s, RejectReason::kEmptyId, "object_id");
  ServiceStatus st = FullServiceStatus();
  st.service_id.clear();
  ExpectRejected(st, RejectReason::kEmptyId, "service_id");
}

TEST(Validate, OptionalIdsMayBeEmpty) {
  Track t = FullTrack();
  t.external_id.clear();
  t.callsign.clear();
  EXPECT_FALSE(Validate(t));
  VehicleState v = FullVehicleState();
  v.nearest_obstacle_id.clear();
  EXPECT_FALSE(Validate(v));
}

TEST(Validate, RejectsNegativeRadii) {
  VehicleState v = FullVehicleState();
  v.safety_radius_m = -1.0;
  ExpectRejected(v, RejectReason::kNegativeRadius, "safety_radius_m");
  v = FullVehicleState();
  v.avoidance_radius_m = -0.5;
  ExpectRejected(v, RejectReason::kNegativeRadius, "avoidance_radius_m");
  Track t = FullTrack();
  t.radius_m = -40.0;
  ExpectRejected(t, RejectReason::kNegativeRadius, "radius_m");
  TruthState s = FullTruthState();
  s.radius_m = -2.0;
  ExpectRejected(s, RejectReason::kNegativeRadius, "radius_m");
}

TEST(Validate, RejectsNegativeSpeeds) {
  VehicleState v = FullVehicleState();
  v.max_speed_mps = -6.0;
  ExpectRejected(v, RejectReason::kNegativeSpeed, "max_speed_mps");
  Mission m = FullMission();
  m.speed_limit_mps = -1.0;
  ExpectRejected(m, RejectReason::kNegativeSpeed, "speed_limit_mps");
}

TEST(Validate, RejectsNegativeDistancesAndVariances) {
  ConflictAlert c = FullConflictAlert();
  c.distance_at_cpa_m = -1.0;
  ExpectRejected(c, RejectReason::kNegativeDistance, "distance_at_cpa_m");
  Plot p = FullPlot();
  p.covariance(1, 1) = -4.0;
  ExpectRejected(p, RejectReason::kNegativeVariance, "covariance[1][1]");
  Track t = FullTrack();
  t.position_covariance(0, 0) = -1.0;
  ExpectRejected(t, RejectReason::kNegativeVariance, "position_covariance[0][0]");
}

TEST(Validate, RejectsPositionsFartherThan1000Km) {
  VehicleState v = FullVehicleState();
  v.position = {800e3, 700e3};  // 1063 km
  ExpectRejected(v, RejectReason::kPositionOutOfRange, "position");
  v.position = {800e3, 500e3};  // 943 km: far, but possible
  EXPECT_FALSE(Validate(v));
  Mission m = FullMission();
  m.waypoints[2] = {0.0, -1.5e6};
  ExpectRejected(m, RejectReason::kPositionOutOfRange, "waypoints[2]");
  Plot p = FullPlot();
  p.position = {2e6, 0.0};
  ExpectRejected(p, RejectReason::kPositionOutOfRange, "position");
  Track t = FullTrack();
  t.position = {-1.1e6, 0.0};
  ExpectRejected(t, RejectReason::kPositionOutOfRange, "position");
  TruthState s = FullTruthState();
  s.position = {0.0, 1e7};
  ExpectRejected(s, RejectReason::kPositionOutOfRange, "position");
}

TEST(Validate, RejectsSpeedsAbove400MetresPerSecond) {
  VehicleState v = FullVehicleState();
  v.velocity = {300.0, 300.0};  // 424 m/s
  ExpectRejected(v, RejectReason::kSpeedOutOfRange, "velocity");
  v = FullVehicleState();
  v.command = {0.0, 401.0};
  ExpectRejected(v, RejectReason::kSpeedOutOfRange, "command");
  v = FullVehicleState();
  v.max_speed_mps = 500.0;
  ExpectRejected(v, RejectReason::kSpeedOutOfRange, "max_speed_mps");
  v = FullVehicleState();
  v.velocity = {0.0, 399.0};
  EXPECT_FALSE(Validate(v));
  Mission m = FullMission();
  m.speed_limit_mps = 1000.0;
  ExpectRejected(m, RejectReason::kSpeedOutOfRange, "speed_limit_mps");
  Track t = FullTrack();
  t.velocity = {-450.0, 0.0};
  ExpectRejected(t, RejectReason::kSpeedOutOfRange, "velocity");
  TruthState s = FullTruthState();
  s.velocity = {0.0, 401.0};
  ExpectRejected(s, RejectReason::kSpeedOutOfRange, "velocity");
}

TEST(Validate, RejectsUnknownEnumerators) {
  VehicleState v = FullVehicleState();
  v.mode = static_cast<VehicleMode>(7);
  ExpectRejected(v, RejectReason::kUnknownEnumerator, "mode");
  EXPECT_EQ(Validate(v)->message, "mode = 7: not a VehicleMode");
  Track t = FullTrack();
  t.status = static_cast<TrackStatus>(-1);
  ExpectRejected(t, RejectReason::kUnknownEnumerator, "status");
  t = FullTrack();
  t.source = static_cast<TrackSource>(7);
  ExpectRejected(t, RejectReason::kUnknownEnumerator, "source");
  ConflictAlert c = FullConflictAlert();
  c.level = static_cast<AlertLevel>(5);
  ExpectRejected(c, RejectReason::kUnknownEnumerator, "level");
  ServiceStatus s = FullServiceStatus();
  s.state = static_cast<ServiceState>(4);
  ExpectRejected(s, RejectReason::kUnknownEnumerator, "state");
}

// --- RejectionLog -----------------------------------------------------------

struct CapturedLog {
  std::ostringstream lines;
  std::shared_ptr<spdlog::logger> logger = std::make_shared<spdlog::logger>(
      "validation_test", std::make_shared<spdlog::sinks::ostream_sink_st>(lines));

  [[nodiscard]] int count() const {
    const std::string text = lines.str();
    int n = 0;
    for (char ch : text) n += ch == '\n' ? 1 : 0;
    return n;
  }
};

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(RejectionLog, CountsPerReasonAndLogsTheFirstOfEachReasonAtOnce) {
  CapturedLog log;
  RejectionLog rejections("wellclear/vehicle_state", log.logger, std::chrono::seconds(10));
  // Given rejections of two reasons within one interval
  EXPECT_TRUE(rejections.Record({RejectReason::kNonFinite, "position.x = nan: ..."}, 0));
  EXPECT_TRUE(rejections.Record({RejectReason::kEmptyId, "vehicle_id is empty"}, 1));
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(rejections.Record({RejectReason::kNonFinite, "position.y = nan"}, 2 + i));
  }
  // Then each is counted, and only the first of each reason was logged
  EXPECT_EQ(rejections.total(), 102u);
  EXPECT_EQ(rejections.count(RejectReason::kNonFinite), 101u);
  EXPECT_EQ(rejections.count(RejectReason::kEmptyId), 1u);
  EXPECT_EQ(rejections.count(RejectReason::kSpeedOutOfRange), 0u);
  EXPECT_EQ(log.count(), 2);
  EXPECT_NE(log.lines.str().find("wellclear/vehicle_state: rejected a sample (non_finite): "
                                 "position.x = nan"),
            std::string::npos)
      << log.lines.str();
}

TEST(RejectionLog, LogsOneSummaryPerReasonPerInterval) {
  CapturedLog log;
  RejectionLog rejections("wellclear/track", log.logger, std::chrono::seconds(10));
  rejections.Record({RejectReason::kNonFinite, "a"}, 0);
  for (int i = 1; i <= 50; ++i)
    rejections.Record({RejectReason::kNonFinite, "b"}, i * kSecond / 10);
  EXPECT_EQ(log.count(), 1);
  // After the interval, the next rejection logs one line with how many were
  // not logged meanwhile (50 + this one).
  EXPECT_TRUE(rejections.Record({RejectReason::kNonFinite, "c"}, 10 * kSecond));
  EXPECT_EQ(log.count(), 2);
  EXPECT_NE(
      log.lines.str().find("rejected 51 more samples (non_finite) in the last 10 s; latest: c"),
      std::string::npos)
      << log.lines.str();
  EXPECT_FALSE(rejections.Record({RejectReason::kNonFinite, "d"}, 11 * kSecond));
  EXPECT_EQ(rejections.count(RejectReason::kNonFinite), 53u);
}

TEST(RejectReason, NamesAreStable) {
  EXPECT_EQ(ReasonName(RejectReason::kNonFinite), "non_finite");
  EXPECT_EQ(ReasonName(RejectReason::kEmptyId), "empty_id");
  EXPECT_EQ(ReasonName(RejectReason::kNegativeRadius), "negative_radius");
  EXPECT_EQ(ReasonName(RejectReason::kNegativeSpeed), "negative_speed");
  EXPECT_EQ(ReasonName(RejectReason::kNegativeDistance), "negative_distance");
  EXPECT_EQ(ReasonName(RejectReason::kNegativeVariance), "negative_variance");
  EXPECT_EQ(ReasonName(RejectReason::kPositionOutOfRange), "position_out_of_range");
  EXPECT_EQ(ReasonName(RejectReason::kSpeedOutOfRange), "speed_out_of_range");
  EXPECT_EQ(ReasonName(RejectReason::kUnknownEnumerator), "unknown_enumerator");
}

}  // namespace
}  // namespace wellclear::bus
