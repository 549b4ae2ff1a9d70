#pragma once
/// \file One MAVLink v2 endpoint: our system/component id, the outgoing sequence number, a
/// transport, a parser, and the link statistics (messages in and out per type, checksum errors,
/// frames lost by the peer's sequence numbers). send() and poll() never allocate or throw.

#include <array>
#include <cstdint>
#include <memory>

#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/messages.hpp"
#include "mavmpc/mavlink/transport.hpp"

namespace mavmpc::mavlink {

constexpr std::size_t kKnownMessageCount = sizeof(kKnownMessages) / sizeof(kKnownMessages[0]);
/// Index of a known message in kKnownMessages (for the per-type counters), or -1.
int known_message_index(std::uint32_t id);

struct LinkStats {
  ParserStats parser;
  std::array<std::uint64_t, kKnownMessageCount> received{};  ///< good frames per known type
  std::array<std::uint64_t, kKnownMessageCount> sent{};      ///< frames sent per known type
  std::uint64_t send_failures = 0;   ///< frames the transport could not send
  std::uint64_t receive_errors = 0;  ///< transport read errors
  /// Frames lost on the way to us, from gaps in each peer component's sequence numbers.
  std::uint64_t sequence_gaps = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
};

class MavlinkLink {
 public:
  MavlinkLink(std::unique_ptr<Transport> transport, std::uint8_t system_id,
              std::uint8_t component_id);

  /// Encodes and sends one message; false if the transport could not send it (counted).
  template <typename Message>
  bool send(const Message& m) {
    std::uint8_t payload[kMaxPayloadLength];
    const std::size_t length = encode(m, payload);
    return send_payload(message_id(m), payload, length);
  }
  bool send_payload(std::uint32_t message_id, const std::uint8_t* payload, std::size_t length);

  /// Waits up to timeout_us for input and hands each good frame to on_frame(const Frame&).
  /// Returns the number of bytes read (0 on a timeout).
  template <typename OnFrame>
  long poll(std::int64_t timeout_us, OnFrame&& on_frame) {
    const long n = transport_->receive(rx_.data(), rx_.size(), timeout_us);
    if (n < 0) {
      ++stats_.receive_errors;
      return 0;
    }
    stats_.bytes_received += static_cast<std::uint64_t>(n);
    parser_.parse(rx_.data(), static_cast<std::size_t>(n), [&](const Frame& f) {
      count_received(f);
      on_frame(f);
    });
    return n;
  }

  /// Statistics so far (the parser's included).
  LinkStats stats() const;
  std::uint8_t system_id() const { return system_id_; }
  void set_system_id(std::uint8_t id) { system_id_ = id; }
  std::uint8_t component_id() const { return component_id_; }
  std::string describe() const { return transport_->describe(); }

 private:
  void count_received(const Frame& f);

  struct PeerSequence {
    std::uint8_t system_id = 0;
    std::uint8_t component_id = 0;
    std::uint8_t last = 0;
    bool used = false;
  };

  std::unique_ptr<Transport> transport_;
  std::uint8_t system_id_;
  std::uint8_t component_id_;
  std::uint8_t sequence_ = 0;
  FrameParser parser_;
  LinkStats stats_;
  std::array<PeerSequence, 8> peers_{};  // a few peer components; more share the last slot
  std::array<std::uint8_t, 2048> rx_{};  // one UDP datagram or one serial read
  std::array<std::uint8_t, kMaxFrameLength> tx_{};
};

}  // namespace mavmpc::mavlink
