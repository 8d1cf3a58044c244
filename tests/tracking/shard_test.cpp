// The border rule of tracker shards (shard.hpp): a track in the block is
// published, one in the ring only until another shard's track of the same
// object (same external id, or within the gate) is on the bus outside the
// block, one beyond the ring never.
#include "wellclear/tracking/shard.hpp"

#include <gtest/gtest.h>

namespace wellclear::tracking {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;

// West owns cells i ≤ -1 of 100 m (x < 0) for j in -5..5.
TrackShard West() { return TrackShard(SectorGrid(100), {{-5, -5}, {-1, 5}}, "west/"); }

tracking::Track Own(double x, double y, StampNs stamp = kT0) {
  tracking::Track t;
  t.track_id = "west/1";
  t.stamp_ns = stamp;
  t.position = {x, y};
  t.velocity = {5, 0};
  t.position_covariance = Mat2::Identity() * 4.0;  // σ 2 m
  t.status = TrackStatus::kConfirmed;
  return t;
}

wellclear::Track Peer(const std::string& id, double x, double y, StampNs stamp = kT0) {
  wellclear::Track u;
  u.track_id = id;
  u.stamp_ns = stamp;
  u.position = {x, y};
  u.velocity = {5, 0};
  u.position_covariance = Mat2::Identity() * 4.0;
  u.status = TrackStatus::kConfirmed;
  return u;
}

TEST(TrackShard, PublishesInItsBlockAndInItsRingUntilTheNeighbourHasTheObject) {
  TrackShard west = West();
  EXPECT_TRUE(west.Publishes(Own(-50, 0), kT0));   // in the block
  EXPECT_TRUE(west.Publishes(Own(30, 0), kT0));    // in the ring, nobody else has it
  EXPECT_FALSE(west.Publishes(Own(150, 0), kT0));  // beyond the ring
  west.OnBusTrack(Peer("east/7", 31, 1));          // east's track of it, in east's block
  EXPECT_FALSE(west.Publishes(Own(30, 0), kT0));   // west yields
  EXPECT_TRUE(west.Publishes(Own(-50, 0), kT0));   // its block: always
  // A different object (beyond the gate: d² = 25² / 8 ≫ 9.21) is no reason.
  EXPECT_TRUE(west.Publishes(Own(30, 25), kT0));
}

TEST(TrackShard, DoesNotYieldToATrackInsideItsOwnBlock) {
  TrackShard west = West();
  // Both estimates of an object riding the border: east's is on west's side.
  west.OnBusTrack(Peer("east/7", -0.5, 0));
  EXPECT_TRUE(west.Publishes(Own(0.5, 0), kT0));  // a duplicate, never a gap
}

TEST(TrackShard, MatchesByExternalIdAndPropagatesThePeer) {
  TrackShard west = West();
  wellclear::Track u = Peer("east/9", 60, 0, kT0);
  u.external_id = "uav3";
  west.OnBusTrack(u);
  tracking::Track t = Own(20, 0);
  t.external_id = "uav3";
  EXPECT_FALSE(west.Publishes(t, kT0));  // same id, 40 m apart: the same vehicle
  t.external_id = "uav4";
  EXPECT_TRUE(west.Publishes(t, kT0));
  // A peer 0.5 s older is where it has moved since (5 m/s): 2.5 m on.
  TrackShard w2 = West();
  w2.OnBusTrack(Peer("east/3", 27.5, 0, kT0 - SecondsToNs(0.5)));
  EXPECT_FALSE(w2.Publishes(Own(30, 0), kT0));
}

TEST(TrackShard, ForgetsDeletedOwnAndStalePeers) {
  TrackShard west = West();
  west.OnBusTrack(Peer("west/4", 31, 0));  // its own: ignored
  EXPECT_EQ(west.peers(), 0U);
  west.OnBusTrack(Peer("east/7", 31, 0));
  EXPECT_EQ(west.peers(), 1U);
  EXPECT_FALSE(west.Publishes(Own(30, 0), kT0));
  // Older than a second: no longer a reason to yield, and forgotten.
  EXPECT_TRUE(west.Publishes(Own(30, 0, kT0 + SecondsToNs(1.5)), kT0 + SecondsToNs(1.5)));
  west.Expire(kT0 + SecondsToNs(1.5));
  EXPECT_EQ(west.peers(), 0U);
  west.OnBusTrack(Peer("east/7", 31, 0));
  wellclear::Track gone = Peer("east/7", 31, 0);
  gone.status = TrackStatus::kDeleted;
  west.OnBusTrack(gone);
  EXPECT_EQ(west.peers(), 0U);
  EXPECT_TRUE(west.Publishes(Own(30, 0), kT0));
}

}  // namespace
}  // namespace wellclear::tracking
