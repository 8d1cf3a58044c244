#include "posix.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wellclear::net::detail {

std::string SystemError(int error) { return std::strerror(error); }

bool SetNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

Result<AddrInfo> Resolve(const std::string& host, std::uint16_t port, int socktype, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = socktype;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return Error{Where(host, port) + ": " + gai_strerror(rc)};
  }
  return AddrInfo(found);
}

int Wait(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd p{fd, events, 0};
  const int ready = poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) return errno == EINTR ? 0 : -1;
  return ready;
}

std::uint16_t BoundPort(int fd) {
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return 0;
  if (bound.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  if (bound.ss_family == AF_INET6) {
    return ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port);
  }
  return 0;
}

Result<void> WriteAll(int fd, const std::uint8_t* data, std::size_t size,
                      std::chrono::milliseconds timeout, int send_flags) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (size > 0) {
    const ssize_t n = send_flags < 0 ? write(fd, data, size) : send(fd, data, size, send_flags);
    if (n > 0) {
      data += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      return Error{SystemError(errno)};
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return Error{"write timed out"};
    if (Wait(fd, POLLOUT, left) < 0) return Error{SystemError(errno)};
  }
  return {};
}

Result<std::size_t> ReadSome(int fd, std::uint8_t* data, std::size_t capacity,
                             std::chrono::milliseconds timeout, const char* closed_message) {
  const int ready = Wait(fd, POLLIN, timeout);
  if (ready < 0) return Error{SystemError(errno)};
  if (ready == 0) return std::size_t{0};
  const ssize_t n = read(fd, data, capacity);
  if (n == 0) return Error{closed_message};
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
    return Error{SystemError(errno)};
  }
  return static_cast<std::size_t>(n);
}

}  // namespace wellclear::net::detail
