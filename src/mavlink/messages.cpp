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
  void put(T value) {
    static_assert(std::is_trivially_copyable<T>::value, "plain field");
    std::memcpy(out_ + n_, &value, sizeof(T));
    n_ += sizeof(T);
  }
  template <typename T, std::size_t N>
  void put(const std::array<T, N>& values) {
    for (const T& v : values) put(v);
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
  void get(T* value) {
    std::memcpy(value, in_ + n_, sizeof(T));
    n_ += sizeof(T);
  }
  template <typename T, std::size_t N>
  void get(std::array<T, N>* values) {
    for (T& v : *values) get(&v);
  }

 private:
  const std::uint8_t* in_;
  std::size_t n_ = 0;
};

}  // namespace

// Field order below is the wire order of common.xml (see messages.hpp).

std::size_t encode(const Heartbeat& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.custom_mode);
  w.put(m.type);
  w.put(m.autopilot);
  w.put(m.base_mode);
  w.put(m.system_status);
  w.put(m.mavlink_version);
  return w.size();
}
void decode(const Frame& f, Heartbeat* m) {
  Reader r(f);
  r.get(&m->custom_mode);
  r.get(&m->type);
  r.get(&m->autopilot);
  r.get(&m->base_mode);
  r.get(&m->system_status);
  r.get(&m->mavlink_version);
}

std::size_t encode(const AttitudeQuaternion& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.time_boot_ms);
  w.put(m.q1);
  w.put(m.q2);
  w.put(m.q3);
  w.put(m.q4);
  w.put(m.rollspeed);
  w.put(m.pitchspeed);
  w.put(m.yawspeed);
  w.put(m.repr_offset_q);
  return w.size();
}
void decode(const Frame& f, AttitudeQuaternion* m) {
  Reader r(f);
  r.get(&m->time_boot_ms);
  r.get(&m->q1);
  r.get(&m->q2);
  r.get(&m->q3);
  r.get(&m->q4);
  r.get(&m->rollspeed);
  r.get(&m->pitchspeed);
  r.get(&m->yawspeed);
  r.get(&m->repr_offset_q);
}

std::size_t encode(const LocalPositionNed& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.time_boot_ms);
  w.put(m.x);
  w.put(m.y);
  w.put(m.z);
  w.put(m.vx);
  w.put(m.vy);
  w.put(m.vz);
  return w.size();
}
void decode(const Frame& f, LocalPositionNed* m) {
  Reader r(f);
  r.get(&m->time_boot_ms);
  r.get(&m->x);
  r.get(&m->y);
  r.get(&m->z);
  r.get(&m->vx);
  r.get(&m->vy);
  r.get(&m->vz);
}

std::size_t encode(const CommandLong& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.param);
  w.put(m.command);
  w.put(m.target_system);
  w.put(m.target_component);
  w.put(m.confirmation);
  return w.size();
}
void decode(const Frame& f, CommandLong* m) {
  Reader r(f);
  r.get(&m->param);
  r.get(&m->command);
  r.get(&m->target_system);
  r.get(&m->target_component);
  r.get(&m->confirmation);
}

std::size_t encode(const CommandAck& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.command);
  w.put(m.result);
  w.put(m.progress);
  w.put(m.result_param2);
  w.put(m.target_system);
  w.put(m.target_component);
  return w.size();
}
void decode(const Frame& f, CommandAck* m) {
  Reader r(f);
  r.get(&m->command);
  r.get(&m->result);
  r.get(&m->progress);
  r.get(&m->result_param2);
  r.get(&m->target_system);
  r.get(&m->target_component);
}

std::size_t encode(const SetAttitudeTarget& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.time_boot_ms);
  w.put(m.q);
  w.put(m.body_roll_rate);
  w.put(m.body_pitch_rate);
  w.put(m.body_yaw_rate);
  w.put(m.thrust);
  w.put(m.target_system);
  w.put(m.target_component);
  w.put(m.type_mask);
  w.put(m.thrust_body);
  return w.size();
}
void decode(const Frame& f, SetAttitudeTarget* m) {
  Reader r(f);
  r.get(&m->time_boot_ms);
  r.get(&m->q);
  r.get(&m->body_roll_rate);
  r.get(&m->body_pitch_rate);
  r.get(&m->body_yaw_rate);
  r.get(&m->thrust);
  r.get(&m->target_system);
  r.get(&m->target_component);
  r.get(&m->type_mask);
  r.get(&m->thrust_body);
}

std::size_t encode(const Timesync& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.tc1);
  w.put(m.ts1);
  w.put(m.target_system);
  w.put(m.target_component);
  return w.size();
}
void decode(const Frame& f, Timesync* m) {
  Reader r(f);
  r.get(&m->tc1);
  r.get(&m->ts1);
  r.get(&m->target_system);
  r.get(&m->target_component);
}

std::size_t encode(const Statustext& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.severity);
  w.put(m.text);
  w.put(m.id);
  w.put(m.chunk_seq);
  return w.size();
}
void decode(const Frame& f, Statustext* m) {
  Reader r(f);
  r.get(&m->severity);
  r.get(&m->text);
  r.get(&m->id);
  r.get(&m->chunk_seq);
}

std::size_t encode(const Odometry& m, std::uint8_t* out) {
  Writer w(out);
  w.put(m.time_usec);
  w.put(m.x);
  w.put(m.y);
  w.put(m.z);
  w.put(m.q);
  w.put(m.vx);
  w.put(m.vy);
  w.put(m.vz);
  w.put(m.rollspeed);
  w.put(m.pitchspeed);
  w.put(m.yawspeed);
  w.put(m.pose_covariance);
  w.put(m.velocity_covariance);
  w.put(m.frame_id);
  w.put(m.child_frame_id);
  w.put(m.reset_counter);
  w.put(m.estimator_type);
  w.put(m.quality);
  return w.size();
}
void decode(const Frame& f, Odometry* m) {
  Reader r(f);
  r.get(&m->time_usec);
  r.get(&m->x);
  r.get(&m->y);
  r.get(&m->z);
  r.get(&m->q);
  r.get(&m->vx);
  r.get(&m->vy);
  r.get(&m->vz);
  r.get(&m->rollspeed);
  r.get(&m->pitchspeed);
  r.get(&m->yawspeed);
  r.get(&m->pose_covariance);
  r.get(&m->velocity_covariance);
  r.get(&m->frame_id);
  r.get(&m->child_frame_id);
  r.get(&m->reset_counter);
  r.get(&m->estimator_type);
  r.get(&m->quality);
}

}  // namespace mavmpc::mavlink
