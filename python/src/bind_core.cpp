// Basic types: state, command, reference points and horizons, trajectories.

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <thread>

#include "bindings.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/trajectory/reference.hpp"
#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc::python {
namespace {

// Quaternion (w, x, y, z) from numpy; a unit quaternion is required, as is_finite(state) does.
Quat quaternion_from_wxyz(const Eigen::Vector4d& q) {
  if (!q.allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
    throw ConfigError("attitude_wxyz: must be a finite unit quaternion (w, x, y, z), |q| = " +
                      format_number(q.norm()));
  }
  return Quat(q(0), q(1), q(2), q(3));
}

Eigen::Vector4d wxyz(const Quat& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

using StateArray = Eigen::Matrix<double, 13, 1>;

StateArray to_array(const VehicleState& s) {
  StateArray x;
  x << s.position_m, s.velocity_mps, wxyz(s.attitude), s.body_rate_radps;
  return x;
}

VehicleState from_array(const StateArray& x, double time_s) {
  VehicleState s;
  s.time_s = time_s;
  s.position_m = x.segment<3>(0);
  s.velocity_mps = x.segment<3>(3);
  s.attitude = quaternion_from_wxyz(x.segment<4>(6));
  s.body_rate_radps = x.segment<3>(10);
  return s;
}

// (N+1, 3) copy of one vector member of every point.
template <class Get>
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> stack3(const ReferenceHorizon& h,
                                                                 Get get) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(h.points.size(), 3);
  for (std::size_t k = 0; k < h.points.size(); ++k) out.row(k) = get(h.points[k]).transpose();
  return out;
}

void require_rows(const char* what, py::ssize_t rows, std::size_t points) {
  if (static_cast<std::size_t>(rows) != points) {
    throw ConfigError(std::string("ReferenceHorizon: '") + what + "' has " + std::to_string(rows) +
                      " rows: must have one per point (" + std::to_string(points) + ")");
  }
}

}  // namespace

void run_interruptibly(const std::function<void()>& work, std::atomic<bool>* stop) {
  std::exception_ptr failure;
  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    finished.set_value();
  });
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release release;
      if (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop->store(true);
      py::gil_scoped_release release;
      done.wait();
      break;
    }
  }
  worker.join();
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
}

void bind_core(py::module_& m) {
  py::class_<VehicleState>(
      m, "VehicleState",
      "Rigid-body state: as the plant knows it or as odometry reports it.\n"
      "position_m, velocity_mps: world frame (z up) [m], [m/s]; "
      "attitude_wxyz: R_IB (body to world) as a unit quaternion (w, x, y, z); "
      "body_rate_radps: body frame [rad/s]; time_s: time stamp [s].\n"
      "The vector fields read as read-only numpy views of the object (no copy); assign a "
      "whole vector to change one.")
      .def(py::init<>(), "At rest at the origin, level, time 0.")
      .def(py::init(
               [](const Vec3& p, const Vec3& v, const Eigen::Vector4d& q, const Vec3& w, double t) {
                 VehicleState s;
                 s.position_m = p;
                 s.velocity_mps = v;
                 s.attitude = quaternion_from_wxyz(q);
                 s.body_rate_radps = w;
                 s.time_s = t;
                 return s;
               }),
           py::arg("position_m"), py::arg("velocity_mps") = Vec3::Zero(),
           py::arg("attitude_wxyz") = Eigen::Vector4d(1, 0, 0, 0),
           py::arg("body_rate_radps") = Vec3::Zero(), py::arg("time_s") = 0.0)
      .def_readwrite("time_s", &VehicleState::time_s, "time stamp [s]")
      .def_readwrite("position_m", &VehicleState::position_m, "p, world frame [m], shape (3,)")
      .def_readwrite("velocity_mps", &VehicleState::velocity_mps,
                     "v, world frame [m/s], shape (3,)")
      .def_readwrite("body_rate_radps", &VehicleState::body_rate_radps,
                     "omega, body frame [rad/s], shape (3,)")
      .def_property(
          "attitude_wxyz", [](const VehicleState& s) { return wxyz(s.attitude); },
          [](VehicleState& s, const Eigen::Vector4d& q) { s.attitude = quaternion_from_wxyz(q); },
          "R_IB (body to world) as a unit quaternion (w, x, y, z), shape (4,) (a copy)")
      .def_property(
          "euler_rad",
          [](const VehicleState& s) {
            const EulerAngles e = euler_from_quaternion(s.attitude);
            return Vec3(e.roll_rad, e.pitch_rad, e.yaw_rad);
          },
          [](VehicleState& s, const Vec3& e) {
            s.attitude = quaternion_from_euler({e(0), e(1), e(2)});
          },
          "(roll, pitch, yaw) [rad], ZYX: R = Rz(yaw) Ry(pitch) Rx(roll), shape (3,) (a copy)")
      .def_property_readonly(
          "rotation_matrix",
          [](const VehicleState& s) { return Mat3(s.attitude.toRotationMatrix()); },
          "R_IB (body to world), shape (3, 3): world = R @ body")
      .def("to_array", &to_array,
           "State as one vector, shape (13,): position_m (0:3, world), velocity_mps (3:6, world), "
           "attitude_wxyz (6:10, R_IB), body_rate_radps (10:13, body).")
      .def_static("from_array", &from_array, py::arg("x"), py::arg("time_s") = 0.0,
                  "Inverse of to_array(); the quaternion must have unit norm.")
      .def(
          "is_finite", [](const VehicleState& s) { return is_finite(s); },
          "Every coefficient finite and the quaternion of unit norm.")
      .def("__repr__", [](const VehicleState& s) {
        const EulerAngles e = euler_from_quaternion(s.attitude);
        return "VehicleState(t=" + format_number(s.time_s) + " s, p=[" +
               format_number(s.position_m.x()) + ", " + format_number(s.position_m.y()) + ", " +
               format_number(s.position_m.z()) + "] m, rpy=[" + format_number(e.roll_rad) + ", " +
               format_number(e.pitch_rad) + ", " + format_number(e.yaw_rad) + "] rad)";
      });

  py::class_<AttitudeCommand>(m, "AttitudeCommand",
                              "What the outer loop sends to the vehicle's attitude controller "
                              "(eq. 5): roll and pitch [rad], yaw rate [rad/s], collective thrust "
                              "[N] (not mass-normalised).")
      .def(py::init([](double r, double p, double y, double t) {
             return AttitudeCommand{r, p, y, t};
           }),
           py::arg("roll_rad") = 0.0, py::arg("pitch_rad") = 0.0, py::arg("yaw_rate_radps") = 0.0,
           py::arg("thrust_n") = 0.0)
      .def_readwrite("roll_rad", &AttitudeCommand::roll_rad, "commanded roll phi_cmd [rad]")
      .def_readwrite("pitch_rad", &AttitudeCommand::pitch_rad, "commanded pitch theta_cmd [rad]")
      .def_readwrite("yaw_rate_radps", &AttitudeCommand::yaw_rate_radps,
                     "commanded heading rate [rad/s]")
      .def_readwrite("thrust_n", &AttitudeCommand::thrust_n, "collective thrust [N]")
      .def(
          "to_array",
          [](const AttitudeCommand& c) {
            return Eigen::Vector4d(c.roll_rad, c.pitch_rad, c.yaw_rate_radps, c.thrust_n);
          },
          "(roll_rad, pitch_rad, yaw_rate_radps, thrust_n), shape (4,)")
      .def_static(
          "from_array",
          [](const Eigen::Vector4d& u) {
            return AttitudeCommand{u(0), u(1), u(2), u(3)};
          },
          py::arg("u"), "Inverse of to_array().")
      .def("__repr__", [](const AttitudeCommand& c) {
        return "AttitudeCommand(roll_rad=" + format_number(c.roll_rad) +
               ", pitch_rad=" + format_number(c.pitch_rad) +
               ", yaw_rate_radps=" + format_number(c.yaw_rate_radps) +
               ", thrust_n=" + format_number(c.thrust_n) + ")";
      });

  py::class_<ReferencePoint>(m, "ReferencePoint",
                             "The desired flat output and its derivatives at one instant, world "
                             "frame: position [m], velocity [m/s], acceleration [m/s^2], yaw "
                             "[rad] (wrapped to (-pi, pi]), yaw rate [rad/s].")
      .def(py::init([](const Vec3& p, const Vec3& v, const Vec3& a, double yaw, double yaw_rate,
                       double t) {
             ReferencePoint r;
             r.position_m = p;
             r.velocity_mps = v;
             r.acceleration_mps2 = a;
             r.yaw_rad = yaw;
             r.yaw_rate_radps = yaw_rate;
             r.time_s = t;
             return r;
           }),
           py::arg("position_m") = Vec3::Zero(), py::arg("velocity_mps") = Vec3::Zero(),
           py::arg("acceleration_mps2") = Vec3::Zero(), py::arg("yaw_rad") = 0.0,
           py::arg("yaw_rate_radps") = 0.0, py::arg("time_s") = 0.0)
      .def_readwrite("time_s", &ReferencePoint::time_s, "[s]")
      .def_readwrite("position_m", &ReferencePoint::position_m, "world frame [m], shape (3,)")
      .def_readwrite("velocity_mps", &ReferencePoint::velocity_mps, "world frame [m/s]")
      .def_readwrite("acceleration_mps2", &ReferencePoint::acceleration_mps2, "world frame [m/s^2]")
      .def_readwrite("yaw_rad", &ReferencePoint::yaw_rad, "[rad]")
      .def_readwrite("yaw_rate_radps", &ReferencePoint::yaw_rate_radps, "[rad/s]");

  py::class_<ReferenceHorizon>(m, "ReferenceHorizon",
                               "The reference over a prediction horizon: point k is the "
                               "reference at t0 + k dt_s, k = 0..steps (steps + 1 points). Fill "
                               "it in place with Trajectory.sample_horizon() or fill().")
      .def(py::init<int, double>(), py::arg("steps"), py::arg("dt_s"),
           "steps + 1 points at the origin, dt_s [s] apart.")
      .def_readwrite("dt_s", &ReferenceHorizon::dt_s, "step between points [s]")
      .def_property_readonly("steps", &ReferenceHorizon::steps, "N (the horizon has N + 1 points)")
      .def("__len__", [](const ReferenceHorizon& h) { return h.points.size(); })
      .def(
          "__getitem__",
          [](ReferenceHorizon& h, py::ssize_t k) -> ReferencePoint& {
            const auto n = static_cast<py::ssize_t>(h.points.size());
            if (k < 0) k += n;
            if (k < 0 || k >= n) throw py::index_error("ReferenceHorizon index out of range");
            return h.points[static_cast<std::size_t>(k)];
          },
          py::return_value_policy::reference_internal, "Point k (a reference into the horizon).")
      .def(
          "fill",
          [](ReferenceHorizon& h, const ReferencePoint& p) {
            for (ReferencePoint& q : h.points) q = p;
          },
          py::arg("point"), "Every point = `point` (a set point held over the horizon).")
      .def_property_readonly(
          "position_m",
          [](const ReferenceHorizon& h) {
            return stack3(h, [](const ReferencePoint& p) { return p.position_m; });
          },
          "positions, world frame [m], shape (steps + 1, 3) (a copy)")
      .def_property_readonly(
          "velocity_mps",
          [](const ReferenceHorizon& h) {
            return stack3(h, [](const ReferencePoint& p) { return p.velocity_mps; });
          },
          "velocities, world frame [m/s], shape (steps + 1, 3) (a copy)")
      .def_property_readonly(
          "acceleration_mps2",
          [](const ReferenceHorizon& h) {
            return stack3(h, [](const ReferencePoint& p) { return p.acceleration_mps2; });
          },
          "accelerations, world frame [m/s^2], shape (steps + 1, 3) (a copy)")
      .def_property_readonly(
          "yaw_rad",
          [](const ReferenceHorizon& h) {
            Eigen::VectorXd y(h.points.size());
            for (std::size_t k = 0; k < h.points.size(); ++k) y(k) = h.points[k].yaw_rad;
            return y;
          },
          "yaw [rad], shape (steps + 1,) (a copy)")
      .def(
          "set_arrays",
          [](ReferenceHorizon& h, const Eigen::MatrixX3d& p, std::optional<Eigen::MatrixX3d> v,
             std::optional<Eigen::MatrixX3d> a, std::optional<Eigen::VectorXd> yaw,
             std::optional<Eigen::VectorXd> yaw_rate, double t0) {
            const std::size_t n = h.points.size();
            require_rows("position_m", p.rows(), n);
            if (v) require_rows("velocity_mps", v->rows(), n);
            if (a) require_rows("acceleration_mps2", a->rows(), n);
            if (yaw) require_rows("yaw_rad", yaw->rows(), n);
            if (yaw_rate) require_rows("yaw_rate_radps", yaw_rate->rows(), n);
            for (std::size_t k = 0; k < n; ++k) {
              ReferencePoint& r = h.points[k];
              r.time_s = t0 + static_cast<double>(k) * h.dt_s;
              r.position_m = p.row(k).transpose();
              r.velocity_mps = v ? Vec3(v->row(k).transpose()) : Vec3::Zero();
              r.acceleration_mps2 = a ? Vec3(a->row(k).transpose()) : Vec3::Zero();
              r.yaw_rad = yaw ? wrap_angle((*yaw)(k)) : 0.0;
              r.yaw_rate_radps = yaw_rate ? (*yaw_rate)(k) : 0.0;
            }
          },
          py::arg("position_m"), py::arg("velocity_mps") = py::none(),
          py::arg("acceleration_mps2") = py::none(), py::arg("yaw_rad") = py::none(),
          py::arg("yaw_rate_radps") = py::none(), py::arg("t0_s") = 0.0,
          "Sets every point from arrays with one row per point (world frame; missing ones zero); "
          "point k gets time t0_s + k dt_s.");

  py::class_<Trajectory, std::shared_ptr<Trajectory>>(
      m, "Trajectory",
      "A reference that can be sampled at any time (world frame). After its end the last "
      "position and yaw are held with zero velocity, acceleration and yaw rate.")
      .def("sample", &Trajectory::sample, py::arg("t_s"), "The reference at time t [s].")
      .def("sample_horizon", &Trajectory::sample_horizon, py::arg("t0_s"), py::arg("horizon"),
           "Fills horizon[k] = sample(t0 + k horizon.dt_s) in place (no allocation).")
      .def_property_readonly("duration_s", &Trajectory::duration_s,
                             "time after which the reference holds still [s] (inf: endless)");

  m.def(
      "quaternion_from_euler",
      [](double roll, double pitch, double yaw) {
        return wxyz(quaternion_from_euler({roll, pitch, yaw}));
      },
      py::arg("roll_rad"), py::arg("pitch_rad"), py::arg("yaw_rad"),
      "(w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll).");
  m.def(
      "euler_from_quaternion",
      [](const Eigen::Vector4d& q) {
        const EulerAngles e = euler_from_quaternion(quaternion_from_wxyz(q));
        return Vec3(e.roll_rad, e.pitch_rad, e.yaw_rad);
      },
      py::arg("wxyz"), "(roll, pitch, yaw) [rad] of a unit quaternion (w, x, y, z), ZYX.");
  m.attr("GRAVITY_MPS2") = kGravity;
}

}  // namespace mavmpc::python
