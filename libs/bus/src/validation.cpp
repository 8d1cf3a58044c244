#include "wellclear/bus/validation.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <utility>
#include <vector>

#include "wellclear/bus/fields.hpp"

namespace wellclear::bus {

std::string_view ReasonName(RejectReason reason) {
  static constexpr std::array<std::string_view, kRejectReasonCount> kNames = {
      "non_finite",        "empty_id",          "negative_radius",       "negative_speed",
      "negative_distance", "negative_variance", "position_out_of_range", "speed_out_of_range",
      "unknown_enumerator"};
  return kNames[static_cast<std::size_t>(reason)];
}

namespace {

/// Collects the first problem of a message.
class Checker {
 public:
  void Fail(RejectReason reason, std::string message) {
    if (!problem_) problem_ = Rejection{reason, std::move(message)};
  }
  [[nodiscard]] std::optional<Rejection> Result() && { return std::move(problem_); }

 private:
  std::optional<Rejection> problem_;
};

// Generic checks that every field gets, by type: numbers are finite and
// enumerators known, through vectors, matrices, sequences and nested structs.
void CheckMember(const std::string& path, double v, Checker& c) {
  if (!std::isfinite(v))
    c.Fail(RejectReason::kNonFinite, fmt::format("{} = {}: not a finite number", path, v));
}
void CheckMember(const std::string& path, const Vec2& v, Checker& c) {
  CheckMember(path + ".x", v.x(), c);
  CheckMember(path + ".y", v.y(), c);
}
void CheckMember(const std::string& path, const Mat2& m, Checker& c) {
  for (int r = 0; r < 2; ++r) {
    for (int col = 0; col < 2; ++col)
      CheckMember(fmt::format("{}[{}][{}]", path, r, col), m(r, col), c);
  }
}
template <NamedEnum E>
void CheckMember(const std::string& path, E v, Checker& c) {
  if (!IsKnown(v)) {
    c.Fail(RejectReason::kUnknownEnumerator,
           fmt::format("{} = {}: not a {}", path, static_cast<int>(v), EnumNames<E>::kType));
  }
}
template <HasFields T>
void CheckMember(const std::string& path, const T& v, Checker& c);
template <typename T>
void CheckMember(const std::string& path, const std::vector<T>& v, Checker& c) {
  for (std::size_t i = 0; i < v.size(); ++i) CheckMember(fmt::format("{}[{}]", path, i), v[i], c);
}
// Strings, integers and booleans cannot be malformed.
void CheckMember(const std::string& /*path*/, const std::string& /*v*/, Checker& /*c*/) {}
void CheckMember(const std::string& /*path*/, std::int64_t /*v*/, Checker& /*c*/) {}
void CheckMember(const std::string& /*path*/, std::uint32_t /*v*/, Checker& /*c*/) {}
void CheckMember(const std::string& /*path*/, bool /*v*/, Checker& /*c*/) {}

template <HasFields T>
void CheckMember(const std::string& path, const T& v, Checker& c) {
  ForEachField<T>([&](const auto& field) {
    CheckMember(path.empty() ? std::string(field.name) : path + "." + std::string(field.name),
                v.*field.domain, c);
  });
}

template <HasFields T>
Checker CheckFields(const T& m) {
  Checker c;
  CheckMember("", m, c);
  return c;
}

// Checks specific to a field's meaning.
void NotEmpty(Checker& c, std::string_view name, const std::string& id) {
  if (id.empty()) c.Fail(RejectReason::kEmptyId, fmt::format("{} is empty", name));
}
void Position(Checker& c, std::string_view name, const Vec2& p) {
  if (p.norm() > kMaxPositionM) {
    c.Fail(RejectReason::kPositionOutOfRange,
           fmt::format("{} = ({}, {}): {} m from the origin, more than {} m", name, p.x(), p.y(),
                       p.norm(), kMaxPositionM));
  }
}
void Velocity(Checker& c, std::string_view name, const Vec2& v) {
  if (v.norm() > kMaxSpeedMps) {
    c.Fail(RejectReason::kSpeedOutOfRange,
           fmt::format("{} = ({}, {}): speed {} m/s, more than {} m/s", name, v.x(), v.y(),
                       v.norm(), kMaxSpeedMps));
  }
}
void Speed(Checker& c, std::string_view name, double s) {
  if (s < 0.0)
    c.Fail(RejectReason::kNegativeSpeed, fmt::format("{} = {}: negative speed", name, s));
  if (s > kMaxSpeedMps) {
    c.Fail(RejectReason::kSpeedOutOfRange,
           fmt::format("{} = {}: more than {} m/s", name, s, kMaxSpeedMps));
  }
}
void Radius(Checker& c, std::string_view name, double r) {
  if (r < 0.0)
    c.Fail(RejectReason::kNegativeRadius, fmt::format("{} = {}: negative radius", name, r));
}
void Distance(Checker& c, std::string_view name, double d) {
  if (d < 0.0) {
    c.Fail(RejectReason::kNegativeDistance, fmt::format("{} = {}: negative distance", name, d));
  }
}
void Covariance(Checker& c, std::string_view name, const Mat2& m) {
  for (int i = 0; i < 2; ++i) {
    if (m(i, i) < 0.0) {
      c.Fail(RejectReason::kNegativeVariance,
             fmt::format("{}[{}][{}] = {}: negative variance", name, i, i, m(i, i)));
    }
  }
}

}  // namespace

std::optional<Rejection> Validate(const VehicleState& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "vehicle_id", m.vehicle_id);
  Position(c, "position", m.position);
  Velocity(c, "velocity", m.velocity);
  Velocity(c, "command", m.command);
  Speed(c, "max_speed_mps", m.max_speed_mps);
  Radius(c, "safety_radius_m", m.safety_radius_m);
  Radius(c, "avoidance_radius_m", m.avoidance_radius_m);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const Mission& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "vehicle_id", m.vehicle_id);
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    Position(c, fmt::format("waypoints[{}]", i), m.waypoints[i]);
  }
  Speed(c, "speed_limit_mps", m.speed_limit_mps);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const Plot& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "sensor_id", m.sensor_id);
  Position(c, "position", m.position);
  Covariance(c, "covariance", m.covariance);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const Track& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "track_id", m.track_id);
  Position(c, "position", m.position);
  Velocity(c, "velocity", m.velocity);
  Covariance(c, "position_covariance", m.position_covariance);
  Radius(c, "radius_m", m.radius_m);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const ConflictAlert& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "first_id", m.first_id);
  NotEmpty(c, "second_id", m.second_id);
  Distance(c, "distance_m", m.distance_m);
  Distance(c, "filtered_distance_m", m.filtered_distance_m);
  Distance(c, "distance_at_cpa_m", m.distance_at_cpa_m);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const TruthState& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "object_id", m.object_id);
  Position(c, "position", m.position);
  Velocity(c, "velocity", m.velocity);
  Radius(c, "radius_m", m.radius_m);
  return std::move(c).Result();
}

std::optional<Rejection> Validate(const ServiceStatus& m) {
  Checker c = CheckFields(m);
  NotEmpty(c, "service_id", m.service_id);
  return std::move(c).Result();
}

RejectionLog::RejectionLog(std::string topic, std::shared_ptr<spdlog::logger> logger,
                           std::chrono::nanoseconds interval)
    : topic_(std::move(topic)),
      logger_(logger ? std::move(logger) : spdlog::default_logger()),
      interval_ns_(interval.count()) {}

bool RejectionLog::Record(const Rejection& rejection, std::int64_t now_ns) {
  ++total_;
  PerReason& p = per_reason_[static_cast<std::size_t>(rejection.reason)];
  ++p.count;
  ++p.unlogged;
  if (p.last_log_ns && now_ns - *p.last_log_ns < interval_ns_) return false;
  if (!p.last_log_ns) {
    logger_->warn("{}: rejected a sample ({}): {}", topic_, ReasonName(rejection.reason),
                  rejection.message);
  } else {
    logger_->warn("{}: rejected {} more samples ({}) in the last {:.0f} s; latest: {}", topic_,
                  p.unlogged, ReasonName(rejection.reason),
                  static_cast<double>(now_ns - *p.last_log_ns) * 1e-9, rejection.message);
  }
  p.unlogged = 0;
  p.last_log_ns = now_ns;
  return true;
}

}  // namespace wellclear::bus
