#include "mavmpc/trajectory/csv_trajectory.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "core/text_file.hpp"
#include "mavmpc/core/config_error.hpp"
#include "trajectory/poly_eval.hpp"

namespace mavmpc {
namespace {

// Column indices into a row of values.
enum Column { kT, kX, kY, kZ, kVx, kVy, kVz, kAx, kAy, kAz, kYaw, kYawRate, kNumColumns };
constexpr std::array<const char*, kNumColumns> kColumnNames = {
    "t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "yaw", "yaw_rate"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // trailing empty cell
  return cells;
}

// Slopes and second derivatives at the knots of the not-a-knot cubic spline through (t, y);
// with 3 rows the spline is the parabola through them, with 2 the straight line.
void spline_derivatives(const std::vector<double>& t, const std::vector<double>& y,
                        std::vector<double>& slope, std::vector<double>& curvature) {
  const int n = static_cast<int>(t.size());
  std::vector<double> h(n - 1), m(n, 0.0);
  for (int i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i];
  if (n == 3) {
    const double d0 = (y[1] - y[0]) / h[0], d1 = (y[2] - y[1]) / h[1];
    std::fill(m.begin(), m.end(), 2.0 * (d1 - d0) / (h[0] + h[1]));
  } else if (n >= 4) {
    // Unknowns: the second derivatives M_i. Interior rows are the usual C^2 conditions,
    // the first and last rows make the third derivative continuous at t_1 and t_{n-2}.
    Eigen::SparseMatrix<double> a(n, n);
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    trip.emplace_back(0, 0, h[1]);
    trip.emplace_back(0, 1, -(h[0] + h[1]));
    trip.emplace_back(0, 2, h[0]);
    for (int i = 1; i + 1 < n; ++i) {
      trip.emplace_back(i, i - 1, h[i - 1]);
      trip.emplace_back(i, i, 2.0 * (h[i - 1] + h[i]));
      trip.emplace_back(i, i + 1, h[i]);
      rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    trip.emplace_back(n - 1, n - 3, h[n - 2]);
    trip.emplace_back(n - 1, n - 2, -(h[n - 3] + h[n - 2]));
    trip.emplace_back(n - 1, n - 1, h[n - 3]);
    a.setFromTriplets(trip.begin(), trip.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(a);
    const Eigen::VectorXd sol = lu.solve(rhs);
    for (int i = 0; i < n; ++i) m[i] = sol[i];
  }
  slope.assign(n, 0.0);
  for (int i = 0; i + 1 < n; ++i) {
    slope[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
  }
  slope[n - 1] = (y[n - 1] - y[n - 2]) / h[n - 2] + h[n - 2] * (m[n - 2] + 2.0 * m[n - 1]) / 6.0;
  curvature = m;
}

// Cells beyond this magnitude (1e6 km, 30 years) are refused, and rows closer than a microsecond:
// together they keep the interpolation and its derivatives finite (no overflow to inf or NaN).
constexpr double kMaxCsvMagnitude = 1e9;
constexpr double kMinCsvRowSpacing = 1e-6;
// Bound on a polynomial coefficient: then value, slope / h and curvature / h^2 stay finite.
constexpr double kMaxCoefficient = 1e250;

}  // namespace

CsvTrajectory::CsvTrajectory(const std::string& path) {
  parse(detail::read_text_file(path, "CSV trajectory file"), path);
}

CsvTrajectory CsvTrajectory::from_text(const std::string& text, const std::string& source) {
  CsvTrajectory traj;
  traj.parse(text, source);
  return traj;
}

void CsvTrajectory::parse(const std::string& text, const std::string& source) {
  auto fail = [&](int line, const std::string& what) {
    throw ConfigError(source + ":" + std::to_string(line) + ": " + what);
  };

  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<int> column_of_cell;  // header position -> Column
  std::array<bool, kNumColumns> present{};
  int header_line = 0;
  std::vector<std::array<double, kNumColumns>> rows;
  std::vector<int> row_lines;  // file line of each row
  while (std::getline(in, line)) {
    ++line_no;
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    const std::vector<std::string> cells = split(content);
    if (header_line == 0) {
      header_line = line_no;
      for (const std::string& name : cells) {
        const auto it = std::find(kColumnNames.begin(), kColumnNames.end(), name);
        if (it == kColumnNames.end()) {
          std::string allowed;
          for (const char* c : kColumnNames) {
            if (!allowed.empty()) allowed += ", ";
            allowed += c;
          }
          fail(line_no, "unknown column '" + name + "' in header; allowed: " + allowed);
        }
        const int col = static_cast<int>(it - kColumnNames.begin());
        if (present[col]) fail(line_no, "duplicate column '" + name + "' in header");
        present[col] = true;
        column_of_cell.push_back(col);
      }
      for (int col : {kT, kX, kY, kZ}) {
        if (!present[col]) {
          fail(line_no, std::string("missing required column '") + kColumnNames[col] +
                            "' in header (required: t, x, y, z)");
        }
      }
      continue;
    }
    if (cells.size() != column_of_cell.size()) {
      fail(line_no, "row has " + std::to_string(cells.size()) + " cells, header has " +
                        std::to_string(column_of_cell.size()));
    }
    std::array<double, kNumColumns> row{};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      const char* name = kColumnNames[column_of_cell[c]];
      char* end = nullptr;
      errno = 0;
      const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) {
        fail(line_no, std::string("column '") + name + "': '" + cell + "' is not a number");
      }
      if (!std::isfinite(v)) {
        fail(line_no, std::string("column '") + name + "': '" + cell + "' is not finite");
      }
      if (std::abs(v) > kMaxCsvMagnitude) {
        fail(line_no, std::string("column '") + name + "': " + format_number(v) +
                          ": must be in [-" + format_number(kMaxCsvMagnitude) + ", " +
                          format_number(kMaxCsvMagnitude) + "]");
      }
      row[column_of_cell[c]] = v;
    }
    if (!rows.empty() && !(row[kT] > rows.back()[kT])) {
      fail(line_no, "time t = " + format_number(row[kT]) + " does not increase (previous row t = " +
                        format_number(rows.back()[kT]) + ")");
    }
    if (!rows.empty() && row[kT] - rows.back()[kT] < kMinCsvRowSpacing) {
      fail(line_no, "time t = " + format_number(row[kT]) + " is less than " +
                        format_number(kMinCsvRowSpacing) +
                        " s after the previous row (t = " + format_number(rows.back()[kT]) + ")");
    }
    rows.push_back(row);
    row_lines.push_back(line_no);
  }
  line_no = std::max(line_no, 1);
  if (header_line == 0) fail(line_no, "no header line (expected e.g. 't,x,y,z')");
  if (rows.size() < 2) {
    fail(line_no, "has " + std::to_string(rows.size()) + " data row(s); need at least 2");
  }

  const std::size_t n = rows.size();
  times_.resize(n);
  for (std::size_t i = 0; i < n; ++i) times_[i] = rows[i][kT];

  // Channel values with derivatives at the knots.
  const int pos_col[kChannels] = {kX, kY, kZ, kYaw};
  const int vel_col[kChannels] = {kVx, kVy, kVz, kYawRate};
  const int acc_col[kChannels] = {kAx, kAy, kAz, -1};
  coefs_.assign((n - 1) * kChannels * 6, 0.0);
  for (int ch = 0; ch < kChannels; ++ch) {
    if (!present[pos_col[ch]]) continue;  // only yaw can be absent: stays 0
    std::vector<double> p(n), v(n), a(n), spline_v, spline_a;
    for (std::size_t i = 0; i < n; ++i) p[i] = rows[i][pos_col[ch]];
    if (ch == 3) {  // unwrap yaw so interpolation takes the short way between rows
      for (std::size_t i = 1; i < n; ++i) p[i] = p[i - 1] + wrap_angle(p[i] - p[i - 1]);
    }
    spline_derivatives(times_, p, spline_v, spline_a);
    const bool has_v = present[vel_col[ch]];
    const bool has_a = acc_col[ch] >= 0 && present[acc_col[ch]];
    for (std::size_t i = 0; i < n; ++i) v[i] = has_v ? rows[i][vel_col[ch]] : spline_v[i];
    if (has_a) {
      for (std::size_t i = 0; i < n; ++i) a[i] = rows[i][acc_col[ch]];
    } else if (has_v) {
      std::vector<double> dv, unused;
      spline_derivatives(times_, v, dv, unused);
      a = dv;
    } else {
      a = spline_a;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // Quintic Hermite in s = (t - t_i) / h matching value, slope and curvature at both ends.
      const double h = times_[i + 1] - times_[i];
      const double dp = p[i + 1] - p[i];
      const double v0 = v[i] * h, v1 = v[i + 1] * h;
      const double a0 = a[i] * h * h, a1 = a[i + 1] * h * h;
      double* c = &coefs_[(i * kChannels + ch) * 6];
      c[0] = p[i];
      c[1] = v0;
      c[2] = 0.5 * a0;
      c[3] = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
      c[4] = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
      c[5] = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
      // With bounded cells and row spacing this holds except for an ill-conditioned spline
      // (wildly uneven spacing); sample() must stay finite, so refuse rather than give NaN.
      for (int j = 0; j < 6; ++j) {
        if (!(std::abs(c[j]) <= kMaxCoefficient)) {
          fail(row_lines[i + 1], "the interpolation of '" + std::string(kColumnNames[pos_col[ch]]) +
                                     "' between t = " + format_number(times_[i]) +
                                     " and t = " + format_number(times_[i + 1]) +
                                     " overflows (rows too unevenly spaced in time)");
        }
      }
    }
  }
}

ReferencePoint CsvTrajectory::sample(double t) const {
  ReferencePoint out;
  out.time_s = t;
  const std::size_t n = times_.size();
  std::size_t seg = 0;
  double s = 0.0;
  bool hold = false;
  if (!(t >= times_.front())) {  // before the start, or NaN: first row at rest
    hold = true;
  } else if (t >= times_.back()) {
    seg = n - 2;
    s = 1.0;
    hold = true;
  } else {
    seg = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) -
                                   times_.begin()) -
          1;
    s = (t - times_[seg]) / (times_[seg + 1] - times_[seg]);
  }
  const double h = times_[seg + 1] - times_[seg];
  double val[kChannels], vel[kChannels], acc[kChannels];
  for (int ch = 0; ch < kChannels; ++ch) {
    const double* c = &coefs_[(seg * kChannels + ch) * 6];
    val[ch] = detail::poly_derivative(c, 6, s, 0);
    vel[ch] = hold ? 0.0 : detail::poly_derivative(c, 6, s, 1) / h;
    acc[ch] = hold ? 0.0 : detail::poly_derivative(c, 6, s, 2) / (h * h);
  }
  out.position_m = Vec3(val[0], val[1], val[2]);
  out.velocity_mps = Vec3(vel[0], vel[1], vel[2]);
  out.acceleration_mps2 = Vec3(acc[0], acc[1], acc[2]);
  out.yaw_rad = wrap_angle(val[3]);
  out.yaw_rate_radps = vel[3];
  return out;
}

}  // namespace mavmpc
