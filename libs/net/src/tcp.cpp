#include "wellclear/net/tcp.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <utility>

#include "posix.hpp"

namespace wellclear::net {

using detail::Resolve;
using detail::SetNonBlocking;
using detail::SystemError;
using detail::Where;

Result<TcpConnection> TcpConnection::Connect(const std::string& host, std::uint16_t port,
                                             std::chrono::milliseconds timeout) {
  auto resolved = Resolve(host, port, SOCK_STREAM, false);
  if (!resolved) return resolved.error();
  std::string last_error = "no address";
  for (const addrinfo* a = resolved.value().get(); a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      last_error = SystemError(errno);
      continue;
    }
    TcpConnection connection(fd);
    if (!SetNonBlocking(fd)) {
      last_error = SystemError(errno);
      continue;
    }
    if (connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      if (errno != EINPROGRESS) {
        last_error = SystemError(errno);
        continue;
      }
      pollfd p{fd, POLLOUT, 0};
      const int ready = poll(&p, 1, static_cast<int>(timeout.count()));
      int error = 0;
      socklen_t length = sizeof error;
      if (ready <= 0) {
        last_error = ready == 0 ? "connection timed out" : SystemError(errno);
        continue;
      }
      if (getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) != 0 || error != 0) {
        last_error = SystemError(error != 0 ? error : errno);
        continue;
      }
    }
    return connection;
  }
  return Error{Where(host, port) + ": " + last_error};
}

TcpConnection::TcpConnection(TcpConnection&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

TcpConnection& TcpConnection::operator=(TcpConnection&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

TcpConnection::~TcpConnection() {
  if (fd_ >= 0) close(fd_);
}

Result<std::size_t> TcpConnection::Receive(std::string& out, std::chrono::milliseconds timeout) {
  std::uint8_t buffer[8192];
  Result<std::size_t> n = Receive(std::span<std::uint8_t>(buffer), timeout);
  if (n.ok()) out.append(reinterpret_cast<const char*>(buffer), n.value());
  return n;
}

Result<std::size_t> TcpConnection::Receive(std::span<std::uint8_t> buffer,
                                           std::chrono::milliseconds timeout) {
  return detail::ReadSome(fd_, buffer.data(), buffer.size(), timeout, "closed by the server");
}

Result<void> TcpConnection::Send(std::span<const std::uint8_t> bytes,
                                 std::chrono::milliseconds timeout) {
  return detail::WriteAll(fd_, bytes.data(), bytes.size(), timeout, MSG_NOSIGNAL);
}

Result<TcpLineServer> TcpLineServer::Listen(const std::string& host, std::uint16_t port,
                                            std::size_t max_pending) {
  auto resolved = Resolve(host, port, SOCK_STREAM, true);
  if (!resolved) return resolved.error();
  const addrinfo* a = resolved.value().get();
  const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
  if (fd < 0) return Error{Where(host, port) + ": " + SystemError(errno)};
  TcpLineServer server(fd, port, max_pending);
  const int yes = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  if (!SetNonBlocking(fd) || bind(fd, a->ai_addr, a->ai_addrlen) != 0 || listen(fd, 16) != 0) {
    return Error{Where(host, port) + ": " + SystemError(errno)};
  }
  server.port_ = detail::BoundPort(fd);
  return server;
}

TcpLineServer::TcpLineServer(TcpLineServer&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      port_(other.port_),
      max_pending_(other.max_pending_),
      clients_(std::move(other.clients_)) {
  other.clients_.clear();
}

TcpLineServer& TcpLineServer::operator=(TcpLineServer&& other) noexcept {
  if (this != &other) {
    DropClients();
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    port_ = other.port_;
    max_pending_ = other.max_pending_;
    clients_ = std::move(other.clients_);
    other.clients_.clear();
  }
  return *this;
}

TcpLineServer::~TcpLineServer() {
  DropClients();
  if (fd_ >= 0) close(fd_);
}

int TcpLineServer::Accept() {
  int accepted = 0;
  while (true) {
    const int client = accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (client < 0) break;  // EAGAIN: nobody waiting (or a transient error)
    const int yes = 1;
    setsockopt(client, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    clients_.push_back({client, {}});
    ++accepted;
  }
  return accepted;
}

bool TcpLineServer::Flush(Client& client) {
  while (!client.pending.empty()) {
    const ssize_t n = send(client.fd, client.pending.data(), client.pending.size(), MSG_NOSIGNAL);
    if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
    client.pending.erase(0, static_cast<std::size_t>(n));
  }
  return true;
}

void TcpLineServer::Broadcast(std::string_view bytes) {
  std::erase_if(clients_, [&](Client& c) {
    c.pending.append(bytes);
    if (Flush(c) && c.pending.size() <= max_pending_) return false;
    close(c.fd);
    return true;
  });
}

void TcpLineServer::DropClients() {
  for (Client& c : clients_) close(c.fd);
  clients_.clear();
}

}  // namespace wellclear::net
