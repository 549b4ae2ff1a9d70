#pragma once
/// \file MAVLink v2 framing: CRC-16/MCRF4XX with each message's CRC_EXTRA, payload truncation on
/// send and zero-extension on receive, sequence numbers, and a byte-wise parser that survives any
/// input. Only the messages mavmpc speaks are known (messages.hpp); others are skipped and
/// counted. No allocation: a frame lives in a fixed 280-byte buffer.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mavmpc::mavlink {

constexpr std::uint8_t kStxV2 = 0xFD;      ///< MAVLink v2 start-of-frame marker
constexpr std::uint8_t kStxV1 = 0xFE;      ///< MAVLink v1 marker (skipped, counted)
constexpr std::size_t kHeaderLength = 10;  ///< STX .. msgid (3 bytes)
constexpr std::size_t kChecksumLength = 2;
constexpr std::size_t kSignatureLength = 13;  ///< link id, 6-byte time stamp, 6-byte signature
constexpr std::size_t kMaxPayloadLength = 255;
/// Largest v2 frame: header, payload, checksum and signature.
constexpr std::size_t kMaxFrameLength =
    kHeaderLength + kMaxPayloadLength + kChecksumLength + kSignatureLength;
constexpr std::uint8_t kIncompatFlagSigned = 0x01;  ///< MAVLINK_IFLAG_SIGNED

/// CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink spec): polynomial 0x1021 reflected, initial
/// 0xFFFF, no final xor.
constexpr std::uint16_t kCrcInit = 0xFFFF;
std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc);
std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t length,
                            std::uint16_t crc = kCrcInit);

/// What the codec must know of one message: its id, the CRC_EXTRA seed (from the message's name
/// and base fields, as MAVLink's generator computes it) and the payload lengths without and
/// with the extension fields.
struct MessageInfo {
  std::uint32_t id;
  std::uint8_t crc_extra;
  std::uint8_t min_length;  ///< base fields only
  std::uint8_t max_length;  ///< with extension fields
  const char* name;
};
/// The known message with this id, or nullptr.
const MessageInfo* find_message_info(std::uint32_t id);

/// One decoded frame. The payload is zero-extended to the message's max_length (v2 truncates
/// trailing zero bytes on the wire), so a decoder may read every field.
struct Frame {
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::uint32_t message_id = 0;
  std::uint8_t payload_length = 0;  ///< as received (before zero-extension)
  std::array<std::uint8_t, kMaxPayloadLength> payload{};
};

/// The header of a well-formed frame the parser does not hand on as a Frame: an id we do not
/// decode (skipped whole, it cannot be checked) or a signed frame (refused). Its sequence number
/// is still the sender's: the sequence counts every message a sender sends.
struct FrameHeader {
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::uint32_t message_id = 0;
};

/// Writes a complete v2 frame of a known message into out (at least kMaxFrameLength bytes):
/// trailing zero bytes of the payload are dropped (at least one byte stays), the checksum covers
/// header and payload and then CRC_EXTRA. Returns the frame length, or 0 when the message id is
/// unknown or length exceeds its max_length.
std::size_t encode_frame(std::uint8_t sequence, std::uint8_t system_id, std::uint8_t component_id,
                         std::uint32_t message_id, const std::uint8_t* payload, std::size_t length,
                         std::uint8_t* out);

/// Parser statistics (what `mavmpc fly` reports as link statistics).
struct ParserStats {
  std::uint64_t frames_ok = 0;           ///< known messages with a good checksum
  std::uint64_t crc_errors = 0;          ///< known messages whose checksum failed
  std::uint64_t unknown_messages = 0;    ///< well-formed frames of ids we do not decode
  std::uint64_t bad_length = 0;          ///< known id but a payload longer than its definition
  std::uint64_t signed_rejected = 0;     ///< frames with the signing flag (unsupported)
  std::uint64_t bad_incompat_flags = 0;  ///< unknown incompatibility flags
  std::uint64_t v1_markers = 0;          ///< MAVLink v1 start markers (v1 is not spoken; skipped)
  std::uint64_t garbage_bytes = 0;       ///< bytes outside any frame
};

/// Byte-wise MAVLink v2 parser. Feed it any bytes, split anywhere; it hands every good frame of
/// a known message to the callback exactly once. On a bad frame (checksum, length, flags) it
/// resynchronises on the next start marker after the bad frame's first byte, so a valid frame
/// hidden inside garbage is still found. A well-formed frame of an unknown id cannot be checked
/// (no CRC_EXTRA) and is skipped whole, as MAVLink's own parsers do. No allocation.
class FrameParser {
 public:
  /// Consumes data; calls on_frame(const Frame&) for each complete, checked frame and
  /// on_skipped(const FrameHeader&) for each well-formed frame skipped (unknown id, signed).
  template <typename OnFrame, typename OnSkipped>
  void parse(const std::uint8_t* data, std::size_t length, OnFrame&& on_frame,
             OnSkipped&& on_skipped) {
    std::size_t at = 0;
    while (at < length || pending_count_ > 0) {
      bool ready = false;
      at += consume(data + at, length - at, &ready);
      if (ready) on_frame(static_cast<const Frame&>(frame_));
      if (skipped_ready_) {
        skipped_ready_ = false;
        on_skipped(static_cast<const FrameHeader&>(skipped_));
      }
    }
  }
  template <typename OnFrame>
  void parse(const std::uint8_t* data, std::size_t length, OnFrame&& on_frame) {
    parse(data, length, on_frame, [](const FrameHeader&) {});
  }
  const ParserStats& stats() const { return stats_; }
  /// Forgets a partial frame (the statistics stay).
  void reset();

 private:
  enum class State { kIdle, kHeader, kBody };
  /// Runs queued bytes first, else takes bytes from data (in bulk where it can: skipping to a
  /// start marker, copying a frame's body); stops after at most one complete frame (*ready).
  /// Returns how many bytes of data it took.
  std::size_t consume(const std::uint8_t* data, std::size_t length, bool* ready);
  /// One byte through the state machine; true when frame_ holds a new good frame.
  bool step(std::uint8_t byte);
  bool finish_frame();
  /// The frame in buffer_ is well-formed but not handed on: keep its header for on_skipped.
  void note_skipped(std::uint32_t id);
  /// The current frame is bad: its bytes after the first go back to the front of the queue.
  void resync();
  void pending_push_back(std::uint8_t byte);
  void pending_push_front(std::uint8_t byte);
  std::uint8_t pending_pop_front();

  static constexpr std::size_t kPendingCapacity = 2 * kMaxFrameLength + 2;
  State state_ = State::kIdle;
  std::array<std::uint8_t, kMaxFrameLength> buffer_{};
  std::size_t size_ = 0;
  std::size_t expected_ = 0;
  // Bytes still to run through step(): the new byte, or a bad frame's bytes being re-scanned.
  std::array<std::uint8_t, kPendingCapacity> pending_{};
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;
  Frame frame_;
  FrameHeader skipped_;
  bool skipped_ready_ = false;
  ParserStats stats_;
};

}  // namespace mavmpc::mavlink
