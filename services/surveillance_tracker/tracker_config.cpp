#include "tracker_config.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "wellclear/config/origin.hpp"
#include "wellclear/config/sectors.hpp"
#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/checks.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/geo/altitude.hpp"
#include "wellclear/tracker.pb.h"

namespace wellclear::surveillance {
namespace {

// TrackerConfig field (CheckTrackerConfig) → file field.
std::string FileField(const std::string& field) {
  static const std::map<std::string, std::string> kNames = {
      {"default_radius.radar_m", "radar_radius_m"},
      {"default_radius.adsb_m", "adsb_radius_m"},
      {"default_radius.fused_m", "fused_radius_m"},
      {"default_radius.remote_id_m", "remote_id_radius_m"},
      {"cooperative.position_sigma_m", "cooperative_position_sigma_m"},
      {"cooperative.velocity_sigma_mps", "cooperative_velocity_sigma_mps"},
  };
  const auto it = kNames.find(field);
  return it != kNames.end() ? it->second : field;
}

}  // namespace

namespace {

// The scalar fields (unset: the defaults) and their checks.
void ReadTrackerFields(const config::TrackerConfigFile& proto, TrackerOptions& out,
                       config::FileIssues& issues) {
  tracking::TrackerConfig& c = out.tracker;
  if (proto.has_service_id()) out.service_id = proto.service_id();
  if (proto.has_publish_rate_hz()) out.publish_rate_hz = proto.publish_rate_hz();
  if (proto.has_process_noise_q()) c.process_noise_q = proto.process_noise_q();
  if (proto.has_vertical_process_noise_q())
    c.vertical_process_noise_q = proto.vertical_process_noise_q();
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
  if (proto.has_remote_id_radius_m()) c.default_radius.remote_id_m = proto.remote_id_radius_m();
  if (proto.has_cooperative_position_sigma_m())
    c.cooperative.position_sigma_m = proto.cooperative_position_sigma_m();
  if (proto.has_cooperative_velocity_sigma_mps())
    c.cooperative.velocity_sigma_mps = proto.cooperative_velocity_sigma_mps();
  if (proto.has_vehicle_report_max_age_s())
    out.vehicle_report_max_age_s = proto.vehicle_report_max_age_s();
  if (proto.has_publish_tentative()) out.publish_tentative = proto.publish_tentative();
  if (proto.has_domain_id()) out.domain_id = proto.domain_id();

  issues.Add(CheckNotEmpty("service_id", out.service_id));
  issues.Add(CheckPositive("publish_rate_hz", out.publish_rate_hz));
  issues.Add(CheckPositive("vehicle_report_max_age_s", out.vehicle_report_max_age_s));
  for (const Issue& issue : tracking::CheckTrackerConfig(c))
    issues.Add(issue, {{FileField(issue.field)}});
  if (proto.has_dds_plots()) out.dds_plots = proto.dds_plots();
  for (int i = 0; i < proto.plot_sensors_size(); ++i) {
    issues.Add(CheckNotEmpty("plot_sensors[" + std::to_string(i) + "]", proto.plot_sensors(i)),
               {{"plot_sensors", i}});
    out.plot_sensors.push_back(proto.plot_sensors(i));
  }
  if (proto.has_publish_on_plot()) out.publish_on_plot = proto.publish_on_plot();
  if (proto.has_receive_in_listener()) out.receive_in_listener = proto.receive_in_listener();
  if (proto.has_reorder_window_s()) out.reorder_window_s = proto.reorder_window_s();
  issues.Add(CheckNonNegative("reorder_window_s", out.reorder_window_s));
}

// Feed names are unique: they key the counters.
class FeedNames {
 public:
  explicit FeedNames(config::FileIssues& issues) : issues_(issues) {}
  std::string operator()(const FieldPath& at, const std::string& given,
                         const std::string& fallback) {
    const std::string chosen = given.empty() ? fallback : given;
    if (!names_.insert(chosen).second) {
      FieldPath field = at;
      field.push_back({"name"});
      issues_.Add(field,
                  "name '" + chosen + "': two feeds with one name (set name to tell them apart)");
    }
    return chosen;
  }

 private:
  config::FileIssues& issues_;
  std::set<std::string> names_;
};

// A TCP feed (`block` sbs, beast or raw: SbsFeed or ModeSFeed): host, port,
// reconnect delays, name.
template <typename Proto>
SbsFeedOptions ReadTcpFeed(const char* block, const Proto& f, int i, FeedNames& name,
                           config::FileIssues& issues) {
  SbsFeedOptions o;
  o.host = f.host();
  if (o.host.empty()) issues.Add({{block, i}, {"host"}}, "host: missing");
  if (f.port() < 1 || f.port() > 65535) {
    issues.Add({{block, i}, {"port"}},
               "port = " + std::to_string(f.port()) + ": must be 1 to 65535");
  }
  o.port = static_cast<std::uint16_t>(f.port());
  if (f.has_reconnect_initial_s()) o.reconnect_initial_s = f.reconnect_initial_s();
  if (f.has_reconnect_max_s()) o.reconnect_max_s = f.reconnect_max_s();
  issues.Add(CheckPositive("reconnect_initial_s", o.reconnect_initial_s),
             {{block, i}, {"reconnect_initial_s"}});
  issues.Add(CheckRange("reconnect_max_s", o.reconnect_max_s, o.reconnect_initial_s,
                        std::numeric_limits<double>::max(), "must be >= reconnect_initial_s"),
             {{block, i}, {"reconnect_max_s"}});
  o.name = name({{block, i}}, f.name(),
                std::string(block) + "-" + o.host + ":" + std::to_string(f.port()));
  return o;
}

// A Mode S feed: the TCP fields and what its decoder takes.
ModeSFeedOptions ReadModeSFeed(const char* block, const config::ModeSFeed& f, int i,
                               FeedNames& name, config::FileIssues& issues) {
  ModeSFeedOptions o;
  static_cast<SbsFeedOptions&>(o) = ReadTcpFeed(block, f, i, name, issues);
  if (f.has_allow_surface()) o.allow_surface = f.allow_surface();
  if (f.has_accept_mlat()) o.accept_mlat = f.accept_mlat();
  return o;
}

// A feed's file, relative to the config file's folder.
std::string ResolvePath(const std::string& file, const std::string& source) {
  const std::filesystem::path given(file);
  return given.is_absolute() ? given.string()
                             : (std::filesystem::path(source).parent_path() / given).string();
}

// A UDP feed's `listen` endpoint: host (default 127.0.0.1) and port.
UdpFeedOptions ReadListen(const char* block, int i, const config::Endpoint& listen,
                          const std::string& given_name, FeedNames& name,
                          config::FileIssues& issues) {
  UdpFeedOptions o;
  if (!listen.host().empty()) o.host = listen.host();
  if (listen.port() < 1 || listen.port() > 65535) {
    issues.Add({{block, i}, {"listen"}, {"port"}},
               "port = " + std::to_string(listen.port()) + ": must be 1 to 65535");
  }
  o.port = static_cast<std::uint16_t>(listen.port());
  o.name = name({{block, i}}, given_name,
                std::string(block) + "-" + o.host + ":" + std::to_string(listen.port()));
  return o;
}

AsterixSensorOptions ReadAsterixSensor(const config::AsterixSensor& p, const FieldPath& at,
                                       config::FileIssues& issues) {
  const auto here = [&](const char* field) {
    FieldPath f = at;
    f.push_back({field});
    return f;
  };
  AsterixSensorOptions o;
  for (const auto& [field, value] : {std::pair{"sac", p.sac()}, {"sic", p.sic()}}) {
    if (value > 255)
      issues.Add(here(field),
                 std::string(field) + " = " + std::to_string(value) + ": must be 0 to 255");
  }
  o.sac = static_cast<std::uint8_t>(p.sac());
  o.sic = static_cast<std::uint8_t>(p.sic());
  o.name = p.has_name() ? p.name()
                        : "asterix-" + std::to_string(p.sac()) + "-" + std::to_string(p.sic());
  if (o.name.empty()) issues.Add(here("name"), "name: empty");
  if (p.has_site()) {
    issues.AddUnder(here("site"), config::CheckOrigin(p.site()));
    o.site = config::ToGeodetic(p.site());
  }
  if (p.has_range_sigma_m()) o.range_sigma_m = p.range_sigma_m();
  if (p.has_azimuth_sigma_deg()) o.azimuth_sigma_deg = p.azimuth_sigma_deg();
  if (p.has_position_sigma_m()) o.position_sigma_m = p.position_sigma_m();
  issues.Add(CheckPositive("range_sigma_m", o.range_sigma_m), here("range_sigma_m"));
  issues.Add(CheckPositive("azimuth_sigma_deg", o.azimuth_sigma_deg), here("azimuth_sigma_deg"));
  if (o.position_sigma_m) {
    issues.Add(CheckPositive("position_sigma_m", *o.position_sigma_m), here("position_sigma_m"));
  }
  return o;
}

AsterixFeedOptions ReadAsterixFeed(const config::AsterixFeed& f, int i, FeedNames& name,
                                   config::FileIssues& issues) {
  AsterixFeedOptions o;
  o.udp = ReadListen("asterix", i, f.listen(), f.name(), name, issues);
  if (f.sensors().empty()) {
    issues.Add({{"asterix", i}, {"sensors"}},
               "sensors: none (give each SAC/SIC whose records the feed takes)");
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  std::set<std::string> names;
  for (int k = 0; k < f.sensors_size(); ++k) {
    const FieldPath at = {{"asterix", i}, {"sensors", k}};
    const config::AsterixSensor& p = f.sensors(k);
    AsterixSensorOptions sensor = ReadAsterixSensor(p, at, issues);
    if (!seen.insert({p.sac(), p.sic()}).second) {
      issues.Add(at, "SAC " + std::to_string(p.sac()) + " SIC " + std::to_string(p.sic()) +
                         ": given twice");
    }
    if (!names.insert(sensor.name).second) {
      FieldPath field = at;
      field.push_back({"name"});
      issues.Add(field, "name '" + sensor.name + "': two sensors with one name");
    }
    o.sensors.push_back(std::move(sensor));
  }
  return o;
}

UdpFeedOptions ReadGdl90Feed(const config::Gdl90Feed& f, int i, FeedNames& name,
                             config::FileIssues& issues) {
  UdpFeedOptions o;
  if (!f.host().empty()) o.host = f.host();
  if (f.port() < 1 || f.port() > 65535) {
    issues.Add({{"gdl90", i}, {"port"}},
               "port = " + std::to_string(f.port()) + ": must be 1 to 65535");
  }
  o.port = static_cast<std::uint16_t>(f.port());
  o.name = name({{"gdl90", i}}, f.name(), "gdl90-" + o.host + ":" + std::to_string(f.port()));
  return o;
}

JsonFeedOptions ReadJsonFeed(const config::JsonFeed& f, int i, const std::string& source,
                             FeedNames& name, config::FileIssues& issues) {
  namespace fs = std::filesystem;
  JsonFeedOptions o;
  o.url = f.url();
  if (!f.file().empty()) {
    if (!o.url.empty()) issues.Add({{"json", i}, {"file"}}, "file: give url or file, not both");
    o.file = ResolvePath(f.file(), source);
  } else if (o.url.rfind("http://", 0) != 0 && o.url.rfind("https://", 0) != 0) {
    issues.Add({{"json", i}, {"url"}},
               "url '" + o.url + "': must start with http:// or https:// (or give a file)");
  }
  if (f.has_period_s()) o.period_s = f.period_s();
  issues.Add(CheckPositive("period_s", o.period_s), {{"json", i}, {"period_s"}});
  o.name = name({{"json", i}}, f.name(),
                o.file.empty() ? "json-" + o.url : "json-" + fs::path(o.file).filename().string());
  return o;
}

// A capture's file is relative to the config file's folder.
CaptureFeedOptions ReadCaptureFeed(const config::CaptureFeed& f, int i, const std::string& source,
                                   FeedNames& name, config::FileIssues& issues) {
  namespace fs = std::filesystem;
  CaptureFeedOptions o;
  const fs::path given(f.file());
  if (f.file().empty()) {
    issues.Add({{"capture", i}, {"file"}}, "file: missing");
  } else {
    o.file = ResolvePath(f.file(), source);
    std::error_code ec;
    if (!fs::is_regular_file(o.file, ec))
      issues.Add({{"capture", i}, {"file"}}, "file '" + o.file + "': no such file");
  }
  if (f.has_speed()) o.speed = f.speed();
  issues.Add(CheckPositive("speed", o.speed), {{"capture", i}, {"speed"}});
  o.loop = f.loop();
  o.name = name({{"capture", i}}, f.name(), "capture-" + given.filename().string());
  return o;
}

// Where the feeds' reports are placed: the origin, the altitude layer, σ.
void ReadFeedFrame(const config::TrackerConfigFile& proto, config::FileIssues& issues,
                   FeedOptions& feeds) {
  if (!feeds.empty() && !proto.has_origin()) {
    issues.Add({{"origin"}},
               "origin: missing (the feeds' latitude/longitude need the local frame's origin)");
  }
  if (proto.has_origin()) {
    issues.AddUnder({{"origin"}}, config::CheckOrigin(proto.origin()));
    feeds.origin = config::ToGeodetic(proto.origin());
  }
  if (proto.has_altitude_layer()) {
    const config::AltitudeLayer& layer = proto.altitude_layer();
    issues.Add(CheckPositive("band_m", layer.band_m()), {{"altitude_layer"}, {"band_m"}});
    issues.Add(CheckFinite("altitude_m", layer.altitude_m()), {{"altitude_layer"}, {"altitude_m"}});
    feeds.altitude_layer =
        AltitudeLayer{layer.altitude_m(), layer.band_m(), layer.drop_unknown_altitude()};
  }
  if (proto.has_receiver()) {
    issues.AddUnder({{"receiver"}}, config::CheckOrigin(proto.receiver()));
    feeds.receiver = config::ToGeodetic(proto.receiver());
  }
  if (proto.has_feed_position_sigma_m()) feeds.position_sigma_m = proto.feed_position_sigma_m();
  issues.Add(CheckPositive("feed_position_sigma_m", feeds.position_sigma_m));
  if (proto.has_feed_velocity_sigma_mps())
    feeds.velocity_sigma_mps = proto.feed_velocity_sigma_mps();
  issues.Add(CheckPositive("feed_velocity_sigma_mps", feeds.velocity_sigma_mps));
  if (proto.has_qnh_hpa()) feeds.qnh_hpa = proto.qnh_hpa();
  if (!(feeds.qnh_hpa >= geo::kMinQnhHpa && feeds.qnh_hpa <= geo::kMaxQnhHpa)) {
    issues.Add({{"qnh_hpa"}}, "qnh_hpa = " + FormatNumber(feeds.qnh_hpa) + ": must be within " +
                                  FormatNumber(geo::kMinQnhHpa) + ".." +
                                  FormatNumber(geo::kMaxQnhHpa) + " hPa");
  }
  if (proto.has_geoid_undulation_m()) {
    feeds.geoid_undulation_m = proto.geoid_undulation_m();
    if (!(std::abs(*feeds.geoid_undulation_m) <= geo::kMaxGeoidUndulationM)) {
      issues.Add({{"geoid_undulation_m"}},
                 "geoid_undulation_m = " + FormatNumber(*feeds.geoid_undulation_m) +
                     ": must be within ±" + FormatNumber(geo::kMaxGeoidUndulationM) +
                     " m (EGM96 spans −107..+86 m)");
    }
  }
}

}  // namespace

Result<TrackerOptions> ParseTrackerConfig(const std::string& text, const std::string& source) {
  return config::ParseConfig<config::TrackerConfigFile>(
      text, source,
      [&](const config::TrackerConfigFile& proto,
          config::FileIssues& issues) -> Result<TrackerOptions> {
        TrackerOptions out;
        ReadTrackerFields(proto, out, issues);
        out.sectors = config::ReadSectors(proto, issues);
        FeedNames names(issues);
        for (int i = 0; i < proto.sbs_size(); ++i)
          out.feeds.sbs.push_back(ReadTcpFeed("sbs", proto.sbs(i), i, names, issues));
        for (int i = 0; i < proto.beast_size(); ++i)
          out.feeds.beast.push_back(ReadModeSFeed("beast", proto.beast(i), i, names, issues));
        for (int i = 0; i < proto.raw_size(); ++i)
          out.feeds.raw.push_back(ReadModeSFeed("raw", proto.raw(i), i, names, issues));
        for (int i = 0; i < proto.gdl90_size(); ++i)
          out.feeds.gdl90.push_back(ReadGdl90Feed(proto.gdl90(i), i, names, issues));
        for (int i = 0; i < proto.asterix_size(); ++i)
          out.feeds.asterix.push_back(ReadAsterixFeed(proto.asterix(i), i, names, issues));
        for (int i = 0; i < proto.remote_id_size(); ++i) {
          const config::RemoteIdFeed& f = proto.remote_id(i);
          out.feeds.remote_id.push_back(
              ReadListen("remote_id", i, f.listen(), f.name(), names, issues));
        }
        for (int i = 0; i < proto.json_size(); ++i)
          out.feeds.json.push_back(ReadJsonFeed(proto.json(i), i, source, names, issues));
        for (int i = 0; i < proto.capture_size(); ++i)
          out.feeds.capture.push_back(ReadCaptureFeed(proto.capture(i), i, source, names, issues));
        ReadFeedFrame(proto, issues, out.feeds);
        return out;
      });
}

Result<TrackerOptions> LoadTrackerConfig(const std::string& path) {
  return config::LoadConfigFile(path, ParseTrackerConfig);
}

}  // namespace wellclear::surveillance
