// wellclear-tracker: plots and vehicle states in, tracks out.
#include "surveillance_tracker_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace st = wellclear::surveillance;
  wellclear::service::ConfigService<st::TrackerOptions> s;
  s.program = "wellclear-tracker";
  s.description = "wellclear-tracker: sensor plots and vehicle states in, tracks out";
  s.config_help = "tracker configuration (Protobuf text)";
  s.load = [](const std::string& path, std::vector<std::string>&) {
    return st::LoadTrackerConfig(path);
  };
  s.run = wellclear::service::RunApp<st::SurveillanceTrackerApp, st::TrackerOptions>;
  return wellclear::service::ServiceMain(argc, argv, s);
}
