// The CSV loader in constant memory per row, its spline solved exactly
// in O(n), a byte-order mark accepted, and a warning when the spline amplifies quantisation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"

namespace mavmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(CsvTrajectoryLarge, ByteOrderMarkBeforeTheHeaderIsIgnored) {
  const CsvTrajectory t =
      CsvTrajectory::from_text("\xEF\xBB\xBFt,x,y,z\n0,0,0,0\n1,1,0,0\n", "bom.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_NEAR(t.sample(0.5).position_m.x(), 0.5, 1e-12);
}

// The not-a-knot spline through samples of a cubic is that cubic, whatever the spacing: an
// exact check of the O(n) tridiagonal solve and its substituted end rows.
TEST(CsvTrajectoryLarge, NotAKnotSplineReproducesACubicOnUnevenRows) {
  auto f = [](double t) { return 0.3 * t * t * t - 1.2 * t * t + 0.5 * t + 2.0; };
  auto df = [](double t) { return 0.9 * t * t - 2.4 * t + 0.5; };
  auto d2f = [](double t) { return 1.8 * t - 2.4; };
  for (int rows : {4, 5, 9, 40}) {
    std::ostringstream s;
    s.precision(17);
    s << "t,x,y,z\n";
    double t = 0.0;
    for (int i = 0; i < rows; ++i) {
      s << t << "," << f(t) << ",0," << -f(t) << "\n";
      t += 0.05 + 0.07 * ((i * 7) % 5);  // uneven
    }
    const CsvTrajectory traj = CsvTrajectory::from_text(s.str(), "cubic.csv");
    for (double q = 0.0; q < traj.duration_s(); q += 0.013) {
      const ReferencePoint p = traj.sample(q);
      EXPECT_NEAR(p.position_m.x(), f(q), 1e-9) << rows << " rows, t = " << q;
      EXPECT_NEAR(p.velocity_mps.x(), df(q), 1e-8) << rows << " rows, t = " << q;
      EXPECT_NEAR(p.acceleration_mps2.x(), d2f(q), 1e-7) << rows << " rows, t = " << q;
      EXPECT_NEAR(p.position_m.z(), -f(q), 1e-9);
    }
  }
}

std::string quantised_circle_csv(double rate_hz, double resolution_m, double seconds) {
  std::ostringstream s;
  s << "t,x,y,z\n";
  char buf[128];
  for (int i = 0; i <= static_cast<int>(seconds * rate_hz); ++i) {
    const double t = i / rate_hz;
    auto q = [resolution_m](double v) { return std::round(v / resolution_m) * resolution_m; };
    std::snprintf(buf, sizeof(buf), "%.4f,%.4f,%.4f,%.4f\n", t, q(2.0 * std::cos(t)),
                  q(2.0 * std::sin(t)), 1.0);
    s << buf;
  }
  return s.str();
}

TEST(CsvTrajectoryLarge, QuantisedHighRatePositionsWarnNamingThePeak) {
  // 1 kHz, rounded to 0.1 mm: the spline's acceleration is mostly rounding noise.
  const CsvTrajectory noisy =
      CsvTrajectory::from_text(quantised_circle_csv(1000.0, 1e-4, 3.0), "noisy.csv");
  ASSERT_EQ(noisy.warnings().size(), 1u);
  EXPECT_THAT(
      noisy.warnings()[0],
      AllOf(HasSubstr("noisy.csv: the spline through the positions reaches"), HasSubstr("m/s^2"),
            HasSubstr("Smooth the positions"), HasSubstr("lower rate")));
  // The same circle at 50 Hz (2 m at 1 rad/s: 2 m/s^2) gives no warning.
  const CsvTrajectory smooth =
      CsvTrajectory::from_text(quantised_circle_csv(50.0, 1e-4, 3.0), "smooth.csv");
  EXPECT_TRUE(smooth.warnings().empty());
}

// Peak memory of a load: a child process with its data segment limited to what it uses now
// plus 120 bytes per row must load a 1 million row file (the former loader needed about 860).
// About 1.3 s of CPU (13 s wall on the loaded 2-core machine). Not under AddressSanitizer,
// whose shadow memory the limit would count.
#if defined(__SANITIZE_ADDRESS__)
#define MAVMPC_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAVMPC_ASAN 1
#endif
#endif

long vm_data_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmData:") {
      long kb = 0;
      status >> kb;
      return kb * 1024;
    }
  }
  return -1;
}

TEST(CsvTrajectoryLarge, OneMillionRowsLoadInUnder120BytesPerRow) {
#ifdef MAVMPC_ASAN
  GTEST_SKIP() << "the data-segment limit would count the sanitizer's shadow memory";
#else
  constexpr long kRows = 1000000;
  const std::string path = ::testing::TempDir() + "/mavmpc_csv_1m.csv";
  {
    std::ofstream out(path);
    out << "t,x,y,z\n";
    char buf[96];
    for (long i = 0; i < kRows; ++i) {
      const double t = 0.001 * static_cast<double>(i);
      std::snprintf(buf, sizeof(buf), "%.3f,%.4f,%.4f,1\n", t, std::sin(t), std::cos(t));
      out << buf;
    }
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const long limit = vm_data_bytes() + 120 * kRows + (16l << 20);  // + 16 MB of slack
    const rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    if (setrlimit(RLIMIT_DATA, &rl) != 0) _exit(3);
    try {
      const CsvTrajectory traj(path);
      _exit(traj.rows() == static_cast<std::size_t>(kRows) ? 0 : 4);
    } catch (...) {
      _exit(5);  // std::bad_alloc: more than 120 bytes per row
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  std::remove(path.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "the loader was killed (signal " << WTERMSIG(status) << ")";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "5: out of memory under the limit of 120 bytes per row";
#endif
}

}  // namespace
}  // namespace mavmpc
