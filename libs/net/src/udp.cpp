#include "wellclear/net/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "posix.hpp"

namespace wellclear::net {

static_assert(sizeof(sockaddr_storage) <= 128);

Result<UdpSocket> UdpSocket::Listen(const std::string& host, std::uint16_t port) {
  auto resolved = detail::Resolve(host, port, SOCK_DGRAM, true);
  if (!resolved) return resolved.error();
  const addrinfo* a = resolved.value().get();
  const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
  if (fd < 0) return Error{detail::Where(host, port) + ": " + detail::SystemError(errno)};
  UdpSocket udp(fd, false);
  if (!detail::SetNonBlocking(fd) || bind(fd, a->ai_addr, a->ai_addrlen) != 0) {
    return Error{detail::Where(host, port) + ": " + detail::SystemError(errno)};
  }
  udp.port_ = detail::BoundPort(fd);
  return udp;
}

Result<UdpSocket> UdpSocket::Connect(const std::string& host, std::uint16_t port) {
  auto resolved = detail::Resolve(host, port, SOCK_DGRAM, false);
  if (!resolved) return resolved.error();
  std::string last_error = "no address";
  for (const addrinfo* a = resolved.value().get(); a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      last_error = detail::SystemError(errno);
      continue;
    }
    UdpSocket udp(fd, true);
    // connect(2) on UDP only fixes the peer: the kernel picks a local port.
    if (!detail::SetNonBlocking(fd) || connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      last_error = detail::SystemError(errno);
      continue;
    }
    std::memcpy(udp.peer_, a->ai_addr, a->ai_addrlen);
    udp.peer_length_ = a->ai_addrlen;
    udp.port_ = detail::BoundPort(fd);
    return udp;
  }
  return Error{detail::Where(host, port) + ": " + last_error};
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      connected_(other.connected_),
      port_(other.port_),
      peer_length_(std::exchange(other.peer_length_, 0)) {
  std::memcpy(peer_, other.peer_, sizeof peer_);
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    connected_ = other.connected_;
    port_ = other.port_;
    peer_length_ = std::exchange(other.peer_length_, 0);
    std::memcpy(peer_, other.peer_, sizeof peer_);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

Result<std::size_t> UdpSocket::Receive(std::span<std::uint8_t> buffer,
                                       std::chrono::milliseconds timeout) {
  const int ready = detail::Wait(fd_, POLLIN, timeout);
  if (ready < 0) return Error{detail::SystemError(errno)};
  if (ready == 0) return std::size_t{0};
  sockaddr_storage from{};
  socklen_t from_length = sizeof from;
  const ssize_t n = recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                             reinterpret_cast<sockaddr*>(&from), &from_length);
  if (n < 0) {
    // ECONNREFUSED: an earlier datagram of a connected socket found nobody.
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) {
      return std::size_t{0};
    }
    return Error{detail::SystemError(errno)};
  }
  if (!connected_) {
    std::memcpy(peer_, &from, from_length);
    peer_length_ = from_length;
  }
  return std::min(static_cast<std::size_t>(n), buffer.size());
}

Result<void> UdpSocket::Send(std::span<const std::uint8_t> datagram) {
  if (peer_length_ == 0)
    return Error{"no peer yet: nothing received on port " + std::to_string(port_)};
  const ssize_t n = connected_ ? send(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL)
                               : sendto(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL,
                                        reinterpret_cast<const sockaddr*>(peer_), peer_length_);
  if (n < 0) {
    if (errno == ECONNREFUSED) return Error{peer() + ": connection refused"};
    return Error{peer() + ": " + detail::SystemError(errno)};
  }
  if (static_cast<std::size_t>(n) != datagram.size()) return Error{peer() + ": datagram cut"};
  return {};
}

std::string UdpSocket::peer() const {
  if (peer_length_ == 0) return "none";
  char host[INET6_ADDRSTRLEN] = "?";
  std::uint16_t port = 0;
  const auto* address = reinterpret_cast<const sockaddr*>(peer_);
  if (address->sa_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(peer_);
    inet_ntop(AF_INET, &in->sin_addr, host, sizeof host);
    port = ntohs(in->sin_port);
  } else if (address->sa_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(peer_);
    inet_ntop(AF_INET6, &in6->sin6_addr, host, sizeof host);
    port = ntohs(in6->sin6_port);
  }
  return detail::Where(host, port);
}

}  // namespace wellclear::net
