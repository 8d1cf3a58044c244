#pragma once

// Airspace sectors on the bus (issue 23): a topic split over the DDS
// partitions "sector/<i>/<j>" of wellclear/core/sectors.hpp, so that a
// reader receives the objects near it and not the whole airspace. Cyclone
// DDS 0.10 fixes an entity's partition when it is created, so both sides
// hold one writer or reader per cell they need:
//
// - SectoredWriter publishes each instance into every cell within `reach_m`
//   of its position and disposes it in the cells it left. A reader at p
//   then receives every object within reach_m of p, whatever cells it has
//   open besides its own (the object's reach covers p's cell).
// - SectoredReader keeps the cells within `open_m` of its vehicle open and
//   closes one only beyond `close_m` (SectorSubscription), taking from all
//   of them. An object near a border arrives from each of its cells: the
//   handler sees it once per cell (state topics keep the newest anyway).

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/core/sectors.hpp"

namespace wellclear::bus {

/// `profile` with the partition of `cell` only.
inline QosProfile InSector(QosProfile profile, SectorCell cell) {
  profile.partitions = {SectorGrid::PartitionName(cell)};
  return profile;
}

/// `profile` in the default partition and every sector's ("sector/*"): a
/// reader of the whole airspace (the monitor, the tracker fusing vehicles)
/// whether its writers are sectored or not.
inline QosProfile InEverySector(QosProfile profile) {
  profile.partitions = {"", "sector/*"};
  return profile;
}

/// `profile` in the partitions of `cells` (a fixed block of the airspace:
/// a monitor shard's).
inline QosProfile InSectors(QosProfile profile, const std::vector<SectorCell>& cells) {
  profile.partitions.clear();
  for (const SectorCell& c : cells) profile.partitions.push_back(SectorGrid::PartitionName(c));
  return profile;
}

/// Whether sectors split topic T: vehicle states and tracks. Every other
/// topic (missions, plots, truth, alerts, statuses) stays in the default
/// partition, and the DDS Security permissions grant it there only.
template <typename T>
inline constexpr bool kSectoredTopic = std::is_same_v<T, VehicleState> || std::is_same_v<T, Track>;

/// The key member of a sectored topic's messages: the object they are of.
template <typename T>
requires kSectoredTopic<T>
constexpr std::string T::*AirspaceKey() {
  if constexpr (std::is_same_v<T, Track>) {
    return &Track::track_id;
  } else {
    return &VehicleState::vehicle_id;
  }
}

/// The reader QoS of T for a reader of the whole airspace: in every sector
/// when the airspace has sectors and sectors split T, else the default
/// partition alone.
template <typename T>
QosProfile WholeAirspaceQos(bool sectored) {
  QosProfile q = TopicTraits<T>::ReaderQos();
  return sectored && kSectoredTopic<T> ? InEverySector(std::move(q)) : q;
}

/// Writes the instances of T (keyed by the string member `key`) into the
/// cells around their positions.
template <typename T>
class SectoredWriter {
 public:
  /// Throws std::invalid_argument for a bad reach (SectorPublication).
  SectoredWriter(const Participant& participant, SectorGrid grid, double reach_m,
                 std::string T::*key, QosProfile qos = TopicTraits<T>::WriterQos())
      : participant_(participant), grid_(grid), reach_m_(reach_m), key_(key), qos_(std::move(qos)) {
    (void)SectorPublication(grid_, reach_m_);  // validates the reach now
  }

  /// Writes `message`, whose object is at `position`, into each cell within
  /// reach, after disposing it in the cells it has left. Stops at the first
  /// error (the cells already written stay written).
  Result<void> Write(const T& message, const Vec2& position) {
    SectorPublication& at = instances_.try_emplace(message.*key_, grid_, reach_m_).first->second;
    const SectorChange change = at.Update(position);
    for (const SectorCell& cell : change.removed) {
      if (auto d = WriterFor(cell).Dispose(message); !d) return d;
    }
    for (const SectorCell& cell : at.cells()) {
      if (auto w = WriterFor(cell).Write(message); !w) return w;
    }
    ++written_;
    return {};
  }

  /// Disposes the instance of `message`'s key in every cell it is in.
  Result<void> Dispose(const T& message) {
    const auto it = instances_.find(message.*key_);
    if (it == instances_.end()) return {};
    for (const SectorCell& cell : it->second.cells()) {
      if (auto d = WriterFor(cell).Dispose(message); !d) return d;
    }
    instances_.erase(it);
    return {};
  }

  /// The cells `key`'s instance is published into (empty: none).
  [[nodiscard]] std::vector<SectorCell> CellsOf(const std::string& key) const {
    const auto it = instances_.find(key);
    if (it == instances_.end()) return {};
    return {it->second.cells().begin(), it->second.cells().end()};
  }
  /// Writers created so far, one per cell ever written into.
  [[nodiscard]] std::size_t cell_writers() const { return writers_.size(); }
  /// Readers matched over every cell's writer (a reader of two cells counts
  /// twice).
  [[nodiscard]] std::uint32_t matched_readers() const {
    std::uint32_t n = 0;
    for (const auto& [cell, writer] : writers_) n += writer->matched_readers();
    return n;
  }
  /// Messages written (each counted once, however many cells it went to).
  [[nodiscard]] std::uint64_t written() const { return written_; }

 private:
  Writer<T>& WriterFor(SectorCell cell) {
    auto it = writers_.find(cell);
    if (it == writers_.end()) {
      it = writers_.emplace(cell, std::make_unique<Writer<T>>(participant_, InSector(qos_, cell)))
               .first;
    }
    return *it->second;
  }

  const Participant& participant_;
  SectorGrid grid_;
  double reach_m_;
  std::string T::*key_;
  QosProfile qos_;
  std::map<SectorCell, std::unique_ptr<Writer<T>>> writers_;
  std::map<std::string, SectorPublication> instances_;
  std::uint64_t written_ = 0;
};

/// Reads T from the cells around a moving vehicle.
template <typename T>
class SectoredReader {
 public:
  /// Throws std::invalid_argument for bad distances (SectorSubscription).
  SectoredReader(const Participant& participant, SectorGrid grid, double open_m, double close_m,
                 QosProfile qos = TopicTraits<T>::ReaderQos(), ReaderOptions options = {})
      : participant_(participant),
        subscription_(grid, open_m, close_m),
        qos_(std::move(qos)),
        options_(std::move(options)) {}

  /// Called with each cell's reader after it was created (opened = true)
  /// and before it is deleted (false): the runtime attaches its condition.
  using CellHook = std::function<void(Reader<T>&, bool opened)>;
  void OnCells(CellHook hook) { hook_ = std::move(hook); }

  /// The vehicle is at `position`: a reader for each cell it came near, none
  /// any more for those it left. Returns what changed.
  SectorChange MoveTo(const Vec2& position) {
    SectorChange change = subscription_.Update(position);
    for (const SectorCell& cell : change.removed) {
      const auto it = readers_.find(cell);
      if (hook_) hook_(*it->second, false);
      closed_received_ += it->second->received();
      closed_rejected_ += it->second->rejections().total();
      readers_.erase(it);
    }
    for (const SectorCell& cell : change.added) {
      auto& reader = readers_
                         .emplace(cell, std::make_unique<Reader<T>>(participant_,
                                                                    InSector(qos_, cell), options_))
                         .first->second;
      if (hook_) hook_(*reader, true);
    }
    return change;
  }

  /// Reader::TakeAll over every open cell, in cell order. Returns how many
  /// messages were handled, or the first take error.
  template <typename F>
  Result<std::size_t> TakeAll(F&& handle) {
    std::size_t handled = 0;
    for (auto& [cell, reader] : readers_) {
      Result<std::size_t> n = reader->TakeAll(handle);
      if (!n) return n.error();
      handled += n.value();
    }
    return handled;
  }

  /// The open cells.
  [[nodiscard]] const std::set<SectorCell>& cells() const { return subscription_.open(); }
  /// Valid samples taken over every cell, closed ones included.
  [[nodiscard]] std::uint64_t received() const {
    std::uint64_t n = closed_received_;
    for (const auto& [cell, reader] : readers_) n += reader->received();
    return n;
  }
  /// Samples rejected over every cell, closed ones included.
  [[nodiscard]] std::uint64_t rejected() const {
    std::uint64_t n = closed_rejected_;
    for (const auto& [cell, reader] : readers_) n += reader->rejections().total();
    return n;
  }
  /// Writers matched over all open cells (a writer in two cells counts twice).
  [[nodiscard]] std::uint32_t matched_writers() const {
    std::uint32_t n = 0;
    for (const auto& [cell, reader] : readers_) n += reader->matched_writers();
    return n;
  }

 private:
  const Participant& participant_;
  SectorSubscription subscription_;
  QosProfile qos_;
  ReaderOptions options_;
  std::map<SectorCell, std::unique_ptr<Reader<T>>> readers_;
  CellHook hook_;
  std::uint64_t closed_received_ = 0;
  std::uint64_t closed_rejected_ = 0;
};

/// A writer of an airspace topic (vehicle states, tracks): into the default
/// partition, or into the cells around each object when there are sectors.
template <typename T>
class AirspaceWriter {
 public:
  AirspaceWriter() = default;
  explicit AirspaceWriter(Writer<T>& plain) : plain_(&plain) {}
  explicit AirspaceWriter(SectoredWriter<T>& sectored) : sectored_(&sectored) {}

  /// Writes `message`, whose object is at `position`.
  Result<void> Write(const T& message, const Vec2& position) {
    return sectored_ != nullptr ? sectored_->Write(message, position) : plain_->Write(message);
  }
  Result<void> Dispose(const T& message) {
    return sectored_ != nullptr ? sectored_->Dispose(message) : plain_->Dispose(message);
  }

 private:
  Writer<T>* plain_ = nullptr;
  SectoredWriter<T>* sectored_ = nullptr;
};

}  // namespace wellclear::bus
