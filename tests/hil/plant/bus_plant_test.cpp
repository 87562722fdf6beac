// The HIL plant's start in lockstep (hil/plant/bus_plant.h): the drivers power up with the
// plant, so what the firmware sent before the plant's first SYNC gets no answer, while the same
// frames sent after it do.
#include "hil/plant/bus_plant.h"

#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "shared/can/can_frame.h"
#include "shared/motor/actuator_description.h"
#include "shared/motor/mit_protocol.h"

namespace ep::hil {
namespace {

// A bus with a firmware that asks every motor to enter motor mode: `before` such rounds are
// waiting when the plant starts, and one more follows each SYNC when `answers_syncs`.
class ArmingFirmwareBus final : public BusPort {
 public:
  ArmingFirmwareBus(int before, bool answers_syncs) : answers_syncs_(answers_syncs) {
    for (int round = 0; round < before; ++round) ask_every_motor();
  }

  bool send(const can::Frame& frame) override {
    sent_.push_back(frame);
    if (frame.id == motor::kSyncCanId && answers_syncs_) ask_every_motor();
    return true;
  }
  can::ReceiveStatus receive(can::Frame& frame) override {
    if (incoming_.empty()) return can::ReceiveStatus::none;
    frame = incoming_.front();
    incoming_.pop_front();
    return can::ReceiveStatus::frame;
  }
  bool wait_readable(int) override { return !incoming_.empty(); }
  std::string failure() const override { return {}; }

  // The drivers' replies (the plant's frames that are not SYNC) sent before its SYNC number
  // `sync` (from 1).
  int replies_before_sync(int sync) const {
    int replies = 0, syncs = 0;
    for (const can::Frame& frame : sent_) {
      if (frame.id == motor::kSyncCanId && ++syncs == sync) break;
      replies += frame.id != motor::kSyncCanId;
    }
    return replies;
  }

 private:
  void ask_every_motor() {
    for (int motor = 1; motor <= kMotorCount; ++motor) {
      incoming_.push_back(can::make_frame(std::uint32_t(motor), motor::kEnterMotorMode));
    }
  }

  bool answers_syncs_;
  std::deque<can::Frame> incoming_;
  std::vector<can::Frame> sent_;
};

std::array<MotorSetup, kMotorCount> motors_on_ids_one_to_six() {
  std::array<MotorSetup, kMotorCount> motors{};
  for (int motor = 0; motor < kMotorCount; ++motor) {
    motors[std::size_t(motor)].can_id = std::uint8_t(motor + 1);
  }
  return motors;
}

// The plant against `bus`, the joints at rest, until it gives up on the firmware arming (which
// this one never does): `ticks` ticks.
void run_ticks(ArmingFirmwareBus& bus, int ticks) {
  const Scenario scenario;
  PlantOptions options;
  options.frame_wait_ms = 20;
  options.first_frame_wait_ms = 20;
  options.start_quiet_ms = 20;
  options.arming_tick_limit = std::uint64_t(ticks);
  BusPlant plant(bus, motors_on_ids_one_to_six(), scenario, options, nullptr);
  const std::vector<double> observation(2 * kMotorCount, 0.0);
  JointArray torque_nm{};
  body::RobotMuscleVector<double> active_force_n{};
  plant.command(observation, torque_nm, active_force_n);
  ASSERT_EQ(plant.tick_count(), std::uint64_t(ticks));
}

TEST(BusPlantStart, FramesSentBeforeTheFirstSyncGetNoReplies) {
  ArmingFirmwareBus bus(/*before=*/3, /*answers_syncs=*/false);
  run_ticks(bus, 3);
  EXPECT_EQ(bus.replies_before_sync(3), 0);
}

TEST(BusPlantStart, FramesSentAfterEachSyncAreAnsweredAtTheNextTick) {
  ArmingFirmwareBus bus(/*before=*/3, /*answers_syncs=*/true);
  run_ticks(bus, 3);
  // The answers to ticks 1 and 2 go out before the SYNCs of ticks 2 and 3.
  EXPECT_EQ(bus.replies_before_sync(2), kMotorCount);
  EXPECT_EQ(bus.replies_before_sync(3), 2 * kMotorCount);
}

}  // namespace
}  // namespace ep::hil
