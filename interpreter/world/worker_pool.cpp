// The pool's threads wait for a job, take its items one by one from a shared counter
// (so a slow item does not hold back the others) and say when they are done.
#include "world/worker_pool.h"

#include <chrono>
#include <stdexcept>

namespace spbd::world {

namespace {

// How long a thread spins for the next job, or for the others to finish, before it
// sleeps: a simulator's steps come a fraction of a millisecond apart, and waking a
// sleeping thread costs tens of microseconds (more on a virtual machine).
constexpr auto kSpin = std::chrono::microseconds(500);

// The core's hint that this is a spin.
void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins until ready() or kSpin has passed; true if ready.
template <class Ready>
bool spin_until(Ready ready) {
  auto until = std::chrono::steady_clock::now() + kSpin;
  for (int k = 0;; ++k) {
    if (ready()) return true;
    if (k % 64 == 63 && std::chrono::steady_clock::now() >= until) return false;
    pause();
  }
}

}  // namespace

WorkerPool::WorkerPool(unsigned threads) {
  for (unsigned w = 1; w < threads; ++w)
    workers_.emplace_back([this, w](std::stop_token stop) { work(stop, w); });
}

// A job posted is finished first (its exception, if any, goes nowhere); then the jthreads
// are asked to stop and joined (start_ waits on their stop tokens).
WorkerPool::~WorkerPool() {
  if (!posted()) return;
  try {
    finish();
  } catch (...) {
  }
}

void WorkerPool::run(size_t items, const std::function<void(size_t, unsigned)>& job) {
  start(items, &job);
  finish();
}

void WorkerPool::post(size_t items, std::function<void(size_t, unsigned)> job) {
  if (job_) throw std::logic_error("WorkerPool: a job was posted before the last one was finished");
  posted_job_ = std::move(job);
  start(items, &posted_job_);
}

void WorkerPool::start(size_t items, const std::function<void(size_t, unsigned)>* job) {
  if (job_) throw std::logic_error("WorkerPool: a job was started before the last one was finished");
  {
    // The job is set under the lock the workers take to see the new generation, so
    // they read it, and the counter reset, after it was written.
    std::lock_guard lock(mutex_);
    job_ = job, items_ = items, error_ = nullptr;
    next_.store(0, std::memory_order_relaxed);
    busy_ = static_cast<unsigned>(workers_.size());
    working_.store(busy_, std::memory_order_relaxed);
    ++generation_;
    posted_.store(generation_, std::memory_order_release);
  }
  start_.notify_all();
}

bool WorkerPool::take_one() {
  size_t item = next_.fetch_add(1, std::memory_order_relaxed);
  if (item >= items_) return false;
  take(item, 0);
  return true;
}

bool WorkerPool::help_until(const std::function<bool()>& done) {
  while (!done()) {
    if (take_one()) continue;
    if (idle()) {  // every item done, and still not: a job failed (finish() throws it)
      finish();
      return done();
    }
    pause();  // another thread has the item in hand
  }
  return true;
}

bool WorkerPool::idle() const {
  return next_.load(std::memory_order_relaxed) >= items_ && working_.load(std::memory_order_acquire) == 0;
}

void WorkerPool::finish() {
  take_items(0);
  spin_until([this] { return working_.load(std::memory_order_acquire) == 0; });
  std::unique_lock lock(mutex_);
  // Each worker counts itself out under the lock after its last item: what it wrote
  // happens before this wait returns.
  done_.wait(lock, [this] { return busy_ == 0; });
  job_ = nullptr;
  posted_job_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void WorkerPool::work(std::stop_token stop, unsigned worker) {
  uint64_t seen = 0;
  for (;;) {
    spin_until([&] { return posted_.load(std::memory_order_acquire) != seen || stop.stop_requested(); });
    {
      std::unique_lock lock(mutex_);
      if (!start_.wait(lock, stop, [&] { return generation_ != seen; })) return;  // stopped
      seen = generation_;
    }
    take_items(worker);
    std::lock_guard lock(mutex_);
    working_.store(busy_ - 1, std::memory_order_release);
    if (--busy_ == 0) done_.notify_one();
  }
}

void WorkerPool::take_items(unsigned worker) {
  for (size_t item; (item = next_.fetch_add(1, std::memory_order_relaxed)) < items_;) take(item, worker);
}

void WorkerPool::take(size_t item, unsigned worker) {
  try {
    (*job_)(item, worker);
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
}

}  // namespace spbd::world
