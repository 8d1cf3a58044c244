#pragma once

// A UDP socket for datagram links such as MAVLink's (PX4 SITL talks to an
// offboard program on udp 14540). Two ways to open one:
//   - Listen(host, port): bound there; it answers whoever sent the last
//     datagram (PX4 sends from its own port to 14540 and expects the replies
//     back at that port);
//   - Connect(host, port): bound to a free local port, sending to host:port
//     and taking datagrams from it only.
// Every wait has a timeout so the thread that owns the socket can stop.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "wellclear/core/result.hpp"

namespace wellclear::net {

class UdpSocket {
 public:
  static Result<UdpSocket> Listen(const std::string& host, std::uint16_t port);
  static Result<UdpSocket> Connect(const std::string& host, std::uint16_t port);
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// Waits up to `timeout` for one datagram and writes it at the start of
  /// `buffer` (cut to its size): the count, 0 at the timeout. A listening
  /// socket remembers the sender as the peer to answer.
  Result<std::size_t> Receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);
  /// Sends one datagram to the peer. An Error when there is none yet (a
  /// listening socket before its first datagram) or sending failed.
  Result<void> Send(std::span<const std::uint8_t> datagram);
  /// Whether there is a peer to send to.
  [[nodiscard]] bool has_peer() const { return peer_length_ > 0; }
  /// The local port (the one picked, for port 0).
  [[nodiscard]] std::uint16_t port() const { return port_; }
  /// host:port of the peer, "none" before there is one.
  [[nodiscard]] std::string peer() const;

 private:
  UdpSocket(int fd, bool connected) : fd_(fd), connected_(connected) {}
  int fd_ = -1;
  bool connected_ = false;  ///< Connect: the kernel filters and addresses
  std::uint16_t port_ = 0;
  // sockaddr_storage, kept as bytes so that the header needs no socket headers.
  alignas(8) unsigned char peer_[128] = {};
  unsigned peer_length_ = 0;
};

}  // namespace wellclear::net
