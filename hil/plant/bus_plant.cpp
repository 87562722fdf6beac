#include "hil/plant/bus_plant.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

namespace ep::hil {
namespace {

std::array<EmulatedMotor, kMotorCount> make_motors(
    const std::array<MotorSetup, kMotorCount>& setups) {
  return {EmulatedMotor(setups[0]), EmulatedMotor(setups[1]), EmulatedMotor(setups[2]),
          EmulatedMotor(setups[3]), EmulatedMotor(setups[4]), EmulatedMotor(setups[5])};
}

double wall_clock_s() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

double monotonic_s() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

}  // namespace

BusPlant::BusPlant(BusPort& port, const std::array<MotorSetup, kMotorCount>& motors,
                   const Scenario& scenario, const PlantOptions& options, CandumpLog* log,
                   RogueNode* rogue)
    : port_(port),
      motors_(make_motors(motors)),
      scenario_(scenario),
      options_(options),
      log_(log),
      rogue_(rogue),
      random_(options.random_seed) {
  ticks_.reserve(std::size_t(scenario.control_steps) + 64);
}

void BusPlant::log_frame(std::uint32_t id, std::span<const std::uint8_t> data) {
  if (log_) log_->frame(now_s(), id, data);
  ++frames_this_tick_;
}

double BusPlant::now_s() const {
  if (!options_.lockstep) return wall_clock_s();
  return double(tick_) * options_.control_period_s + 1e-6 * double(frames_this_tick_);
}

bool BusPlant::lose_frame() {
  if (loss_rate_ <= 0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(random_) < loss_rate_;
}

void BusPlant::send(std::uint32_t id, std::span<const std::uint8_t> data) {
  log_frame(id, data);
  if (port_.send(can::make_frame(id, data))) ++counters_.frames_sent;
}

void BusPlant::apply_faults() {
  loss_rate_ = 0;
  delay_ticks_ = 0;
  bool silent_now = false;
  for (EmulatedMotor& motor : motors_) motor.faults() = MotorFaults{};
  for (const Fault& fault : scenario_.faults) {
    if (!active(fault)) continue;
    switch (fault.type) {
      case FaultType::frame_loss:
        loss_rate_ = std::max(loss_rate_, fault.rate);
        break;
      case FaultType::delay:
        delay_ticks_ = std::max(delay_ticks_, fault.delay_ticks);
        break;
      case FaultType::silent_motor:
        if (!motors_[std::size_t(fault.joint)].faults().silent && !detectable_tick_) {
          // Its last reply reached the firmware at last_delivery_tick_; the watchdog fires once
          // more than feedback_timeout_ticks ticks have passed since.
          detectable_tick_ = last_delivery_tick_[std::size_t(fault.joint)] +
                             options_.actuators.feedback_timeout_ticks;
        }
        motors_[std::size_t(fault.joint)].faults().silent = true;
        break;
      case FaultType::motor_error:
        motors_[std::size_t(fault.joint)].faults().error_code = fault.error_code;
        break;
      case FaultType::stuck_encoder:
        motors_[std::size_t(fault.joint)].faults().encoder_stuck = true;
        break;
      case FaultType::bus_silence:
        silent_now = true;
        break;
      default:
        break;  // the second node's faults (is_rogue_fault), sent by hil/rogue/
    }
  }
  if (silent_now && !bus_silent_ && !detectable_tick_) {
    // The firmware's first tick without SYNC is forced by its timeout; that tick can see it.
    detectable_tick_ = tick_;
  }
  bus_silent_ = silent_now;
}

void BusPlant::note_delivery(int motor, const FrameBytes& data, std::uint8_t size) {
  const std::size_t index = std::size_t(motor);
  last_delivery_tick_[index] = tick_;
  motor::MotorReply reply;
  motor::decode_reply(std::span(data).first(size), motors_[index].setup().ranges, reply);
  const bool moving =
      std::abs(reply.velocity_rad_s) >= options_.actuators.encoder_stuck_velocity_rad_s;
  stuck_deliveries_[index] = moving && last_delivered_position_[index] == reply.position_rad
                                 ? stuck_deliveries_[index] + 1
                                 : 0;
  last_delivered_position_[index] = reply.position_rad;
  if (detectable_tick_ || episode_step_ < 0) return;
  for (const Fault& fault : scenario_.faults) {
    if (!active(fault) || fault.joint != motor) continue;
    if (fault.type == FaultType::motor_error && reply.error_code != 0) detectable_tick_ = tick_;
    if (fault.type == FaultType::stuck_encoder &&
        stuck_deliveries_[index] >= options_.actuators.encoder_stuck_replies) {
      detectable_tick_ = tick_;
    }
  }
}

void BusPlant::make_replies(const std::array<float, kMotorCount>& angle,
                            const std::array<float, kMotorCount>& velocity) {
  for (int index = 0; index < kMotorCount; ++index) {
    EmulatedMotor& motor = motors_[std::size_t(index)];
    if (!motor.reply_due()) continue;
    PendingReply reply{tick_ + std::uint64_t(delay_ticks_), index, {}, 0};
    std::array<std::uint8_t, motor::kReplyWithStatusSize> data{};
    reply.size = std::uint8_t(
        motor.take_reply(angle[std::size_t(index)], velocity[std::size_t(index)], data));
    std::copy(data.begin(), data.end(), reply.data.begin());
    pending_.push_back(reply);
  }
}

void BusPlant::deliver_replies() {
  std::size_t kept = 0;
  for (const PendingReply& reply : pending_) {
    if (reply.release_tick > tick_) {
      pending_[kept++] = reply;
      continue;
    }
    if (bus_silent_) continue;  // the bus is gone: nothing reaches the firmware
    if (lose_frame()) {
      ++counters_.frames_lost;
      continue;
    }
    send(options_.actuators.reply_can_id, std::span(reply.data).first(reply.size));
    note_delivery(reply.motor, reply.data, reply.size);
    delivered_[std::size_t(reply.motor)] = DeliveredReply{reply.data, reply.size};
  }
  pending_.resize(kept);
}

void BusPlant::receive_frame(const can::Frame& frame, TickRecord& record,
                             std::array<bool, kMotorCount>& heard, bool& exit_seen,
                             bool& motion_seen, const std::array<float, kMotorCount>& angle,
                             const std::array<float, kMotorCount>& velocity) {
  int motor_index = -1;
  for (int index = 0; index < kMotorCount; ++index) {
    if (motors_[std::size_t(index)].setup().can_id == frame.id) motor_index = index;
  }
  if (motor_index >= 0 && rogue_ && rogue_->claims(frame)) {
    // The second node's command: a driver obeys whoever addresses it; the firmware did not send
    // it, so it is neither in the firmware's recording nor in its commands.
    ++counters_.foreign_frames;
    motors_[std::size_t(motor_index)].on_frame(frame.bytes(), tick_);
    return;
  }
  log_frame(frame.id, frame.bytes());
  ++counters_.frames_received;
  if (motor_index < 0) {
    ++counters_.unknown_frames;
    return;
  }
  const std::size_t index = std::size_t(motor_index);
  heard[index] = true;
  FrameBytes bytes{};
  std::copy(frame.data.begin(), frame.data.end(), bytes.begin());
  // What the firmware sent, whether or not the driver gets it: its first frame this tick.
  if (!record.command[index]) record.command[index] = bytes;
  // What the firmware did is seen on the bus, whatever then happens to the frame.
  const motor::CommandKind kind = motor::classify_command(frame.bytes());
  if (kind == motor::CommandKind::exit_motor_mode) exit_seen = true;
  motor::MotorCommand decoded;
  if (kind == motor::CommandKind::motion &&
      motor::decode_command(frame.bytes(), motors_[index].setup().ranges, decoded)) {
    motion_seen = true;
    counters_.max_command_nm =
        std::max(counters_.max_command_nm, double(std::abs(decoded.torque_nm)));
    if (index == 0) {
      const double now = monotonic_s();
      if (counters_.first_motor_commands++ == 0) first_command_s_ = now;
      counters_.first_motor_command_span_s = now - first_command_s_;
    }
  }
  if (bus_silent_ || lose_frame()) {
    // Lost on the wire (or the bus is off): the driver never sees it.
    if (!bus_silent_) ++counters_.frames_lost;
    record.command_lost[index] = true;
    return;
  }
  motors_[index].on_frame(frame.bytes(), tick_);
  if (!options_.lockstep) {
    // A real driver answers at once, from where the joint is now.
    make_replies(angle, velocity);
    deliver_replies();
  }
}

// The drivers power up with the plant: a frame the firmware sent before its first SYNC is no
// answer to it. A firmware that started first forces a tick each sync timeout (1 s by default)
// and asks every motor to enter motor mode; taken as the answer to the first SYNC, those frames
// would have the plant send its second SYNC while the firmware is still on its first, which
// reads to the firmware as a second SYNC producer (bad_sync). So they are dropped, and the first
// SYNC waits until the bus has been quiet for start_quiet_ms: well before the firmware's next
// forced tick. A failed bus is left for the tick to find.
void BusPlant::drop_frames_before_start() {
  std::optional<double> quiet_from_s;
  can::Frame frame;
  for (;;) {
    can::ReceiveStatus status;
    while ((status = port_.receive(frame)) == can::ReceiveStatus::frame) {
      quiet_from_s = monotonic_s();
    }
    if (!quiet_from_s || status == can::ReceiveStatus::error) return;
    const double left_s = *quiet_from_s + 1e-3 * options_.start_quiet_ms - monotonic_s();
    if (left_s <= 0) return;
    port_.wait_readable(int(std::ceil(left_s * 1e3)));
  }
}

void BusPlant::run_tick(const std::array<float, kMotorCount>& angle,
                        const std::array<float, kMotorCount>& velocity) {
  if (options_.lockstep && tick_ == 0) drop_frames_before_start();
  ++tick_;
  frames_this_tick_ = 0;
  TickRecord record;
  record.tick = tick_;
  apply_faults();
  delivered_ = {};
  if (options_.lockstep) {
    make_replies(angle, velocity);  // answers to the last tick's frames, from the state now
    deliver_replies();
    if (rogue_) rogue_->before_sync(tick_, episode_step_, delivered_, now_s());
    if (!bus_silent_) send(motor::kSyncCanId, std::span<const std::uint8_t>());
    if (rogue_) rogue_->after_sync(tick_, episode_step_, now_s());
  } else {
    if (tick_ == 1) realtime_start_s_ = monotonic_s();
    deliver_replies();  // the delayed ones now due
    if (rogue_) rogue_->before_sync(tick_, episode_step_, delivered_, now_s());
  }
  if (rogue_ && !detectable_tick_ && rogue_->first_offending_tick()) {
    detectable_tick_ = rogue_->first_offending_tick();
  }

  std::array<bool, kMotorCount> heard{};
  bool exit_seen = false;
  bool motion_seen = false;
  const int frame_wait_ms = counters_.frames_received == 0
                                ? std::max(options_.frame_wait_ms, options_.first_frame_wait_ms)
                                : options_.frame_wait_ms;
  const double wait_s = options_.lockstep ? (safe_tick_ ? 0.02 : 1e-3 * frame_wait_ms) : 0.0;
  const double give_up_s = options_.lockstep
                               ? monotonic_s() + wait_s
                               : realtime_start_s_ + double(tick_) * options_.control_period_s;
  can::Frame frame;
  for (;;) {
    can::ReceiveStatus status;
    while ((status = port_.receive(frame)) == can::ReceiveStatus::frame) {
      receive_frame(frame, record, heard, exit_seen, motion_seen, angle, velocity);
    }
    if (status == can::ReceiveStatus::error) {
      bus_failure_ = port_.failure();
      break;
    }
    const bool all_heard =
        std::all_of(heard.begin(), heard.end(), [](bool value) { return value; });
    if (options_.lockstep && all_heard) break;
    const double left_s = give_up_s - monotonic_s();
    if (left_s <= 0) {
      if (options_.lockstep) ++counters_.wait_timeouts;
      break;
    }
    port_.wait_readable(int(std::ceil(std::min(left_s, 0.01) * 1e3)));
  }

  bool all_motion = true;
  for (int index = 0; index < kMotorCount; ++index) {
    const std::optional<FrameBytes>& command = record.command[std::size_t(index)];
    all_motion &= motors_[std::size_t(index)].in_motor_mode() && command &&
                  !record.command_lost[std::size_t(index)] &&
                  motor::classify_command(*command) == motor::CommandKind::motion;
  }
  if (!physics_started_ && all_motion) {
    physics_started_ = true;
    episode_step_ = 0;
    first_run_tick_ = tick_;
  }
  if (motion_seen) ever_ran_ = true;
  if (exit_seen && ever_ran_ && !safe_tick_) safe_tick_ = tick_ - 1;
  for (int index = 0; index < kMotorCount; ++index) {
    record.torque_nm[std::size_t(index)] = motors_[std::size_t(index)].joint_torque_nm(
        angle[std::size_t(index)], velocity[std::size_t(index)], tick_);
  }
  if (physics_started_) ++counters_.motion_ticks;
  ticks_.push_back(record);
}

void BusPlant::command(std::span<const double> observation, JointArray& commanded_torque_nm,
                       body::RobotMuscleVector<double>& active_force_n) {
  std::array<float, kMotorCount> angle{}, velocity{};
  for (int index = 0; index < kMotorCount; ++index) {
    angle[std::size_t(index)] = float(observation[std::size_t(index)]);
    velocity[std::size_t(index)] = float(observation[std::size_t(kMotorCount + index)]);
  }
  if (physics_started_) {
    ++episode_step_;
    run_tick(angle, velocity);
  } else {
    // Arming: the robot waits at its initial posture until every motor runs.
    while (!physics_started_ && tick_ < options_.arming_tick_limit && !safe_tick_ &&
           bus_failure_.empty()) {
      run_tick(angle, velocity);
    }
  }
  const TickRecord& last = ticks_.back();
  for (int index = 0; index < kMotorCount; ++index) {
    commanded_torque_nm[std::size_t(index)] =
        physics_started_ ? double(last.torque_nm[std::size_t(index)]) : 0.0;
  }
  active_force_n = {};
}

void BusPlant::record_until_stopped(const std::function<bool()>& stopped, double quiet_s,
                                    double timeout_s) {
  const double give_up_s = monotonic_s() + timeout_s;
  double last_frame_s = monotonic_s();
  can::Frame frame;
  while (monotonic_s() < give_up_s && bus_failure_.empty()) {
    can::ReceiveStatus status;
    while ((status = port_.receive(frame)) == can::ReceiveStatus::frame) {
      log_frame(frame.id, frame.bytes());
      last_frame_s = monotonic_s();
    }
    if (status == can::ReceiveStatus::error) bus_failure_ = port_.failure();
    if (stopped() && monotonic_s() - last_frame_s >= quiet_s) break;
    port_.wait_readable(5);
  }
}

bool BusPlant::finished() const {
  if (!bus_failure_.empty()) return true;
  if (!physics_started_ && (tick_ >= options_.arming_tick_limit || safe_tick_)) return true;
  return safe_tick_ && tick_ >= *safe_tick_ + scenario_.after_safe_ticks;
}

}  // namespace ep::hil
