#pragma once
/// \file The one stage-wise QP of both MPCs: eq. (7) of the paper with the input box (the linear
/// MPC) and the Gauss-Newton QP of each SQP iteration of eq. (13)-(16) (the nonlinear MPC),
///
///   minimise  sum_{k=1..N} 1/2 x_k' Q_k x_k + q_k' x_k
///           + sum_{k=0..N-1} 1/2 u_k' R u_k + r_k' u_k + 1/2 |u_k - u_k-1|^2_Rd   (u_-1 = 0)
///   subject to x_k+1 = A_k x_k + B_k u_k + c_k (x_0 given),  lb <= U <= ub,
///
/// with U = (u_0, ..., u_N-1). An MPC fills it once per tick (the matrices when they change, the
/// vectors every tick) and StageQpSolver solves it with either back-end: condensed (the dense
/// 1/2 U'HU + g'U, CondensedStageQp) or stage-wise (RiccatiBoxQp). A u_-1 other than zero enters
/// as -Rd u_-1 in r_0. Every buffer is sized at construction: filling it never allocates.

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <vector>

namespace mavmpc {

template <int NX, int NU>
struct StageQp {
  using StateMatrix = Eigen::Matrix<double, NX, NX>;
  using InputMatrix = Eigen::Matrix<double, NX, NU>;
  using InputWeight = Eigen::Matrix<double, NU, NU>;
  using StateVector = Eigen::Matrix<double, NX, 1>;
  using StateTrajectory = Eigen::Matrix<double, NX, Eigen::Dynamic>;
  using InputTrajectory = Eigen::Matrix<double, NU, Eigen::Dynamic>;

  /// Zero data for horizon N (>= 1) with the input weights R and Rd, which stay fixed.
  StageQp(int horizon, const InputWeight& r_weight, const InputWeight& r_delta_weight)
      : r(r_weight),
        r_delta(r_delta_weight),
        a(static_cast<std::size_t>(horizon), StateMatrix::Zero()),
        b(static_cast<std::size_t>(horizon), InputMatrix::Zero()),
        q(static_cast<std::size_t>(horizon) + 1, StateMatrix::Zero()),
        x0(StateVector::Zero()),
        c(StateTrajectory::Zero(NX, horizon)),
        ql(StateTrajectory::Zero(NX, horizon + 1)),
        rl(InputTrajectory::Zero(NU, horizon)),
        lb(Eigen::VectorXd::Zero(NU * horizon)),
        ub(Eigen::VectorXd::Zero(NU * horizon)) {}

  int horizon() const { return static_cast<int>(a.size()); }

  // Matrices (StageQpSolver::prepare() after a change).
  InputWeight r;                                                      ///< R, positive definite
  InputWeight r_delta;                                                ///< Rd, positive semidefinite
  std::vector<StateMatrix, Eigen::aligned_allocator<StateMatrix>> a;  ///< A_k, k < N
  std::vector<InputMatrix, Eigen::aligned_allocator<InputMatrix>> b;  ///< B_k, k < N
  std::vector<StateMatrix, Eigen::aligned_allocator<StateMatrix>>
      q;  ///< Q_k, k = 1..N (q[0] unused)
  // Vectors (read by every solve).
  StateVector x0;      ///< x_0
  StateTrajectory c;   ///< c_k, k < N (NX x N)
  StateTrajectory ql;  ///< q_k, k = 1..N (NX x N+1, column 0 unused)
  InputTrajectory rl;  ///< r_k, k < N (NU x N)
  Eigen::VectorXd lb;  ///< lower bounds on U (NU N; -inf allowed)
  Eigen::VectorXd ub;  ///< upper bounds on U
};

}  // namespace mavmpc
