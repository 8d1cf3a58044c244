#pragma once

/// Validation of received samples at the bus boundary (issue 4): a sample
/// with a non-finite number, a negative radius, speed, distance or variance,
/// an empty id, an unknown enumerator or an absurd value is rejected before
/// anything downstream sees it. Pure functions over the domain types; the
/// Reader counts and logs what they reject.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "wellclear/core/messages.hpp"

namespace spdlog {
class logger;
}

namespace wellclear::bus {

/// |position| above this is absurd (1000 km from the origin of the plane).
inline constexpr double kMaxPositionM = 1.0e6;
/// A speed above this is absurd for anything wellclear tracks.
inline constexpr double kMaxSpeedMps = 400.0;

enum class RejectReason : std::size_t {
  kNonFinite,
  kEmptyId,
  kNegativeRadius,
  kNegativeSpeed,
  kNegativeDistance,
  kNegativeVariance,
  kPositionOutOfRange,
  kSpeedOutOfRange,
  kUnknownEnumerator,
};
inline constexpr std::size_t kRejectReasonCount = 9;

/// "non_finite", "empty_id", ... (used in counter names and logs).
std::string_view ReasonName(RejectReason reason);

/// Why a sample was rejected; `message` names the field and its value, e.g.
/// "position.x = nan: not a finite number".
struct Rejection {
  RejectReason reason;
  std::string message;
};

/// The first problem of a message, or nothing when it is acceptable.
std::optional<Rejection> Validate(const VehicleState& m);
std::optional<Rejection> Validate(const Mission& m);
std::optional<Rejection> Validate(const Plot& m);
std::optional<Rejection> Validate(const Track& m);
std::optional<Rejection> Validate(const ConflictAlert& m);
std::optional<Rejection> Validate(const TruthState& m);
std::optional<Rejection> Validate(const ServiceStatus& m);

/// Rejections of one topic, counted per reason and logged once per reason
/// with rate limiting: the first rejection of a reason is logged at once;
/// later ones of that reason at most once per `interval`, as one line that
/// says how many were rejected since the last line.
class RejectionLog {
 public:
  RejectionLog(std::string topic, std::shared_ptr<spdlog::logger> logger,
               std::chrono::nanoseconds interval = std::chrono::seconds(10));

  /// Counts `rejection` and logs it if its reason is due; `now_ns` is a
  /// monotonic clock in ns. Returns whether it logged.
  bool Record(const Rejection& rejection, std::int64_t now_ns);

  [[nodiscard]] std::uint64_t total() const { return total_; }
  [[nodiscard]] std::uint64_t count(RejectReason reason) const {
    return per_reason_[static_cast<std::size_t>(reason)].count;
  }

 private:
  struct PerReason {
    std::uint64_t count = 0;
    std::uint64_t unlogged = 0;  // rejected since the last line about this reason
    std::optional<std::int64_t> last_log_ns;
  };

  std::string topic_;
  std::shared_ptr<spdlog::logger> logger_;
  std::int64_t interval_ns_;
  std::uint64_t total_ = 0;
  std::array<PerReason, kRejectReasonCount> per_reason_{};
};

}  // namespace wellclear::bus
