// The robot on its calibration stand with the firmware's own core in the same process: the
// host's episode runner steps the stand model of a built robot, six emulated MIT drivers
// (hil/plant/emulated_motor.h) answer the core (firmware/core) as the HIL's plant answers the
// firmware program, and every frame goes into a candump -L recording, stamped as the HIL's
// lockstep recordings are. What a builder's `candump -L can0 > stand.log` holds, without a CAN
// bus, for the tests and the identification benchmark.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>

#include "firmware/core/firmware_core.h"
#include "hil/plant/emulated_motor.h"
#include "host/common/candump_log.h"
#include "host/sim/built_robot.h"
#include "host/sim/command_source.h"
#include "host/sim/episode_runner.h"
#include "shared/calibration/calibration_plan.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/motor/mit_protocol.h"

namespace ep::test {

// A prior for `ep identify` that leaves the joints' damping, the motors' torque and the latency
// open and fixes the rest: a fit of a few seconds.
inline constexpr const char* kQuickFitPrior = R"(format = "ep-variations"
version = 1
[joints]
damping_scale = [0.5, 2.0]
[motors]
torque_scale = [0.8, 1.2]
latency_periods = [0, 1]
[sensing]
quantize = true
)";

inline constexpr int kStandJoints = robot::kActuatedJointCount;

// Weights that carry what calibrate mode reads of them (the control period, each joint's CAN
// id, direction, peak torque, no-load speed and range) for `config`'s motors and `robot`'s
// joints; their controller commands nothing.
inline fixed::ControllerWeights stand_weights(const RunConfig& config, const RobotModel& robot) {
  fixed::ControllerWeights weights;
  weights.output = fixed::ControllerOutput::joint_torques;
  weights.layer_count = 1;
  weights.input_count = 12;
  weights.control_period_us = std::uint32_t(std::llround(config.episode.control_period_s * 1e6));
  weights.input_scale = *fixed::tensor_scale_from_real(1.0 / 1024.0);
  weights.torque_scale = *fixed::tensor_scale_from_real(1.0 / 1024.0);
  fixed::QuantizedLayer& layer = weights.layers[0];
  layer.inputs = 12;
  layer.outputs = 6;
  layer.requantizer = {1 << 14, 14};
  layer.weight_scale = weights.input_scale;
  layer.output_scale = weights.torque_scale;
  for (int joint = 0; joint < kStandJoints; ++joint) {
    const std::size_t j = std::size_t(joint);
    weights.actuators[j] = {std::uint8_t(joint + 1), 1,
                            std::int16_t(std::lround(config.actuator.peak_torque_nm[j] * 1024.0)),
                            std::int16_t(std::floor(robot.joints()[j].range_min_rad * 1024.0)),
                            std::int16_t(std::ceil(robot.joints()[j].range_max_rad * 1024.0)),
                            float(config.actuator.no_load_speed_rad_s[j])};
  }
  return weights;
}

// The bus between the core and the drivers, as the episode's command source.
class InProcessStand final : public CommandSource {
 public:
  InProcessStand(const fixed::ControllerWeights& weights, const motor::ActuatorsConfig& actuators,
                 const calibration::CalibrationPlan& plan, CandumpLog& log)
      : actuators_(actuators), log_(log), period_s_(1e-6 * double(weights.control_period_us)),
        motors_(make_motors(weights, actuators)) {
    if (core_.start(&weights, actuators, &plan) != firmware::State::arming) {
      throw std::runtime_error(std::string("the core refused the stand: ") +
                               firmware::safe_cause_name(core_.cause()));
    }
  }

  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override {
    for (int joint = 0; joint < kStandJoints; ++joint) {
      angle_[std::size_t(joint)] = float(observation[std::size_t(joint)]);
      velocity_[std::size_t(joint)] = float(observation[std::size_t(kStandJoints + joint)]);
    }
    // Arming ticks do not advance the physics: the robot hangs still until the plan runs.
    do {
      run_tick();
    } while (core_.state() == firmware::State::arming && tick_ < kArmingTickLimit);
    for (int joint = 0; joint < kStandJoints; ++joint) {
      commanded_torque_nm[std::size_t(joint)] = double(motors_[std::size_t(joint)].joint_torque_nm(
          angle_[std::size_t(joint)], velocity_[std::size_t(joint)], tick_));
    }
    active_force_n = {};
  }

  bool finished() const override { return core_.state() == firmware::State::safe; }

  // After the episode: the ticks that put the core's stop sequence on the bus.
  void finish() {
    for (std::uint32_t tick = 0; tick <= firmware::kExitMotorModeTicks; ++tick) run_tick();
  }

  const firmware::FirmwareCore& core() const { return core_; }

 private:
  static constexpr std::uint64_t kArmingTickLimit = 1000;

  static std::array<hil::EmulatedMotor, kStandJoints> make_motors(
      const fixed::ControllerWeights& weights, const motor::ActuatorsConfig& actuators) {
    auto setup = [&](int joint) {
      hil::MotorSetup motor;
      motor.can_id = weights.actuators[std::size_t(joint)].can_id;
      motor.direction = weights.actuators[std::size_t(joint)].direction;
      motor.zero_offset_rad = actuators.zero_offset_rad[std::size_t(joint)];
      motor.ranges = actuators.ranges;
      motor.reply_bytes = actuators.reply_bytes;
      return hil::EmulatedMotor(motor);
    };
    return {setup(0), setup(1), setup(2), setup(3), setup(4), setup(5)};
  }

  void log_frame(std::uint32_t id, std::span<const std::uint8_t> data) {
    log_.frame(double(tick_) * period_s_ + 1e-6 * double(frames_this_tick_++), id, data);
  }

  // One tick as the HIL's lockstep plant runs it: the replies due, from the state now; SYNC;
  // the core's tick; its frames to the drivers.
  void run_tick() {
    frames_this_tick_ = 0;
    for (int joint = 0; joint < kStandJoints; ++joint) {
      hil::EmulatedMotor& motor = motors_[std::size_t(joint)];
      if (!motor.reply_due()) continue;
      std::array<std::uint8_t, motor::kReplyWithStatusSize> data{};
      const std::size_t size =
          motor.take_reply(angle_[std::size_t(joint)], velocity_[std::size_t(joint)], data);
      const can::Frame frame =
          can::make_frame(actuators_.reply_can_id, std::span(data).first(size));
      log_frame(frame.id, frame.bytes());
      core_.on_frame(frame);
    }
    can::Frame sync;
    sync.id = motor::kSyncCanId;
    sync.size = 0;
    log_frame(sync.id, sync.bytes());
    core_.on_frame(sync);
    const firmware::TickFrames& frames = core_.tick();
    for (std::size_t index = 0; index < frames.count; ++index) {
      const firmware::OutgoingFrame& outgoing = frames.frames[index];
      log_frame(outgoing.can_id, outgoing.data);
      motors_[outgoing.joint].on_frame(outgoing.data, tick_);
    }
    ++tick_;
  }

  motor::ActuatorsConfig actuators_;
  CandumpLog& log_;
  double period_s_;
  std::array<hil::EmulatedMotor, kStandJoints> motors_;
  firmware::FirmwareCore core_;
  std::array<float, kStandJoints> angle_{}, velocity_{};
  std::uint64_t tick_ = 0;
  int frames_this_tick_ = 0;
};

// `plan` played on `built` on the stand (`stand`: the design's model on the stand), the bus
// recorded to `log_path`; `posture_seed` draws the posture the legs hang in before arming.
// Returns the plan's ticks the core ran in RUN.
inline std::uint64_t record_stand_run(const Design& design, const RunConfig& config,
                                      const RobotModel& stand, const BuiltRobot& built,
                                      const calibration::CalibrationPlan& plan,
                                      const std::filesystem::path& log_path,
                                      std::uint64_t posture_seed = 1000,
                                      const motor::ActuatorsConfig& actuators = {}) {
  const fixed::ControllerWeights weights = stand_weights(config, stand);
  CandumpLog log(log_path, "can0");
  InProcessStand bus(weights, actuators, plan, log);
  RunConfig stand_config = config;
  stand_config.episode.control_steps = int(plan.total_ticks()) + 2;
  EpisodeRunner runner(stand, stand_config);
  runner.run(design, posture_seed, nullptr, &bus, &built);
  bus.finish();
  log.finish();
  return bus.core().plan_ticks();
}

}  // namespace ep::test
