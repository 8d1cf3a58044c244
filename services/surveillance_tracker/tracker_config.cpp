#include "tracker_config.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "wellclear/config/origin.hpp"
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

// A finite number > 0.
bool Positive(double value) { return value > 0.0 && std::isfinite(value); }

}  // namespace

Result<TrackerOptions> ParseTrackerConfig(const std::string& text, const std::string& source) {
  config::TrackerConfigFile proto;
  Result<config::TextLocations> parsed = config::ParseTextProto(text, source, proto);
  if (!parsed) return parsed.error();
  const config::TextLocations& where = parsed.value();

  std::string errors;
  auto error = [&](const FieldPath& field, const std::string& message) {
    if (!errors.empty()) errors += '\n';
    errors += where.Prefix(field) + message;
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

  if (out.service_id.empty()) error({{"service_id"}}, "service_id: must not be empty");
  if (!(out.publish_rate_hz > 0.0 && std::isfinite(out.publish_rate_hz)))
    error({{"publish_rate_hz"}},
          "publish_rate_hz = " + FormatNumber(out.publish_rate_hz) + ": must be > 0");
  if (!(out.vehicle_report_max_age_s > 0.0 && std::isfinite(out.vehicle_report_max_age_s))) {
    error({{"vehicle_report_max_age_s"}},
          "vehicle_report_max_age_s = " + FormatNumber(out.vehicle_report_max_age_s) +
              ": must be > 0");
  }
  for (const tracking::ConfigIssue& issue : tracking::CheckTrackerConfig(c)) {
    error({{FileField(issue.field)}}, issue.message);
  }
  if (proto.has_dds_plots()) out.dds_plots = proto.dds_plots();
  if (proto.has_publish_on_plot()) out.publish_on_plot = proto.publish_on_plot();
  if (out.publish_on_plot && !out.dds_plots)
    error({{"publish_on_plot"}}, "publish_on_plot = true needs dds_plots = true");

  // Feeds. Names are unique: they key the counters.
  FeedOptions& feeds = out.feeds;
  std::set<std::string> names;
  auto name = [&](const FieldPath& at, const std::string& given, const std::string& fallback) {
    const std::string chosen = given.empty() ? fallback : given;
    if (!names.insert(chosen).second) {
      FieldPath field = at;
      field.push_back({"name"});
      error(field, "name '" + chosen + "': two feeds with one name (set name to tell them apart)");
    }
    return chosen;
  };
  for (int i = 0; i < proto.sbs_size(); ++i) {
    const config::SbsFeed& f = proto.sbs(i);
    SbsFeedOptions o;
    o.host = f.host();
    if (o.host.empty()) error({{"sbs", i}, {"host"}}, "host: missing");
    if (f.port() < 1 || f.port() > 65535) {
      error({{"sbs", i}, {"port"}}, "port = " + std::to_string(f.port()) + ": must be 1 to 65535");
    }
    o.port = static_cast<std::uint16_t>(f.port());
    if (f.has_reconnect_initial_s()) o.reconnect_initial_s = f.reconnect_initial_s();
    if (f.has_reconnect_max_s()) o.reconnect_max_s = f.reconnect_max_s();
    if (!Positive(o.reconnect_initial_s)) {
      error({{"sbs", i}, {"reconnect_initial_s"}},
            "reconnect_initial_s = " + FormatNumber(o.reconnect_initial_s) + ": must be > 0");
    }
    if (!(std::isfinite(o.reconnect_max_s) && o.reconnect_max_s >= o.reconnect_initial_s)) {
      error({{"sbs", i}, {"reconnect_max_s"}},
            "reconnect_max_s = " + FormatNumber(o.reconnect_max_s) +
                ": must be >= reconnect_initial_s");
    }
    o.name = name({{"sbs", i}}, f.name(), "sbs-" + o.host + ":" + std::to_string(f.port()));
    feeds.sbs.push_back(std::move(o));
  }
  for (int i = 0; i < proto.json_size(); ++i) {
    const config::JsonFeed& f = proto.json(i);
    JsonFeedOptions o;
    o.url = f.url();
    if (o.url.rfind("http://", 0) != 0 && o.url.rfind("https://", 0) != 0) {
      error({{"json", i}, {"url"}}, "url '" + o.url + "': must start with http:// or https://");
    }
    if (f.has_period_s()) o.period_s = f.period_s();
    if (!Positive(o.period_s)) {
      error({{"json", i}, {"period_s"}},
            "period_s = " + FormatNumber(o.period_s) + ": must be > 0");
    }
    o.name = name({{"json", i}}, f.name(), "json-" + o.url);
    feeds.json.push_back(std::move(o));
  }
  namespace fs = std::filesystem;
  for (int i = 0; i < proto.capture_size(); ++i) {
    const config::CaptureFeed& f = proto.capture(i);
    CaptureFeedOptions o;
    const fs::path given(f.file());
    if (f.file().empty()) {
      error({{"capture", i}, {"file"}}, "file: missing");
    } else {
      o.file =
          given.is_absolute() ? given.string() : (fs::path(source).parent_path() / given).string();
      std::error_code ec;
      if (!fs::is_regular_file(o.file, ec))
        error({{"capture", i}, {"file"}}, "file '" + o.file + "': no such file");
    }
    if (f.has_speed()) o.speed = f.speed();
    if (!Positive(o.speed))
      error({{"capture", i}, {"speed"}}, "speed = " + FormatNumber(o.speed) + ": must be > 0");
    o.loop = f.loop();
    o.name = name({{"capture", i}}, f.name(), "capture-" + given.filename().string());
    feeds.capture.push_back(std::move(o));
  }
  if (!feeds.empty() && !proto.has_origin()) {
    error({{"origin"}},
          "origin: missing (the feeds' latitude/longitude need the local frame's origin)");
  }
  if (proto.has_origin()) {
    for (const config::OriginIssue& issue : config::CheckOrigin(proto.origin()))
      error({{"origin"}, {issue.field}}, issue.message);
    feeds.origin = config::ToGeodetic(proto.origin());
  }
  if (proto.has_altitude_layer()) {
    const config::AltitudeLayer& layer = proto.altitude_layer();
    if (!Positive(layer.band_m())) {
      error({{"altitude_layer"}, {"band_m"}},
            "band_m = " + FormatNumber(layer.band_m()) + ": must be > 0");
    }
    if (!std::isfinite(layer.altitude_m())) {
      error({{"altitude_layer"}, {"altitude_m"}},
            "altitude_m = " + FormatNumber(layer.altitude_m()) + ": must be finite");
    }
    feeds.altitude_layer = AltitudeLayer{layer.altitude_m(), layer.band_m()};
  }
  if (proto.has_feed_position_sigma_m()) feeds.position_sigma_m = proto.feed_position_sigma_m();
  if (!Positive(feeds.position_sigma_m)) {
    error({{"feed_position_sigma_m"}},
          "feed_position_sigma_m = " + FormatNumber(feeds.position_sigma_m) + ": must be > 0");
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
