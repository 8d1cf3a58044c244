#include "agent_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "wellclear/agent.pb.h"
#include "wellclear/config/law_params.hpp"
#include "wellclear/config/origin.hpp"
#include "wellclear/config/scenario_file.hpp"
#include "wellclear/config/sectors.hpp"
#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/checks.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/core/vertical.hpp"
#include "wellclear/geo/altitude.hpp"
#include "wellclear/net/serial.hpp"

namespace wellclear::agent {
namespace {

// The proto package is wellclear.config: spell the domain Vec2 in full.
::wellclear::Vec2 ToVec2(const config::Vec2& v) { return {v.x(), v.y()}; }

}  // namespace

Result<Vec2> ParsePoint(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return Error{"'" + text + "': expected X,Y in metres"};
  const std::string xs = text.substr(0, comma), ys = text.substr(comma + 1);
  char* end_x = nullptr;
  char* end_y = nullptr;
  const double x = std::strtod(xs.c_str(), &end_x);
  const double y = std::strtod(ys.c_str(), &end_y);
  if (xs.empty() || ys.empty() || *end_x != '\0' || *end_y != '\0' || !std::isfinite(x) ||
      !std::isfinite(y)) {
    return Error{"'" + text + "': expected X,Y in metres"};
  }
  return Vec2(x, y);
}

Result<std::vector<Vec2>> ParseRoute(const std::string& text) {
  std::vector<Vec2> route;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string point = text.substr(start, end - start);
    if (!point.empty()) {
      Result<Vec2> p = ParsePoint(point);
      if (!p) return Error{"route: " + p.error().message};
      route.push_back(p.value());
    }
    start = end + 1;
  }
  return route;
}

namespace {

// The file's fields (unset: the defaults); --id replaces the file's id.
void ReadAgentFields(const config::AgentConfig& proto, const AgentOverrides& overrides,
                     AgentOptions& out) {
  guidance::AgentSettings& s = out.settings;
  s.id = overrides.id.value_or(proto.id());
  s.vehicle = {proto.max_speed_mps(), proto.gain_l(), proto.safety_radius_m(),
               proto.avoidance_radius_m()};
  s.law = config::MergeLaw({&proto.law()});
  if (proto.has_arrival_tolerance_m()) s.arrival_tolerance_m = proto.arrival_tolerance_m();
  if (proto.has_track_staleness_s()) s.staleness_timeout_s = proto.track_staleness_s();
  if (proto.has_uncertainty_kappa()) s.uncertainty_kappa = proto.uncertainty_kappa();
  if (proto.has_latency_margin_s()) s.latency_margin_s = proto.latency_margin_s();
  if (proto.has_combine_parallel_obstacles())
    s.combine_parallel_obstacles = proto.combine_parallel_obstacles();
  if (proto.has_combine_velocity_tolerance_mps()) {
    s.combine_velocity_tolerance_mps = proto.combine_velocity_tolerance_mps();
  }
  if (proto.has_require_surveillance()) s.require_surveillance = proto.require_surveillance();
  if (proto.has_failsafe_radius_growth_mps())
    s.failsafe_radius_growth_mps = proto.failsafe_radius_growth_mps();
  if (proto.has_failsafe_max_track_age_s())
    s.failsafe_max_track_age_s = proto.failsafe_max_track_age_s();
  if (proto.has_avoidance_enabled()) s.avoidance_enabled = proto.avoidance_enabled();
  if (proto.has_altitude_m()) s.altitude_m = proto.altitude_m();  // MAVLINK: ReadMavlink
  if (proto.has_safety_half_height_m()) s.safety_half_height_m = proto.safety_half_height_m();
  if (proto.has_avoidance_half_height_m())
    s.avoidance_half_height_m = proto.avoidance_half_height_m();
  out.initial = {ToVec2(proto.position()), ToVec2(proto.velocity())};
  for (const auto& w : proto.route()) out.route.push_back(ToVec2(w));
  if (proto.has_control_rate_hz()) out.control_rate_hz = proto.control_rate_hz();
  out.state_rate_hz = proto.has_state_rate_hz() ? proto.state_rate_hz() : out.control_rate_hz;
  out.domain_id = proto.has_domain_id() ? proto.domain_id() : 0;
  if (proto.has_tick_on_track()) out.tick_on_track = proto.tick_on_track();
  if (proto.has_min_step_interval_s()) out.min_step_interval_s = proto.min_step_interval_s();
  if (proto.has_receive_in_listener()) out.receive_in_listener = proto.receive_in_listener();
  if (proto.has_track_wake_look_ahead_s())
    s.track_wake_look_ahead_s = proto.track_wake_look_ahead_s();
  out.backend = config::AgentConfig::Backend_Name(proto.backend());
}

// An endpoint's host (default 127.0.0.1) and port (1–65535).
void ReadEndpoint(const config::Endpoint& e, const char* name, MavlinkLinkOptions& link,
                  config::FileIssues& issues) {
  link.host = e.host().empty() ? "127.0.0.1" : e.host();
  if (e.port() < 1 || e.port() > 65535) {
    issues.Add({{"mavlink"}, {name}, {"port"}},
               "port = " + std::to_string(e.port()) + ": must be 1 to 65535");
  }
  link.port = static_cast<std::uint16_t>(e.port());
}

// backend MAVLINK: the `mavlink` block and the origin it needs.
void ReadMavlink(const config::AgentConfig& proto, AgentOptions& out, config::FileIssues& issues) {
  if (proto.backend() != config::AgentConfig::MAVLINK) {
    if (proto.has_mavlink()) issues.Add({{"mavlink"}}, "mavlink: only with backend: MAVLINK");
    return;
  }
  const config::MavlinkBackend& p = proto.mavlink();
  MavlinkOptions m;
  using Kind = MavlinkLinkOptions::Kind;
  const auto endpoint = [&](Kind kind, const config::Endpoint& e, const char* name) {
    m.link.kind = kind;
    ReadEndpoint(e, name, m.link, issues);
  };
  switch (p.link_case()) {
    case config::MavlinkBackend::kUdpListen:
      endpoint(Kind::kUdpListen, p.udp_listen(), "udp_listen");
      break;
    case config::MavlinkBackend::kUdpConnect:
      endpoint(Kind::kUdpConnect, p.udp_connect(), "udp_connect");
      break;
    case config::MavlinkBackend::kTcpConnect:
      endpoint(Kind::kTcpConnect, p.tcp_connect(), "tcp_connect");
      break;
    case config::MavlinkBackend::kSerial:
      m.link.kind = Kind::kSerial;
      m.link.device = p.serial().device();
      if (m.link.device.empty())
        issues.Add({{"mavlink"}, {"serial"}, {"device"}}, "device: missing");
      if (p.serial().baud() != 0) m.link.baud = p.serial().baud();
      if (!net::IsStandardBaud(m.link.baud)) {
        issues.Add({{"mavlink"}, {"serial"}, {"baud"}},
                   "baud = " + std::to_string(m.link.baud) + ": not a standard rate");
      }
      break;
    case config::MavlinkBackend::LINK_NOT_SET:
      break;  // udp listen 127.0.0.1:14540, PX4 SITL's offboard port
  }
  AutopilotOptions& a = m.autopilot;
  a.kind = p.autopilot() == config::MavlinkBackend::ARDUPILOT ? AutopilotKind::kArduPilot
                                                              : AutopilotKind::kPx4;
  const std::pair<const char*, std::optional<std::uint32_t>> ids[] = {
      {"target_system", p.has_target_system() ? std::optional(p.target_system()) : std::nullopt},
      {"target_component",
       p.has_target_component() ? std::optional(p.target_component()) : std::nullopt},
      {"own_system", p.has_own_system() ? std::optional(p.own_system()) : std::nullopt},
      {"own_component", p.has_own_component() ? std::optional(p.own_component()) : std::nullopt}};
  std::uint8_t* targets[] = {&a.target_system, &a.target_component, &a.own_system,
                             &a.own_component};
  for (std::size_t i = 0; i < std::size(ids); ++i) {
    const auto& [field, value] = ids[i];
    if (!value) continue;
    // 0 is "the first heard" for the target's, "broadcast" (not a sender) for ours.
    const std::uint32_t lowest = i < 2 ? 0 : 1;
    if (*value < lowest || *value > 255) {
      issues.Add({{"mavlink"}, {field}}, std::string(field) + " = " + std::to_string(*value) +
                                             ": must be " + std::to_string(lowest) + " to 255");
    }
    *targets[i] = static_cast<std::uint8_t>(*value);
  }
  if (p.has_setpoint_rate_hz()) a.setpoint_rate_hz = p.setpoint_rate_hz();
  if (p.has_position_rate_hz()) a.position_rate_hz = p.position_rate_hz();
  if (p.has_link_timeout_s()) a.link_timeout_s = p.link_timeout_s();
  if (p.has_altitude_m()) a.layer_altitude_m = p.altitude_m();
  // Until the autopilot reports its altitude, the agent's is the layer's.
  if (!proto.has_altitude_m()) out.settings.altitude_m = a.layer_altitude_m;
  a.arm = p.arm();
  m.resume = p.resume();
  m.adsb_from_autopilot = p.adsb_from_autopilot();
  if (p.has_adsb_position_sigma_m()) m.adsb_position_sigma_m = p.adsb_position_sigma_m();
  if (p.has_geoid_undulation_m()) {
    a.geoid_undulation_m = p.geoid_undulation_m();
    if (!(std::abs(p.geoid_undulation_m()) <= geo::kMaxGeoidUndulationM)) {
      issues.Add({{"mavlink"}, {"geoid_undulation_m"}},
                 "geoid_undulation_m = " + FormatNumber(p.geoid_undulation_m()) +
                     ": must be within +-" + FormatNumber(geo::kMaxGeoidUndulationM) + " m");
    }
  }
  if (p.has_qnh_hpa()) m.qnh_hpa = p.qnh_hpa();
  issues.Add(CheckRange("qnh_hpa", m.qnh_hpa, geo::kMinQnhHpa, geo::kMaxQnhHpa,
                        "must be within 850 to 1100 hPa"),
             {{"mavlink"}, {"qnh_hpa"}});
  // Setpoints faster than 2 Hz: PX4 leaves OFFBOARD below that.
  issues.Add(CheckRange("setpoint_rate_hz", a.setpoint_rate_hz, 2.0, 1000.0, "must be 2 to 1000"),
             {{"mavlink"}, {"setpoint_rate_hz"}});
  issues.Add(CheckRange("position_rate_hz", a.position_rate_hz, 1.0, 1000.0, "must be 1 to 1000"),
             {{"mavlink"}, {"position_rate_hz"}});
  issues.Add(CheckPositive("link_timeout_s", a.link_timeout_s), {{"mavlink"}, {"link_timeout_s"}});
  issues.Add(CheckPositive("altitude_m", a.layer_altitude_m), {{"mavlink"}, {"altitude_m"}});
  issues.Add(CheckPositive("adsb_position_sigma_m", m.adsb_position_sigma_m),
             {{"mavlink"}, {"adsb_position_sigma_m"}});
  if (!proto.has_origin()) {
    issues.Add({{"origin"}},
               "origin: missing (backend MAVLINK places the autopilot's EKF origin through it)");
  } else {
    issues.AddUnder({{"origin"}}, config::CheckOrigin(proto.origin()));
    a.origin = config::ToGeodetic(proto.origin());
  }
  m.vehicle_id = out.settings.id;
  out.mavlink = m;
}

// --scenario (start, route and parameters of the vehicle --id), --start,
// --route, in that order; an error names the flag.
Result<void> ApplyOverrides(const AgentOverrides& overrides, AgentOptions& out) {
  guidance::AgentSettings& s = out.settings;
  if (overrides.scenario) {
    Result<config::LoadedScenario> loaded = config::LoadScenarioFile(*overrides.scenario);
    if (!loaded) return Error{"--scenario: " + loaded.error().message};
    const std::vector<sim::VehicleSpec>& vehicles = loaded.value().scenario.vehicles;
    const auto spec = std::find_if(vehicles.begin(), vehicles.end(),
                                   [&](const sim::VehicleSpec& v) { return v.id == s.id; });
    if (spec == vehicles.end()) {
      std::string ids;
      for (const sim::VehicleSpec& v : vehicles) ids += (ids.empty() ? "" : ", ") + v.id;
      return Error{"--scenario " + *overrides.scenario + ": no vehicle '" + s.id +
                   "' (vehicles: " + (ids.empty() ? "none" : ids) + ")"};
    }
    s.vehicle = spec->params;
    s.law = spec->law;
    s.arrival_tolerance_m = spec->arrival_tolerance_m;
    out.initial = {spec->position, spec->velocity};
    out.route = spec->waypoints;
  }
  if (overrides.start) {
    Result<Vec2> start = ParsePoint(*overrides.start);
    if (!start) return Error{"--start " + start.error().message};
    out.initial.position = start.value();
  }
  if (overrides.route) {
    Result<std::vector<Vec2>> route = ParseRoute(*overrides.route);
    if (!route) return Error{"--route " + route.error().message};
    out.route = route.value();
  }
  return {};
}

// Every field's check, then (when those pass) the law's constraints; the
// law's warnings go to `warnings` with the file and line.
void CheckAgentOptions(const AgentOptions& out, config::FileIssues& issues,
                       std::vector<std::string>* warnings) {
  const guidance::AgentSettings& s = out.settings;
  issues.Add(CheckNotEmpty("id", s.id, "missing (set it in the file or with --id)"));
  const std::pair<const char*, double> positive[] = {
      {"max_speed_mps", s.vehicle.max_speed_mps},
      {"gain_l", s.vehicle.gain_l},
      {"safety_radius_m", s.vehicle.safety_radius_m},
      {"avoidance_radius_m", s.vehicle.avoidance_radius_m},
      {"arrival_tolerance_m", s.arrival_tolerance_m},
      {"control_rate_hz", out.control_rate_hz},
      {"state_rate_hz", out.state_rate_hz},
      {"track_staleness_s", s.staleness_timeout_s},
      {"failsafe_max_track_age_s", s.failsafe_max_track_age_s}};
  for (const auto& [field, value] : positive)
    issues.Add(CheckPositive(field, value, "missing or not > 0"));
  issues.Add(CheckNonNegative("uncertainty_kappa", s.uncertainty_kappa));
  issues.Add(CheckNonNegative("latency_margin_s", s.latency_margin_s));
  issues.Add(CheckNonNegative("min_step_interval_s", out.min_step_interval_s));
  issues.Add(CheckNonNegative("track_wake_look_ahead_s", s.track_wake_look_ahead_s));
  issues.Add(CheckFinite("altitude_m", s.altitude_m));
  if (s.safety_half_height_m != kUnboundedHeight)
    issues.Add(CheckPositive("safety_half_height_m", s.safety_half_height_m));
  if (s.avoidance_half_height_m != kUnboundedHeight) {
    issues.Add(CheckPositive("avoidance_half_height_m", s.avoidance_half_height_m));
    if (!(s.avoidance_half_height_m >= s.safety_half_height_m)) {
      issues.Add({{"avoidance_half_height_m"}},
                 "avoidance_half_height_m = " + FormatNumber(s.avoidance_half_height_m) +
                     ": must be ≥ safety_half_height_m (h_a ≥ h_s; an unset h_s is unbounded)");
    }
  }
  issues.Add(CheckNonNegative("failsafe_radius_growth_mps", s.failsafe_radius_growth_mps));
  issues.Add(CheckNonNegative("combine_velocity_tolerance_mps", s.combine_velocity_tolerance_mps));
  // A reach shorter than what this vehicle's step may need: an obstacle
  // there is heard only once it is nearer (reach_m is the airspace's).
  const double needs_m =
      s.vehicle.avoidance_radius_m + s.vehicle.max_speed_mps * s.track_wake_look_ahead_s;
  if (out.sectors && out.sectors->reach_m < needs_m && warnings != nullptr) {
    warnings->push_back(
        issues.where().Prefix({{"sectors"}, {"reach_m"}}) +
        "reach_m = " + FormatNumber(out.sectors->reach_m) +
        ": less than avoidance_radius_m + max_speed_mps x track_wake_look_ahead_s (" +
        FormatNumber(needs_m) +
        " m); an obstacle beyond it is not received until it is within reach_m");
  }
  if (issues.empty()) {
    const avoidance::Validation law = avoidance::Validate(s.law, s.vehicle);
    for (const Issue& issue : law.errors) issues.Add(issue, avoidance::IssueFieldPath(issue, {}));
    if (warnings != nullptr) {
      for (const Issue& issue : law.warnings) {
        warnings->push_back(issues.where().Prefix(avoidance::IssueFieldPath(issue, {})) +
                            issue.message);
      }
    }
    if (out.initial.velocity.norm() > s.vehicle.max_speed_mps) {
      issues.Add({{"velocity"}},
                 "velocity: initial speed " + FormatNumber(out.initial.velocity.norm()) +
                     " m/s exceeds max_speed_mps = " + FormatNumber(s.vehicle.max_speed_mps));
    }
  }
}

}  // namespace

Result<AgentOptions> ParseAgentConfig(const std::string& text, const std::string& source,
                                      const AgentOverrides& overrides,
                                      std::vector<std::string>* warnings) {
  return config::ParseConfig<config::AgentConfig>(
      text, source,
      [&](const config::AgentConfig& proto, config::FileIssues& issues) -> Result<AgentOptions> {
        AgentOptions out;
        ReadAgentFields(proto, overrides, out);
        if (Result<void> applied = ApplyOverrides(overrides, out); !applied) return applied.error();
        ReadMavlink(proto, out, issues);
        out.sectors = config::ReadSectors(proto, issues);
        CheckAgentOptions(out, issues, warnings);
        return out;
      });
}

Result<AgentOptions> LoadAgentConfig(const std::string& path, const AgentOverrides& overrides,
                                     std::vector<std::string>* warnings) {
  return config::LoadConfigFile(path, [&](const std::string& text, const std::string& source) {
    return ParseAgentConfig(text, source, overrides, warnings);
  });
}

}  // namespace wellclear::agent
