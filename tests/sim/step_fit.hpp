#pragma once
// Test helper: least-squares fit of a first-order step response y(t) = k u (1 - exp(-t / tau)).
#include <cmath>
#include <vector>

namespace mavmpc::test {

struct FirstOrderFit {
  double tau_s = 0.0;
  double gain = 0.0;
  double rms_error = 0.0;
};

/// For a given tau the best gain is linear least squares; tau by grid + golden-section search.
inline FirstOrderFit fit_first_order(const std::vector<double>& t, const std::vector<double>& y,
                                     double u) {
  auto evaluate = [&](double tau, double* gain) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double b = u * (1.0 - std::exp(-t[i] / tau));
      num += b * y[i];
      den += b * b;
    }
    *gain = num / den;
    double sse = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = y[i] - *gain * u * (1.0 - std::exp(-t[i] / tau));
      sse += e * e;
    }
    return sse;
  };
  double best_tau = 0.01, best = 1e300, g = 0.0;
  for (double tau = 0.01; tau < 1.0; tau += 0.005) {
    const double sse = evaluate(tau, &g);
    if (sse < best) {
      best = sse;
      best_tau = tau;
    }
  }
  double a = best_tau - 0.005, b = best_tau + 0.005;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (evaluate(c, &g) < evaluate(d, &g)) {
      b = d;
    } else {
      a = c;
    }
  }
  FirstOrderFit fit;
  fit.tau_s = 0.5 * (a + b);
  const double sse = evaluate(fit.tau_s, &fit.gain);
  fit.rms_error = std::sqrt(sse / static_cast<double>(t.size()));
  return fit;
}

}  // namespace mavmpc::test
