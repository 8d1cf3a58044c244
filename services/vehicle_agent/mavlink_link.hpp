#pragma once

// The byte link to an autopilot, whichever transport the config names: UDP
// (listening, as PX4 SITL's offboard port 14540 expects, or sending to an
// address), TCP (ArduPilot SITL's tcp:5760) or a serial device (a TELEM
// port). One interface so that the backend's loop is written once.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wellclear/core/result.hpp"

namespace wellclear::agent {

struct MavlinkLinkOptions {
  enum class Kind { kUdpListen, kUdpConnect, kTcpConnect, kSerial };
  Kind kind = Kind::kUdpListen;
  std::string host = "127.0.0.1";
  std::uint16_t port = 14540;  ///< PX4 SITL's offboard port
  std::string device;          ///< kSerial
  std::uint32_t baud = 57600;  ///< kSerial

  /// "udp listen 127.0.0.1:14540", "tcp 127.0.0.1:5760", "serial /dev/ttyACM0 at 57600".
  [[nodiscard]] std::string Describe() const;
  /// Whether a failed link is opened again (TCP, serial) rather than fatal.
  [[nodiscard]] bool reopens() const { return kind == Kind::kTcpConnect || kind == Kind::kSerial; }
};

class MavlinkLink {
 public:
  virtual ~MavlinkLink() = default;
  /// Waits up to `timeout` for bytes (a datagram, or what the stream holds):
  /// their count at the start of `buffer`, 0 at the timeout; an Error when
  /// the link failed (a TCP peer closed it, the device went away).
  virtual Result<std::size_t> Receive(std::span<std::uint8_t> buffer,
                                      std::chrono::milliseconds timeout) = 0;
  /// Sends the bytes (one datagram on UDP). A UDP listener with no peer yet
  /// drops them and succeeds: nobody to answer.
  virtual Result<void> Send(std::span<const std::uint8_t> bytes) = 0;
};

/// Opens the link; an Error names it and the reason.
Result<std::unique_ptr<MavlinkLink>> OpenMavlinkLink(const MavlinkLinkOptions& options);

}  // namespace wellclear::agent
