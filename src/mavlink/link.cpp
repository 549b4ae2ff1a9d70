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
  PeerSequence* slot = &peers_.back();
  for (PeerSequence& p : peers_) {
    if (!p.used || (p.system_id == f.system_id && p.component_id == f.component_id)) {
      slot = &p;
      break;
    }
  }
  if (slot->used && slot->system_id == f.system_id && slot->component_id == f.component_id) {
    stats_.sequence_gaps += static_cast<std::uint8_t>(f.sequence - slot->last - 1);
  }
  *slot = PeerSequence{f.system_id, f.component_id, f.sequence, true};
}

LinkStats MavlinkLink::stats() const {
  LinkStats s = stats_;
  s.parser = parser_.stats();
  return s;
}

}  // namespace mavmpc::mavlink
