// Connection strings, UDP over loopback through two links, a serial link over a pseudo-terminal
// pair, and the link's statistics.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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
    const std::size_t len =
        encode_frame(static_cast<std::uint8_t>(seq), 1, 1, kIdHeartbeat, payload, n, frame);
    ASSERT_TRUE(transport->send(frame, len));
  }
  int got = 0;
  for (int i = 0; i < 40 && got < 4; ++i) listener.poll(50000, [&](const Frame&) { ++got; });
  ASSERT_EQ(got, 4);
  EXPECT_EQ(listener.stats().sequence_gaps, 3u + 254u);
}

/// Hands the bytes it is given to the link in one read, as one UDP datagram would arrive.
class ScriptedTransport : public Transport {
 public:
  explicit ScriptedTransport(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  bool send(const std::uint8_t*, std::size_t) override { return true; }
  long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t) override {
    const std::size_t n = std::min(capacity, bytes_.size());
    std::copy(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(n), buffer);
    bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(n));
    return static_cast<long>(n);
  }
  std::string describe() const override { return "scripted"; }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// A well-formed frame of an id mavmpc does not decode (SYS_STATUS, 1): header, payload and a
/// checksum nobody can check without the id's CRC_EXTRA.
void append_unknown_frame(std::uint8_t seq, std::uint8_t sys, std::uint8_t comp,
                          std::vector<std::uint8_t>* out) {
  const std::vector<std::uint8_t> f = {kStxV2, 3, 0, 0, seq, sys,  comp, 1,
                                       0,      0, 7, 8, 9,   0x12, 0x34};
  out->insert(out->end(), f.begin(), f.end());
}

void append_heartbeat(std::uint8_t seq, std::uint8_t sys, std::uint8_t comp,
                      std::vector<std::uint8_t>* out) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  const std::size_t n = encode(Heartbeat{}, payload);
  const std::size_t len = encode_frame(seq, sys, comp, kIdHeartbeat, payload, n, frame);
  out->insert(out->end(), frame, frame + len);
}

TEST(MavlinkLinkTest, SequenceGapsArePerSenderOverAllItsFramesDecodedOrNot) {
  // The autopilot (1, 1) numbers every frame it sends: decoded ones (HEARTBEAT) and ones we skip
  // (SYS_STATUS) share one sequence. A camera (1, 100) and a second vehicle (2, 1) interleave
  // their own sequences. Only the autopilot's frame 6 and the camera's frames 1 and 2 are lost.
  std::vector<std::uint8_t> bytes;
  append_heartbeat(0, 1, 1, &bytes);
  append_unknown_frame(1, 1, 1, &bytes);
  append_unknown_frame(0, 1, 100, &bytes);
  append_unknown_frame(2, 1, 1, &bytes);
  append_heartbeat(40, 2, 1, &bytes);
  append_heartbeat(3, 1, 1, &bytes);
  append_unknown_frame(3, 1, 100, &bytes);
  append_unknown_frame(4, 1, 1, &bytes);
  append_heartbeat(41, 2, 1, &bytes);
  append_heartbeat(5, 1, 1, &bytes);
  append_heartbeat(7, 1, 1, &bytes);
  // A corrupt heartbeat (bad checksum) has no trustworthy header: it neither counts nor resets.
  std::vector<std::uint8_t> corrupt;
  append_heartbeat(200, 1, 1, &corrupt);
  corrupt[kHeaderLength] ^= 0xFF;
  bytes.insert(bytes.end(), corrupt.begin(), corrupt.end());
  append_heartbeat(8, 1, 1, &bytes);
  MavlinkLink link(std::make_unique<ScriptedTransport>(bytes), 1, kCompIdOnboardComputer);
  int decoded = 0;
  link.poll(0, [&](const Frame&) { ++decoded; });
  EXPECT_EQ(decoded, 7);
  const LinkStats s = link.stats();
  EXPECT_EQ(s.parser.unknown_messages, 5u);
  EXPECT_EQ(s.parser.crc_errors, 1u);
  EXPECT_EQ(s.sequence_gaps, 3u);
  ASSERT_EQ(s.sender_count, 3u);
  EXPECT_EQ(s.senders[0].system_id, 1);
  EXPECT_EQ(s.senders[0].component_id, 1);
  EXPECT_EQ(s.senders[0].frames, 8u);
  EXPECT_EQ(s.senders[0].sequence_gaps, 1u);
  EXPECT_EQ(s.senders[1].component_id, 100);
  EXPECT_EQ(s.senders[1].frames, 2u);
  EXPECT_EQ(s.senders[1].sequence_gaps, 2u);
  EXPECT_EQ(s.senders[2].system_id, 2);
  EXPECT_EQ(s.senders[2].frames, 2u);
  EXPECT_EQ(s.senders[2].sequence_gaps, 0u);
  EXPECT_EQ(s.untracked_sender_frames, 0u);
}

TEST(MavlinkLinkTest, SendersBeyondTheTableAreCountedNotMistakenForGaps) {
  std::vector<std::uint8_t> bytes;
  // One more sender than the table holds, each sending two consecutive frames, interleaved.
  for (int round = 0; round < 2; ++round) {
    for (std::size_t k = 0; k <= kMaxTrackedSenders; ++k) {
      append_heartbeat(static_cast<std::uint8_t>(10 * k + round), static_cast<std::uint8_t>(k + 1),
                       1, &bytes);
    }
  }
  MavlinkLink link(std::make_unique<ScriptedTransport>(bytes), 1, kCompIdOnboardComputer);
  link.poll(0, [](const Frame&) {});
  const LinkStats s = link.stats();
  EXPECT_EQ(s.sender_count, kMaxTrackedSenders);
  EXPECT_EQ(s.untracked_sender_frames, 2u);
  EXPECT_EQ(s.sequence_gaps, 0u);
}

/// A pseudo-terminal pair: the transport opens the slave's path as its serial device, the test
/// plays the vehicle on the master side.
struct PseudoTerminal {
  PseudoTerminal() {
    char name[128] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) == 0) path = name;
  }
  ~PseudoTerminal() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
  }
  void close_master() {
    ::close(master);
    master = -1;
  }
  int master = -1;
  int slave = -1;
  std::string path;
};

std::vector<std::uint8_t> frame_bytes(const Heartbeat& hb, std::uint8_t seq) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  const std::size_t n = encode(hb, payload);
  const std::size_t len = encode_frame(seq, 1, kCompIdAutopilot1, kIdHeartbeat, payload, n, frame);
  return {frame, frame + len};
}

TEST(SerialTransport, CarriesFramesBothWaysOverAPseudoTerminal) {
  PseudoTerminal pty;
  ASSERT_FALSE(pty.path.empty()) << "openpty failed";
  MavlinkLink link(open_transport(parse_connection_url("serial://" + pty.path + ":921600")), 1,
                   kCompIdOnboardComputer);
  // One frame split across two writes (a UART delivers bytes as they come), then 40 frames in
  // one write (the parser's bulk path), each with its own custom_mode to check order.
  std::vector<std::uint8_t> first = frame_bytes(Heartbeat{}, 0);
  ASSERT_EQ(::write(pty.master, first.data(), 5), 5);
  std::vector<std::uint32_t> modes;
  const auto collect = [&](const Frame& f) {
    ASSERT_EQ(f.message_id, kIdHeartbeat);
    Heartbeat hb;
    decode(f, &hb);
    modes.push_back(hb.custom_mode);
  };
  link.poll(100000, collect);
  EXPECT_TRUE(modes.empty()) << "half a frame must not be delivered";
  ASSERT_EQ(::write(pty.master, first.data() + 5, first.size() - 5),
            static_cast<ssize_t>(first.size() - 5));
  std::vector<std::uint8_t> burst;
  for (std::uint32_t i = 1; i <= 40; ++i) {
    Heartbeat hb;
    hb.custom_mode = i;
    const std::vector<std::uint8_t> f = frame_bytes(hb, static_cast<std::uint8_t>(i));
    burst.insert(burst.end(), f.begin(), f.end());
  }
  ASSERT_EQ(::write(pty.master, burst.data(), burst.size()), static_cast<ssize_t>(burst.size()));
  for (int i = 0; i < 50 && modes.size() < 41; ++i) link.poll(100000, collect);
  ASSERT_EQ(modes.size(), 41u);
  for (std::uint32_t i = 0; i <= 40; ++i) EXPECT_EQ(modes[i], i);
  EXPECT_EQ(link.stats().sequence_gaps, 0u);

  // The other way: what the link sends arrives byte-exact and parses on the vehicle's side.
  Heartbeat ours;
  ours.custom_mode = 12345;
  ASSERT_TRUE(link.send(ours));
  std::uint8_t rx[kMaxFrameLength * 2];
  std::size_t got = 0;
  FrameParser vehicle;
  std::vector<Frame> frames;
  for (int i = 0; i < 50 && frames.empty(); ++i) {
    pollfd p{pty.master, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::read(pty.master, rx, sizeof(rx));
    ASSERT_GT(n, 0);
    got += static_cast<std::size_t>(n);
    vehicle.parse(rx, static_cast<std::size_t>(n), [&](const Frame& f) { frames.push_back(f); });
  }
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].message_id, kIdHeartbeat);
  Heartbeat back;
  decode(frames[0], &back);
  EXPECT_EQ(back.custom_mode, 12345u);
  EXPECT_EQ(frames[0].component_id, kCompIdOnboardComputer);
  EXPECT_EQ(got, link.stats().bytes_sent);
}

TEST(SerialTransport, AVanishedDeviceIsAReceiveErrorNotATimeout) {
  PseudoTerminal pty;
  ASSERT_FALSE(pty.path.empty()) << "openpty failed";
  MavlinkLink link(open_transport(parse_connection_url("serial://" + pty.path + ":57600")), 1,
                   kCompIdOnboardComputer);
  link.poll(10000, [](const Frame&) {});
  EXPECT_EQ(link.stats().receive_errors, 0u) << "a quiet line is a timeout";
  // Closing the master side is what unplugging a USB adapter looks like: reads fail with EIO.
  pty.close_master();
  ::close(pty.slave);  // the test's own slave handle; the transport holds its own
  pty.slave = -1;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(link.poll(10000, [](const Frame&) {}), 0);
  EXPECT_EQ(link.stats().receive_errors, 3u);
}

}  // namespace
}  // namespace mavmpc::mavlink
