#pragma once

// One vehicle agent's decisions, free of DDS and clocks so they can be tested
// directly: its table of tracks and vehicles (which are obstacles, when they
// are stale), the route from configuration or a Mission, and the FAILSAFE
// policy; each tick flies the guidance step (step.hpp) over a World built
// from the table. The agent service (services/vehicle_agent) feeds it
// samples and ticks it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/guidance/step.hpp"
#include "wellclear/guidance/world.hpp"

namespace wellclear::guidance {

struct AgentSettings {
  std::string id;
  avoidance::VehicleParams vehicle;
  avoidance::LawParams law;
  double arrival_tolerance_m = 1.0;
  /// Tracks and vehicle states not heard from for this long are dropped, and
  /// a tracker heartbeat missing this long means surveillance is lost.
  double staleness_timeout_s = 1.0;
  /// r_k is inflated by κ·sqrt(λmax(P_pos)) (DESIGN.md §4); 0 = off.
  double uncertainty_kappa = 0.0;
  /// r_k is inflated by ‖v_k‖ × this: a latency's worst case (docs/safety.md); 0 = off.
  double latency_margin_s = 0.0;
  bool combine_parallel_obstacles = true;
  double combine_velocity_tolerance_mps = avoidance::kDefaultCombineVelocityToleranceMps;
  /// Benchmarks only: false groups by trying every pair of tracks (the same
  /// groups as the grid, in O(n²)).
  bool combine_with_grid = true;
  /// Wait in IDLE until a tracker heartbeat has been seen.
  bool require_surveillance = false;
  /// FAILSAFE: the radius of a last-known obstacle grows by this much per
  /// second of its age (how far it may have strayed from its propagation).
  double failsafe_radius_growth_mps = 1.0;
  /// FAILSAFE: last-known obstacles older than this are forgotten.
  double failsafe_max_track_age_s = 30.0;
  /// Tests and demos only: fly the route ignoring every obstacle.
  bool avoidance_enabled = true;
  /// The layer the vehicle holds (m above the origin; an autopilot backend
  /// reports the real one, SetAltitude) and its volumes' half heights h_s,
  /// h_a (kUnboundedHeight: every altitude, the paper's plane).
  double altitude_m = 0.0;
  double safety_half_height_m = kUnboundedHeight;
  double avoidance_half_height_m = kUnboundedHeight;
  /// OnTrack's answer: a track wants a step when it is within r_a plus what
  /// it and the vehicle can close in this long (s) of the vehicle's last
  /// position.
  double track_wake_look_ahead_s = 1.0;
};

/// Something the agent wants logged (it never logs itself).
struct AgentEvent {
  enum class Kind {
    kMissionApplied,        ///< a Mission replaced the route (detail: revision)
    kWaypointPassed,        ///< moved on to the next waypoint
    kArrived,               ///< reached the last waypoint
    kFlyingWithoutTracker,  ///< once: no tracker heartbeat seen, flying on tracks alone
    kFailsafeEntered,       ///< tracker heartbeat lost
    kFailsafeCleared,       ///< tracker heartbeat back
  };
  Kind kind;
  std::string detail;
};

/// One obstacle as the law saw it at a tick (propagated, inflated).
struct ObstacleInUse {
  std::string_view id;           ///< valid until the next call that changes the agent
  Vec2 position = Vec2::Zero();  ///< propagated to the tick
  Vec2 velocity = Vec2::Zero();
  Vec2 filtered_position = Vec2::Zero();  ///< p + v/l (a vehicle's own l_j)
  double radius_m = 0.0;                  ///< inflated
  bool is_vehicle = false;
  StampNs source_stamp_ns = 0;  ///< Track::source_stamp_ns; 0 for a vehicle
};

struct TickResult {
  Vec2 command = Vec2::Zero();  ///< v_c for the backend
  VehicleMode mode = VehicleMode::kIdle;
  std::uint32_t waypoint_index = 0;
  std::string nearest_obstacle_id;     ///< empty when nothing is known
  double nearest_clearance_m = 0.0;    ///< ‖ξ − ξ_k‖ − r_k of the nearest real obstacle
  int active_obstacles = 0;            ///< inside the avoidance area
  StampNs newest_source_stamp_ns = 0;  ///< newest Track::source_stamp_ns among the obstacles used
  std::vector<AgentEvent> events;
};

class AgentCore {
 public:
  explicit AgentCore(AgentSettings settings);

  /// The route from configuration (may be empty: wait for a Mission).
  void SetRoute(std::vector<Vec2> route);
  /// A Mission for this vehicle replaces the route at once, unless it is the
  /// revision already flying (transient-local redelivery). Returns whether it
  /// was applied.
  bool OnMission(const Mission& mission);
  /// Stores the track; returns whether it may change the next step (within
  /// r_a + (v_m + ‖v_k‖)·track_wake_look_ahead_s + r_k of the vehicle's last
  /// position, or no step yet): the agent steps at once only for those.
  bool OnTrack(const Track& track, StampNs received_ns);
  void OnVehicleState(const VehicleState& state, StampNs received_ns);
  /// A ServiceStatus of a tracker: the surveillance heartbeat.
  void OnTrackerHeartbeat(StampNs received_ns);
  /// The vehicle's measured altitude (m above the origin) and vertical
  /// speed, from its backend; until then the settings' altitude.
  void SetAltitude(double altitude_m, double vertical_speed_mps);
  [[nodiscard]] double altitude_m() const { return altitude_m_; }
  [[nodiscard]] double vertical_speed_mps() const { return vertical_speed_mps_; }

  /// One control step at `now_ns` (the clock the stamps are in) from the
  /// vehicle's own state.
  TickResult Tick(const avoidance::Kinematics& own, StampNs now_ns);

  [[nodiscard]] const AgentSettings& settings() const { return settings_; }
  [[nodiscard]] const std::vector<Vec2>& route() const { return route_; }
  [[nodiscard]] std::uint32_t mission_revision() const { return mission_revision_; }
  /// The obstacles of the last tick, tracks (uncombined) then vehicles.
  [[nodiscard]] const std::vector<ObstacleInUse>& obstacles_in_use() const;

 private:
  // What a tick takes of a Track (the rest of the sample is not kept).
  struct TrackSlot {
    std::string track_id;  // the table's key for this slot
    std::string external_id;
    bool used = false;  // false: on the free list
    bool deleted = false;
    StampNs received_ns = 0;
    StampNs source_stamp_ns = 0;
    KnownObstacle known;  // h_k = 0: a track's altitude is a point (the tracker's estimate)
  };
  struct VehicleEntry {
    VehicleState state;
    StampNs received_ns = 0;
  };

  [[nodiscard]] bool SurveillanceLost(StampNs now_ns) const;
  /// z_i and h_a,i: which obstacles the law takes.
  [[nodiscard]] VerticalExtent band() const {
    return {altitude_m_, settings_.avoidance_half_height_m};
  }
  void UpdateFailsafe(const Vec2& xi, StampNs now_ns, TickResult& out);
  [[nodiscard]] Goal ChooseGoal(const Vec2& xi);
  void CollectObstacles(StampNs now_ns, bool failsafe, TickResult& out);
  /// The slot of a track id, a new one (from the free list first) for an id not in the table.
  [[nodiscard]] std::uint32_t SlotFor(const std::string& track_id);
  void FreeSlot(std::uint32_t slot);

  AgentSettings settings_;
  std::vector<Vec2> route_;
  std::uint32_t waypoint_index_ = 0;
  std::uint32_t mission_revision_ = 0;
  bool has_mission_ = false;
  bool arrived_reported_ = false;
  // The track table: slots in one array (a tick walks them in order; a
  // dropped track's slot goes on the free list and is taken again by the
  // next new track) and the slot of each track id.
  std::vector<TrackSlot> slots_;
  std::vector<std::uint32_t> free_slots_;
  std::unordered_map<std::string, std::uint32_t> slot_of_;
  // The slots OnTrack found, in the order of the calls since the last tick:
  // a tracker sends its tracks in the same order every cycle, so the n-th
  // call is usually for the n-th slot again and needs no hashing (a hint is
  // taken when the slot still holds that id).
  std::vector<std::uint32_t> track_hints_;
  std::size_t track_calls_ = 0;
  std::unordered_map<std::string, VehicleEntry> vehicles_;
  std::unordered_map<std::string, bool> cooperative_ids_;  // every vehicle_id ever heard
  std::optional<StampNs> last_tracker_heartbeat_ns_;
  bool failsafe_ = false;
  bool said_no_tracker_ = false;
  std::optional<Vec2> hold_point_;  // where it waits while IDLE or in FAILSAFE
  std::optional<StampNs> first_tick_ns_;
  double speed_limit_mps_ = 0.0;       // from the Mission; 0 = none
  std::optional<Vec2> last_position_;  // the vehicle's, at the last step
  double altitude_m_ = 0.0;
  double vertical_speed_mps_ = 0.0;
  std::vector<AgentEvent> pending_events_;
  // The last tick's view: obstacles then vehicles in the World's order, with
  // where each one's id is (an obstacle's slot stays in use until the next
  // tick); in_use_ is formed from them on demand, again after a new slot
  // (the slots may have moved).
  World world_;
  Guidance guidance_;
  std::vector<std::uint32_t> obstacle_slots_;
  std::vector<std::string_view> vehicle_ids_;
  mutable std::vector<ObstacleInUse> in_use_;
  mutable bool in_use_current_ = false;
};

}  // namespace wellclear::guidance
