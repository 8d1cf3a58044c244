#include "wellclear/core/worker_pool.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace wellclear {
namespace {

// About 20 µs of polling before a thread sleeps: a simulator's next part
// usually comes sooner, and a futex wake costs more than that poll.
constexpr int kSpins = 20000;

inline void Relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// Returns once `value` is no longer `old`: polls first, then sleeps.
template <typename T>
void WaitWhile(const std::atomic<T>& value, T old) {
  for (int spin = 0; value.load() == old; ++spin) {
    if (spin < kSpins) {
      Relax();
    } else {
      value.wait(old);
    }
  }
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int part = 1; part < threads; ++part) workers_.emplace_back([this, part] { Work(part); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true);
  generation_.fetch_add(1);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::RunPart(int part) {
  try {
    (*task_)(part);
  } catch (...) {
    const std::lock_guard lock(error_mutex_);
    if (!error_) error_ = std::current_exception();
  }
}

void WorkerPool::Run(const std::function<void(int part)>& task) {
  if (workers_.empty()) {
    task(0);
    return;
  }
  task_ = &task;
  error_ = nullptr;
  pending_.store(static_cast<int>(workers_.size()));
  generation_.fetch_add(1);  // releases task_ to the workers
  generation_.notify_all();
  RunPart(0);
  for (int left = pending_.load(); left != 0; left = pending_.load()) WaitWhile(pending_, left);
  task_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::Work(int part) {
  std::uint32_t seen = 0;
  for (;;) {
    WaitWhile(generation_, seen);
    seen = generation_.load();
    if (stop_.load()) return;
    RunPart(part);
    if (pending_.fetch_sub(1) == 1) pending_.notify_one();
  }
}

}  // namespace wellclear
