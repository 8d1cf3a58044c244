#include "wellclear/feeds/tcp.hpp"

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

namespace wellclear::feeds {
namespace {

std::string Where(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

std::string SystemError(int error) { return std::strerror(error); }

bool SetNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

struct AddrInfoDeleter {
  void operator()(addrinfo* info) const { freeaddrinfo(info); }
};

Result<std::unique_ptr<addrinfo, AddrInfoDeleter>> Resolve(const std::string& host,
                                                           std::uint16_t port, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return Error{Where(host, port) + ": " + gai_strerror(rc)};
  }
  return std::unique_ptr<addrinfo, AddrInfoDeleter>(found);
}

}  // namespace

Result<TcpConnection> TcpConnection::Connect(const std::string& host, std::uint16_t port,
                                             std::chrono::milliseconds timeout) {
  auto resolved = Resolve(host, port, false);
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
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) {
    if (errno == EINTR) return std::size_t{0};
    return Error{SystemError(errno)};
  }
  if (ready == 0) return std::size_t{0};
  char buffer[8192];
  const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
  if (n == 0) return Error{"closed by the server"};
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
    return Error{SystemError(errno)};
  }
  out.append(buffer, static_cast<std::size_t>(n));
  return static_cast<std::size_t>(n);
}

Result<TcpLineServer> TcpLineServer::Listen(const std::string& host, std::uint16_t port,
                                            std::size_t max_pending) {
  auto resolved = Resolve(host, port, true);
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
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) == 0) {
    if (bound.ss_family == AF_INET)
      server.port_ = ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
    else if (bound.ss_family == AF_INET6)
      server.port_ = ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port);
  }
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

}  // namespace wellclear::feeds
