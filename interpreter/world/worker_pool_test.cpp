// The worker pool: every item once, whatever the number of threads; what the items
// wrote is seen after run(); a job's exception comes back to the caller.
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

}  // namespace
}  // namespace spbd::world
