#pragma once

// A sleep a std::jthread's stop request cuts short: the feed and link
// threads of the services wait between retries with it.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stop_token>

namespace wellclear {

/// Sleeps `seconds`, or less when a stop is requested; false when stopped.
inline bool SleepFor(const std::stop_token& stop, double seconds) {
  std::mutex mutex;
  std::condition_variable_any cv;
  std::unique_lock lock(mutex);
  cv.wait_for(lock, stop, std::chrono::duration<double>(seconds), [] { return false; });
  return !stop.stop_requested();
}

}  // namespace wellclear
