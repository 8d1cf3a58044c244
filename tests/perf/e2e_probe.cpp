// e2e_probe: the end-to-end latency of the surveillance chain (issue 11,
// items 5 and 6). Subscribes to wellclear/vehicle_state and, for each new
// command — a state whose source_stamp_ns is newer than the last one of its
// vehicle — takes now − source_stamp_ns: the time from the plot's
// measurement stamp, through traffic → tracker → agent, to this reader.
// Beside it the stages: plots (now − stamp_ns) and tracks (now −
// source_stamp_ns, per new source stamp of a track), read the same way
// (not with --no-stages: then it has no plot and track readers at all).
// With --agents N it also watches wellclear/status and notes when every one
// of N agents has its vehicle_state reader matched with N writers (every
// agent discovered every other). Prints one JSON line on stdout; exits 0
// when it got --samples samples (and saw the N agents matched), 1 when
// --max-run ran out first, 2 for a usage error.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::perf {
namespace {

struct ProbeOptions {
  std::int64_t domain = 0;
  std::size_t samples = 10'000;
  double max_run_s = 120.0;
  double warmup_s = 2.0;  ///< samples in the first seconds are not counted
  std::uint32_t agents = 0;
  bool stages = true;  ///< also read plots and tracks (two more readers in the chain)
};

/// Nearest-rank percentile of sorted values, q in [0, 1].
double Percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

/// Latencies now − source stamp, one per new source stamp of each key (a
/// vehicle, a track); the first sample of a key is skipped, as it may
/// repeat a stamp already used before the probe started.
class LatencySeries {
 public:
  /// Counts the sample when `source_ns` is new for `key` and `counting`.
  void Add(const std::string& key, StampNs source_ns, StampNs now_ns, bool counting) {
    if (source_ns == 0) return;
    auto [it, first] = last_.try_emplace(key, source_ns);
    if (first || source_ns <= it->second) return;
    it->second = source_ns;
    if (counting) values_us_.push_back(static_cast<double>(now_ns - source_ns) * 1e-3);
  }
  /// Counts one sample of a stamp of its own (a plot).
  void Add(StampNs stamp_ns, StampNs now_ns, bool counting) {
    if (counting) values_us_.push_back(static_cast<double>(now_ns - stamp_ns) * 1e-3);
  }
  [[nodiscard]] std::size_t size() const { return values_us_.size(); }
  [[nodiscard]] std::size_t keys() const { return last_.size(); }

  /// samples, p50_us, p99_us, max_us, mean_us.
  [[nodiscard]] nlohmann::ordered_json Summary() const {
    std::vector<double> sorted = values_us_;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0.0;
    for (const double v : sorted) mean += v / static_cast<double>(sorted.size());
    return {{"samples", sorted.size()},
            {"p50_us", Percentile(sorted, 0.50)},
            {"p99_us", Percentile(sorted, 0.99)},
            {"max_us", sorted.empty() ? 0.0 : sorted.back()},
            {"mean_us", mean}};
  }

 private:
  std::map<std::string, StampNs> last_;
  std::vector<double> values_us_;
};

/// An agent's vehicle_state.matched_writers in its status, -1 without one.
std::int64_t MatchedVehicleStateWriters(const ServiceStatus& s) {
  for (const StatusCounter& c : s.counters) {
    if (c.name == "vehicle_state.matched_writers") return c.value;
  }
  return -1;
}

int Run(const ProbeOptions& o) {
  const bus::Participant participant(static_cast<dds_domainid_t>(o.domain));
  bus::Reader<VehicleState> states(participant);
  // Without stages there are no plot and track readers at all: each is one
  // more process that the traffic's and the tracker's writes wake.
  std::optional<bus::Reader<Track>> tracks;
  std::optional<bus::Reader<Plot>> plots;
  bus::Reader<ServiceStatus> statuses(participant);
  bus::WaitSet waitset(participant);
  waitset.Attach(states.condition());
  if (o.stages) {
    tracks.emplace(participant);
    plots.emplace(participant);
    waitset.Attach(tracks->condition());
    waitset.Attach(plots->condition());
  }
  if (o.agents > 0) waitset.Attach(statuses.condition());
  const bus::ShutdownSignals signals(waitset);

  // The stages of the chain, each from the plot's stamp: the plot as
  // published by traffic, the track that used it, the command that used it.
  LatencySeries to_plot, to_track, to_command;
  std::map<std::string, std::int64_t> matched;  // agent service_id -> its writers matched
  std::optional<StampNs> all_matched_ns;        // status stamp that completed the set
  const auto agents_matched = [&] {
    return std::count_if(matched.begin(), matched.end(), [&](const auto& kv) {
      return kv.second >= static_cast<std::int64_t>(o.agents);
    });
  };
  const auto done = [&] {
    return to_command.size() >= o.samples && (o.agents == 0 || all_matched_ns.has_value());
  };

  const std::int64_t start = MonotonicNowNs();
  while (!bus::ShutdownSignals::requested() && !done() &&
         MonotonicNowNs() - start < SecondsToNs(o.max_run_s)) {
    const Result<int> woke = waitset.Wait(std::chrono::milliseconds(100));
    if (!woke) std::cerr << "e2e_probe: " << woke.error().message << '\n';
    if (waitset.triggered()) break;
    const StampNs now = WallClockNowNs();
    const bool counting =
        MonotonicNowNs() - start >= SecondsToNs(o.warmup_s) && to_command.size() < o.samples;
    (void)states.TakeAll(
        [&](VehicleState&& s) { to_command.Add(s.vehicle_id, s.source_stamp_ns, now, counting); });
    if (o.stages) {
      (void)tracks->TakeAll(
          [&](Track&& t) { to_track.Add(t.track_id, t.source_stamp_ns, now, counting); });
      (void)plots->TakeAll([&](Plot&& p) { to_plot.Add(p.stamp_ns, now, counting); });
    }
    if (o.agents > 0) {
      (void)statuses.TakeAll([&](ServiceStatus&& s) {
        if (s.kind != "agent" || all_matched_ns) return;
        matched[s.service_id] = MatchedVehicleStateWriters(s);
        if (agents_matched() >= static_cast<std::int64_t>(o.agents)) all_matched_ns = s.stamp_ns;
      });
    }
  }

  nlohmann::ordered_json out = to_command.Summary();
  out["vehicles"] = to_command.keys();
  if (o.stages) {
    out["plot"] = to_plot.Summary();
    out["track"] = to_track.Summary();
  }
  if (o.agents > 0) {
    out["agents_seen"] = matched.size();
    out["agents_matched"] = agents_matched();
    out["all_matched_ns"] = all_matched_ns.value_or(0);
  }
  std::cout << out.dump() << std::endl;
  if (!done()) {
    std::cerr << "e2e_probe: stopped with " << to_command.size() << " of " << o.samples
              << " samples"
              << (o.agents > 0 && !all_matched_ns ? ", not every agent matched every other" : "")
              << '\n';
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace wellclear::perf

int main(int argc, char** argv) {
  CLI::App app{
      "e2e_probe: end-to-end latency plot -> tracker -> agent -> here, from "
      "VehicleState.source_stamp_ns; optionally the agents' discovery of each other"};
  wellclear::perf::ProbeOptions o;
  app.add_option("--domain", o.domain, "DDS domain id")->required()->check(CLI::Range(0, 230));
  app.add_option("--samples", o.samples, "latency samples to collect")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-run", o.max_run_s, "give up after this many seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup_s, "seconds at the start whose samples are not counted")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--agents", o.agents,
                 "also wait until this many agents each match this many vehicle_state writers")
      ->capture_default_str();
  bool no_stages = false;
  app.add_flag("--no-stages", no_stages,
               "read vehicle_state only: no plot and track readers, so no stage figures");
  try {
    app.parse(argc, argv);
    o.stages = !no_stages;
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a usage error prints why and exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return wellclear::perf::Run(o);
  } catch (const std::exception& e) {
    std::cerr << "e2e_probe: " << e.what() << '\n';
    return 1;
  }
}
