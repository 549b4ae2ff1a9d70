#include "mavmpc/mavlink/messages.hpp"

#include <cstring>
#include <type_traits>

namespace mavmpc::mavlink {
namespace {

// MAVLink is little-endian on the wire; so is every host this builds for.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "MAVLink fields are little-endian");

// Little-endian field writer and reader over a payload buffer, in wire order.
class Writer {
 public:
  explicit Writer(std::uint8_t* out) : out_(out) {}
  template <typename T>
  void operator()(const T& value) {
    static_assert(std::is_trivially_copyable<T>::value, "plain field");
    std::memcpy(out_ + n_, &value, sizeof(T));  // arrays too: their elements are contiguous
    n_ += sizeof(T);
  }
  std::size_t size() const { return n_; }

 private:
  std::uint8_t* out_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(const Frame& f) : in_(f.payload.data()) {}
  template <typename T>
  void operator()(T& value) {
    std::memcpy(&value, in_ + n_, sizeof(T));
    n_ += sizeof(T);
  }

 private:
  const std::uint8_t* in_;
  std::size_t n_ = 0;
};

// Each message's fields, in wire order, once: the same list writes (Io = Writer, M const) and
// reads (Io = Reader). The order is common.xml's wire order (see messages.hpp).
#define MAVMPC_MESSAGE_FIELDS(Type)  \
  template <typename Io, typename M> \
  std::enable_if_t<std::is_same_v<std::remove_const_t<M>, Type>> fields(Io& io, M& m)

MAVMPC_MESSAGE_FIELDS(Heartbeat) {
  io(m.custom_mode);
  io(m.type);
  io(m.autopilot);
  io(m.base_mode);
  io(m.system_status);
  io(m.mavlink_version);
}

MAVMPC_MESSAGE_FIELDS(AttitudeQuaternion) {
  io(m.time_boot_ms);
  io(m.q1);
  io(m.q2);
  io(m.q3);
  io(m.q4);
  io(m.rollspeed);
  io(m.pitchspeed);
  io(m.yawspeed);
  io(m.repr_offset_q);
}

MAVMPC_MESSAGE_FIELDS(LocalPositionNed) {
  io(m.time_boot_ms);
  io(m.x);
  io(m.y);
  io(m.z);
  io(m.vx);
  io(m.vy);
  io(m.vz);
}

MAVMPC_MESSAGE_FIELDS(CommandLong) {
  io(m.param);
  io(m.command);
  io(m.target_system);
  io(m.target_component);
  io(m.confirmation);
}

MAVMPC_MESSAGE_FIELDS(CommandAck) {
  io(m.command);
  io(m.result);
  io(m.progress);
  io(m.result_param2);
  io(m.target_system);
  io(m.target_component);
}

MAVMPC_MESSAGE_FIELDS(SetAttitudeTarget) {
  io(m.time_boot_ms);
  io(m.q);
  io(m.body_roll_rate);
  io(m.body_pitch_rate);
  io(m.body_yaw_rate);
  io(m.thrust);
  io(m.target_system);
  io(m.target_component);
  io(m.type_mask);
  io(m.thrust_body);
}

MAVMPC_MESSAGE_FIELDS(Timesync) {
  io(m.tc1);
  io(m.ts1);
  io(m.target_system);
  io(m.target_component);
}

MAVMPC_MESSAGE_FIELDS(Statustext) {
  io(m.severity);
  io(m.text);
  io(m.id);
  io(m.chunk_seq);
}

MAVMPC_MESSAGE_FIELDS(Odometry) {
  io(m.time_usec);
  io(m.x);
  io(m.y);
  io(m.z);
  io(m.q);
  io(m.vx);
  io(m.vy);
  io(m.vz);
  io(m.rollspeed);
  io(m.pitchspeed);
  io(m.yawspeed);
  io(m.pose_covariance);
  io(m.velocity_covariance);
  io(m.frame_id);
  io(m.child_frame_id);
  io(m.reset_counter);
  io(m.estimator_type);
  io(m.quality);
}

MAVMPC_MESSAGE_FIELDS(AttitudeTarget) {
  io(m.time_boot_ms);
  io(m.q);
  io(m.body_roll_rate);
  io(m.body_pitch_rate);
  io(m.body_yaw_rate);
  io(m.thrust);
  io(m.type_mask);
}

MAVMPC_MESSAGE_FIELDS(SetPositionTargetLocalNed) {
  io(m.time_boot_ms);
  io(m.x);
  io(m.y);
  io(m.z);
  io(m.vx);
  io(m.vy);
  io(m.vz);
  io(m.afx);
  io(m.afy);
  io(m.afz);
  io(m.yaw);
  io(m.yaw_rate);
  io(m.type_mask);
  io(m.target_system);
  io(m.target_component);
  io(m.coordinate_frame);
}

MAVMPC_MESSAGE_FIELDS(ParamRequestRead) {
  io(m.param_index);
  io(m.target_system);
  io(m.target_component);
  io(m.param_id);
}

MAVMPC_MESSAGE_FIELDS(ParamValue) {
  io(m.param_value);
  io(m.param_count);
  io(m.param_index);
  io(m.param_id);
  io(m.param_type);
}

MAVMPC_MESSAGE_FIELDS(ExtendedSysState) {
  io(m.vtol_state);
  io(m.landed_state);
}

}  // namespace

#define MAVMPC_MESSAGE_CODEC(Type)                       \
  std::size_t encode(const Type& m, std::uint8_t* out) { \
    Writer w(out);                                       \
    fields(w, m);                                        \
    return w.size();                                     \
  }                                                      \
  void decode(const Frame& f, Type* m) {                 \
    Reader r(f);                                         \
    fields(r, *m);                                       \
  }

MAVMPC_MESSAGE_CODEC(Heartbeat)
MAVMPC_MESSAGE_CODEC(AttitudeQuaternion)
MAVMPC_MESSAGE_CODEC(LocalPositionNed)
MAVMPC_MESSAGE_CODEC(CommandLong)
MAVMPC_MESSAGE_CODEC(CommandAck)
MAVMPC_MESSAGE_CODEC(SetAttitudeTarget)
MAVMPC_MESSAGE_CODEC(Timesync)
MAVMPC_MESSAGE_CODEC(Statustext)
MAVMPC_MESSAGE_CODEC(Odometry)
MAVMPC_MESSAGE_CODEC(AttitudeTarget)
MAVMPC_MESSAGE_CODEC(SetPositionTargetLocalNed)
MAVMPC_MESSAGE_CODEC(ParamRequestRead)
MAVMPC_MESSAGE_CODEC(ParamValue)
MAVMPC_MESSAGE_CODEC(ExtendedSysState)

}  // namespace mavmpc::mavlink
