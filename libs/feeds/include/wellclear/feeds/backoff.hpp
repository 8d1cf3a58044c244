#pragma once

// Capped exponential backoff for a feed that reconnects: the first retry
// after `initial_s`, each next one `factor` times later, never more than
// `max_s`; a successful connection resets it.

#include <algorithm>

namespace wellclear::feeds {

class Backoff {
 public:
  explicit Backoff(double initial_s = 0.5, double max_s = 10.0, double factor = 2.0)
      : initial_s_(initial_s), max_s_(max_s), factor_(factor), next_s_(initial_s) {}

  /// The delay before the next attempt; the one after it grows.
  double Next() {
    const double delay = next_s_;
    next_s_ = std::min(next_s_ * factor_, max_s_);
    return std::min(delay, max_s_);
  }
  void Reset() { next_s_ = initial_s_; }

 private:
  double initial_s_, max_s_, factor_, next_s_;
};

}  // namespace wellclear::feeds
