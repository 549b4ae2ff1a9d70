// `mavmpc fly` against `mavmpc sim`'s vehicle in one process, over an in-memory wire instead of
// sockets: the whole flight (heartbeat, streams, arming and the offboard mode, the outer loop,
// the follow check, the end at the duration) on the session's own code, quickly and without a
// port. Real time, as on a vehicle, so the checks leave a margin for a loaded machine.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/simulated_autopilot.hpp"
#include "mavmpc/mavlink/offboard_session.hpp"

namespace mavmpc::mavlink {
namespace {

// One direction of the wire: datagrams in order, a reader that waits for the next one.
class Channel {
 public:
  void push(const std::uint8_t* data, std::size_t length) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      datagrams_.emplace_back(data, data + length);
    }
    ready_.notify_one();
  }
  long pop(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, std::chrono::microseconds(timeout_us),
                         [this] { return !datagrams_.empty(); })) {
      return 0;
    }
    std::vector<std::uint8_t> d = std::move(datagrams_.front());
    datagrams_.pop_front();
    const std::size_t n = std::min(capacity, d.size());
    std::copy(d.begin(), d.begin() + static_cast<long>(n), buffer);
    return static_cast<long>(n);
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::vector<std::uint8_t>> datagrams_;
};

class WireEnd final : public Transport {
 public:
  WireEnd(Channel* out, Channel* in, std::string name) : out_(out), in_(in), name_(name) {}
  bool send(const std::uint8_t* data, std::size_t length) override {
    out_->push(data, length);
    return true;
  }
  long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) override {
    return in_->pop(buffer, capacity, timeout_us);
  }
  std::string describe() const override { return name_; }

 private:
  Channel* out_;
  Channel* in_;
  std::string name_;
};

struct InProcessFlight {
  OffboardReport fly;
  SimulatedAutopilotReport vehicle;
};

InProcessFlight fly_in_process(const Scenario& scenario, const std::string& controller_name) {
  Channel to_vehicle, to_companion;
  MavlinkLink vehicle_link(std::make_unique<WireEnd>(&to_companion, &to_vehicle, "vehicle end"), 1,
                           kCompIdAutopilot1);
  MavlinkLink companion_link(std::make_unique<WireEnd>(&to_vehicle, &to_companion, "companion end"),
                             1, kCompIdOnboardComputer);
  SimulatedAutopilotSettings sim_settings;
  sim_settings.exit_after_silence_s = 1.0;
  std::atomic<bool> stop_vehicle{false};
  InProcessFlight result;
  std::thread vehicle([&] {
    result.vehicle =
        run_simulated_autopilot(scenario, vehicle_link, sim_settings, stop_vehicle, nullptr);
  });
  OffboardSettings settings;
  settings.duration_s = scenario.duration_s;
  settings.arm = true;
  settings.offboard = true;
  std::unique_ptr<Controller> controller = make_controller(controller_name, scenario);
  const std::atomic<bool> stop_flight{false};
  result.fly = fly_offboard(scenario, model_vehicle(scenario.vehicle, scenario.faults), *controller,
                            companion_link, settings, stop_flight, nullptr);
  stop_vehicle = true;
  vehicle.join();
  return result;
}

std::string events_of(const OffboardReport& r) {
  std::string all;
  for (const std::string& e : r.events) all += e + "\n";
  return all;
}

TEST(FlyInProcess, ThePidHoldsTheHoverThroughTheWholeSessionWithoutASocket) {
  Scenario s = load_scenario_file(MAVMPC_SOURCE_DIR "/config/scenarios/hover_no_wind.yaml");
  s.duration_s = 3.0;
  s.metrics_start_s = 1.0;
  const InProcessFlight f = fly_in_process(s, "pid");
  ASSERT_EQ(f.fly.end, OffboardEnd::kDuration) << f.fly.end_detail << "\n" << events_of(f.fly);
  EXPECT_TRUE(f.fly.clock_synchronised);
  EXPECT_FALSE(f.fly.run.summary.crashed);
  EXPECT_FALSE(f.vehicle.crashed) << f.vehicle.crash_reason;
  // Armed in the offboard mode on our set-points, and they were all taken.
  EXPECT_GT(f.vehicle.setpoints_received, 200);
  EXPECT_EQ(f.vehicle.setpoints_rejected, 0);
  bool flew_offboard_armed = false;
  for (const SimulatedAutopilotSample& x : f.vehicle.samples) {
    flew_offboard_armed = flew_offboard_armed || (x.offboard && x.armed && !x.failsafe);
  }
  EXPECT_TRUE(flew_offboard_armed);
  // About 3 s at 100 Hz of ticks, holding the hover within centimetres (the noise of the sim's
  // odometry and a late tick or two on a busy machine; a sign error or a wrong frame is metres).
  EXPECT_GT(f.fly.run.ticks.size(), 250u);
  EXPECT_GT(f.fly.run.summary.rmse.samples, 150);
  EXPECT_LT(f.fly.run.summary.rmse.xyz, 0.03);  // measured 0.4 cm
  EXPECT_EQ(f.fly.link.sequence_gaps, 0u);      // the wire loses nothing
  EXPECT_EQ(f.fly.link.send_failures, 0u);
}

}  // namespace
}  // namespace mavmpc::mavlink
