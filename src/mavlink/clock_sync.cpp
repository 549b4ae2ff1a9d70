#include "mavmpc/mavlink/clock_sync.hpp"

#include <algorithm>

namespace mavmpc::mavlink {

void ClockSync::on_answer(std::int64_t ours_sent_ns, std::int64_t theirs_ns, std::int64_t now_ns) {
  const std::int64_t rtt = now_ns - ours_sent_ns;
  if (rtt < 0 || rtt > 1'000'000'000) return;
  answers_[next_] = Answer{rtt, theirs_ns - (ours_sent_ns + rtt / 2)};
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
  // Newest first, so that of equal round trips the newest wins.
  const Answer* best = nullptr;
  for (std::size_t k = 0; k < count_; ++k) {
    const Answer& a = answers_[(next_ + kWindow - 1 - k) % kWindow];
    if (best == nullptr || a.rtt_ns < best->rtt_ns) best = &a;
  }
  offset_ns_ = best->offset_ns;
  have_offset_ = true;
}

std::int64_t ClockSync::ours(std::int64_t theirs_ns, std::int64_t now_ns) {
  if (!have_offset_) {
    offset_ns_ = theirs_ns - now_ns;
    have_offset_ = true;
  }
  return theirs_ns - offset_ns_;
}

}  // namespace mavmpc::mavlink
