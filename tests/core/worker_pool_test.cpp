// libs/core WorkerPool: every part runs once per task, on as many threads as
// asked, an exception from a part comes back to the caller after every part
// has ended and the pool runs on; Slice cuts a range into contiguous parts.
#include "wellclear/core/worker_pool.hpp"

#include <atomic>
#include <gtest/gtest.h>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace wellclear {
namespace {

TEST(WorkerPool, EveryPartRunsOncePerTaskOnItsOwnThread) {
  for (const int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int task = 0; task < 200; ++task) {
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(threads));
      std::mutex mutex;
      std::set<std::thread::id> ids;
      pool.Run([&](int part) {
        ++runs[static_cast<std::size_t>(part)];
        const std::lock_guard lock(mutex);
        ids.insert(std::this_thread::get_id());
      });
      for (const std::atomic<int>& r : runs) ASSERT_EQ(r.load(), 1) << threads << " threads";
      ASSERT_EQ(ids.size(), static_cast<std::size_t>(threads));  // one thread per part
      ASSERT_EQ(ids.count(std::this_thread::get_id()), 1U);      // part 0 is the caller's
    }
  }
  EXPECT_EQ(WorkerPool(0).threads(), 1);  // fewer than one counts as one
}

TEST(WorkerPool, AnExceptionComesBackAfterEveryPartAndThePoolRunsOn) {
  WorkerPool pool(3);
  std::atomic<int> ended{0};
  EXPECT_THROW(pool.Run([&](int part) {
    ++ended;
    if (part == 2) throw std::runtime_error("part 2 failed");
  }),
               std::runtime_error);
  EXPECT_EQ(ended.load(), 3);
  std::atomic<int> again{0};
  pool.Run([&](int) { ++again; });
  EXPECT_EQ(again.load(), 3);
}

TEST(WorkerPool, SliceCutsARangeIntoContiguousNearlyEqualParts) {
  for (const std::size_t count : {0UL, 1UL, 7UL, 1000UL}) {
    for (const int parts : {1, 2, 3, 8}) {
      std::size_t next = 0;
      for (int p = 0; p < parts; ++p) {
        const auto [begin, end] = WorkerPool::Slice(count, p, parts);
        EXPECT_EQ(begin, next);
        EXPECT_LE(end - begin, count / static_cast<std::size_t>(parts) + 1);
        next = end;
      }
      EXPECT_EQ(next, count);
    }
  }
}

}  // namespace
}  // namespace wellclear
