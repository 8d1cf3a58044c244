#include "traffic_config.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "wellclear/config/origin.hpp"
#include "wellclear/config/scenario_file.hpp"
#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/traffic.pb.h"

namespace wellclear::traffic {

Result<TrafficOptions> LoadTrafficConfig(const std::string& path, const TrafficOverrides& overrides,
                                         std::vector<std::string>* warnings) {
  config::TrafficConfig proto;
  Result<config::TextLocations> parsed = config::ParseTextProtoFile(path, proto);
  if (!parsed) return parsed.error();
  const config::TextLocations& where = parsed.value();

  std::string errors;
  auto error = [&](const FieldPath& field, const std::string& message) {
    if (!errors.empty()) errors += '\n';
    errors += where.Prefix(field) + message;
  };

  TrafficOptions out;
  if (proto.has_service_id()) out.service_id = proto.service_id();
  if (proto.has_seed()) out.seed = proto.seed();
  if (proto.has_truth_rate_hz()) out.truth_rate_hz = proto.truth_rate_hz();
  if (proto.has_motion_step_s()) out.motion_step_s = proto.motion_step_s();
  if (proto.has_domain_id()) out.domain_id = proto.domain_id();
  if (overrides.seed) out.seed = *overrides.seed;

  if (out.service_id.empty()) error({{"service_id"}}, "service_id: must not be empty");
  if (!(out.truth_rate_hz > 0.0 && std::isfinite(out.truth_rate_hz)))
    error({{"truth_rate_hz"}},
          "truth_rate_hz = " + FormatNumber(out.truth_rate_hz) + ": must be > 0");
  if (!(out.motion_step_s > 0.0 && std::isfinite(out.motion_step_s)))
    error({{"motion_step_s"}},
          "motion_step_s = " + FormatNumber(out.motion_step_s) + ": must be > 0");

  std::set<std::string> ids;
  for (int i = 0; i < proto.radars_size(); ++i) {
    const config::RadarConfig& r = proto.radars(i);
    RadarOptions radar;
    sim::RadarParams& p = radar.params;
    p.sensor_id = r.sensor_id();
    p.site_position = {r.site().x(), r.site().y()};
    if (r.has_range_m()) p.range_m = r.range_m();
    if (r.has_update_period_s()) p.update_period_s = r.update_period_s();
    if (r.has_position_sigma_m()) p.position_sigma_m = r.position_sigma_m();
    if (r.has_detection_probability()) p.detection_probability = r.detection_probability();
    if (r.has_false_plots_per_scan()) p.false_plots_per_scan = r.false_plots_per_scan();
    if (r.has_latency_s()) p.latency_s = r.latency_s();
    if (r.has_transponder_probability()) p.transponder_probability = r.transponder_probability();
    if (r.has_transponder_sigma_m()) p.transponder_sigma_m = r.transponder_sigma_m();
    if (r.has_sees_vehicles()) radar.sees_vehicles = r.sees_vehicles();
    if (p.sensor_id.empty()) {
      error({{"radars", i}, {"sensor_id"}}, "sensor_id: missing");
    } else if (!ids.insert(p.sensor_id).second) {
      error({{"radars", i}, {"sensor_id"}}, "sensor_id '" + p.sensor_id + "': used twice");
    }
    for (const sim::Finding& f : sim::CheckRadarParams(p)) {
      FieldPath field = f.path;
      for (FieldStep& step : field) {
        if (step.field == "site_position") step.field = "site";
      }
      field.insert(field.begin(), FieldStep{"radars", i});
      error(field, f.message);
    }
    out.radars.push_back(std::move(radar));
  }

  if (proto.has_sbs_server()) {
    const config::SbsServerConfig& c = proto.sbs_server();
    SbsServerOptions server;
    if (c.has_host()) server.host = c.host();
    if (c.has_port()) {
      if (c.port() > 65535)
        error({{"sbs_server"}, {"port"}},
              "port = " + std::to_string(c.port()) + ": must be 0 to 65535");
      server.port = static_cast<std::uint16_t>(c.port());
    }
    if (server.host.empty()) error({{"sbs_server"}, {"host"}}, "host: must not be empty");
    if (!proto.has_origin()) {
      error({{"origin"}},
            "origin: missing (the SBS-1 server needs the local frame's geodetic origin)");
    }
    out.sbs_server = server;
  }
  if (proto.has_origin()) {
    for (const config::OriginIssue& issue : config::CheckOrigin(proto.origin()))
      error({{"origin"}, {issue.field}}, issue.message);
    out.origin = config::ToGeodetic(proto.origin());
  }

  namespace fs = std::filesystem;
  if (overrides.scenario) {
    out.scenario_path = *overrides.scenario;
  } else if (proto.scenario().empty()) {
    error({{"scenario"}}, "scenario: missing (set it in the file or with --scenario)");
  } else {
    const fs::path given(proto.scenario());
    out.scenario_path =
        given.is_absolute() ? given.string() : (fs::path(path).parent_path() / given).string();
  }
  if (!errors.empty()) return Error{errors};

  Result<config::LoadedScenario> scenario = config::LoadScenarioFile(out.scenario_path);
  if (!scenario) {
    const std::string origin =
        overrides.scenario ? std::string("--scenario: ") : where.Prefix({{"scenario"}});
    return Error{origin + "cannot load the scenario:\n" + scenario.error().message};
  }
  if (warnings != nullptr) {
    for (const std::string& w : scenario.value().warnings) warnings->push_back(w);
  }
  out.scenario = std::move(scenario.value().scenario);
  return out;
}

}  // namespace wellclear::traffic
