#include "wellclear/sim/encounter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/avoidance/traditional.hpp"
#include "wellclear/guidance/step.hpp"
#include "wellclear/sim/random.hpp"

namespace wellclear::sim {
namespace {

constexpr double kStartMargin_m = 5.0;  // obstacles start this far outside the avoidance area
constexpr int kMaxDraws = 10000;        // per obstacle; a redraw is rare (slow relative motion)

// Draws one obstacle that starts outside the avoidance area (see the header).
avoidance::MovingObstacle DrawObstacle(Random& random, const Encounter& e, double cruise_time_s) {
  const double v_m = e.vehicle.max_speed_mps;
  const double l = e.vehicle.gain_l;
  const double distance = e.waypoint.norm();
  const Vec2 xi0 = avoidance::FilteredPosition(e.start.position, e.start.velocity, l);
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const double radius = random.Uniform(1.0, 20.0);
    const double speed =
        e.obstacles_faster ? v_m * random.Uniform(1.0, 2.0) : v_m * random.Uniform(0.2, 0.95);
    const double angle = random.Uniform(0.0, 2.0 * std::numbers::pi);
    const double fraction = random.Uniform(0.2, 0.8);
    const double miss = random.Uniform(-1.0, 1.0) * (e.vehicle.avoidance_radius_m + radius);
    const Vec2 velocity = speed * Vec2(std::cos(angle), std::sin(angle));
    // The miss distance is across the relative motion, so it is the distance
    // at the closest approach to the vehicle flying straight at cruise speed.
    const Vec2 relative = velocity - e.start.velocity;
    const double relative_speed = relative.norm();
    const Vec2 across = relative_speed > 1e-9
                            ? Vec2(Vec2(-relative.y(), relative.x()) / relative_speed)
                            : Vec2::UnitY();
    const double crossing_time = fraction * cruise_time_s;
    const Vec2 crossing = fraction * distance * Vec2::UnitX() + miss * across;
    const Vec2 position = crossing - velocity * crossing_time;
    const Vec2 xi_k = avoidance::FilteredPosition(position, velocity, l);
    if ((xi0 - xi_k).norm() > e.vehicle.avoidance_radius_m + radius + kStartMargin_m) {
      return {position, velocity, radius};
    }
  }
  throw std::logic_error("GenerateEncounter: no obstacle outside the avoidance area");
}

// Whether nothing can happen any more: the vehicle is at its waypoint and
// every obstacle moves away from it, farther than it could be seen to act.
bool Settled(const Encounter& e, double t, double margin_m) {
  for (const avoidance::MovingObstacle& o : e.obstacles) {
    const Vec2 from_waypoint = o.position + o.velocity * t - e.waypoint;
    if (from_waypoint.dot(o.velocity) < 0.0) return false;
    if (from_waypoint.norm() - o.radius_m <= e.vehicle.avoidance_radius_m + margin_m) return false;
  }
  return true;
}

// The vehicle's draws, common to both kinds (the crossing encounters' draws
// come first, in this order). Returns the cruise time T.
double DrawVehicle(Random& random, Encounter& e) {
  e.vehicle.max_speed_mps = random.Uniform(2.0, 10.0);
  e.vehicle.gain_l = random.Uniform(1.0, 5.0);
  e.vehicle.safety_radius_m = random.Uniform(3.0, 15.0);
  e.vehicle.avoidance_radius_m = e.vehicle.safety_radius_m * random.Uniform(1.5, 3.0);
  const double cruise_time_s = random.Uniform(20.0, 40.0);
  e.start = {Vec2::Zero(), Vec2(e.vehicle.max_speed_mps, 0.0)};
  e.waypoint = Vec2(e.vehicle.max_speed_mps * cruise_time_s, 0.0);
  e.time_limit_s = 2.0 * cruise_time_s + 20.0;
  return cruise_time_s;
}

}  // namespace

Encounter GenerateEncounter(std::uint64_t seed, std::uint64_t index) {
  Random random(StreamSeed(seed, index));
  Encounter e;
  e.index = index;
  const double cruise_time_s = DrawVehicle(random, e);
  e.obstacles_faster = random.Uniform() < 0.5;
  const int count = 1 + static_cast<int>(random.Uniform() * 4.0);
  for (int k = 0; k < count; ++k) e.obstacles.push_back(DrawObstacle(random, e, cruise_time_s));
  e.noise_seed = Mix64(StreamSeed(seed, index));
  return e;
}

Encounter GenerateOvertaking(std::uint64_t seed, std::uint64_t index) {
  // Its own stream: an overtaking encounter i is not crossing encounter i.
  Random random(StreamSeed(Mix64(seed ^ 0x6f76657274616b65ULL), index));  // "overtake"
  Encounter e;
  e.index = index;
  e.kind = EncounterKind::kOvertaking;
  DrawVehicle(random, e);
  const double v_m = e.vehicle.max_speed_mps;
  const double r_a = e.vehicle.avoidance_radius_m;
  const double l = e.vehicle.gain_l;
  const Vec2 xi0 = avoidance::FilteredPosition(e.start.position, e.start.velocity, l);
  for (int draw = 0;; ++draw) {
    if (draw == kMaxDraws) throw std::logic_error("GenerateOvertaking: no obstacle outside");
    const double radius = random.Uniform(1.0, 20.0);
    const double speed = v_m * random.Uniform(0.3, 0.7);
    const double heading = random.Uniform(-20.0, 20.0) * std::numbers::pi / 180.0;
    const double ahead = random.Uniform(2.0, 6.0) * r_a + radius;
    const double across = random.Uniform(-0.25, 0.25) * r_a;
    const avoidance::MovingObstacle o{Vec2(ahead, across),
                                      speed * Vec2(std::cos(heading), std::sin(heading)), radius};
    const Vec2 xi_k = avoidance::FilteredPosition(o.position, o.velocity, l);
    if ((xi0 - xi_k).norm() > r_a + radius + kStartMargin_m) {
      e.obstacles.push_back(o);
      break;
    }
  }
  e.noise_seed = Mix64(StreamSeed(seed ^ 0x6f76657274616b65ULL, index));
  return e;
}

Encounter Generate(EncounterKind kind, std::uint64_t seed, std::uint64_t index) {
  return kind == EncounterKind::kOvertaking ? GenerateOvertaking(seed, index)
                                            : GenerateEncounter(seed, index);
}

std::string_view LawName(LawKind law) {
  switch (law) {
    case LawKind::kPaper:
      return "paper";
    case LawKind::kExtended:
      return "extended";
    case LawKind::kTraditional:
      return "traditional";
    case LawKind::kVelocityObstacle:
      return "vo";
  }
  return "?";
}

namespace {

avoidance::LawParams ExtendedLaw(const EncounterSettings& settings) {
  avoidance::LawParams law = settings.law;
  law.closing_speed_tau_s = settings.extensions.closing_speed_tau_s;
  law.look_ahead_s = settings.extensions.look_ahead_s;
  law.vo_filter_horizon_s = settings.extensions.vo_filter_horizon_s;
  law.vo_filter_speed_ratio = settings.extensions.vo_filter_speed_ratio;
  law.overtaking_gain = settings.extensions.overtaking_gain;
  return law;
}

}  // namespace

EncounterOutcome RunEncounter(const Encounter& e, LawKind law, const EncounterSettings& settings) {
  const avoidance::VehicleParams& vehicle = e.vehicle;
  const avoidance::LawParams gains =
      law == LawKind::kExtended ? ExtendedLaw(settings) : settings.law;
  const avoidance::Validation validation = avoidance::Validate(gains, vehicle);
  if (!validation.ok()) {
    throw std::invalid_argument("RunEncounter: " + validation.errors.front().message);
  }
  if (!(settings.control_period_s > 0.0)) {
    throw std::invalid_argument("RunEncounter: control_period_s must be > 0");
  }
  const double h = settings.control_period_s;
  const double l = vehicle.gain_l;
  const Perception& sensor = settings.perception;
  const double lag_s = sensor.tracked || sensor.compensate_latency ? 0.0 : sensor.latency_s;
  const double sigma_m = sensor.tracked ? sensor.radar.sigma_m : sensor.noise_sigma_m;
  double fastest = 0.0;
  for (const avoidance::MovingObstacle& o : e.obstacles)
    fastest = std::max(fastest, o.velocity.norm());
  // An obstacle may look this much closer than it is: latency, 5 σ of noise
  // (a track's error, for the tracked sensor), ξ's lead.
  const double settle_margin_m = fastest * (lag_s + 1.0 / l) + 5.0 * sigma_m + 1.0 +
                                 (sensor.tracked ? fastest * sensor.radar.latency_s : 0.0);

  EncounterOutcome out;
  out.straight_distance_m = (e.waypoint - e.start.position).norm() - settings.arrival_tolerance_m;
  out.straight_time_s = out.straight_distance_m / vehicle.max_speed_mps;
  out.min_filtered_clearance_m = std::numeric_limits<double>::infinity();
  out.min_true_clearance_m = std::numeric_limits<double>::infinity();

  Random noise(e.noise_seed);
  std::optional<TrackedSensor> tracker;
  if (sensor.tracked) tracker.emplace(sensor.radar, e.noise_seed);
  avoidance::Kinematics state = e.start;
  // What the vehicle knows: each obstacle at its stamp, as the agents get it.
  std::vector<guidance::KnownObstacle> seen;
  seen.reserve(e.obstacles.size());
  std::vector<avoidance::MovingObstacle> now_seen;  // propagated to t (traditional, VO)
  std::vector<avoidance::Circle> circles;
  avoidance::CommandResult command_out;
  // The paper's law flies the agents' guidance step on what the sensor shows.
  guidance::World world;
  guidance::Guidance guidance;
  guidance::WorldOptions world_options;
  world_options.combine_parallel_obstacles = settings.combine_parallel_obstacles;
  if (law == LawKind::kExtended) {
    world_options.uncertainty_kappa = settings.extensions.uncertainty_kappa;
    world_options.latency_margin_s = settings.extensions.latency_margin_s;
  }
  const Mat2 raw_covariance = sigma_m * sigma_m * Mat2::Identity();
  const double r_a = vehicle.avoidance_radius_m;
  const guidance::Goal goal{std::span(&e.waypoint, 1), 0, settings.arrival_tolerance_m};

  const long steps = std::lround(e.time_limit_s / h);
  double path_m = 0.0;
  for (long step = 0;; ++step) {
    const double t = static_cast<double>(step) * h;
    // Observe the truth at t.
    const Vec2 xi = avoidance::FilteredPosition(state.position, state.velocity, l);
    for (const avoidance::MovingObstacle& o : e.obstacles) {
      const Vec2 p_k = o.position + o.velocity * t;
      const double filtered_clearance =
          (xi - avoidance::FilteredPosition(p_k, o.velocity, l)).norm() - o.radius_m;
      const double true_clearance = (state.position - p_k).norm() - o.radius_m;
      out.min_filtered_clearance_m = std::min(out.min_filtered_clearance_m, filtered_clearance);
      out.min_true_clearance_m = std::min(out.min_true_clearance_m, true_clearance);
      out.loss_of_separation |= filtered_clearance <= vehicle.safety_radius_m;
      out.collision |= true_clearance < 0.0;
    }
    if (!out.arrived && (state.position - e.waypoint).norm() <= settings.arrival_tolerance_m) {
      out.arrived = true;
      out.arrival_time_s = t;
      out.path_length_m = path_m;
    }
    out.simulated_s = t;
    if (step >= steps || (out.arrived && Settled(e, t, settle_margin_m))) break;

    // What the sensor shows at t. The raw sensor draws noise for every
    // obstacle every step, so every law sees the same noise; the tracked one
    // depends only on the truth and its seed, so every law sees the same tracks.
    const StampNs now_ns = SecondsToNs(t);
    seen.clear();
    if (tracker) {
      for (const SensedObstacle& o : tracker->Observe(t, e.obstacles)) {
        seen.push_back({o.position, o.velocity, o.radius_m, o.stamp_ns, o.position_covariance});
      }
    } else {
      for (const avoidance::MovingObstacle& o : e.obstacles) {
        const Vec2 w(noise.Normal(), noise.Normal());
        seen.push_back({o.position + o.velocity * (t - lag_s) + sensor.noise_sigma_m * w,
                        o.velocity, o.radius_m, now_ns, raw_covariance});
      }
    }
    Vec2 command;
    if (law == LawKind::kPaper || law == LawKind::kExtended) {
      world.Begin(now_ns, world_options);
      for (const guidance::KnownObstacle& o : seen) world.AddObstacle(o);
      const guidance::ReaderView view{r_a};
      world.Finish({std::span(&view, 1)});
      command = guidance.Step(world, {state, vehicle, gains, goal}).command;
    } else {
      now_seen.clear();
      for (const guidance::KnownObstacle& o : seen) {
        now_seen.push_back({guidance::PropagatedPosition(o.position, o.velocity,
                                                         guidance::AgeSeconds(o.stamp_ns, now_ns)),
                            o.velocity, o.radius_m});
      }
      if (law == LawKind::kTraditional) {
        circles.clear();
        for (const avoidance::MovingObstacle& o : now_seen)
          circles.push_back({o.position, o.radius_m});
        avoidance::ComputeTraditionalCommand(state.position, e.waypoint, circles, vehicle, gains,
                                             command_out);
      } else {
        avoidance::ComputeVelocityObstacleCommand(state.position, state.velocity, e.waypoint,
                                                  now_seen, vehicle, gains,
                                                  settings.velocity_obstacle, command_out);
      }
      command = command_out.command;
    }
    const avoidance::Kinematics next = avoidance::StepExact(state, command, l, h);
    path_m += (next.position - state.position).norm();
    state = next;
  }
  if (!out.arrived) out.path_length_m = path_m;
  return out;
}

}  // namespace wellclear::sim
