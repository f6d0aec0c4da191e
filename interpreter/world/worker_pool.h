// A small pool of threads that run the items of one job at a time: the simulator's
// sensing of many robots in parallel (Stage's worldfile `threads`), while the caller
// waits or, for a job posted, goes on.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <utility>
#include <mutex>
#include <stop_token>
#include <thread>
#include <vector>

namespace spbd::world {

class WorkerPool {
 public:
  // `threads` in all, the caller of run() among them: threads - 1 are started here.
  explicit WorkerPool(unsigned threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // Calls job(item, worker) for every item in [0, items), each once, on the calling
  // thread (worker 0) and the pool's (1 ... threads - 1), and returns when all are done;
  // what the job wrote is then visible to the caller. Which worker takes which item
  // varies from run to run: a job must give the same whichever takes it. The first
  // exception a job throws is thrown here once all are done.
  void run(size_t items, const std::function<void(size_t item, unsigned worker)>& job);

  // A job run in the background: post() hands its items to the pool's threads and
  // returns at once; meanwhile the caller may take items too (take_one(), as worker 0),
  // and it must finish() before it posts or runs another job (or the pool goes), which
  // does the items left and waits for the rest, as run() does.
  void post(size_t items, std::function<void(size_t item, unsigned worker)> job);
  bool take_one();       // the next item not yet taken, done here; false if none is left
  // Takes items until done() holds, or every item is done (then finish(), which throws
  // a job's exception); returns done().
  bool help_until(const std::function<bool()>& done);
  bool idle() const;     // every item is done (finish() may still throw a job's exception)
  void finish();
  bool posted() const { return job_ != nullptr; }

 private:
  void start(size_t items, const std::function<void(size_t, unsigned)>* job);
  void wait();
  void work(std::stop_token stop, unsigned worker);
  void take_items(unsigned worker);
  void take(size_t item, unsigned worker);

  std::mutex mutex_;
  std::condition_variable_any start_;  // a new job (generation_ moved on), or stop
  std::condition_variable done_;       // busy_ fell to 0
  uint64_t generation_ = 0;
  unsigned busy_ = 0;                  // workers of the pool still on this job
  const std::function<void(size_t, unsigned)>* job_ = nullptr;
  std::function<void(size_t, unsigned)> posted_job_;  // post()'s, kept until it is finished
  size_t items_ = 0;
  std::atomic<size_t> next_{0};        // the next item to take
  // Mirrors of generation_ and busy_ to spin on, briefly, before sleeping on the
  // condition variables (what they guard is still read under the mutex).
  std::atomic<uint64_t> posted_{0};
  std::atomic<unsigned> working_{0};
  std::exception_ptr error_;
  std::vector<std::jthread> workers_;  // last: stopped and joined before the rest goes
};

}  // namespace spbd::world
