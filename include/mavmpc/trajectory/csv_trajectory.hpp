#pragma once
/// \file A trajectory read from a CSV table.

#include <array>
#include <istream>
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
/// A UTF-8 byte-order mark before the header is ignored. The loader streams the file and keeps
/// 80 bytes per row (104 with a yaw column): a 3 million row file needs about 250 MB and loads in a
/// few seconds (docs/trajectories.md); the file itself may have at most 64 MiB.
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
  /// What the loader found suspicious but not wrong (the caller decides whether to print it):
  /// an acceleration the spline made up from the positions beyond kSuspectAccelerationMps2,
  /// the sign of quantised positions at a high rate.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Above this peak acceleration of the spline through the positions (where no acceleration
  /// column is given) the loader warns [m/s^2]: 3 g, more than a multirotor can follow.
  static constexpr double kSuspectAccelerationMps2 = 30.0;

 private:
  CsvTrajectory() = default;
  void parse(std::istream& in, const std::string& source);

  static constexpr int kChannels = 4;  // x, y, z, unwrapped yaw
  // Memory: 8 bytes per row for the time and 24 per channel (x, y, z, and yaw if the file has
  // it): 80 or 104 bytes per row; the quintic of a segment is formed when it is sampled.
  std::vector<double> times_;
  // knots_[channel][3 * row + {0, 1, 2}]: value, first and second derivative at the row.
  std::array<std::vector<double>, kChannels> knots_;
  bool has_yaw_ = false;
  std::vector<std::string> warnings_;
};

}  // namespace mavmpc
