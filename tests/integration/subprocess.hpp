#pragma once

// A child process for integration tests: stdout and stderr captured through
// pipes (drained whenever the test waits, so the child never blocks on a full
// pipe), bounded waits only, and no orphans — the destructor kills and reaps
// the child, and the child dies with the test process (PR_SET_PDEATHSIG).

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace wellclear::integration {

class Subprocess {
 public:
  /// Starts argv[0] (a path) with `argv`. Throws std::runtime_error when
  /// it cannot.
  explicit Subprocess(std::vector<std::string> argv);
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  /// The next line of stdout (without '\n'), or nothing at the timeout or
  /// when stdout closed.
  std::optional<std::string> ReadLine(std::chrono::milliseconds timeout);

  /// The exit code (128 + signal when killed), or nothing at the timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout);

  /// Waits until stderr contains `text`; returns whether it did in time.
  bool WaitForStderr(const std::string& text, std::chrono::milliseconds timeout);

  void Signal(int signal) const;

  /// What the child wrote to stderr so far.
  const std::string& err();
  /// What it wrote to stdout and no ReadLine returned yet.
  const std::string& out();
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& command() const { return command_; }

 private:
  /// Moves available output into the buffers, waiting up to `timeout`.
  void Pump(std::chrono::milliseconds timeout);
  void Reap(int status);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string out_;
  std::string err_;
  std::optional<int> exit_code_;
  std::string command_;
};

/// Runs argv to completion (bounded by `timeout`, killed after it) and
/// returns {exit code, stdout, stderr}; exit code -1 at the timeout.
struct Completed {
  int exit_code = -1;
  std::string out;
  std::string err;
};
Completed RunToCompletion(std::vector<std::string> argv, std::chrono::milliseconds timeout);

/// "COMMAND stderr:\n..." — what a failing test prints of a child.
inline std::string Logs(Subprocess& p) { return p.command() + " stderr:\n" + p.err() + "\n"; }

}  // namespace wellclear::integration
