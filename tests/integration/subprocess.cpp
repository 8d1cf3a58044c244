#include "subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace wellclear::integration {
namespace {

using Clock = std::chrono::steady_clock;

std::chrono::milliseconds Left(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? left : std::chrono::milliseconds(0);
}

void Drain(int& fd, std::string& into) {
  if (fd < 0) return;
  std::array<char, 4096> chunk{};
  for (;;) {
    const ssize_t n = read(fd, chunk.data(), chunk.size());
    if (n > 0) {
      into.append(chunk.data(), static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {  // closed
      close(fd);
      fd = -1;
    }
    return;  // EAGAIN or closed
  }
}

}  // namespace

Subprocess::Subprocess(std::vector<std::string> argv) {
  for (const std::string& a : argv) command_ += (command_.empty() ? "" : " ") + a;
  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int devnull = open("/dev/null", O_RDONLY);
    dup2(devnull, STDIN_FILENO);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
  fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
}

Subprocess::~Subprocess() {
  if (!exit_code_) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void Subprocess::Pump(std::chrono::milliseconds timeout) {
  std::array<pollfd, 2> fds{{{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}}};
  if (out_fd_ >= 0 || err_fd_ >= 0) {
    poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  } else if (timeout.count() > 0) {
    usleep(static_cast<useconds_t>(std::min<long>(timeout.count(), 20) * 1000));
  }
  Drain(out_fd_, out_);
  Drain(err_fd_, err_);
}

void Subprocess::Reap(int status) {
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::optional<std::string> Subprocess::ReadLine(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (const std::size_t eol = out_.find('\n'); eol != std::string::npos) {
      std::string line = out_.substr(0, eol);
      out_.erase(0, eol + 1);
      return line;
    }
    if (out_fd_ < 0 || Clock::now() >= deadline) return std::nullopt;
    Pump(std::min(Left(deadline), std::chrono::milliseconds(50)));
  }
}

std::optional<int> Subprocess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!exit_code_) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      Reap(status);
      break;
    }
    if (Clock::now() >= deadline) return std::nullopt;
    Pump(std::min(Left(deadline), std::chrono::milliseconds(20)));
  }
  // Whatever the child wrote before it exited.
  Pump(std::chrono::milliseconds(0));
  return exit_code_;
}

bool Subprocess::WaitForStderr(const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (err_.find(text) == std::string::npos) {
    if (err_fd_ < 0 || Clock::now() >= deadline) return false;
    Pump(std::min(Left(deadline), std::chrono::milliseconds(50)));
  }
  return true;
}

void Subprocess::Signal(int signal) const {
  if (!exit_code_) kill(pid_, signal);
}

const std::string& Subprocess::err() {
  Pump(std::chrono::milliseconds(0));
  return err_;
}

const std::string& Subprocess::out() {
  Pump(std::chrono::milliseconds(0));
  return out_;
}

Completed RunToCompletion(std::vector<std::string> argv, std::chrono::milliseconds timeout) {
  Subprocess p(std::move(argv));
  Completed c;
  c.exit_code = p.Wait(timeout).value_or(-1);
  c.out = p.out();
  c.err = p.err();
  return c;
}

}  // namespace wellclear::integration
