// wellclear-tracker: plots and vehicle states in, tracks out.
#include "surveillance_tracker_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace st = wellclear::surveillance;
  wellclear::service::ConfigService<st::TrackerOptions> s(
      "wellclear-tracker", "sensor plots and vehicle states in, tracks out", "tracker");
  s.load = [](const std::string& path, std::vector<std::string>&) {
    return st::LoadTrackerConfig(path);
  };
  return wellclear::service::ServiceMain<st::SurveillanceTrackerApp>(argc, argv, s);
}
