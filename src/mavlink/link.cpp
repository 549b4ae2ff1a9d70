#include "mavmpc/mavlink/link.hpp"

#include <utility>

namespace mavmpc::mavlink {

int known_message_index(std::uint32_t id) {
  for (std::size_t i = 0; i < kKnownMessageCount; ++i) {
    if (kKnownMessages[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

MavlinkLink::MavlinkLink(std::unique_ptr<Transport> transport, std::uint8_t system_id,
                         std::uint8_t component_id)
    : transport_(std::move(transport)), system_id_(system_id), component_id_(component_id) {}

bool MavlinkLink::send_payload(std::uint32_t message_id, const std::uint8_t* payload,
                               std::size_t length) {
  const std::size_t n =
      encode_frame(sequence_, system_id_, component_id_, message_id, payload, length, tx_.data());
  if (n == 0) return false;
  ++sequence_;
  if (!transport_->send(tx_.data(), n)) {
    ++stats_.send_failures;
    return false;
  }
  const int index = known_message_index(message_id);
  if (index >= 0) ++stats_.sent[static_cast<std::size_t>(index)];
  stats_.bytes_sent += n;
  return true;
}

void MavlinkLink::count_received(const Frame& f) {
  const int index = known_message_index(f.message_id);
  if (index >= 0) ++stats_.received[static_cast<std::size_t>(index)];
}

void MavlinkLink::count_sequence(std::uint8_t system_id, std::uint8_t component_id,
                                 std::uint8_t sequence) {
  for (std::size_t i = 0; i < stats_.sender_count; ++i) {
    SenderSequence& s = stats_.senders[i];
    if (s.system_id != system_id || s.component_id != component_id) continue;
    // The sequence wraps at 256: the frames between the last one and this are lost (a repeated
    // number, a duplicate or a sender's restart, counts as 255 lost: it cannot be told apart).
    const auto lost = static_cast<std::uint8_t>(sequence - s.last_sequence - 1);
    s.sequence_gaps += lost;
    stats_.sequence_gaps += lost;
    s.last_sequence = sequence;
    ++s.frames;
    return;
  }
  if (stats_.sender_count == stats_.senders.size()) {
    ++stats_.untracked_sender_frames;
    return;
  }
  stats_.senders[stats_.sender_count++] = SenderSequence{system_id, component_id, sequence, 1, 0};
}

LinkStats MavlinkLink::stats() const {
  LinkStats s = stats_;
  s.parser = parser_.stats();
  return s;
}

}  // namespace mavmpc::mavlink
