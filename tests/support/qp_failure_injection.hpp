#pragma once
// Test-only injection: while set, every update of the MPC treats its QP as failed
// (kNumericalFailure), so that the fallback path runs exactly as on a real failure. A friend of
// both MPCs; the library itself has no switch for it.
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"

namespace mavmpc {

struct QpFailureInjection {
  static void set(LinearMpc& c, bool on) noexcept { c.force_qp_failure_ = on; }
  static void set(NonlinearMpc& c, bool on) noexcept { c.force_qp_failure_ = on; }
};

}  // namespace mavmpc
