#include "snapshot.hpp"

#include "wellclear/bus/json.hpp"

namespace wellclear::conflict_monitor {
namespace {

using Json = nlohmann::ordered_json;

Json Optional(const std::optional<double>& value) { return value ? Json(*value) : Json(nullptr); }

}  // namespace

std::string LevelName(AlertLevel level) {
  const auto i = static_cast<std::size_t>(level);
  return std::string(i < kAlertLevelNames.size() ? kAlertLevelNames[i] : "?");
}

Json EncounterJson(const monitor::Encounter& e) {
  Json j = bus::ToJson(e.alert);
  j["begin_ns"] = e.begin_ns;
  j["worst_level"] = LevelName(e.worst_level);
  j["min_distance_m"] = e.min_distance_m;
  if (e.end_ns != 0) j["end_ns"] = e.end_ns;
  return j;
}

Json EventJson(const monitor::AlertEvent& event) {
  const monitor::Encounter& e = event.encounter;
  Json j;
  j["event"] = std::string(monitor::kAlertEventNames[static_cast<std::size_t>(event.kind)]);
  j["stamp_ns"] = e.alert.stamp_ns;
  j["alert"] = bus::ToJson(e.alert);
  j["begin_ns"] = e.begin_ns;
  j["worst_level"] = LevelName(e.worst_level);
  j["min_distance_m"] = e.min_distance_m;
  return j;
}

Json SnapshotJson(const SnapshotInputs& in) {
  const monitor::Monitor& m = *in.monitor;
  Json j;
  j["stamp_ns"] = in.stamp_ns;
  Json vehicles = Json::array();
  for (const auto& [id, v] : m.vehicles()) {
    Json s = bus::ToJson(v.state);
    s["alive"] = v.alive;
    s["true_clearance_m"] = Optional(v.true_clearance_m);
    s["min_true_clearance_m"] = Optional(v.min_true_clearance_m);
    vehicles.push_back(std::move(s));
  }
  j["vehicles"] = std::move(vehicles);
  Json missions = Json::array();
  for (const auto& [id, mission] : *in.missions) missions.push_back(bus::ToJson(mission));
  j["missions"] = std::move(missions);
  Json tracks = Json::array();
  for (const Track& t : m.Tracks()) tracks.push_back(bus::ToJson(t));
  j["tracks"] = std::move(tracks);
  Json truth = Json::array();
  for (const auto& [id, t] : m.truths()) truth.push_back(bus::ToJson(t));
  j["truth"] = std::move(truth);
  Json alerts = Json::array();
  for (const monitor::Encounter& e : m.ActiveEncounters()) {
    Json a = EncounterJson(e);
    if (in.acks != nullptr) {
      const auto ack = in.acks->find({e.alert.first_id, e.alert.second_id});
      if (ack != in.acks->end()) {
        a["acknowledged_by"] = ack->second.by;
        a["acknowledged_ns"] = ack->second.stamp_ns;
      }
    }
    alerts.push_back(std::move(a));
  }
  j["alerts"] = std::move(alerts);
  Json recent = Json::array();
  for (const monitor::Encounter& e : *in.recent) recent.push_back(EncounterJson(e));
  j["recent"] = std::move(recent);
  const monitor::TruthSummary& truth_summary = m.truth_summary();
  j["separation"] = {
      {"min_distance_m", Optional(in.min_distance_m)},
      {"min_clearance_m", Optional(in.min_clearance_m)},
      {"true_min_clearance_m", Optional(truth_summary.min_clearance_m)},
      {"true_min_clearance_run_m", Optional(truth_summary.min_clearance_run_m)},
      {"true_losses_of_separation", truth_summary.losses_of_separation},
  };
  j["profile"] = {
      {"manned_profile",
       std::string(kWellClearProfileNames[static_cast<std::size_t>(m.config().manned_profile)])}};
  Json peers = Json::array();
  for (const Peer& p : in.peers) {
    peers.push_back({{"service_id", p.service_id},
                     {"kind", p.kind},
                     {"state", std::string(kServiceStateNames[static_cast<std::size_t>(p.state)])},
                     {"alive", p.alive}});
  }
  j["peers"] = std::move(peers);
  return j;
}

}  // namespace wellclear::conflict_monitor
