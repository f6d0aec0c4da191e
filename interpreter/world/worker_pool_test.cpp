// The worker pool: every item once, whatever the number of threads; what the items
// wrote is seen after run() or finish(); a job's exception comes back to the caller;
// a job posted runs while the caller goes on.
#include "world/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace spbd::world {
namespace {

TEST(WorkerPool, RunsEveryItemOnceOnEveryNumberOfThreads) {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (size_t items : {0u, 1u, 5u, 1000u}) {
      std::vector<int> done(items, 0);
      std::vector<unsigned> by(items, 99);
      pool.run(items, [&](size_t item, unsigned worker) { ++done[item], by[item] = worker; });
      for (size_t k = 0; k < items; ++k) {
        EXPECT_EQ(done[k], 1) << threads << " threads, item " << k;
        EXPECT_LT(by[k], threads);
      }
    }
  }
}

TEST(WorkerPool, RunsJobAfterJobOnTheSameThreads) {
  WorkerPool pool(3);
  for (int job = 0; job < 200; ++job) {
    std::vector<long> part(3, 0);  // each worker adds into its own
    pool.run(50, [&](size_t item, unsigned worker) { part[worker] += static_cast<long>(item); });
    EXPECT_EQ(part[0] + part[1] + part[2], 50 * 49 / 2);
  }
}

TEST(WorkerPool, AJobsExceptionIsThrownToTheCallerOnceAllAreDone) {
  WorkerPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.run(100, [&](size_t item, unsigned) {
    ++ran;
    if (item == 37) throw std::runtime_error("item 37");
  }), std::runtime_error);
  EXPECT_EQ(ran.load(), 100);  // the others still ran
  pool.run(10, [&](size_t, unsigned) { ++ran; });  // and the pool still works
  EXPECT_EQ(ran.load(), 110);
}

// A job posted runs on the pool's threads while the caller goes on: the caller may do
// items of it too, and once finish() returns, every item is done once and what it wrote
// is seen. A job's exception comes back at finish().
TEST(WorkerPool, APostedJobRunsWhileTheCallerGoesOnAndTakesItemsToo) {
  for (unsigned threads : {1u, 2u, 4u}) {
    WorkerPool pool(threads);
    for (int job = 0; job < 50; ++job) {
      std::vector<std::atomic<int>> done(300);
      std::vector<long> written(300, 0);
      pool.post(300, [&](size_t item, unsigned) {
        written[item] = static_cast<long>(item) * 3;
        done[item].fetch_add(1, std::memory_order_release);
      });
      EXPECT_TRUE(pool.posted());
      int taken = 0;
      while (taken < 20 && pool.take_one()) ++taken;
      if (threads == 1) {
        EXPECT_EQ(taken, 20);  // no one else to take them
      }
      pool.finish();
      EXPECT_FALSE(pool.posted());
      for (size_t k = 0; k < 300; ++k) {
        ASSERT_EQ(done[k].load(), 1) << threads << " threads, item " << k;
        ASSERT_EQ(written[k], static_cast<long>(k) * 3);
      }
    }
    pool.post(10, [](size_t item, unsigned) {
      if (item == 4) throw std::runtime_error("item 4");
    });
    while (!pool.idle()) pool.take_one();
    EXPECT_THROW(pool.finish(), std::runtime_error);
    EXPECT_FALSE(pool.posted());
  }
}

// Another job while one is posted would race with it: refused, and the posted one is
// left to finish as it was.
TEST(WorkerPool, AJobStartedWhileOneIsPostedIsRefused) {
  WorkerPool pool(2);
  std::atomic<int> ran{0};
  pool.post(100, [&](size_t, unsigned) { ++ran; });
  EXPECT_THROW(pool.run(5, [&](size_t, unsigned) { ran += 1000; }), std::logic_error);
  EXPECT_THROW(pool.post(5, [&](size_t, unsigned) { ran += 1000; }), std::logic_error);
  pool.finish();
  EXPECT_EQ(ran.load(), 100);
  pool.post(7, [&](size_t, unsigned) { ++ran; });  // a pool destroyed with a job posted finishes it first
}

}  // namespace
}  // namespace spbd::world
