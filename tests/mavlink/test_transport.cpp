// Connection strings, UDP over loopback through two links, and the link's statistics.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/mavlink/link.hpp"
#include "mavmpc/mavlink/transport.hpp"

namespace mavmpc::mavlink {
namespace {

std::string error_of(const std::string& url) {
  try {
    parse_connection_url(url);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConnectionUrl, ParsesTheThreeKinds) {
  ConnectionUrl u = parse_connection_url("udpin://0.0.0.0:14540");
  EXPECT_EQ(u.kind, ConnectionUrl::Kind::kUdpIn);
  EXPECT_EQ(u.host, "0.0.0.0");
  EXPECT_EQ(u.port, 14540);
  u = parse_connection_url("udpout://127.0.0.1:14550");
  EXPECT_EQ(u.kind, ConnectionUrl::Kind::kUdpOut);
  EXPECT_EQ(u.port, 14550);
  u = parse_connection_url("serial:///dev/ttyUSB0:921600");
  EXPECT_EQ(u.kind, ConnectionUrl::Kind::kSerial);
  EXPECT_EQ(u.device, "/dev/ttyUSB0");
  EXPECT_EQ(u.baud, 921600);
}

TEST(ConnectionUrl, ErrorsNameTheStringAndWhatIsAllowed) {
  for (const std::string bad :
       {"udp://1.2.3.4:5", "udpin://0.0.0.0", "udpin://0.0.0.0:0", "udpin://0.0.0.0:70000",
        "udpin://0.0.0.0:12ab", "serial:///dev/ttyUSB0:12345", "14540", "serial://:57600"}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("'" + bad + "'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("udpin://HOST:PORT"), std::string::npos) << e;
  }
  EXPECT_NE(error_of("serial:///dev/ttyUSB0:12345").find("921600"), std::string::npos);
}

TEST(Transport, OpeningFailuresAreConfigErrors) {
  EXPECT_THROW(open_transport(parse_connection_url("udpin://not-an-ip:14540")), ConfigError);
  EXPECT_THROW(open_transport(parse_connection_url("serial:///nonexistent/tty:57600")),
               ConfigError);
}

std::uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t n = sizeof(a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(MavlinkLinkTest, TwoLinksTalkOverLoopbackAndCountEverything) {
  const std::string port = std::to_string(free_udp_port());
  MavlinkLink listener(open_transport(parse_connection_url("udpin://127.0.0.1:" + port)), 1,
                       kCompIdOnboardComputer);
  MavlinkLink sender(open_transport(parse_connection_url("udpout://127.0.0.1:" + port)), 1,
                     kCompIdAutopilot1);
  // udpin knows no peer until it hears one.
  EXPECT_FALSE(listener.send(Heartbeat{}));
  Heartbeat hb;
  hb.autopilot = kMavAutopilotPx4;
  ASSERT_TRUE(sender.send(hb));
  ASSERT_TRUE(sender.send(Odometry{}));
  int heartbeats = 0;
  int odometry = 0;
  for (int i = 0; i < 20 && heartbeats + odometry < 2; ++i) {
    listener.poll(100000, [&](const Frame& f) {
      heartbeats += f.message_id == kIdHeartbeat;
      odometry += f.message_id == kIdOdometry;
      EXPECT_EQ(f.component_id, kCompIdAutopilot1);
    });
  }
  EXPECT_EQ(heartbeats, 1);
  EXPECT_EQ(odometry, 1);
  // Now the listener has a peer and answers.
  ASSERT_TRUE(listener.send(CommandAck{}));
  int acks = 0;
  for (int i = 0; i < 20 && acks == 0; ++i) {
    sender.poll(100000, [&](const Frame& f) { acks += f.message_id == kIdCommandAck; });
  }
  EXPECT_EQ(acks, 1);
  const LinkStats s = listener.stats();
  EXPECT_EQ(s.received[static_cast<std::size_t>(known_message_index(kIdOdometry))], 1u);
  EXPECT_EQ(s.sent[static_cast<std::size_t>(known_message_index(kIdCommandAck))], 1u);
  EXPECT_EQ(s.sequence_gaps, 0u);
}

TEST(MavlinkLinkTest, SequenceGapsCountLostFrames) {
  const std::string port = std::to_string(free_udp_port());
  MavlinkLink listener(open_transport(parse_connection_url("udpin://127.0.0.1:" + port)), 1, 191);
  // Frames with sequence numbers 0, 1, then 5 (three lost), then 4 wrapping to 4+256 (255 lost).
  const auto transport = open_transport(parse_connection_url("udpout://127.0.0.1:" + port));
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  const std::size_t n = encode(Heartbeat{}, payload);
  for (int seq : {0, 1, 5, 4}) {
    const std::size_t len = encode_frame(static_cast<std::uint8_t>(seq), 1, 1, kIdHeartbeat,
                                         payload, n, frame);
    ASSERT_TRUE(transport->send(frame, len));
  }
  int got = 0;
  for (int i = 0; i < 40 && got < 4; ++i) listener.poll(50000, [&](const Frame&) { ++got; });
  ASSERT_EQ(got, 4);
  EXPECT_EQ(listener.stats().sequence_gaps, 3u + 254u);
}

}  // namespace
}  // namespace mavmpc::mavlink
