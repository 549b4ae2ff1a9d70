#pragma once
/// \file A trajectory read from a CSV table.

#include <string>
#include <vector>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// A table of samples, interpolated smoothly.
///
/// Format: the first non-empty line is a header naming the columns, comma separated, any
/// order: required `t`, `x`, `y`, `z`; optional `vx`, `vy`, `vz`, `ax`, `ay`, `az`, `yaw`,
/// `yaw_rate` (SI units: s, m, m/s, m/s^2, rad, rad/s). Then one row per sample with strictly
/// increasing t (rows at least 1e-6 s apart) and finite numbers of magnitude at most 1e9 (so
/// the interpolation cannot overflow). Empty lines and lines starting with '#' are skipped.
///
/// Interpolation: per channel a quintic Hermite piece between rows that matches value, first
/// and second derivative at both rows. Derivatives that are not in the file are taken from a
/// not-a-knot cubic spline through the values (for acceleration: through the velocity column
/// if given, else the spline's second derivative), so with no derivative columns the position
/// is exactly that cubic spline. Yaw is unwrapped before fitting and re-wrapped on output;
/// without a yaw column yaw is 0.
///
/// Time: the file's t is the trajectory time. Before the first row the first position and
/// yaw are held at rest, after the last row the last ones.
class CsvTrajectory : public Trajectory {
 public:
  /// Reads a file. Throws ConfigError "<path>:<line>: <problem>" for a file that cannot be
  /// read, a bad header (unknown, duplicate or missing required column), a cell that is not
  /// a finite number (or is larger than 1e9 in magnitude), a row with the wrong number of
  /// cells, non-increasing time (or rows less than 1e-6 s apart), or fewer than 2 rows.
  explicit CsvTrajectory(const std::string& path);
  /// Parses CSV text; source names it in error messages.
  static CsvTrajectory from_text(const std::string& text, const std::string& source);

  ReferencePoint sample(double t) const override;
  /// Time of the last row [s].
  double duration_s() const override { return times_.back(); }
  double start_time_s() const { return times_.front(); }
  std::size_t rows() const { return times_.size(); }

 private:
  CsvTrajectory() = default;
  void parse(const std::string& text, const std::string& source);

  static constexpr int kChannels = 4;  // x, y, z, unwrapped yaw
  std::vector<double> times_;
  // coefs_[(segment * kChannels + channel) * 6 + j]: quintic in s = (t - t_i) / h_i.
  std::vector<double> coefs_;
};

}  // namespace mavmpc
