// The condensed LMPC solution against IPOPT on the same problem in its sparse, uncondensed form:
// states and inputs as variables, the dynamics (eq. 8) as equality constraints, input boxes as
// variable bounds.

#include <gtest/gtest.h>

#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <random>
#include <vector>

#include "mavmpc/control/lmpc.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

struct Triplet {
  Index row, col;
  double value;
};

// min 1/2 z'Hz z + c'z  s.t.  J z = b,  lo <= z <= hi, with z = (u_0..u_N-1, x_1..x_N).
class UncondensedMpc : public Ipopt::TNLP {
 public:
  UncondensedMpc(const LinearMpc& c, const Vec3& force) {
    const int n = c.horizon_steps();
    const int nu = 3, nx = 8;
    nz_ = nu * n + nx * n;
    nc_ = nx * n;
    auto ui = [&](int k) { return nu * k; };
    auto xi = [&](int k) { return nu * n + nx * (k - 1); };  // k = 1..N
    Eigen::MatrixXd hz = Eigen::MatrixXd::Zero(nz_, nz_);
    c_ = Eigen::VectorXd::Zero(nz_);
    const auto& q = c.state_weight();
    const auto& r = c.input_weight();
    const auto& rd = c.input_rate_weight();
    for (int k = 0; k < n; ++k) {
      hz.block(ui(k), ui(k), nu, nu) += 2.0 * r + 2.0 * rd;
      c_.segment(ui(k), nu) -= 2.0 * r * c.input_reference().col(k);
      if (k + 1 < n) {
        hz.block(ui(k), ui(k), nu, nu) += 2.0 * rd;
        hz.block(ui(k), ui(k + 1), nu, nu) -= 2.0 * rd;
        hz.block(ui(k + 1), ui(k), nu, nu) -= 2.0 * rd;
      }
    }
    c_.segment(ui(0), nu) -= 2.0 * rd * c.previous_input();
    for (int k = 1; k <= n; ++k) {
      const HoverStateMatrix w = k < n ? q : c.terminal_weight();
      hz.block(xi(k), xi(k), nx, nx) += 2.0 * w;
      c_.segment(xi(k), nx) -= 2.0 * w * c.state_reference().col(k);
    }
    // Dynamics x_{k+1} - A x_k - B u_k = B_d F (+ A x_0 for k = 0).
    Eigen::MatrixXd jz = Eigen::MatrixXd::Zero(nc_, nz_);
    b_ = Eigen::VectorXd::Zero(nc_);
    const HoverModel& m = c.model();
    for (int k = 0; k < n; ++k) {
      jz.block(nx * k, xi(k + 1), nx, nx) = HoverStateMatrix::Identity();
      if (k > 0) jz.block(nx * k, xi(k), nx, nx) = -m.a;
      jz.block(nx * k, ui(k), nx, nu) = -m.b;
      b_.segment(nx * k, nx) = m.b_d * force;
    }
    b_.segment(0, nx) += m.a * c.initial_state();
    for (Index j = 0; j < nz_; ++j)
      for (Index i = j; i < nz_; ++i)
        if (hz(i, j) != 0.0) h_.push_back({i, j, hz(i, j)});
    for (Index i = 0; i < nc_; ++i)
      for (Index j = 0; j < nz_; ++j)
        if (jz(i, j) != 0.0) j_.push_back({i, j, jz(i, j)});
    hz_ = hz;
    jz_ = jz;
    lo_ = Eigen::VectorXd::Constant(nz_, -1e19);
    hi_ = Eigen::VectorXd::Constant(nz_, 1e19);
    lo_.head(nu * n) = c.input_lower_bounds();
    hi_.head(nu * n) = c.input_upper_bounds();
    sol_ = Eigen::VectorXd::Zero(nz_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nz_;
    m = nc_;
    nnz_jac_g = static_cast<Index>(j_.size());
    nnz_h_lag = static_cast<Index>(h_.size());
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lo_[i];
      x_u[i] = hi_[i];
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = b_[i];
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    obj = 0.5 * z.dot(hz_ * z) + c_.dot(z);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = hz_ * z + c_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    Eigen::Map<Eigen::VectorXd>(g, m) = jz_ * z;
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index nele, Index* irow, Index* jcol,
                  Number* values) override {
    for (Index k = 0; k < nele; ++k) {
      if (values == nullptr) {
        irow[k] = j_[k].row;
        jcol[k] = j_[k].col;
      } else {
        values[k] = j_[k].value;
      }
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index nele,
              Index* irow, Index* jcol, Number* values) override {
    for (Index k = 0; k < nele; ++k) {
      if (values == nullptr) {
        irow[k] = h_[k].row;
        jcol[k] = h_[k].col;
      } else {
        values[k] = obj_factor * h_[k].value;  // constraints are linear
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    sol_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  Eigen::VectorXd sol_;

 private:
  Index nz_ = 0, nc_ = 0;
  Eigen::MatrixXd hz_, jz_;
  Eigen::VectorXd c_, b_, lo_, hi_;
  std::vector<Triplet> h_, j_;
};

// horizon 0: the default N = 20 with every fourth instance at N = 12; else that N over 2 s.
void compare_with_ipopt(QpMethod method, int horizon, int instances) {
  const VehicleParams v = lmpc_test::test_vehicle();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  int instances_with_active_bounds = 0;
  const int kInstances = instances;
  for (int trial = 0; trial < kInstances; ++trial) {
    LinearMpcSettings s;
    s.qp_method = method;
    if (trial % 3 == 1) s.r_delta_command = Vec3(2.0, 2.0, 0.05);
    if (horizon > 0) {
      s.horizon_steps = horizon;
      s.dt_s = 2.0 / horizon;
    } else if (trial % 4 == 3) {
      s.horizon_steps = 12;
      s.dt_s = 0.15;
    }
    LinearMpc c(v, s);
    ASSERT_EQ(c.qp_method(), method);
    const double spread = trial % 2 == 0 ? 10.0 : 2.0;
    ReferenceHorizon ref(s.horizon_steps, s.dt_s);
    const Vec3 p0(spread * ud(rng), spread * ud(rng), spread * ud(rng));
    const Vec3 vel(ud(rng), ud(rng), 0.5 * ud(rng));
    for (int k = 0; k <= s.horizon_steps; ++k) {
      auto& pt = ref.points[k];
      pt.position_m = p0 + vel * (k * s.dt_s);
      pt.velocity_mps = vel;
      pt.acceleration_mps2 = Vec3(3.0 * ud(rng), 3.0 * ud(rng), 2.0 * ud(rng));
      pt.yaw_rad = ud(rng);
    }
    HoverStateVector x0;
    x0 << 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), ud(rng), 0.3 * ud(rng),
        0.3 * ud(rng);
    const Vec3 force(8.0 * ud(rng), 8.0 * ud(rng), 8.0 * ud(rng));
    const double yaw = 3.0 * ud(rng);
    ControllerInput in;
    in.reference = &ref;
    in.external_force_n = force;
    in.state = lmpc_test::state_from_hover(x0, yaw, 0.0);
    // Two ticks so the second has a previous input for the rate weight.
    c.update(in);
    in.state.time_s = 0.01;
    const ControllerOutput out = c.update(in);
    ASSERT_EQ(out.status, ControllerStatus::kOk) << trial;
    if (c.qp_info().active_bounds > 0) ++instances_with_active_bounds;

    Ipopt::SmartPtr<UncondensedMpc> nlp = new UncondensedMpc(c, force);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-12);
    app->Options()->SetNumericValue("bound_relax_factor", 0.0);
    app->Options()->SetStringValue("hessian_constant", "yes");
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    app->Options()->SetIntegerValue("max_iter", 1000);
    ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
    ASSERT_TRUE(st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level)
        << "trial " << trial << " ipopt status " << st;
    const int nv = 3 * s.horizon_steps;
    const double diff = (nlp->sol_.head(nv) - c.planned_inputs()).cwiseAbs().maxCoeff();
    EXPECT_LT(diff, 1e-6) << "trial " << trial;
  }
  // The comparison must exercise the constraints, not only the unconstrained solve.
  EXPECT_GE(instances_with_active_bounds, kInstances / 2);
}

TEST(LinearMpcVsIpopt, CondensedSolutionEqualsTheUncondensedOne) {
  compare_with_ipopt(QpMethod::kCondensed, 0, 24);
}
TEST(LinearMpcVsIpopt, RiccatiSolutionEqualsTheUncondensedOne) {
  compare_with_ipopt(QpMethod::kRiccati, 0, 24);
}
// N = 80 over the same 2 s: both paths (6 instances each, about 20 s in all, mostly IPOPT).
TEST(LinearMpcVsIpopt, LongHorizonBothPaths) {
  compare_with_ipopt(QpMethod::kCondensed, 80, 6);
  compare_with_ipopt(QpMethod::kRiccati, 80, 6);
}

}  // namespace
}  // namespace mavmpc
