#include "wellclear/monitor/shard.hpp"

#include <set>

namespace wellclear::monitor {

bool MonitorShard::Decide(const Monitor& monitor, const std::string& first_id, StampNs now,
                          bool fallback) const {
  const std::optional<Vec2> p = monitor.PositionAt(first_id, now);
  return p ? block_.Contains(grid_.CellOf(*p)) : fallback;
}

ShardCycle MonitorShard::Sort(const Monitor& monitor, const CycleReport& report) {
  ShardCycle out;
  const StampNs now = report.stamp_ns;
  std::set<PairKey> with_event;
  for (const AlertEvent& event : report.events) {
    const ConflictAlert& a = event.encounter.alert;
    PairKey key{a.first_id, a.second_id};
    const auto known = owned_.find(key);
    bool owned = false;
    if (event.kind == AlertEventKind::kEnd) {
      // The shard that owned the encounter ends it.
      owned = known != owned_.end() ? known->second : Decide(monitor, a.first_id, now, false);
      if (known != owned_.end()) owned_.erase(known);
    } else {
      owned = Decide(monitor, a.first_id, now, known != owned_.end() && known->second);
      const bool before = known != owned_.end() && known->second;
      if (before && !owned) out.handed_over.push_back(a);
      owned_[key] = owned;
      with_event.insert(std::move(key));
    }
    if (owned) out.events.push_back(event);
  }
  for (const Encounter& e : monitor.ActiveEncounters()) {
    PairKey key{e.alert.first_id, e.alert.second_id};
    if (with_event.count(key) != 0) continue;
    bool& owned = owned_[key];  // false for a pair never sorted
    const bool now_owned = Decide(monitor, e.alert.first_id, now, owned);
    if (now_owned && !owned) out.taken_over.push_back(e);
    if (!now_owned && owned) out.handed_over.push_back(e.alert);
    owned = now_owned;
  }
  return out;
}

bool MonitorShard::Owns(const ConflictAlert& alert) const {
  const auto it = owned_.find({alert.first_id, alert.second_id});
  return it != owned_.end() && it->second;
}

}  // namespace wellclear::monitor
