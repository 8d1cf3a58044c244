// wellclear-tracker: plots and vehicle states in, tracks out.
#include <optional>

#include "surveillance_tracker_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace st = wellclear::surveillance;
  wellclear::service::ConfigService<st::TrackerOptions> s(
      "wellclear-tracker", "sensor plots and vehicle states in, tracks out", "tracker");
  std::optional<wellclear::SectorBlock> shard;
  s.add_flags = [&](CLI::App& app) {
    wellclear::service::AddShardFlag(
        app, shard, "publishes the tracks in the block, ids prefixed with the service id");
  };
  s.load = [&](const std::string& path, std::vector<std::string>&) {
    return wellclear::service::RequireSectorsForShard(st::LoadTrackerConfig(path), path, shard);
  };
  s.override = [&](st::TrackerOptions& o) {
    if (!shard) return;
    o.shard = shard;
    o.tracker.track_id_prefix = o.service_id + "/";
  };
  return wellclear::service::ServiceMain<st::SurveillanceTrackerApp>(argc, argv, s);
}
