#pragma once
// Private: linear interpolation of series sampled at increasing times, for queries in increasing
// order (a cursor that only moves forward: O(1) amortised per query). Used to resample a log onto
// the fit's uniform grid and a simulated odometry log from its message stamps onto the ticks.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace mavmpc::detail {

class ForwardInterpolator {
 public:
  /// times: non-decreasing, at least one sample; outside [front, back] the end values are held.
  explicit ForwardInterpolator(const std::vector<double>& times) : times_(times) {}

  /// Brackets time t (not before the previous query's t).
  void seek(double t) {
    while (k_ + 2 < times_.size() && times_[k_ + 1] <= t) ++k_;
    next_ = std::min(k_ + 1, times_.size() - 1);
    const double span = times_[next_] - times_[k_];
    w_ = span > 0.0 ? std::clamp((t - times_[k_]) / span, 0.0, 1.0) : 0.0;
  }
  /// The series v (sampled at the same times) at the last seek's t.
  double operator()(const std::vector<double>& v) const {
    return (1.0 - w_) * v[k_] + w_ * v[next_];
  }

 private:
  const std::vector<double>& times_;
  std::size_t k_ = 0, next_ = 0;
  double w_ = 0.0;
};

}  // namespace mavmpc::detail
