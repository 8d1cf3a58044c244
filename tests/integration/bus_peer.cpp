// bus_peer: one participant of the discovery test. Publishes its
// ServiceStatus (StatusPublisher) and reads everyone's on wellclear/status;
// prints one JSON line when its status writer and reader each match
// --expect endpoints (all processes, itself included), then one line at
// every later change of the matched counts. Exits 0 on SIGTERM/SIGINT, or at
// --max-run (3 if it never saw --expect peers).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/core/time.hpp"

namespace {

int Run(std::int64_t domain, const std::string& id, std::uint32_t expect, double max_run_s) {
  namespace bus = wellclear::bus;
  const std::int64_t start_ns = wellclear::MonotonicNowNs();
  const bus::Participant participant(static_cast<dds_domainid_t>(domain));
  bus::Reader<wellclear::ServiceStatus> reader(participant);
  bus::StatusPublisher status(participant, id, "bus_peer");
  status.Watch(reader);
  status.SetState(wellclear::ServiceState::kRunning);
  bus::WaitSet waitset(participant);
  waitset.Attach(reader.condition());
  const bus::ShutdownSignals signals(waitset);

  bool discovered = false;
  std::uint32_t last_writers = 0;
  std::uint32_t last_readers = 0;
  std::int64_t next_publish_ns = start_ns;
  while (!bus::ShutdownSignals::requested()) {
    const std::int64_t now_ns = wellclear::MonotonicNowNs();
    if (now_ns - start_ns > wellclear::SecondsToNs(max_run_s)) return discovered ? 0 : 3;
    if (now_ns >= next_publish_ns) {
      (void)status.Publish();
      next_publish_ns = now_ns + wellclear::SecondsToNs(0.5);
    }
    (void)waitset.Wait(std::chrono::milliseconds(50));
    (void)reader.Take();
    const std::uint32_t writers = reader.matched_writers();
    const std::uint32_t readers = status.writer().matched_readers();
    const bool all = writers >= expect && readers >= expect;
    if ((all && !discovered) ||
        (discovered && (writers != last_writers || readers != last_readers))) {
      nlohmann::json line = {{"event", discovered ? "changed" : "discovered"},
                             {"id", id},
                             {"ms", (wellclear::MonotonicNowNs() - start_ns) / 1'000'000},
                             {"writers", writers},
                             {"readers", readers}};
      std::cout << line.dump() << std::endl;
      discovered = true;
    }
    last_writers = writers;
    last_readers = readers;
  }
  status.SetState(wellclear::ServiceState::kStopping);
  (void)status.Publish();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"Discovery test participant: reports when it matched --expect status endpoints."};
    std::int64_t domain = 0;
    std::string id = "peer";
    std::uint32_t expect = 2;
    double max_run_s = 60.0;
    app.add_option("--domain", domain, "DDS domain id")->required();
    app.add_option("--id", id, "service id to publish")->required();
    app.add_option("--expect", expect, "status writers and readers to match, itself included")
        ->required();
    app.add_option("--max-run", max_run_s, "exit after this many seconds")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    return Run(domain, id, expect, max_run_s);
  } catch (const std::exception& e) {
    std::cerr << "bus_peer: " << e.what() << '\n';
    return 1;
  }
}
