#include "tracker_config.hpp"

#include <cmath>
#include <map>

#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/tracker.pb.h"

namespace wellclear::surveillance {
namespace {

// TrackerConfig field (CheckTrackerConfig) → file field.
std::string FileField(const std::string& field) {
  static const std::map<std::string, std::string> kNames = {
      {"default_radius.radar_m", "radar_radius_m"},
      {"default_radius.adsb_m", "adsb_radius_m"},
      {"default_radius.fused_m", "fused_radius_m"},
      {"cooperative.position_sigma_m", "cooperative_position_sigma_m"},
      {"cooperative.velocity_sigma_mps", "cooperative_velocity_sigma_mps"},
  };
  const auto it = kNames.find(field);
  return it != kNames.end() ? it->second : field;
}

}  // namespace

Result<TrackerOptions> ParseTrackerConfig(const std::string& text, const std::string& source) {
  config::TrackerConfigFile proto;
  Result<config::TextLocations> parsed = config::ParseTextProto(text, source, proto);
  if (!parsed) return parsed.error();
  const config::TextLocations& where = parsed.value();

  std::string errors;
  auto error = [&](const std::string& field, const std::string& message) {
    if (!errors.empty()) errors += '\n';
    errors += where.Prefix({{field}}) + message;
  };

  TrackerOptions out;
  tracking::TrackerConfig& c = out.tracker;
  if (proto.has_service_id()) out.service_id = proto.service_id();
  if (proto.has_publish_rate_hz()) out.publish_rate_hz = proto.publish_rate_hz();
  if (proto.has_process_noise_q()) c.process_noise_q = proto.process_noise_q();
  if (proto.has_gate()) c.gate = proto.gate();
  if (proto.has_confirm_hits()) c.confirm_hits = proto.confirm_hits();
  if (proto.has_confirm_window()) c.confirm_window = proto.confirm_window();
  if (proto.has_coast_after_misses()) c.coast_after_misses = proto.coast_after_misses();
  if (proto.has_coast_time_s()) c.coast_time_s = proto.coast_time_s();
  if (proto.has_identified_coast_after_s())
    c.identified_coast_after_s = proto.identified_coast_after_s();
  if (proto.has_radar_radius_m()) c.default_radius.radar_m = proto.radar_radius_m();
  if (proto.has_adsb_radius_m()) c.default_radius.adsb_m = proto.adsb_radius_m();
  if (proto.has_fused_radius_m()) c.default_radius.fused_m = proto.fused_radius_m();
  if (proto.has_cooperative_position_sigma_m())
    c.cooperative.position_sigma_m = proto.cooperative_position_sigma_m();
  if (proto.has_cooperative_velocity_sigma_mps())
    c.cooperative.velocity_sigma_mps = proto.cooperative_velocity_sigma_mps();
  if (proto.has_vehicle_report_max_age_s())
    out.vehicle_report_max_age_s = proto.vehicle_report_max_age_s();
  if (proto.has_publish_tentative()) out.publish_tentative = proto.publish_tentative();
  if (proto.has_domain_id()) out.domain_id = proto.domain_id();

  if (out.service_id.empty()) error("service_id", "service_id: must not be empty");
  if (!(out.publish_rate_hz > 0.0 && std::isfinite(out.publish_rate_hz)))
    error("publish_rate_hz",
          "publish_rate_hz = " + FormatNumber(out.publish_rate_hz) + ": must be > 0");
  if (!(out.vehicle_report_max_age_s > 0.0 && std::isfinite(out.vehicle_report_max_age_s))) {
    error("vehicle_report_max_age_s",
          "vehicle_report_max_age_s = " + FormatNumber(out.vehicle_report_max_age_s) +
              ": must be > 0");
  }
  for (const tracking::ConfigIssue& issue : tracking::CheckTrackerConfig(c)) {
    error(FileField(issue.field), issue.message);
  }
  if (!errors.empty()) return Error{errors};
  return out;
}

Result<TrackerOptions> LoadTrackerConfig(const std::string& path) {
  Result<std::string> text = config::ReadTextFile(path);
  if (!text) return text.error();
  return ParseTrackerConfig(text.value(), path);
}

}  // namespace wellclear::surveillance
