#include "mavmpc/mavlink/codec.hpp"

#include <algorithm>
#include <cstring>

#include "mavmpc/mavlink/messages.hpp"

namespace mavmpc::mavlink {

namespace {

// CRC-16/MCRF4XX is the reflected CRC with polynomial 0x1021 (0x8408 reflected): a byte-wise
// table gives the same result as MAVLink's shift-and-xor crc_accumulate (checksum.h), faster.
struct CrcTable {
  std::array<std::uint16_t, 256> entry{};
  constexpr CrcTable() {
    for (int i = 0; i < 256; ++i) {
      std::uint16_t c = static_cast<std::uint16_t>(i);
      for (int k = 0; k < 8; ++k)
        c = (c & 1) ? static_cast<std::uint16_t>((c >> 1) ^ 0x8408) : c >> 1;
      entry[static_cast<std::size_t>(i)] = c;
    }
  }
};
constexpr CrcTable kCrcTable;

}  // namespace

std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  return static_cast<std::uint16_t>((crc >> 8) ^ kCrcTable.entry[(crc ^ byte) & 0xFF]);
}

std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t length, std::uint16_t crc) {
  for (std::size_t i = 0; i < length; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

const MessageInfo* find_message_info(std::uint32_t id) {
  for (const MessageInfo& info : kKnownMessages) {
    if (info.id == id) return &info;
  }
  return nullptr;
}

std::size_t encode_frame(std::uint8_t sequence, std::uint8_t system_id, std::uint8_t component_id,
                         std::uint32_t message_id, const std::uint8_t* payload, std::size_t length,
                         std::uint8_t* out) {
  const MessageInfo* info = find_message_info(message_id);
  if (info == nullptr || length > info->max_length) return 0;
  // v2 drops trailing zero bytes of the payload; at least one byte stays.
  while (length > 1 && payload[length - 1] == 0) --length;
  out[0] = kStxV2;
  out[1] = static_cast<std::uint8_t>(length);
  out[2] = 0;  // incompatibility flags: unsigned
  out[3] = 0;  // compatibility flags
  out[4] = sequence;
  out[5] = system_id;
  out[6] = component_id;
  out[7] = static_cast<std::uint8_t>(message_id & 0xFF);
  out[8] = static_cast<std::uint8_t>((message_id >> 8) & 0xFF);
  out[9] = static_cast<std::uint8_t>((message_id >> 16) & 0xFF);
  std::memcpy(out + kHeaderLength, payload, length);
  std::uint16_t crc = crc_calculate(out + 1, kHeaderLength - 1 + length);
  crc = crc_accumulate(info->crc_extra, crc);
  out[kHeaderLength + length] = static_cast<std::uint8_t>(crc & 0xFF);
  out[kHeaderLength + length + 1] = static_cast<std::uint8_t>(crc >> 8);
  return kHeaderLength + length + kChecksumLength;
}

void FrameParser::reset() {
  state_ = State::kIdle;
  size_ = 0;
  expected_ = 0;
  pending_count_ = 0;
  skipped_ready_ = false;
}

void FrameParser::pending_push_back(std::uint8_t byte) {
  pending_[(pending_head_ + pending_count_) % kPendingCapacity] = byte;
  ++pending_count_;
}

void FrameParser::pending_push_front(std::uint8_t byte) {
  pending_head_ = (pending_head_ + kPendingCapacity - 1) % kPendingCapacity;
  pending_[pending_head_] = byte;
  ++pending_count_;
}

std::uint8_t FrameParser::pending_pop_front() {
  const std::uint8_t b = pending_[pending_head_];
  pending_head_ = (pending_head_ + 1) % kPendingCapacity;
  --pending_count_;
  return b;
}

void FrameParser::resync() {
  // Invariant: size_ + pending_count_ never exceeds one frame plus one byte, because every byte
  // in the buffer came out of the queue; the capacity leaves room for both.
  for (std::size_t i = size_; i > 1; --i) pending_push_front(buffer_[i - 1]);
  state_ = State::kIdle;
  size_ = 0;
}

std::size_t FrameParser::consume(const std::uint8_t* data, std::size_t length, bool* ready) {
  if (pending_count_ > 0) {  // bytes of a bad frame being re-scanned come before new input
    *ready = step(pending_pop_front());
    return 0;
  }
  if (length == 0) return 0;
  if (state_ == State::kIdle) {
    // Skip to the next start marker in one go.
    const void* hit = std::memchr(data, kStxV2, length);
    const std::size_t skip =
        hit ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - data) : length;
    for (std::size_t i = 0; i < skip; ++i) stats_.v1_markers += data[i] == kStxV1;
    stats_.garbage_bytes += skip;
    if (skip == length) return length;
    *ready = step(data[skip]);
    return skip + 1;
  }
  if (state_ == State::kBody) {
    // Copy as much of the frame's body as has arrived.
    const std::size_t n = std::min(expected_ - size_ - 1, length);
    std::memcpy(buffer_.data() + size_, data, n);
    size_ += n;
    if (n == length) return n;
    *ready = step(data[n]);  // the frame's last byte completes it
    return n + 1;
  }
  *ready = step(data[0]);
  return 1;
}

bool FrameParser::step(std::uint8_t byte) {
  switch (state_) {
    case State::kIdle:
      if (byte == kStxV2) {
        buffer_[0] = byte;
        size_ = 1;
        state_ = State::kHeader;
      } else {
        if (byte == kStxV1) ++stats_.v1_markers;
        ++stats_.garbage_bytes;
      }
      return false;
    case State::kHeader: {
      buffer_[size_++] = byte;
      if (size_ < kHeaderLength) return false;
      const std::uint8_t incompat = buffer_[2];
      if ((incompat & ~kIncompatFlagSigned) != 0) {
        ++stats_.bad_incompat_flags;
        resync();
        return false;
      }
      const std::size_t signature = (incompat & kIncompatFlagSigned) ? kSignatureLength : 0;
      expected_ = kHeaderLength + buffer_[1] + kChecksumLength + signature;
      state_ = State::kBody;
      return false;
    }
    case State::kBody:
      buffer_[size_++] = byte;
      if (size_ < expected_) return false;
      return finish_frame();
  }
  return false;
}

void FrameParser::note_skipped(std::uint32_t id) {
  skipped_ = FrameHeader{buffer_[4], buffer_[5], buffer_[6], id};
  skipped_ready_ = true;
}

bool FrameParser::finish_frame() {
  const std::size_t length = buffer_[1];
  const std::uint32_t id = static_cast<std::uint32_t>(buffer_[7]) |
                           (static_cast<std::uint32_t>(buffer_[8]) << 8) |
                           (static_cast<std::uint32_t>(buffer_[9]) << 16);
  const MessageInfo* info = find_message_info(id);
  if (info == nullptr) {
    // Cannot be checked without its CRC_EXTRA: skipped whole, as MAVLink's parsers do.
    ++stats_.unknown_messages;
    note_skipped(id);
    state_ = State::kIdle;
    size_ = 0;
    return false;
  }
  if (length > info->max_length) {
    ++stats_.bad_length;
    resync();
    return false;
  }
  std::uint16_t crc = crc_calculate(buffer_.data() + 1, kHeaderLength - 1 + length);
  crc = crc_accumulate(info->crc_extra, crc);
  const std::uint16_t wire = static_cast<std::uint16_t>(buffer_[kHeaderLength + length] |
                                                        (buffer_[kHeaderLength + length + 1] << 8));
  if (crc != wire) {
    ++stats_.crc_errors;
    resync();
    return false;
  }
  state_ = State::kIdle;
  size_ = 0;
  if (buffer_[2] & kIncompatFlagSigned) {
    // A genuine signed frame; signing is not implemented, so it is refused (and counted).
    ++stats_.signed_rejected;
    note_skipped(id);
    return false;
  }
  frame_.sequence = buffer_[4];
  frame_.system_id = buffer_[5];
  frame_.component_id = buffer_[6];
  frame_.message_id = id;
  frame_.payload_length = static_cast<std::uint8_t>(length);
  std::memcpy(frame_.payload.data(), buffer_.data() + kHeaderLength, length);
  // Zero-extension of a truncated v2 payload.
  std::fill(frame_.payload.begin() + static_cast<std::ptrdiff_t>(length), frame_.payload.end(), 0);
  ++stats_.frames_ok;
  return true;
}

}  // namespace mavmpc::mavlink
