#pragma once

// A monitor shard (issue 23, `wellclear-monitor --sectors i0:i1,j0:j1`): N
// monitors on N hosts, each owning a block of airspace cells, together
// report every pair exactly once.
//
// A shard reads its block and one ring of cells around it (SectorBlock::
// WithRing), so it sees the second member of a pair across its border, and
// runs the whole monitor (monitor.hpp) on what it reads. It *publishes* a
// pair only while it owns it: while the pair's first member (first_id, the
// smaller id) is in a cell of its block. Ownership is decided per cycle from
// the first member's position; when that member is gone, the last decision
// stands (so the shard that owned an encounter publishes its END).
//
// When the first member crosses into another shard's block mid-encounter,
// the old owner hands the alert over (it stops writing it, without an END:
// the app unregisters its DDS instance) and the new owner takes it over: it
// has been evaluating the pair since the member entered its ring, so the
// lifecycle it continues is the same one (same begin, same since_ns) —
// provided the new owner saw the pair from its BEGIN, i.e. the first member
// began the encounter within the new owner's ring. With cells of the
// default 2 km that is every encounter that travels less than a cell while
// it alerts.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/core/sectors.hpp"
#include "wellclear/monitor/monitor.hpp"

namespace wellclear::monitor {

/// What one shard does with one cycle of its monitor.
struct ShardCycle {
  std::vector<AlertEvent> events;          ///< the lifecycle events it publishes
  std::vector<Encounter> taken_over;       ///< active encounters it owns from now on
  std::vector<ConflictAlert> handed_over;  ///< alerts another shard owns from now on
};

class MonitorShard {
 public:
  MonitorShard(SectorGrid grid, SectorBlock block) : grid_(grid), block_(block) {}

  /// The cells the shard reads: its block and one ring more, in (i, j) order.
  [[nodiscard]] std::vector<SectorCell> ReadCells() const { return block_.WithRing().Cells(); }
  [[nodiscard]] const SectorBlock& block() const { return block_; }

  /// Sorts `report` (from monitor.Evaluate, the cycle just run) into what
  /// this shard publishes, takes over and hands over. Call once per cycle.
  ShardCycle Sort(const Monitor& monitor, const CycleReport& report);

  /// Whether the shard owns the active encounter of `alert`'s pair (as of
  /// the last Sort).
  [[nodiscard]] bool Owns(const ConflictAlert& alert) const;

 private:
  using PairKey = std::pair<std::string, std::string>;

  // Whether the first member is in the block now; `fallback` when unknown.
  [[nodiscard]] bool Decide(const Monitor& monitor, const std::string& first_id, StampNs now,
                            bool fallback) const;

  SectorGrid grid_;
  SectorBlock block_;
  std::map<PairKey, bool> owned_;  // active pairs: owned at the last Sort
};

}  // namespace wellclear::monitor
