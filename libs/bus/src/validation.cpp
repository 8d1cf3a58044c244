#include "wellclear/bus/validation.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include "wellclear/bus/fields.hpp"
#include "wellclear/core/checks.hpp"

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
  /// A failed check of wellclear/core/checks.hpp, rejected for `reason`.
  void Fail(RejectReason reason, std::optional<Issue> issue) {
    if (issue) Fail(reason, std::move(issue->message));
  }
  [[nodiscard]] std::optional<Rejection> Result() && { return std::move(problem_); }

 private:
  std::optional<Rejection> problem_;
};

// A field's path ("track.position.x", "covariance[0][1]"), formatted only
// when a check fails: samples are checked on every take, and the paths of
// fields that pass are never needed.
struct Path {
  static constexpr std::size_t kNoIndex = static_cast<std::size_t>(-1);
  const Path* parent = nullptr;
  std::string_view name;         ///< a member's name, when index is kNoIndex
  std::size_t index = kNoIndex;  ///< an element of a sequence or a matrix row/column
  [[nodiscard]] std::string str() const {
    std::string head = parent != nullptr ? parent->str() : std::string();
    if (index != kNoIndex) return head + "[" + std::to_string(index) + "]";
    return head.empty() ? std::string(name) : head + "." + std::string(name);
  }
};

// Generic checks that every field gets, by type: numbers are finite and
// enumerators known, through vectors, matrices, sequences and nested structs.
void CheckMember(const Path& path, double v, Checker& c) {
  if (!IsFinite(v))
    c.Fail(RejectReason::kNonFinite, MakeIssue(path.str(), v, "not a finite number"));
}
void CheckMember(const Path& path, const Vec2& v, Checker& c) {
  CheckMember(Path{&path, "x"}, v.x(), c);
  CheckMember(Path{&path, "y"}, v.y(), c);
}
void CheckMember(const Path& path, const Mat2& m, Checker& c) {
  for (std::size_t r = 0; r < 2; ++r) {
    const Path row{&path, {}, r};
    for (std::size_t col = 0; col < 2; ++col)
      CheckMember(Path{&row, {}, col}, m(static_cast<int>(r), static_cast<int>(col)), c);
  }
}
template <NamedEnum E>
void CheckMember(const Path& path, E v, Checker& c) {
  if (!IsKnown(v)) {
    c.Fail(RejectReason::kUnknownEnumerator,
           fmt::format("{} = {}: not a {}", path.str(), static_cast<int>(v), EnumNames<E>::kType));
  }
}
template <HasFields T>
void CheckMember(const Path& path, const T& v, Checker& c);
template <typename T>
void CheckMember(const Path& path, const std::vector<T>& v, Checker& c) {
  for (std::size_t i = 0; i < v.size(); ++i) CheckMember(Path{&path, {}, i}, v[i], c);
}
// Strings, integers and booleans cannot be malformed.
void CheckMember(const Path& /*path*/, const std::string& /*v*/, Checker& /*c*/) {}
void CheckMember(const Path& /*path*/, std::int64_t /*v*/, Checker& /*c*/) {}
void CheckMember(const Path& /*path*/, std::uint32_t /*v*/, Checker& /*c*/) {}
void CheckMember(const Path& /*path*/, bool /*v*/, Checker& /*c*/) {}

template <HasFields T>
void CheckMember(const Path& path, const T& v, Checker& c) {
  ForEachField<T>([&](const auto& field) {
    CheckMember(Path{path.name.empty() && path.parent == nullptr ? nullptr : &path, field.name},
                v.*field.domain, c);
  });
}

template <HasFields T>
Checker CheckFields(const T& m) {
  Checker c;
  CheckMember(Path{}, m, c);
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
// NaN and infinity fail the generic finiteness check first, so the negative
// checks below only ever report a finite negative value.
void Speed(Checker& c, std::string_view name, double s) {
  c.Fail(RejectReason::kNegativeSpeed, CheckNonNegative(name, s, "negative speed"));
  if (s > kMaxSpeedMps) {
    c.Fail(RejectReason::kSpeedOutOfRange,
           fmt::format("{} = {}: more than {} m/s", name, s, kMaxSpeedMps));
  }
}
void Radius(Checker& c, std::string_view name, double r) {
  c.Fail(RejectReason::kNegativeRadius, CheckNonNegative(name, r, "negative radius"));
}
void Distance(Checker& c, std::string_view name, double d) {
  c.Fail(RejectReason::kNegativeDistance, CheckNonNegative(name, d, "negative distance"));
}
void Covariance(Checker& c, std::string_view name, const Mat2& m) {
  for (int i = 0; i < 2; ++i) {
    if (!IsNonNegative(m(i, i))) {  // the name is formatted only for a rejection
      c.Fail(RejectReason::kNegativeVariance,
             MakeIssue(fmt::format("{}[{}][{}]", name, i, i), m(i, i), "negative variance"));
    }
  }
}

// What a top-level field means, by its IDL name (names are the contract,
// DESIGN.md §3, so one table serves every message): which check beyond the
// generic ones it gets. A field not listed gets none.
enum class Meaning {
  kNone,
  kRequiredId,
  kPosition,
  kVelocity,
  kSpeed,
  kRadius,
  kDistance,
  kCovariance
};

constexpr Meaning MeaningOf(std::string_view name) {
  constexpr std::pair<std::string_view, Meaning> kTable[] = {
      {"vehicle_id", Meaning::kRequiredId},
      {"sensor_id", Meaning::kRequiredId},
      {"track_id", Meaning::kRequiredId},
      {"first_id", Meaning::kRequiredId},
      {"second_id", Meaning::kRequiredId},
      {"object_id", Meaning::kRequiredId},
      {"service_id", Meaning::kRequiredId},
      {"position", Meaning::kPosition},
      {"waypoints", Meaning::kPosition},
      {"velocity", Meaning::kVelocity},
      {"command", Meaning::kVelocity},
      {"max_speed_mps", Meaning::kSpeed},
      {"speed_limit_mps", Meaning::kSpeed},
      {"safety_radius_m", Meaning::kRadius},
      {"avoidance_radius_m", Meaning::kRadius},
      {"radius_m", Meaning::kRadius},
      {"distance_m", Meaning::kDistance},
      {"filtered_distance_m", Meaning::kDistance},
      {"distance_at_cpa_m", Meaning::kDistance},
      {"covariance", Meaning::kCovariance},
      {"position_covariance", Meaning::kCovariance},
  };
  for (const auto& [field, meaning] : kTable) {
    if (field == name) return meaning;
  }
  return Meaning::kNone;
}

// The meaning of each field of T, in field-table order, found at compile time.
template <HasFields T>
constexpr auto kMeanings = std::apply(
    [](const auto&... field) {
      return std::array<Meaning, sizeof...(field)>{MeaningOf(field.name)...};
    },
    Fields<T>::kAll);

void CheckMeaning(Checker& c, Meaning meaning, std::string_view name, const std::string& v) {
  if (meaning == Meaning::kRequiredId) NotEmpty(c, name, v);
}
void CheckMeaning(Checker& c, Meaning meaning, std::string_view name, const Vec2& v) {
  if (meaning == Meaning::kPosition) Position(c, name, v);
  if (meaning == Meaning::kVelocity) Velocity(c, name, v);
}
void CheckMeaning(Checker& c, Meaning meaning, std::string_view name, double v) {
  if (meaning == Meaning::kSpeed) Speed(c, name, v);
  if (meaning == Meaning::kRadius) Radius(c, name, v);
  if (meaning == Meaning::kDistance) Distance(c, name, v);
}
void CheckMeaning(Checker& c, Meaning meaning, std::string_view name, const Mat2& v) {
  if (meaning == Meaning::kCovariance) Covariance(c, name, v);
}
void CheckMeaning(Checker& c, Meaning meaning, std::string_view name,
                  const std::vector<Vec2>& points) {
  if (meaning != Meaning::kPosition) return;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].norm() > kMaxPositionM) Position(c, fmt::format("{}[{}]", name, i), points[i]);
  }
}
template <typename Other>
void CheckMeaning(Checker& /*c*/, Meaning /*meaning*/, std::string_view /*name*/,
                  const Other& /*v*/) {}

// The generic checks of every field first, then those of the fields'
// meanings in field order; the first problem found is the rejection.
template <HasFields T>
std::optional<Rejection> ValidateFields(const T& m) {
  Checker c = CheckFields(m);
  std::size_t i = 0;
  ForEachField<T>(
      [&](const auto& field) { CheckMeaning(c, kMeanings<T>[i++], field.name, m.*field.domain); });
  return std::move(c).Result();
}

}  // namespace

std::optional<Rejection> Validate(const VehicleState& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const Mission& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const Plot& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const Track& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const ConflictAlert& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const TruthState& m) { return ValidateFields(m); }
std::optional<Rejection> Validate(const ServiceStatus& m) { return ValidateFields(m); }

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
