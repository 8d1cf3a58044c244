// Airspace sectors over DDS partitions (issue 23): SectoredWriter and
// SectoredReader on a real Cyclone participant.
#include "wellclear/bus/sectored.hpp"

#include <algorithm>
#include <chrono>
#include <gtest/gtest.h>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "loopback_env.hpp"

#include "wellclear/bus/participant.hpp"

namespace wellclear::bus {
namespace {

using namespace std::chrono_literals;
using testing::TestDomain;

Track TrackAt(const std::string& id, const Vec2& p, StampNs stamp) {
  Track t;
  t.track_id = id;
  t.position = p;
  t.stamp_ns = stamp;
  t.radius_m = 10;
  t.status = TrackStatus::kConfirmed;
  return t;
}

// Takes until `expected` ids have come (or 3 s passed); the ids seen.
std::set<std::string> TakeIds(SectoredReader<Track>& reader, std::size_t expected, StampNs stamp) {
  std::set<std::string> seen;
  (void)PollUntil(
      [&] {
        EXPECT_TRUE(reader
                        .TakeAll([&](const Track& t) {
                          if (t.stamp_ns == stamp) seen.insert(t.track_id);
                        })
                        .ok());
        return seen.size() >= expected;
      },
      3s);
  // Anything more that was on its way.
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(reader
                  .TakeAll([&](const Track& t) {
                    if (t.stamp_ns == stamp) seen.insert(t.track_id);
                  })
                  .ok());
  return seen;
}

// 200 tracks over 600 m x 600 m of 100 m cells, each written into the cells
// within 30 m of it; a reader with its own cell open receives exactly those
// written into that cell — among them every track within 30 m of it — and
// not the rest of the airspace.
TEST(Sectors, AReaderReceivesWhatIsNearItAndNotTheWholeAirspace) {
  const Participant p(TestDomain());
  const SectorGrid grid(100);
  SectoredWriter<Track> writer(p, grid, 30, &Track::track_id);
  SectoredReader<Track> reader(p, grid, 0, 50);
  const Vec2 here(17, -42);
  const SectorChange opened = reader.MoveTo(here);
  ASSERT_EQ(opened.added.size(), 1U);
  EXPECT_EQ(opened.added[0], grid.CellOf(here));

  std::mt19937 random(23);
  std::uniform_real_distribution<double> coordinate(-300, 300);
  std::vector<Track> tracks;
  for (int k = 0; k < 200; ++k) {
    tracks.push_back(TrackAt("T" + std::to_string(k), Vec2(coordinate(random), coordinate(random)),
                             1'000'000'000LL));
  }
  // A first round creates the cells' writers (volatile: what is written
  // before the reader matches is not for it), then the round that counts.
  for (const Track& t : tracks) ASSERT_TRUE(writer.Write(t, t.position).ok());
  ASSERT_TRUE(PollUntil([&] { return reader.matched_writers() >= 1; }, 2s));
  std::set<std::string> expected, near;
  std::set<SectorCell> used;
  for (Track& t : tracks) {
    t.stamp_ns = 2'000'000'000LL;
    ASSERT_TRUE(writer.Write(t, t.position).ok());
    const std::vector<SectorCell> cells = writer.CellsOf(t.track_id);
    used.insert(cells.begin(), cells.end());
    if (std::find(cells.begin(), cells.end(), grid.CellOf(here)) != cells.end())
      expected.insert(t.track_id);
    if ((t.position - here).norm() <= 30) near.insert(t.track_id);
  }
  const std::set<std::string> seen = TakeIds(reader, expected.size(), 2'000'000'000LL);
  std::cout << "a reader with one cell open received " << seen.size() << " of " << tracks.size()
            << " tracks, " << near.size() << " of them within reach\n";
  EXPECT_EQ(seen, expected);
  for (const std::string& id : near) EXPECT_EQ(seen.count(id), 1U) << id << " is within reach";
  EXPECT_FALSE(near.empty());
  // 36 cells: the reader's own and the 30 m rims of its neighbours hold
  // about 1/36 x (160 x 160 / 100 x 100) of the tracks, not all of them.
  EXPECT_LT(seen.size(), tracks.size() / 6);
  EXPECT_EQ(writer.cell_writers(), used.size());
}

// A track that moves from one cell to the next is written into the new one
// and disposed in the old one; a reader that moves across the airspace
// closes the cells behind it (beyond close_m) and opens those ahead.
TEST(Sectors, ObjectsAndReadersMoveFromCellToCell) {
  const Participant p(TestDomain());
  const SectorGrid grid(100);
  SectoredWriter<Track> writer(p, grid, 10, &Track::track_id);
  const Track at_start = TrackAt("mover", Vec2(50, 50), 1);
  ASSERT_TRUE(writer.Write(at_start, at_start.position).ok());
  EXPECT_EQ(writer.CellsOf("mover"), (std::vector<SectorCell>{{0, 0}}));
  const Track on_border = TrackAt("mover", Vec2(95, 50), 2);
  ASSERT_TRUE(writer.Write(on_border, on_border.position).ok());
  EXPECT_EQ(writer.CellsOf("mover"), (std::vector<SectorCell>{{0, 0}, {1, 0}}));
  const Track beyond = TrackAt("mover", Vec2(150, 50), 3);
  ASSERT_TRUE(writer.Write(beyond, beyond.position).ok());
  EXPECT_EQ(writer.CellsOf("mover"), (std::vector<SectorCell>{{1, 0}}));

  // The reader: open within 20 m, closed beyond 60 m of a cell.
  SectoredReader<Track> reader(p, grid, 20, 60);
  (void)reader.MoveTo(Vec2(50, 50));
  EXPECT_EQ(reader.cells(), (std::set<SectorCell>{{0, 0}}));
  ASSERT_TRUE(PollUntil([&] { return reader.matched_writers() >= 1; }, 2s));
  const Track here = TrackAt("mover", Vec2(50, 50), 4);
  ASSERT_TRUE(writer.Write(here, here.position).ok());
  EXPECT_EQ(TakeIds(reader, 1, 4), (std::set<std::string>{"mover"}));

  // 90 m: within 20 m of cell (1, 0), which opens; (0, 0) stays.
  const SectorChange to_border = reader.MoveTo(Vec2(90, 50));
  EXPECT_EQ(to_border.added, (std::vector<SectorCell>{{1, 0}}));
  EXPECT_TRUE(to_border.removed.empty());
  // 155 m: 55 m from (0, 0), still open (hysteresis); 165 m closes it.
  EXPECT_TRUE(reader.MoveTo(Vec2(155, 50)).empty());
  EXPECT_EQ(reader.MoveTo(Vec2(165, 50)).removed, (std::vector<SectorCell>{{0, 0}}));
  EXPECT_EQ(reader.cells(), (std::set<SectorCell>{{1, 0}}));
  ASSERT_TRUE(PollUntil([&] { return reader.matched_writers() >= 1; }, 2s));
  // The track back in (0, 0) alone: the reader no longer hears it; in
  // (1, 0) again: it does.
  const Track back = TrackAt("mover", Vec2(40, 50), 5);
  ASSERT_TRUE(writer.Write(back, back.position).ok());
  EXPECT_TRUE(TakeIds(reader, 1, 5).empty());
  const Track again = TrackAt("mover", Vec2(140, 50), 6);
  ASSERT_TRUE(writer.Write(again, again.position).ok());
  EXPECT_EQ(TakeIds(reader, 1, 6), (std::set<std::string>{"mover"}));
}

// Sectors split vehicle states and tracks only: a whole-airspace reader of
// any other topic stays in the default partition (where the DDS Security
// permissions grant it: a recorder of every sector was refused its mission
// reader).
TEST(Sectors, OnlyVehicleStatesAndTracksAreReadInEverySector) {
  const std::vector<std::string> every = {"", "sector/*"};
  EXPECT_EQ(WholeAirspaceQos<Track>(true).partitions, every);
  EXPECT_EQ(WholeAirspaceQos<VehicleState>(true).partitions, every);
  EXPECT_TRUE(WholeAirspaceQos<Track>(false).partitions.empty());
  EXPECT_TRUE(WholeAirspaceQos<Mission>(true).partitions.empty());
  EXPECT_TRUE(WholeAirspaceQos<ServiceStatus>(true).partitions.empty());
  EXPECT_TRUE(WholeAirspaceQos<ConflictAlert>(true).partitions.empty());
}

// A reader of the whole airspace (partitions "" and "sector/*") gets what
// is written without sectors and into any sector, not other partitions.
TEST(Sectors, AWholeAirspaceReaderGetsTheDefaultPartitionAndEverySector) {
  const Participant p(TestDomain());
  QosProfile other = TopicTraits<Track>::WriterQos();
  other.partitions = {"elsewhere"};
  Writer<Track> plain(p), unrelated(p, other);
  SectoredWriter<Track> sectored(p, SectorGrid(100), 10, &Track::track_id);
  Reader<Track> reader(p, WholeAirspaceQos<Track>(true));
  ASSERT_TRUE(sectored.Write(TrackAt("warm-up", Vec2(-250, 350), 1), Vec2(-250, 350)).ok());
  ASSERT_TRUE(reader.WaitForWriters(2, 2s));
  ASSERT_TRUE(plain.Write(TrackAt("plain", Vec2(0, 0), 2)).ok());
  ASSERT_TRUE(unrelated.Write(TrackAt("unrelated", Vec2(0, 0), 2)).ok());
  const Track far = TrackAt("sectored", Vec2(-250, 350), 2);
  ASSERT_TRUE(sectored.Write(far, far.position).ok());
  std::set<std::string> seen;
  ASSERT_TRUE(PollUntil(
      [&] {
        EXPECT_TRUE(reader.TakeAll([&](const Track& t) { seen.insert(t.track_id); }).ok());
        return seen.count("plain") != 0 && seen.count("sectored") != 0;
      },
      3s));
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(reader.TakeAll([&](const Track& t) { seen.insert(t.track_id); }).ok());
  EXPECT_EQ(seen.count("unrelated"), 0U);
  EXPECT_EQ(reader.matched_writers(), 2U) << "the default partition's and sector/-3/3's";
}

TEST(Sectors, BadDistancesAreRefused) {
  const Participant p(TestDomain());
  EXPECT_THROW(SectoredWriter<Track>(p, SectorGrid(100), -1, &Track::track_id),
               std::invalid_argument);
  EXPECT_THROW(SectoredReader<Track>(p, SectorGrid(100), 50, 20), std::invalid_argument);
}

}  // namespace
}  // namespace wellclear::bus
