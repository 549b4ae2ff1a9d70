// The fully converged SQP solution of the NMPC against IPOPT on the same discretised NLP:
// multiple-shooting variables (x_0..x_N, u_0..u_N-1), the integrator's x_k+1 = F(x_k, u_k) as
// equality constraints (exact Jacobians from the integrator's sensitivities, which
// test_integrators.cpp checks against finite differences), x_0 fixed, the same input boxes and
// the same cost. IPOPT gets the exact Hessian of the Lagrangian (the cost's plus the
// constraints' curvature, the latter by central differences of the integrator's sensitivities),
// so nothing of the Gauss-Newton machinery is shared.

#include <gtest/gtest.h>

#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "mavmpc/control/nmpc.hpp"
#include "nmpc_test_util.hpp"

namespace mavmpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr int kNx = 9;
constexpr int kNu = 3;

class ShootingNlp : public Ipopt::TNLP {
 public:
  explicit ShootingNlp(const NonlinearMpc& c)
      : c_(c), n_(c.horizon_steps()), model_(c.model()), integ_(c.integrator()) {
    nz_ = kNx * (n_ + 1) + kNu * n_;
    x0_ = c.planned_states().col(0);
    sol_ = Eigen::VectorXd::Zero(nz_);
  }
  int xi(int k) const { return kNx * k; }
  int ui(int k) const { return kNx * (n_ + 1) + kNu * k; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nz_;
    m = kNx * n_;
    // Row block k: -A_k (9x9), -B_k (9x3), I (9 entries on x_k+1).
    nnz_jac_g = n_ * (kNx * kNx + kNx * kNu + kNx);
    build_hessian_structure();
    nnz_h_lag = static_cast<Index>(h_rows_.size());
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -1e19;
      x_u[i] = 1e19;
    }
    for (int i = 0; i < kNx; ++i) x_l[i] = x_u[i] = x0_(i);  // x_0 = x(t0)
    for (int k = 0; k < n_; ++k) {
      for (int i = 0; i < kNu; ++i) {
        x_l[ui(k) + i] = c_.input_lower_bound()(i);
        x_u[ui(k) + i] = c_.input_upper_bound()(i);
      }
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = 0.0;
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return true;
    // From the reference (not from the NMPC's answer).
    for (int k = 0; k <= n_; ++k) {
      for (int i = 0; i < kNx; ++i) x[xi(k) + i] = k == 0 ? x0_(i) : c_.state_reference()(i, k);
    }
    for (int k = 0; k < n_; ++k) {
      for (int i = 0; i < kNu; ++i) {
        x[ui(k) + i] = std::clamp(c_.input_reference()(i, k), c_.input_lower_bound()(i),
                                  c_.input_upper_bound()(i));
      }
    }
    return true;
  }
  // 1/2 sum_k=1..N-1 |x_k - x_ref,k|^2_Q_k + 1/2 |x_N - x_ref,N|^2_P
  //   + 1/2 sum_k |u_k - u_ref,k|^2_R + 1/2 sum_k |u_k - u_k-1|^2_Rdelta.
  bool eval_f(Index, const Number* z, bool, Number& obj) override {
    obj = 0.0;
    for (int k = 1; k <= n_; ++k) {
      const Eigen::Matrix<double, kNx, 1> e = x(z, k) - c_.state_reference().col(k);
      const auto& w = k < n_ ? c_.stage_state_weight(k) : c_.terminal_weight();
      obj += 0.5 * e.dot(w * e);
    }
    for (int k = 0; k < n_; ++k) {
      const Eigen::Vector3d e = u(z, k) - c_.input_reference().col(k);
      obj += 0.5 * e.dot(c_.input_weight() * e);
      const Eigen::Vector3d d = u(z, k) - (k > 0 ? u(z, k - 1) : c_.previous_input());
      obj += 0.5 * d.dot(c_.input_rate_weight() * d);
    }
    return true;
  }
  bool eval_grad_f(Index n, const Number* z, bool, Number* grad) override {
    Eigen::Map<Eigen::VectorXd> gr(grad, n);
    gr.setZero();
    for (int k = 1; k <= n_; ++k) {
      const Eigen::Matrix<double, kNx, 1> e = x(z, k) - c_.state_reference().col(k);
      const auto& w = k < n_ ? c_.stage_state_weight(k) : c_.terminal_weight();
      gr.segment<kNx>(xi(k)) += w * e;
    }
    for (int k = 0; k < n_; ++k) {
      gr.segment<kNu>(ui(k)) += c_.input_weight() * (u(z, k) - c_.input_reference().col(k));
      const Eigen::Vector3d d = u(z, k) - (k > 0 ? u(z, k - 1) : c_.previous_input());
      gr.segment<kNu>(ui(k)) += c_.input_rate_weight() * d;
      if (k > 0) gr.segment<kNu>(ui(k - 1)) -= c_.input_rate_weight() * d;
    }
    return true;
  }
  bool eval_g(Index, const Number* z, bool, Index m, Number* g) override {
    Eigen::Map<Eigen::VectorXd> gv(g, m);
    for (int k = 0; k < n_; ++k) {
      NonlinearMpc::State xn;
      if (!integ_.integrate(model_, x(z, k), u(z, k), &xn)) return false;
      gv.segment<kNx>(kNx * k) = x(z, k + 1) - xn;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* irow, Index* jcol,
                  Number* values) override {
    Index e = 0;
    for (int k = 0; k < n_; ++k) {
      NonlinearMpc::StateMatrix a;
      NonlinearMpc::InputMatrix b;
      if (values != nullptr) {
        NonlinearMpc::State xn;
        if (!integ_.integrate(model_, x(z, k), u(z, k), &xn, &a, &b)) return false;
      }
      for (int r = 0; r < kNx; ++r) {
        for (int j = 0; j < kNx; ++j, ++e) {
          if (values == nullptr) {
            irow[e] = kNx * k + r;
            jcol[e] = xi(k) + j;
          } else {
            values[e] = -a(r, j);
          }
        }
        for (int j = 0; j < kNu; ++j, ++e) {
          if (values == nullptr) {
            irow[e] = kNx * k + r;
            jcol[e] = ui(k) + j;
          } else {
            values[e] = -b(r, j);
          }
        }
        if (values == nullptr) {
          irow[e] = kNx * k + r;
          jcol[e] = xi(k + 1) + r;
        } else {
          values[e] = 1.0;
        }
        ++e;
      }
    }
    return true;
  }
  bool eval_h(Index n, const Number* z, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele; ++e) {
        irow[e] = h_rows_[static_cast<std::size_t>(e)];
        jcol[e] = h_cols_[static_cast<std::size_t>(e)];
      }
      return true;
    }
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    for (int k = 1; k <= n_; ++k) {
      h.block<kNx, kNx>(xi(k), xi(k)) +=
          obj_factor * (k < n_ ? c_.stage_state_weight(k) : c_.terminal_weight());
    }
    const Eigen::Matrix3d& r = c_.input_weight();
    const Eigen::Matrix3d& rd = c_.input_rate_weight();
    for (int k = 0; k < n_; ++k) {
      h.block<kNu, kNu>(ui(k), ui(k)) += obj_factor * (r + rd);
      if (k + 1 < n_) {
        h.block<kNu, kNu>(ui(k), ui(k)) += obj_factor * rd;
        h.block<kNu, kNu>(ui(k + 1), ui(k)) -= obj_factor * rd;
        h.block<kNu, kNu>(ui(k), ui(k + 1)) -= obj_factor * rd;
      }
    }
    // Constraint k is x_k+1 - F(x_k, u_k): its curvature is -d/dv (J_k' lambda_k), v = (x_k, u_k).
    const double eps = 1e-5;
    for (int k = 0; k < n_; ++k) {
      const Eigen::Map<const Eigen::Matrix<double, kNx, 1>> lam(lambda + kNx * k);
      Eigen::Matrix<double, 12, 12> hk;
      for (int j = 0; j < 12; ++j) {
        Eigen::Matrix<double, 12, 1> vp, vm;
        vp << x(z, k), u(z, k);
        vm = vp;
        vp(j) += eps;
        vm(j) -= eps;
        hk.col(j) = (jt_lambda(vp, lam) - jt_lambda(vm, lam)) / (2 * eps);
      }
      hk = -0.5 * (hk + hk.transpose()).eval();
      const int idx[12] = {xi(k),     xi(k) + 1, xi(k) + 2, xi(k) + 3, xi(k) + 4, xi(k) + 5,
                           xi(k) + 6, xi(k) + 7, xi(k) + 8, ui(k),     ui(k) + 1, ui(k) + 2};
      for (int a = 0; a < 12; ++a) {
        for (int b = 0; b < 12; ++b) h(idx[a], idx[b]) += hk(a, b);
      }
    }
    for (Index e = 0; e < nele; ++e) {
      values[e] = h(h_rows_[static_cast<std::size_t>(e)], h_cols_[static_cast<std::size_t>(e)]);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* z, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    sol_ = Eigen::Map<const Eigen::VectorXd>(z, n);
  }

  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  Eigen::VectorXd sol_;

 private:
  NonlinearMpc::State x(const Number* z, int k) const {
    return Eigen::Map<const NonlinearMpc::State>(z + xi(k));
  }
  NonlinearMpc::Input u(const Number* z, int k) const {
    return Eigen::Map<const NonlinearMpc::Input>(z + ui(k));
  }

  // J' lambda with J = [A B] of interval at v = (x, u).
  Eigen::Matrix<double, 12, 1> jt_lambda(const Eigen::Matrix<double, 12, 1>& v,
                                         const Eigen::Matrix<double, kNx, 1>& lam) const {
    NonlinearMpc::State xn;
    NonlinearMpc::StateMatrix a;
    NonlinearMpc::InputMatrix b;
    integ_.integrate(model_, v.head<kNx>(), v.tail<kNu>(), &xn, &a, &b);
    Eigen::Matrix<double, 12, 1> out;
    out << a.transpose() * lam, b.transpose() * lam;
    return out;
  }
  // Lower triangle of the Lagrangian Hessian: the cost blocks and one 12 x 12 block per interval.
  void build_hessian_structure() {
    std::map<std::pair<Index, Index>, int> seen;
    auto add = [&](Index r, Index c) {
      if (r < c) std::swap(r, c);
      if (seen.emplace(std::make_pair(r, c), 0).second) {
        h_rows_.push_back(r);
        h_cols_.push_back(c);
      }
    };
    h_rows_.clear();
    h_cols_.clear();
    for (int k = 0; k <= n_; ++k) {
      for (int a = 0; a < kNx; ++a) {
        for (int b = 0; b < kNx; ++b) add(xi(k) + a, xi(k) + b);
      }
      if (k == n_) continue;
      for (int a = 0; a < kNu; ++a) {
        for (int b = 0; b < kNx; ++b) add(ui(k) + a, xi(k) + b);
        for (int b = 0; b < kNu; ++b) {
          add(ui(k) + a, ui(k) + b);
          if (k + 1 < n_) add(ui(k + 1) + a, ui(k) + b);
        }
      }
    }
  }

  const NonlinearMpc& c_;
  int n_;
  std::vector<Index> h_rows_, h_cols_;
  AttitudeLoopDynamics model_;
  ShootingIntegrator integ_;
  Index nz_ = 0;
  NonlinearMpc::State x0_;
};

// The oracle's settings, once: tight tolerances and no bound relaxation, so its optimum can be
// compared with ours to 1e-10. Null if IPOPT cannot initialise.
Ipopt::SmartPtr<Ipopt::IpoptApplication> tight_ipopt() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("acceptable_tol", 1e-12);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetNumericValue("bound_push", 1e-6);
  app->Options()->SetNumericValue("bound_frac", 1e-6);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return nullptr;
  return app;
}

// horizon 0: the default N = 20 with every third trial at N = 12; else that N over 2 s.
void compare_with_ipopt(IntegratorType type, int trials, unsigned seed,
                        QpMethod method = QpMethod::kCondensed, int horizon = 0) {
  const VehicleParams v = nmpc_test::test_vehicle();
  std::mt19937 rng(seed);
  int with_active_bounds = 0;
  for (int trial = 0; trial < trials; ++trial) {
    NonlinearMpcSettings s;
    s.integrator = type;
    s.sqp_converge = true;
    s.sqp_iterations = 300;
    s.sqp_step_tolerance = 1e-12;
    if (trial % 3 == 1) s.r_delta_command = Vec3(2.0, 2.0, 0.05);
    s.qp_method = method;
    if (horizon > 0) {
      s.horizon_steps = horizon;
      s.dt_s = 2.0 / horizon;
    } else if (trial % 3 == 2) {
      s.horizon_steps = 12;
      s.dt_s = 0.15;
      s.q_attitude = Eigen::Vector2d(5.0, 40.0);
    }
    // Offsets up to 0.8 m and 0.8 m/s from the reference, random reference acceleration, F_ext
    // and yaw: the Gauss-Newton SQP converges there, and some input bounds are active at the
    // solution. (Far from the reference with many saturated inputs the Gauss-Newton iteration
    // can stop contracting, because it neglects the constraint curvature; see docs/nmpc.md.)
    const double spread = trial % 2 == 0 ? 4.0 : 1.0;
    const auto prob = nmpc_test::near_problem(rng, s.horizon_steps, s.dt_s, spread, 0.4);
    NonlinearMpc c(v, s);
    ControllerInput in;
    in.reference = &prob.reference;
    in.external_force_n = prob.force_n;
    in.state = nmpc_test::state_from_model(prob.x0, 0.0);
    // Two ticks so the rate weight has a previous input; the second one is compared.
    ASSERT_NE(c.feedback(in).status, ControllerStatus::kSolverFailed);
    const ControllerOutput out = c.feedback(in);
    ASSERT_EQ(out.status, ControllerStatus::kOk) << "trial " << trial;
    ASSERT_LT(c.last_step_norm(), 1e-10) << "trial " << trial;

    Ipopt::SmartPtr<ShootingNlp> nlp = new ShootingNlp(c);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = tight_ipopt();
    ASSERT_FALSE(Ipopt::IsNull(app));
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    ASSERT_TRUE(st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level)
        << "trial " << trial << " ipopt status " << st;
    const int n = s.horizon_steps;
    double du = 0.0, dx = 0.0;
    for (int k = 0; k < n; ++k) {
      du = std::max(
          du,
          (nlp->sol_.segment<kNu>(nlp->ui(k)) - c.planned_inputs().col(k)).cwiseAbs().maxCoeff());
    }
    for (int k = 0; k <= n; ++k) {
      dx = std::max(
          dx,
          (nlp->sol_.segment<kNx>(nlp->xi(k)) - c.planned_states().col(k)).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(du, 1e-5) << "trial " << trial;
    EXPECT_LT(dx, 1e-5) << "trial " << trial;
    int active = 0;
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < kNu; ++i) {
        const double uk = c.planned_inputs()(i, k);
        if (uk <= c.input_lower_bound()(i) + 1e-9 || uk >= c.input_upper_bound()(i) - 1e-9) {
          ++active;
        }
      }
    }
    if (active > 0) ++with_active_bounds;
  }
  // The comparison must cover the constrained case too.
  EXPECT_GE(with_active_bounds, 1);
}

TEST(NonlinearMpcVsIpopt, ConvergedSqpEqualsIpoptWithRk4) {
  compare_with_ipopt(IntegratorType::kRk4, 6, 11);
}

// First-order optimality of the converged iterate, independently of both solvers: the reduced
// cost J(U) (x_0 given, x_k+1 = F(x_k, u_k) simulated, the cost of eval_f above) differentiated
// by central differences in every input; at a KKT point its projection onto the input box is
// zero (free inputs: dJ/du = 0; at a lower bound dJ/du >= 0, at an upper bound <= 0). Returns
// the largest violation.
double projected_gradient_by_differences(const NonlinearMpc& c) {
  const int n = c.horizon_steps();
  auto cost = [&c, n](const NonlinearMpc::InputTrajectory& us) {
    NonlinearMpc::State x = c.planned_states().col(0);
    double j = 0.0;
    for (int k = 0; k < n; ++k) {
      NonlinearMpc::State xn;
      c.integrator().integrate(c.model(), x, us.col(k), &xn);
      x = xn;
      const NonlinearMpc::State e = x - c.state_reference().col(k + 1);
      j += 0.5 * e.dot((k + 1 < n ? c.stage_state_weight(k + 1) : c.terminal_weight()) * e);
      const Eigen::Vector3d eu = us.col(k) - c.input_reference().col(k);
      j += 0.5 * eu.dot(c.input_weight() * eu);
      const Eigen::Vector3d d = us.col(k) - (k > 0 ? Eigen::Vector3d(us.col(k - 1))
                                                   : Eigen::Vector3d(c.previous_input()));
      j += 0.5 * d.dot(c.input_rate_weight() * d);
    }
    return j;
  };
  const double h = 1e-5;
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < kNu; ++i) {
      NonlinearMpc::InputTrajectory up = c.planned_inputs(), um = c.planned_inputs();
      up(i, k) += h;
      um(i, k) -= h;
      const double g = (cost(up) - cost(um)) / (2.0 * h);
      const double u = c.planned_inputs()(i, k);
      double violation = std::abs(g);
      if (u <= c.input_lower_bound()(i) + 1e-9) violation = std::max(-g, 0.0);
      if (u >= c.input_upper_bound()(i) - 1e-9) violation = std::max(g, 0.0);
      worst = std::max(worst, violation);
    }
  }
  return worst;
}

// 20 random problems far from a hover reference at the origin (positions within
// +-3 m, velocities +-2 m/s, roll and pitch +-0.3 rad), the shipped weights and vehicle, at most
// 100 SQP iterations, on both QP paths. Every one must converge (status ok, full step below
// 1e-11): the Gauss-Newton Hessian alone stalled on 11 of them (steps about 1e-6, reported as
// iteration_limit), the tilt curvature restores the contraction. The result must
// be a KKT point by finite differences of the reduced cost, and its first inputs IPOPT's to
// 2e-10 (IPOPT with the exact Hessian, solved once per problem). About 4 s.
TEST(NonlinearMpcVsIpopt, ConvergedSqpConvergesOnTwentyFarProblems) {
  const VehicleParams v = nmpc_test::test_vehicle();
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  int max_iterations = 0;
  double worst_u0 = 0.0, worst_gradient = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    NonlinearMpc::State x0 = NonlinearMpc::State::Zero();
    x0.segment<3>(0) = 3.0 * Vec3(ud(rng), ud(rng), ud(rng));
    x0.segment<3>(3) = 2.0 * Vec3(ud(rng), ud(rng), ud(rng));
    x0(6) = 0.3 * ud(rng);
    x0(7) = 0.3 * ud(rng);
    Eigen::Vector3d ipopt_u0 = Eigen::Vector3d::Zero();
    for (const QpMethod method : {QpMethod::kCondensed, QpMethod::kRiccati}) {
      NonlinearMpcSettings s;
      s.sqp_converge = true;
      s.sqp_iterations = 100;
      // The iteration converges linearly (Gauss-Newton plus the tilt curvature), so an iterate
      // whose step fell below the default 1e-10 can still be a few 1e-10 from the optimum
      // (3.8e-10 measured in the clang sanitizer build): stop at 1e-11 for the 2e-10
      // comparison. (1e-12 is not reached within 100 iterations on trial 10 in that build.)
      s.sqp_step_tolerance = 1e-11;
      s.qp_method = method;
      NonlinearMpc c(v, s);
      const ReferenceHorizon ref =
          nmpc_test::hover_reference(s.horizon_steps, s.dt_s, Vec3::Zero());
      ControllerInput in;
      in.reference = &ref;
      in.state = nmpc_test::state_from_model(x0, 0.0);
      const ControllerOutput out = c.feedback(in);
      const std::string where =
          "trial " + std::to_string(trial) + " " + std::string(to_string(method));
      ASSERT_EQ(out.status, ControllerStatus::kOk) << where;
      ASSERT_LT(c.last_step_norm(), s.sqp_step_tolerance) << where;
      ASSERT_LE(c.last_sqp_iterations(), 100) << where;
      max_iterations = std::max(max_iterations, c.last_sqp_iterations());
      // Rounding of the differences ~1e-7; an iterate whose step is still 1e-6 (where the
      // Gauss-Newton iteration stalled) shows 1e-5 to 1e-3 here (measured after 12 iterations).
      const double grad = projected_gradient_by_differences(c);
      EXPECT_LT(grad, 1e-6) << where;
      worst_gradient = std::max(worst_gradient, grad);
      if (method == QpMethod::kCondensed) {
        Ipopt::SmartPtr<ShootingNlp> nlp = new ShootingNlp(c);
        Ipopt::SmartPtr<Ipopt::IpoptApplication> app = tight_ipopt();
        ASSERT_FALSE(Ipopt::IsNull(app));
        const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
        ASSERT_TRUE(st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level)
            << where << " ipopt status " << st;
        ipopt_u0 = nlp->sol_.segment<kNu>(nlp->ui(0));
      }
      const double du0 = (ipopt_u0 - c.planned_inputs().col(0)).cwiseAbs().maxCoeff();
      EXPECT_LT(du0, 2e-10) << where;
      worst_u0 = std::max(worst_u0, du0);
    }
  }
  ::testing::Test::RecordProperty("max_sqp_iterations", max_iterations);
  auto sci = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  ::testing::Test::RecordProperty("max_u0_difference_to_ipopt", sci(worst_u0));
  ::testing::Test::RecordProperty("max_projected_gradient", sci(worst_gradient));
}

TEST(NonlinearMpcVsIpopt, ConvergedSqpOnRiccatiPathEqualsIpopt) {
  compare_with_ipopt(IntegratorType::kRk4, 6, 11, QpMethod::kRiccati);
}

// N = 80 over the same 2 s on both QP paths (3 trials each).
TEST(NonlinearMpcVsIpopt, LongHorizonBothPaths) {
  compare_with_ipopt(IntegratorType::kRk4, 3, 13, QpMethod::kCondensed, 80);
  compare_with_ipopt(IntegratorType::kRk4, 3, 13, QpMethod::kRiccati, 80);
}

TEST(NonlinearMpcVsIpopt, ConvergedSqpEqualsIpoptWithGaussLegendre) {
  compare_with_ipopt(IntegratorType::kGaussLegendre4, 3, 12);
}

}  // namespace
}  // namespace mavmpc
