#include "mavlink_link.hpp"

#include <type_traits>
#include <utility>

#include "wellclear/net/serial.hpp"
#include "wellclear/net/tcp.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::agent {
namespace {

using std::chrono::milliseconds;

// A stream write never waits longer than one setpoint period would allow.
constexpr milliseconds kSendTimeout{20};
constexpr milliseconds kConnectTimeout{2000};

// One class for the three transports: each has Receive(span, timeout);
// they differ in how they send.
template <typename Socket>
class SocketLink final : public MavlinkLink {
 public:
  explicit SocketLink(Socket socket) : socket_(std::move(socket)) {}
  Result<std::size_t> Receive(std::span<std::uint8_t> buffer, milliseconds timeout) override {
    return socket_.Receive(buffer, timeout);
  }
  Result<void> Send(std::span<const std::uint8_t> bytes) override {
    if constexpr (std::is_same_v<Socket, net::UdpSocket>) {
      if (!socket_.has_peer()) return {};
      return socket_.Send(bytes);
    } else {
      return socket_.Send(bytes, kSendTimeout);
    }
  }

 private:
  Socket socket_;
};

template <typename Socket>
Result<std::unique_ptr<MavlinkLink>> Wrap(Result<Socket> socket, const std::string& what) {
  if (!socket) return Error{what + ": " + socket.error().message};
  return std::unique_ptr<MavlinkLink>(
      std::make_unique<SocketLink<Socket>>(std::move(socket).value()));
}

}  // namespace

std::string MavlinkLinkOptions::Describe() const {
  const std::string address = host + ":" + std::to_string(port);
  switch (kind) {
    case Kind::kUdpListen:
      return "udp listen " + address;
    case Kind::kUdpConnect:
      return "udp connect " + address;
    case Kind::kTcpConnect:
      return "tcp " + address;
    case Kind::kSerial:
      return "serial " + device + " at " + std::to_string(baud);
  }
  return "?";
}

Result<std::unique_ptr<MavlinkLink>> OpenMavlinkLink(const MavlinkLinkOptions& options) {
  const std::string what = options.Describe();
  switch (options.kind) {
    case MavlinkLinkOptions::Kind::kUdpListen:
      return Wrap(net::UdpSocket::Listen(options.host, options.port), what);
    case MavlinkLinkOptions::Kind::kUdpConnect:
      return Wrap(net::UdpSocket::Connect(options.host, options.port), what);
    case MavlinkLinkOptions::Kind::kTcpConnect:
      return Wrap(net::TcpConnection::Connect(options.host, options.port, kConnectTimeout), what);
    case MavlinkLinkOptions::Kind::kSerial:
      return Wrap(net::SerialPort::Open(options.device, options.baud), what);
  }
  return Error{what + ": unknown link"};
}

}  // namespace wellclear::agent
