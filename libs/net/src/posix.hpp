#pragma once

// What the sockets and the serial port share: addresses resolved with
// getaddrinfo, non-blocking descriptors, bounded waits. Private to libs/net.

#include <netdb.h>
#include <poll.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "wellclear/core/result.hpp"

namespace wellclear::net::detail {

inline std::string Where(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

std::string SystemError(int error);
bool SetNonBlocking(int fd);

struct AddrInfoDeleter {
  void operator()(addrinfo* info) const { freeaddrinfo(info); }
};
using AddrInfo = std::unique_ptr<addrinfo, AddrInfoDeleter>;

/// host:port as addresses for sockets of `socktype` (SOCK_STREAM, SOCK_DGRAM).
Result<AddrInfo> Resolve(const std::string& host, std::uint16_t port, int socktype, bool passive);

/// Waits up to `timeout` for `events` on fd: 1 ready, 0 timed out or
/// interrupted, −1 failed (errno set).
int Wait(int fd, short events, std::chrono::milliseconds timeout);

/// The port a bound socket got (its own, for port 0).
std::uint16_t BoundPort(int fd);

/// Writes all of `size` bytes to a non-blocking descriptor, waiting up to
/// `timeout` in all for it to take them (`send_flags` < 0: write(2), for a
/// serial port).
Result<void> WriteAll(int fd, const std::uint8_t* data, std::size_t size,
                      std::chrono::milliseconds timeout, int send_flags);

/// Reads what is there (after waiting up to `timeout` for something) into
/// [data, data + capacity): the count, 0 at the timeout, an Error when the
/// peer closed (`closed_message`) or reading failed.
Result<std::size_t> ReadSome(int fd, std::uint8_t* data, std::size_t capacity,
                             std::chrono::milliseconds timeout, const char* closed_message);

}  // namespace wellclear::net::detail
