#pragma once

// TCP: a client connection with bounded waits (the tracker's SBS-1 feeds,
// an autopilot's TCP link), and a server that streams lines to every client
// that connects — wellclear-traffic's dump1090 stand-in and the tests'
// capture server. POSIX sockets; every wait has a timeout so the threads
// that own them can stop.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/core/result.hpp"

namespace wellclear::net {

/// One connected stream socket; closes on destruction. Move-only.
class TcpConnection {
 public:
  /// Connects to host:port (a name or a numeric address) within `timeout`.
  static Result<TcpConnection> Connect(const std::string& host, std::uint16_t port,
                                       std::chrono::milliseconds timeout);
  TcpConnection(TcpConnection&& other) noexcept;
  TcpConnection& operator=(TcpConnection&& other) noexcept;
  TcpConnection(const TcpConnection&) = delete;
  TcpConnection& operator=(const TcpConnection&) = delete;
  ~TcpConnection();

  /// Waits up to `timeout` for bytes and appends what arrived to `out`:
  /// the count (0 at the timeout), or an Error when the peer closed the
  /// connection or it failed.
  Result<std::size_t> Receive(std::string& out, std::chrono::milliseconds timeout);
  /// The same into `buffer`: the count of bytes written at its start.
  Result<std::size_t> Receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);
  /// Sends every byte, waiting up to `timeout` in all for the kernel to take
  /// them; an Error when the connection failed or the time ran out.
  Result<void> Send(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout);

 private:
  explicit TcpConnection(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// A listening socket that streams bytes to all its clients. A client that
/// closes, or falls more than `max_pending` bytes behind, is dropped.
/// Not thread-safe: one thread accepts and broadcasts.
class TcpLineServer {
 public:
  /// Listens on host:port (port 0: a free port, see port()).
  static Result<TcpLineServer> Listen(const std::string& host, std::uint16_t port,
                                      std::size_t max_pending = 1 << 16);
  TcpLineServer(TcpLineServer&& other) noexcept;
  TcpLineServer& operator=(TcpLineServer&& other) noexcept;
  TcpLineServer(const TcpLineServer&) = delete;
  TcpLineServer& operator=(const TcpLineServer&) = delete;
  ~TcpLineServer();

  [[nodiscard]] std::uint16_t port() const { return port_; }
  /// Accepts the clients waiting now (never blocks); returns how many.
  int Accept();
  /// Sends `bytes` (whole lines, with their line ends) to every client.
  void Broadcast(std::string_view bytes);
  [[nodiscard]] std::size_t clients() const { return clients_.size(); }
  /// Closes every client connection (the listening socket stays open).
  void DropClients();

 private:
  struct Client {
    int fd = -1;
    std::string pending;  ///< bytes the kernel did not take yet
  };
  TcpLineServer(int fd, std::uint16_t port, std::size_t max_pending)
      : fd_(fd), port_(port), max_pending_(max_pending) {}
  bool Flush(Client& client);  // false: drop it
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::size_t max_pending_ = 0;
  std::vector<Client> clients_;
};

}  // namespace wellclear::net
