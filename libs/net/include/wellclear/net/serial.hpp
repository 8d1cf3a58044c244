#pragma once

// A serial port for links to hardware (an autopilot's TELEM port through a
// USB adapter, /dev/ttyACM0 or /dev/ttyUSB0): raw 8N1, no flow control, at
// a standard baud rate, with termios. Every wait has a timeout.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "wellclear/core/result.hpp"

namespace wellclear::net {

/// Whether Open takes `baud` (the rates listed there).
bool IsStandardBaud(std::uint32_t baud);

class SerialPort {
 public:
  /// Opens `device` raw at `baud` (9600, 19200, 38400, 57600, 115200,
  /// 230400, 460800, 500000, 921600, 1000000, 1500000, 2000000, 3000000);
  /// an Error names the device and the reason (no such device, permission,
  /// an unsupported rate, not a terminal).
  static Result<SerialPort> Open(const std::string& device, std::uint32_t baud);
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  /// Waits up to `timeout` for bytes and writes what arrived at the start of
  /// `buffer`: the count, 0 at the timeout; an Error when the device went away.
  Result<std::size_t> Receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);
  /// Writes every byte, waiting up to `timeout` in all.
  Result<void> Send(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout);
  [[nodiscard]] const std::string& device() const { return device_; }

 private:
  SerialPort(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  int fd_ = -1;
  std::string device_;
};

}  // namespace wellclear::net
