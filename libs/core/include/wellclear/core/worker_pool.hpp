#pragma once

// A fixed set of threads that run one task in parts, for loops that are
// parallel over independent items and short (a simulator step: 0.1–10 ms).
// The workers start once and wait between tasks, spinning a little before
// they sleep (std::atomic::wait), so a task is handed out in well under the
// time of a thread start. Run blocks until every part is done; the calling
// thread does part 0 itself.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace wellclear {

class WorkerPool {
 public:
  /// threads ≥ 1 (fewer counts as 1): the caller and threads − 1 workers.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  [[nodiscard]] int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls task(part) once for each part in [0, threads()), concurrently,
  /// and returns when all have returned. An exception from a part is
  /// rethrown here (the first one) after every part has ended.
  void Run(const std::function<void(int part)>& task);

  /// [begin, end) of part `part` when `count` items are cut into `parts`
  /// contiguous pieces of nearly equal size.
  static std::pair<std::size_t, std::size_t> Slice(std::size_t count, int part, int parts) {
    const auto p = static_cast<std::size_t>(part), n = static_cast<std::size_t>(parts);
    return {count * p / n, count * (p + 1) / n};
  }

 private:
  void Work(int part);
  void RunPart(int part);

  std::vector<std::thread> workers_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace wellclear
