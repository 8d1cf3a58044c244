#include "wellclear/net/serial.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

#include "posix.hpp"

namespace wellclear::net {
namespace {

// termios speed constants (termios(3), "Line speed").
bool SpeedOf(std::uint32_t baud, speed_t& out) {
  switch (baud) {
    case 9600:
      out = B9600;
      return true;
    case 19200:
      out = B19200;
      return true;
    case 38400:
      out = B38400;
      return true;
    case 57600:
      out = B57600;
      return true;
    case 115200:
      out = B115200;
      return true;
    case 230400:
      out = B230400;
      return true;
    case 460800:
      out = B460800;
      return true;
    case 500000:
      out = B500000;
      return true;
    case 921600:
      out = B921600;
      return true;
    case 1000000:
      out = B1000000;
      return true;
    case 1500000:
      out = B1500000;
      return true;
    case 2000000:
      out = B2000000;
      return true;
    case 3000000:
      out = B3000000;
      return true;
    default:
      return false;
  }
}

}  // namespace

bool IsStandardBaud(std::uint32_t baud) {
  speed_t unused = 0;
  return SpeedOf(baud, unused);
}

Result<SerialPort> SerialPort::Open(const std::string& device, std::uint32_t baud) {
  speed_t speed{};
  if (!SpeedOf(baud, speed)) {
    return Error{device + ": baud rate " + std::to_string(baud) + " is not a standard rate"};
  }
  const int fd = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{device + ": " + detail::SystemError(errno)};
  SerialPort port(fd, device);
  termios tty{};
  if (tcgetattr(fd, &tty) != 0) return Error{device + ": " + detail::SystemError(errno)};
  cfmakeraw(&tty);  // 8 data bits, no parity, no echo, no line editing
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cflag &= ~(CSTOPB | CRTSCTS);  // 1 stop bit, no hardware flow control
  tty.c_cc[VMIN] = 0;
  tty.c_cc[VTIME] = 0;
  if (cfsetispeed(&tty, speed) != 0 || cfsetospeed(&tty, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &tty) != 0) {
    return Error{device + ": " + detail::SystemError(errno)};
  }
  tcflush(fd, TCIOFLUSH);
  return port;
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), device_(std::move(other.device_)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    device_ = std::move(other.device_);
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) close(fd_);
}

Result<std::size_t> SerialPort::Receive(std::span<std::uint8_t> buffer,
                                        std::chrono::milliseconds timeout) {
  Result<std::size_t> n =
      detail::ReadSome(fd_, buffer.data(), buffer.size(), timeout, "device closed");
  if (!n.ok()) return Error{device_ + ": " + n.error().message};
  return n;
}

Result<void> SerialPort::Send(std::span<const std::uint8_t> bytes,
                              std::chrono::milliseconds timeout) {
  Result<void> sent = detail::WriteAll(fd_, bytes.data(), bytes.size(), timeout, -1);
  if (!sent.ok()) return Error{device_ + ": " + sent.error().message};
  return sent;
}

}  // namespace wellclear::net
