#include "mavmpc/mavlink/setpoint_follow_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mavmpc::mavlink {

SetpointFollowCheck::SetpointFollowCheck(const FollowCheckSettings& settings)
    : settings_(settings) {}

void SetpointFollowCheck::reset() noexcept {
  count_ = 0;
  next_ = 0;
  verdict_ = FollowVerdict::kUnknown;
  target_mismatch_since_s_ = -1.0;
  attitude_mismatch_since_s_ = -1.0;
  detail_[0] = '\0';
}

void SetpointFollowCheck::on_sent(double t_s, double roll_rad, double pitch_rad,
                                  double throttle) noexcept {
  sent_[next_] = Sent{t_s, roll_rad, pitch_rad, throttle};
  next_ = (next_ + 1) % sent_.size();
  count_ = std::min(count_ + 1, sent_.size());
}

void SetpointFollowCheck::on_target(double t_s, double roll_rad, double pitch_rad,
                                    double throttle) noexcept {
  ++targets_;
  double angle = 1e9, throttle_error = 1e9;
  bool any = false;
  for (std::size_t i = 0; i < count_; ++i) {
    const Sent& s = sent_[i];
    if (s.t_s > t_s || s.t_s < t_s - settings_.target_lag_s) continue;
    any = true;
    // The nearest of the recent set-points in both respects at once.
    const double a = std::max(std::abs(s.roll_rad - roll_rad), std::abs(s.pitch_rad - pitch_rad));
    const double th = std::abs(s.throttle - throttle);
    if (a / settings_.target_tolerance_rad + th / settings_.throttle_tolerance <
        angle / settings_.target_tolerance_rad + throttle_error / settings_.throttle_tolerance) {
      angle = a;
      throttle_error = th;
    }
  }
  if (!any) return;
  const bool angle_ok = angle <= settings_.target_tolerance_rad;
  const bool throttle_ok = throttle_error <= settings_.throttle_tolerance;
  if (angle_ok && throttle_ok) {
    ++matched_;
    target_mismatch_since_s_ = -1.0;
    if (attitude_mismatch_since_s_ < 0.0) verdict_ = FollowVerdict::kFollowing;
    return;
  }
  if (target_mismatch_since_s_ < 0.0) target_mismatch_since_s_ = t_s;
  if (t_s - target_mismatch_since_s_ >= settings_.window_s) {
    verdict_ = FollowVerdict::kNotFollowing;
    if (!angle_ok) {
      std::snprintf(detail_.data(), detail_.size(),
                    "its attitude target differs from our set-point by %.1f deg for %.1f s",
                    angle * 180.0 / 3.14159265358979, t_s - target_mismatch_since_s_);
    } else {
      std::snprintf(detail_.data(), detail_.size(),
                    "its throttle (%.2f) differs from our set-point's by %.2f for %.1f s", throttle,
                    throttle_error, t_s - target_mismatch_since_s_);
    }
  }
}

void SetpointFollowCheck::on_attitude(double t_s, double roll_rad, double pitch_rad) noexcept {
  double angle = 1e9;
  bool any = false;
  for (std::size_t i = 0; i < count_; ++i) {
    const Sent& s = sent_[i];
    if (s.t_s > t_s || s.t_s < t_s - settings_.attitude_lag_s) continue;
    any = true;
    angle = std::min(angle,
                     std::max(std::abs(s.roll_rad - roll_rad), std::abs(s.pitch_rad - pitch_rad)));
  }
  if (!any) return;
  if (angle <= settings_.attitude_tolerance_rad) {
    attitude_mismatch_since_s_ = -1.0;
    return;
  }
  if (attitude_mismatch_since_s_ < 0.0) attitude_mismatch_since_s_ = t_s;
  if (t_s - attitude_mismatch_since_s_ >= settings_.window_s) {
    verdict_ = FollowVerdict::kNotFollowing;
    std::snprintf(detail_.data(), detail_.size(),
                  "its attitude differs from our set-points by %.1f deg for %.1f s",
                  angle * 180.0 / 3.14159265358979, t_s - attitude_mismatch_since_s_);
  }
}

}  // namespace mavmpc::mavlink
