#pragma once
// Private helpers for the periodic trajectories: the phase profile theta(t) with its smooth
// ramps, and a second-order jet (value, d/dt, d2/dt2) so each curve is written once as a
// function of theta and its velocity and acceleration follow by the chain rule, exactly.

#include <cmath>
#include <limits>

namespace mavmpc::detail {

/// f, f', f'' of one scalar with respect to time.
struct Jet {
  double v = 0.0;
  double d = 0.0;
  double dd = 0.0;
};

inline Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline Jet operator-(const Jet& a, const Jet& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline Jet operator+(const Jet& a, double c) { return {a.v + c, a.d, a.dd}; }
inline Jet operator*(double c, const Jet& a) { return {c * a.v, c * a.d, c * a.dd}; }
inline Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
inline Jet operator/(const Jet& a, const Jet& b) {
  // q = a / b  =>  a = q b: solve order by order.
  const double q = a.v / b.v;
  const double qd = (a.d - q * b.d) / b.v;
  const double qdd = (a.dd - 2.0 * qd * b.d - q * b.dd) / b.v;
  return {q, qd, qdd};
}
inline Jet sin(const Jet& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s, c * a.d, -s * a.d * a.d + c * a.dd};
}
inline Jet cos(const Jet& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c, -s * a.d, -c * a.d * a.d - s * a.dd};
}

/// theta(t): 0 up to t = 0, then the rate rises from 0 to `rate` over `ramp` seconds with
/// the quintic smoothstep s(u) = 10u^3 - 15u^4 + 6u^5 (so theta_ddot is continuous), cruises,
/// and with a finite `duration` falls back to 0 over the last `ramp` seconds; after
/// `duration` theta holds. Requires duration >= 2 ramp.
struct PhaseProfile {
  double rate = 0.0;
  double ramp = 0.0;
  double duration = std::numeric_limits<double>::infinity();

  Jet eval(double t) const {
    // Before the start (and NaN): the start point, moving at the start rate (0 with a ramp).
    if (!(t > 0.0)) t = 0.0;
    if (std::isfinite(duration)) {
      const double total = rate * (duration - ramp);
      if (t >= duration) return {total, 0.0, 0.0};
      if (ramp > 0.0 && t > duration - ramp) {
        const Jet r = ramp_up(duration - t);  // mirror image of the start
        return {total - r.v, r.d, -r.dd};
      }
    }
    if (ramp > 0.0 && t < ramp) return ramp_up(t);
    return {rate * (t - 0.5 * ramp), rate, 0.0};  // int_0^ramp s(t/ramp) dt = ramp / 2
  }

 private:
  Jet ramp_up(double t) const {
    const double u = t / ramp;
    const double u2 = u * u, u3 = u2 * u;
    const double s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
    const double ds = 30.0 * u2 * (1.0 - 2.0 * u + u2);
    const double big_s = u2 * u2 * (2.5 - 3.0 * u + u2);  // int_0^u s
    return {rate * ramp * big_s, rate * s, rate * ds / ramp};
  }
};

}  // namespace mavmpc::detail
