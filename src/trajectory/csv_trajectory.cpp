#include "mavmpc/trajectory/csv_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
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

// [b, e) of line without surrounding blanks.
void trim(const std::string& line, std::size_t* b, std::size_t* e) {
  while (*b < *e && (line[*b] == ' ' || line[*b] == '\t' || line[*b] == '\r')) ++*b;
  while (*e > *b && (line[*e - 1] == ' ' || line[*e - 1] == '\t' || line[*e - 1] == '\r')) --*e;
}

// Slopes (and, if curvature is not null, second derivatives) at the knots of the not-a-knot
// cubic spline through (t_i, y[i * stride]); with 3 knots the spline is the parabola through
// them, with 2 the straight line. O(n) time and one n-vector of scratch (the former
// sparse LU needed several hundred bytes per row). The not-a-knot end rows
//   h1 M0 - (h0 + h1) M1 + h0 M2 = 0  (and their mirror at the end)
// are solved for M0 and M_n-1 and substituted into the first and last interior rows, which
// leaves a strictly diagonally dominant tridiagonal system in M1 .. M_n-2 for the Thomas
// algorithm (no pivoting needed).
void spline_slopes(const std::vector<double>& t, const double* y, std::size_t stride, double* slope,
                   double* curvature, std::size_t out_stride, std::vector<double>* scratch_m,
                   std::vector<double>* scratch_c) {
  const std::size_t n = t.size();
  auto Y = [&](std::size_t i) { return y[i * stride]; };
  auto h = [&](std::size_t i) { return t[i + 1] - t[i]; };
  std::vector<double>& m = *scratch_m;
  m.assign(n, 0.0);
  if (n == 3) {
    const double d0 = (Y(1) - Y(0)) / h(0), d1 = (Y(2) - Y(1)) / h(1);
    std::fill(m.begin(), m.end(), 2.0 * (d1 - d0) / (h(0) + h(1)));
  } else if (n >= 4) {
    std::vector<double>& c = *scratch_c;
    c.assign(n, 0.0);
    const std::size_t last = n - 2;  // interior unknowns 1 .. last
    for (std::size_t i = 1; i <= last; ++i) {
      const double h0 = h(i - 1), h1 = h(i);
      double lower = h0, diag = 2.0 * (h0 + h1), upper = h1;
      const double rhs = 6.0 * ((Y(i + 1) - Y(i)) / h1 - (Y(i) - Y(i - 1)) / h0);
      if (i == 1) {  // M0 = ((h0 + h1) M1 - h0 M2) / h1
        diag += h0 * (h0 + h1) / h1;
        upper -= h0 * h0 / h1;
        lower = 0.0;
      }
      if (i == last) {  // M_n-1 = ((h0 + h1) M_n-2 - h1 M_n-3) / h0, with h0 = h_n-3, h1 = h_n-2
        diag += h1 * (h0 + h1) / h0;
        lower -= h1 * h1 / h0;
        upper = 0.0;
      }
      const double denom = diag - lower * (i > 1 ? c[i - 1] : 0.0);
      c[i] = upper / denom;
      m[i] = (rhs - lower * (i > 1 ? m[i - 1] : 0.0)) / denom;
    }
    for (std::size_t i = last; i-- > 1;) m[i] -= c[i] * m[i + 1];
    m[0] = ((h(0) + h(1)) * m[1] - h(0) * m[2]) / h(1);
    m[n - 1] = ((h(n - 3) + h(n - 2)) * m[n - 2] - h(n - 2) * m[n - 3]) / h(n - 3);
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    slope[i * out_stride] = (Y(i + 1) - Y(i)) / h(i) - h(i) * (2.0 * m[i] + m[i + 1]) / 6.0;
  }
  slope[(n - 1) * out_stride] =
      (Y(n - 1) - Y(n - 2)) / h(n - 2) + h(n - 2) * (m[n - 2] + 2.0 * m[n - 1]) / 6.0;
  if (curvature != nullptr) {
    for (std::size_t i = 0; i < n; ++i) curvature[i * out_stride] = m[i];
  }
}

// Quintic Hermite in s = (t - t_i) / h matching value, slope and curvature at both ends.
void hermite_coefficients(const double* k0, const double* k1, double h, double c[6]) {
  const double dp = k1[0] - k0[0];
  const double v0 = k0[1] * h, v1 = k1[1] * h;
  const double a0 = k0[2] * h * h, a1 = k1[2] * h * h;
  c[0] = k0[0];
  c[1] = v0;
  c[2] = 0.5 * a0;
  c[3] = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
  c[4] = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
  c[5] = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
}

// Cells beyond this magnitude (1e6 km, 30 years) are refused, and rows closer than a microsecond:
// together they keep the interpolation and its derivatives finite (no overflow to inf or NaN).
constexpr double kMaxCsvMagnitude = 1e9;
constexpr double kMinCsvRowSpacing = 1e-6;
// Consecutive rows' yaws at most this far apart the short way [rad]: within 45 deg of half a
// turn the direction of the turn between them is a guess (200 deg apart: -160 or +200?).
constexpr double kMaxCsvYawChangeBetweenRows_rad = 0.75 * kPi;
// Bound on a polynomial coefficient: then value, slope / h and curvature / h^2 stay finite.
constexpr double kMaxCoefficient = 1e250;

bool is_blank_or_comment(const std::string& line) {
  std::size_t b = 0, e = line.size();
  trim(line, &b, &e);
  return b == e || line[b] == '#';
}

// The file line of data row `row` (0-based), for an error found after parsing.
int line_of_row(std::istream& in, std::size_t row) {
  in.clear();
  in.seekg(0);
  std::string line;
  int line_no = 0;
  bool header = true;
  std::size_t seen = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (is_blank_or_comment(line)) continue;
    if (header) {
      header = false;
      continue;
    }
    if (seen++ == row) return line_no;
  }
  return line_no;
}

}  // namespace

CsvTrajectory::CsvTrajectory(const std::string& path) {
  std::ifstream in = detail::open_text_file(path, "CSV trajectory file");
  parse(in, path);
}

CsvTrajectory CsvTrajectory::from_text(const std::string& text, const std::string& source) {
  CsvTrajectory traj;
  std::istringstream in(text);
  traj.parse(in, source);
  return traj;
}

void CsvTrajectory::parse(std::istream& in, const std::string& source) {
  auto fail = [&](int line, const std::string& what) {
    throw ConfigError(source + ":" + std::to_string(line) + ": " + what);
  };
  // A first pass counts the lines, so every array is allocated once at its final size (growth
  // by doubling would need up to twice the memory).
  std::size_t lines = 0;
  {
    std::string line;
    while (std::getline(in, line)) ++lines;
    in.clear();
    in.seekg(0);
  }

  std::string line;
  int line_no = 0;
  std::array<int, kNumColumns + 1> column_of_cell{};  // header position -> Column
  std::size_t columns = 0;
  std::array<bool, kNumColumns> present{};
  int header_line = 0;
  const int pos_col[kChannels] = {kX, kY, kZ, kYaw};
  const int vel_col[kChannels] = {kVx, kVy, kVz, kYawRate};
  const int acc_col[kChannels] = {kAx, kAy, kAz, -1};
  std::array<double, kNumColumns> row{};
  while (std::getline(in, line)) {
    ++line_no;
    // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    std::size_t b = 0, e = line.size();
    trim(line, &b, &e);
    if (b == e || line[b] == '#') continue;
    std::size_t cells = 0;
    for (std::size_t cb = b;; ++cells) {
      std::size_t ce = line.find(',', cb);
      const bool at_end = ce == std::string::npos || ce >= e;
      if (at_end) ce = e;
      std::size_t tb = cb, te = ce;
      trim(line, &tb, &te);
      if (header_line == 0) {
        const std::string name = line.substr(tb, te - tb);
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
        column_of_cell[cells] = col;
      } else if (cells < columns) {
        const char* name = kColumnNames[column_of_cell[cells]];
        const std::string cell = line.substr(tb, te - tb);
        char* end = nullptr;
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
        row[column_of_cell[cells]] = v;
      }
      if (at_end) break;
      cb = ce + 1;
    }
    ++cells;
    if (header_line == 0) {
      header_line = line_no;
      columns = cells;
      for (int col : {kT, kX, kY, kZ}) {
        if (!present[col]) {
          fail(line_no, std::string("missing required column '") + kColumnNames[col] +
                            "' in header (required: t, x, y, z)");
        }
      }
      has_yaw_ = present[kYaw];
      times_.reserve(lines);
      for (int ch = 0; ch < kChannels; ++ch) {
        if (ch < 3 || has_yaw_) knots_[ch].reserve(3 * lines);
      }
      continue;
    }
    if (cells != columns) {
      fail(line_no,
           "row has " + std::to_string(cells) + " cells, header has " + std::to_string(columns));
    }
    if (!times_.empty() && !(row[kT] > times_.back())) {
      fail(line_no, "time t = " + format_number(row[kT]) + " does not increase (previous row t = " +
                        format_number(times_.back()) + ")");
    }
    if (!times_.empty() && row[kT] - times_.back() < kMinCsvRowSpacing) {
      fail(line_no, "time t = " + format_number(row[kT]) + " is less than " +
                        format_number(kMinCsvRowSpacing) +
                        " s after the previous row (t = " + format_number(times_.back()) + ")");
    }
    times_.push_back(row[kT]);
    for (int ch = 0; ch < kChannels; ++ch) {
      if (ch == 3 && !has_yaw_) continue;
      std::vector<double>& k = knots_[ch];
      k.push_back(row[pos_col[ch]]);
      k.push_back(present[vel_col[ch]] ? row[vel_col[ch]] : 0.0);
      k.push_back(acc_col[ch] >= 0 && present[acc_col[ch]] ? row[acc_col[ch]] : 0.0);
    }
  }
  line_no = std::max(line_no, 1);
  if (header_line == 0) fail(line_no, "no header line (expected e.g. 't,x,y,z')");
  if (times_.size() < 2) {
    fail(line_no, "has " + std::to_string(times_.size()) + " data row(s); need at least 2");
  }

  // Derivatives that are not in the file, per channel, into the knots (stride 3: p, v, a).
  const std::size_t n = times_.size();
  std::vector<double> scratch_m, scratch_c;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (ch == 3 && !has_yaw_) continue;
    double* k = knots_[ch].data();
    if (ch == 3) {  // unwrap yaw so interpolation takes the short way between rows
      for (std::size_t i = 1; i < n; ++i) {
        const double turn = wrap_angle(k[3 * i] - k[3 * (i - 1)]);
        // Near half a turn the short way is a guess (200 deg apart: -160 or +200?): refuse it.
        if (std::abs(turn) > kMaxCsvYawChangeBetweenRows_rad) {
          const double deg = 180.0 / kPi;
          fail(line_of_row(in, i),
               "yaw changes by " + format_number(turn * deg) +
                   " deg from the previous row the short way (" +
                   format_number((turn - std::copysign(2.0 * kPi, turn)) * deg) +
                   " deg the other way): the direction of the turn is ambiguous; give rows at "
                   "most " +
                   format_number(kMaxCsvYawChangeBetweenRows_rad * deg) + " deg apart");
        }
        k[3 * i] = k[3 * (i - 1)] + turn;
      }
    }
    const bool has_v = present[vel_col[ch]];
    const bool has_a = acc_col[ch] >= 0 && present[acc_col[ch]];
    if (!has_v) {
      // With neither, the position is exactly the cubic spline (its slope and curvature).
      spline_slopes(times_, k, 3, k + 1, has_a ? nullptr : k + 2, 3, &scratch_m, &scratch_c);
    } else if (!has_a) {
      spline_slopes(times_, k + 1, 3, k + 2, nullptr, 3, &scratch_m, &scratch_c);
    }
  }
  scratch_m = std::vector<double>();
  scratch_c = std::vector<double>();

  // With bounded cells and row spacing the coefficients stay bounded except for an
  // ill-conditioned spline (wildly uneven spacing); sample() must stay finite, so refuse rather
  // than give NaN. Also the peak acceleration the spline made up, for the quantisation warning.
  double peak_acc = 0.0;
  double peak_t = times_.front();
  int peak_ch = 0;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (ch == 3 && !has_yaw_) continue;
    const double* k = knots_[ch].data();
    const bool derived_a = ch < 3 && !present[acc_col[ch]];
    for (std::size_t i = 0; i + 1 < n; ++i) {
      double c[6];
      hermite_coefficients(k + 3 * i, k + 3 * (i + 1), times_[i + 1] - times_[i], c);
      for (int j = 0; j < 6; ++j) {
        if (!(std::abs(c[j]) <= kMaxCoefficient)) {
          fail(line_of_row(in, i + 1),
               "the interpolation of '" + std::string(kColumnNames[pos_col[ch]]) +
                   "' between t = " + format_number(times_[i]) + " and t = " +
                   format_number(times_[i + 1]) + " overflows (rows too unevenly spaced in time)");
        }
      }
      if (derived_a && std::abs(k[3 * i + 2]) > peak_acc) {
        peak_acc = std::abs(k[3 * i + 2]);
        peak_t = times_[i];
        peak_ch = ch;
      }
    }
  }
  if (peak_acc > kSuspectAccelerationMps2) {
    warnings_.push_back(
        source + ": the spline through the positions reaches " + format_number(peak_acc) +
        " m/s^2 in '" + kColumnNames[pos_col[peak_ch]] + "' at t = " + format_number(peak_t) +
        " s, more than the " + format_number(kSuspectAccelerationMps2) +
        " m/s^2 a multirotor can follow: the rows are probably quantised (rounded) at a high "
        "rate, and the spline amplifies the rounding. Smooth the positions, give fewer rows "
        "(a lower rate), or give the ax, ay, az (and vx, vy, vz) columns");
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
  double val[kChannels] = {0.0, 0.0, 0.0, 0.0}, vel[kChannels] = {0.0, 0.0, 0.0, 0.0},
         acc[kChannels] = {0.0, 0.0, 0.0, 0.0};
  for (int ch = 0; ch < kChannels; ++ch) {
    if (ch == 3 && !has_yaw_) continue;
    const double* k = knots_[ch].data() + 3 * seg;
    double c[6];
    hermite_coefficients(k, k + 3, h, c);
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
