#pragma once
// Private: evaluation of a polynomial sum_j c[j] s^j and its derivatives.

namespace mavmpc::detail {

/// order-th derivative with respect to s of sum_{j<n} c[j] s^j (Horner on the differentiated
/// coefficients; no allocation).
inline double poly_derivative(const double* c, int n, double s, int order) {
  double acc = 0.0;
  for (int j = n - 1; j >= order; --j) {
    double f = 1.0;  // j! / (j - order)!
    for (int k = 0; k < order; ++k) f *= static_cast<double>(j - k);
    acc = acc * s + f * c[j];
  }
  return acc;
}

}  // namespace mavmpc::detail
