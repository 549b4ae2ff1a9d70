#pragma once
/// \file Does the vehicle take our set-points? Two witnesses: the attitude target the vehicle's
/// own attitude controller reports tracking (ATTITUDE_TARGET, 83), and its measured attitude.
/// An autopilot that drops or misreads our SET_ATTITUDE_TARGET acknowledges nothing and says
/// nothing; only what it then does shows it.

#include <array>
#include <cstdint>
#include <string>

namespace mavmpc::mavlink {

struct FollowCheckSettings {
  /// A mismatch that lasts this long means "not following" [s].
  double window_s = 1.0;
  /// The target may trail ours by up to this much (input shaping, link) [s].
  double target_lag_s = 0.4;
  /// The measured attitude may trail the command by up to this much (the attitude loop) [s].
  double attitude_lag_s = 0.6;
  double target_tolerance_rad = 0.087;   ///< 5 deg between our attitude and the target
  double throttle_tolerance = 0.08;      ///< between our throttle and the target's
  double attitude_tolerance_rad = 0.26;  ///< 15 deg between the command and the attitude
};

enum class FollowVerdict {
  kUnknown,       ///< not enough evidence yet (no target seen, or too short)
  kFollowing,     ///< the last target matched what we sent
  kNotFollowing,  ///< a mismatch lasted window_s
};

/// Fed with each set-point sent, each ATTITUDE_TARGET and each measured attitude; never
/// allocates or throws (a fixed ring of the last 128 set-points).
class SetpointFollowCheck {
 public:
  explicit SetpointFollowCheck(const FollowCheckSettings& settings = {});

  void on_sent(double t_s, double roll_rad, double pitch_rad, double throttle) noexcept;
  /// What the vehicle's attitude controller tracks, at our receive time t_s.
  void on_target(double t_s, double roll_rad, double pitch_rad, double throttle) noexcept;
  /// The vehicle's measured attitude at t_s.
  void on_attitude(double t_s, double roll_rad, double pitch_rad) noexcept;
  /// Forget everything (a new phase where the vehicle is not expected to follow yet).
  void reset() noexcept;

  FollowVerdict verdict() const { return verdict_; }
  /// Why not following: which witness, and by how much (for the end message).
  const char* detail() const { return detail_.data(); }
  /// Set-points the target matched, and targets seen.
  long matched() const { return matched_; }
  long targets() const { return targets_; }

 private:
  struct Sent {
    double t_s, roll_rad, pitch_rad, throttle;
  };
  FollowCheckSettings settings_;
  std::array<Sent, 128> sent_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  FollowVerdict verdict_ = FollowVerdict::kUnknown;
  double target_mismatch_since_s_ = -1.0;  // < 0: no mismatch running
  double attitude_mismatch_since_s_ = -1.0;
  long matched_ = 0;
  long targets_ = 0;
  std::array<char, 200> detail_{};
};

}  // namespace mavmpc::mavlink
