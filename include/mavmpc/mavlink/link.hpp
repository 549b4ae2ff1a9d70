#pragma once
/// \file One MAVLink v2 endpoint: our system/component id, the outgoing sequence number, a
/// transport, a parser, and the link statistics (messages in and out per type, checksum errors,
/// frames lost by each sender's sequence numbers). send() and poll() never allocate or throw.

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

/// One sender (system id, component id) heard on the link and the frames it lost on the way.
struct SenderSequence {
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::uint8_t last_sequence = 0;
  std::uint64_t frames = 0;         ///< well-formed frames, of any id (decoded or skipped)
  std::uint64_t sequence_gaps = 0;  ///< frames missing between them
};
/// Senders followed one by one; a link to one vehicle hears a few (autopilot, camera, gimbal,
/// a ground station's echo).
constexpr std::size_t kMaxTrackedSenders = 16;

struct LinkStats {
  ParserStats parser;
  std::array<std::uint64_t, kKnownMessageCount> received{};  ///< good frames per known type
  std::array<std::uint64_t, kKnownMessageCount> sent{};      ///< frames sent per known type
  std::uint64_t send_failures = 0;   ///< frames the transport could not send
  std::uint64_t receive_errors = 0;  ///< transport read errors
  /// Frames lost on the way to us: the sum over senders of the gaps in each sender's sequence
  /// numbers. A sender numbers all its messages, so every well-formed frame counts, also those of
  /// ids we skip; corrupt frames (bad checksum, length or flags) have no trustworthy header.
  std::uint64_t sequence_gaps = 0;
  std::array<SenderSequence, kMaxTrackedSenders> senders{};  ///< the first sender_count used
  std::size_t sender_count = 0;
  /// Frames of senders beyond the first kMaxTrackedSenders (their gaps are not counted).
  std::uint64_t untracked_sender_frames = 0;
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
    parser_.parse(
        rx_.data(), static_cast<std::size_t>(n),
        [&](const Frame& f) {
          count_received(f);
          count_sequence(f.system_id, f.component_id, f.sequence);
          on_frame(f);
        },
        [&](const FrameHeader& h) { count_sequence(h.system_id, h.component_id, h.sequence); });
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
  void count_sequence(std::uint8_t system_id, std::uint8_t component_id, std::uint8_t sequence);

  std::unique_ptr<Transport> transport_;
  std::uint8_t system_id_;
  std::uint8_t component_id_;
  std::uint8_t sequence_ = 0;
  FrameParser parser_;
  LinkStats stats_;
  std::array<std::uint8_t, 2048> rx_{};  // one UDP datagram or one serial read
  std::array<std::uint8_t, kMaxFrameLength> tx_{};
};

}  // namespace mavmpc::mavlink
