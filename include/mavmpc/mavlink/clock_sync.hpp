#pragma once
/// \file The vehicle's clock from TIMESYNC (111): each state message's time stamp in our clock,
/// so its age is known.

#include <array>
#include <cstdint>

namespace mavmpc::mavlink {

/// Vehicle clock -> our clock. A TIMESYNC answer gives the offset to within half its round
/// trip. Of the last kWindow answers (one second at the request rate) the one with the shortest
/// round trip gives the offset: its bound is the tightest, and a clock that drifts against ours
/// is followed within the window. (A simulator's clock does: ArduPilot SITL on a loaded machine
/// runs slower than the wall clock, and ages read from a stale offset grow until the watchdog
/// calls fresh messages stale.) Before any answer the first stamp seen is taken as "now" (ages
/// are then relative to that message). Never allocates or throws.
class ClockSync {
 public:
  static constexpr std::size_t kWindow = 5;

  /// An answer to our request sent at ours_sent_ns, carrying the vehicle's time theirs_ns,
  /// received at now_ns. Round trips beyond 1 s or negative are ignored.
  void on_answer(std::int64_t ours_sent_ns, std::int64_t theirs_ns, std::int64_t now_ns);
  /// Our time [ns] of a vehicle time stamp [ns].
  std::int64_t ours(std::int64_t theirs_ns, std::int64_t now_ns);
  bool synced() const { return count_ > 0; }
  /// Seconds between requests.
  double request_interval_s() const { return 0.2; }

 private:
  struct Answer {
    std::int64_t rtt_ns = 0;
    std::int64_t offset_ns = 0;  // vehicle minus ours
  };
  std::array<Answer, kWindow> answers_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::int64_t offset_ns_ = 0;
  bool have_offset_ = false;
};

}  // namespace mavmpc::mavlink
