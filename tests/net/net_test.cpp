// libs/net on loopback: TCP (moved from the feeds' tests), UDP in both
// modes, a serial port on a pseudo-terminal.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <gtest/gtest.h>
#include <string>
#include <thread>
#include <vector>

#include "wellclear/net/serial.hpp"
#include "wellclear/net/tcp.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::net {
namespace {

using namespace std::chrono_literals;

std::span<const std::uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::string Text(const std::vector<std::uint8_t>& buffer, std::size_t n) {
  return {reinterpret_cast<const char*>(buffer.data()), n};
}

void ReceiveAtLeast(TcpConnection& c, std::string& out, std::size_t size) {
  for (int i = 0; i < 100 && out.size() < size; ++i) {
    ASSERT_TRUE(c.Receive(out, 20ms).ok());
  }
}

TEST(Tcp, AServerStreamsLinesToEveryClientOnLoopback) {
  Result<TcpLineServer> listening = TcpLineServer::Listen("127.0.0.1", 0);
  ASSERT_TRUE(listening.ok()) << listening.error().message;
  TcpLineServer& server = listening.value();
  ASSERT_NE(server.port(), 0);

  Result<TcpConnection> a = TcpConnection::Connect("127.0.0.1", server.port(), 1000ms);
  Result<TcpConnection> b = TcpConnection::Connect("localhost", server.port(), 1000ms);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(b.ok()) << b.error().message;
  for (int i = 0; i < 100 && server.clients() < 2; ++i) {
    server.Accept();
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(server.clients(), 2U);
  server.Broadcast("one\r\ntwo\n");
  std::string got_a, got_b;
  ReceiveAtLeast(a.value(), got_a, 9);
  ReceiveAtLeast(b.value(), got_b, 9);
  EXPECT_EQ(got_a, "one\r\ntwo\n");
  EXPECT_EQ(got_b, "one\r\ntwo\n");

  // The server drops its clients: each sees the connection closed.
  server.DropClients();
  std::string rest;
  Result<std::size_t> r = a.value().Receive(rest, 1000ms);
  for (int i = 0; i < 50 && r.ok(); ++i) r = a.value().Receive(rest, 20ms);
  EXPECT_FALSE(r.ok());
}

TEST(Tcp, AClientThatLeavesIsDroppedAndConnectingToNobodyIsAnError) {
  Result<TcpLineServer> listening = TcpLineServer::Listen("127.0.0.1", 0);
  ASSERT_TRUE(listening.ok());
  TcpLineServer& server = listening.value();
  {
    Result<TcpConnection> c = TcpConnection::Connect("127.0.0.1", server.port(), 1000ms);
    ASSERT_TRUE(c.ok());
    for (int i = 0; i < 100 && server.clients() < 1; ++i) {
      server.Accept();
      std::this_thread::sleep_for(5ms);
    }
  }  // closed
  // The first send may still succeed (the peer's RST has not come back yet).
  for (int i = 0; i < 100 && server.clients() > 0; ++i) {
    server.Broadcast("line\n");
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(server.clients(), 0U);

  const std::uint16_t port = server.port();
  listening = Error{"closed"};  // the listening socket is gone
  Result<TcpConnection> refused = TcpConnection::Connect("127.0.0.1", port, 500ms);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("127.0.0.1:" + std::to_string(port)), std::string::npos)
      << refused.error().message;
}

TEST(Tcp, BytesGoBothWaysOnOneConnection) {
  // The client sends (the line server ignores what clients send) and
  // receives what the server broadcasts.
  Result<TcpLineServer> listening = TcpLineServer::Listen("127.0.0.1", 0);
  ASSERT_TRUE(listening.ok());
  Result<TcpConnection> c = TcpConnection::Connect("127.0.0.1", listening.value().port(), 1000ms);
  ASSERT_TRUE(c.ok()) << c.error().message;
  for (int i = 0; i < 100 && listening.value().clients() < 1; ++i) {
    listening.value().Accept();
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(c.value().Send(Bytes("ping"), 1000ms).ok());
  listening.value().Broadcast("pong");
  std::vector<std::uint8_t> buffer(16);
  Result<std::size_t> n = c.value().Receive(std::span<std::uint8_t>(buffer), 1000ms);
  ASSERT_TRUE(n.ok()) << n.error().message;
  EXPECT_EQ(Text(buffer, n.value()), "pong");
}

TEST(Udp, AListenerAnswersWhoeverSentLastAndAConnectedSocketHearsOnlyItsPeer) {
  Result<UdpSocket> listener = UdpSocket::Listen("127.0.0.1", 0);
  ASSERT_TRUE(listener.ok()) << listener.error().message;
  ASSERT_NE(listener.value().port(), 0);
  EXPECT_FALSE(listener.value().has_peer());
  EXPECT_FALSE(listener.value().Send(Bytes("nobody")).ok());

  Result<UdpSocket> client = UdpSocket::Connect("127.0.0.1", listener.value().port());
  ASSERT_TRUE(client.ok()) << client.error().message;
  ASSERT_TRUE(client.value().Send(Bytes("hello")).ok());
  std::vector<std::uint8_t> buffer(64);
  Result<std::size_t> n = listener.value().Receive(std::span<std::uint8_t>(buffer), 1000ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(Text(buffer, n.value()), "hello");
  EXPECT_EQ(listener.value().peer(), "127.0.0.1:" + std::to_string(client.value().port()));

  ASSERT_TRUE(listener.value().Send(Bytes("back")).ok());
  n = client.value().Receive(std::span<std::uint8_t>(buffer), 1000ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(Text(buffer, n.value()), "back");

  // A stranger's datagram to the client is filtered by the kernel.
  Result<UdpSocket> stranger = UdpSocket::Connect("127.0.0.1", client.value().port());
  ASSERT_TRUE(stranger.ok());
  ASSERT_TRUE(stranger.value().Send(Bytes("spam")).ok());
  n = client.value().Receive(std::span<std::uint8_t>(buffer), 100ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 0U);

  // A datagram longer than the buffer is cut to it, the rest dropped.
  ASSERT_TRUE(client.value().Send(Bytes(std::string(100, 'x'))).ok());
  n = listener.value().Receive(std::span<std::uint8_t>(buffer), 1000ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), buffer.size());
  // Nothing left over: the next receive times out.
  n = listener.value().Receive(std::span<std::uint8_t>(buffer), 50ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 0U);
}

TEST(Udp, APortInUseIsAnErrorThatNamesIt) {
  // (No test of a name that does not resolve: that would ask a DNS server.)
  Result<UdpSocket> first = UdpSocket::Listen("127.0.0.1", 0);
  ASSERT_TRUE(first.ok());
  Result<UdpSocket> taken = UdpSocket::Listen("127.0.0.1", first.value().port());
  ASSERT_FALSE(taken.ok());
  EXPECT_NE(taken.error().message.find("127.0.0.1:" + std::to_string(first.value().port())),
            std::string::npos);
  EXPECT_NE(taken.error().message.find("in use"), std::string::npos) << taken.error().message;
}

TEST(Serial, BytesGoBothWaysThroughAPseudoTerminal) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string device = ptsname(master);
  Result<SerialPort> port = SerialPort::Open(device, 57600);
  ASSERT_TRUE(port.ok()) << port.error().message;
  ASSERT_TRUE(port.value().Send(Bytes("to the autopilot"), 1000ms).ok());
  char got[64] = {};
  ssize_t n = 0;
  for (int i = 0; i < 100 && n <= 0; ++i) {
    n = read(master, got, sizeof got);
    if (n <= 0) std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(std::string(got, static_cast<std::size_t>(n)), "to the autopilot");

  ASSERT_EQ(write(master, "\xFD\x00raw", 5), 5);  // raw: no byte is special
  std::vector<std::uint8_t> buffer(64);
  Result<std::size_t> r = port.value().Receive(std::span<std::uint8_t>(buffer), 1000ms);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(Text(buffer, r.value()), std::string("\xFD\x00raw", 5));
  close(master);
}

TEST(Serial, AMissingDeviceAndAnOddRateAreErrors) {
  Result<SerialPort> missing = SerialPort::Open("/dev/wellclear-no-such-tty", 57600);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/dev/wellclear-no-such-tty"), std::string::npos);
  Result<SerialPort> odd = SerialPort::Open("/dev/null", 12345);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("12345"), std::string::npos);
  Result<SerialPort> not_a_tty = SerialPort::Open("/dev/null", 57600);
  ASSERT_FALSE(not_a_tty.ok());
}

}  // namespace
}  // namespace wellclear::net
