#include "firmware/core/firmware_core.h"

#include <cmath>

#include "shared/calibration/plan_fit.h"
#include "shared/fixed/actuators_fit.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/motor/bus_load.h"

namespace ep::firmware {
namespace {

constexpr int kObservationInputs = 2 * kJointCount;  // angles, then velocities

}  // namespace

const char* weights_reload_name(WeightsReload result) {
  switch (result) {
    case WeightsReload::accepted: return "accepted";
    case WeightsReload::not_running: return "not running";
    case WeightsReload::unusable: return "weights this firmware cannot run";
    case WeightsReload::different_actuators: return "a different actuator map or limits";
    case WeightsReload::different_mode: return "a different muscle mode";
    case WeightsReload::different_period: return "a different control period";
    case WeightsReload::calibrating: return "a calibration plan is playing";
  }
  return "?";
}

std::array<can::IdFilter, kListenedIdCount> listened_ids(const fixed::ControllerWeights& weights,
                                                         const motor::ActuatorsConfig& config) {
  std::array<can::IdFilter, kListenedIdCount> filters{};
  filters[0] = {motor::kSyncCanId, 0x7FF};
  filters[1] = {config.reply_can_id, 0x7FF};
  for (int joint = 0; joint < kJointCount; ++joint) {
    filters[std::size_t(2 + joint)] = {weights.actuators[std::size_t(joint)].can_id, 0x7FF};
  }
  return filters;
}

SafeCause check_weights(const fixed::ControllerWeights& weights) {
  if (weights.input_count != kObservationInputs || weights.layer_count < 1) {
    return SafeCause::weights_rejected;
  }
  return SafeCause::none;
}

State FirmwareCore::start(const fixed::ControllerWeights* weights,
                          const motor::ActuatorsConfig& config,
                          const calibration::CalibrationPlan* plan) {
  config_ = config;
  weights_ = weights;
  plan_ = plan;
  plan_ticks_ = 0;
  ticks_ = 0;
  state_since_tick_ = 0;
  feedback_ = {};
  commanded_nm_ = {};
  accounts_ = {};
  counters_ = {};
  last_sync_ns_ = 0;
  sync_since_tick_ = false;
  bus_echoes_ = false;
  unseen_frames_ = 0;
  replies_since_tick_ = false;
  last_sync_answered_ = true;
  unanswered_sync_gaps_ = 0;
  answered_syncs_in_row_ = 0;
  // A reply may answer any command sent within the watchdog's window (a late reply crosses a
  // tick boundary; a real-time plant that stalled answers a burst); at most the 64 bits kept.
  const std::uint32_t window_ticks =
      config.feedback_timeout_ticks + 1 < 64 ? config.feedback_timeout_ticks + 1 : 64;
  unanswered_window_ =
      window_ticks >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << window_ticks) - 1;
  pending_cause_ = SafeCause::none;
  motors_armed_ = false;
  if (weights == nullptr || check_weights(*weights) != SafeCause::none) {
    enter_safe(SafeCause::weights_rejected);
    return state_;
  }
  const double rate_hz = 1e6 / double(weights->control_period_us);
  // The busiest bus decides.
  std::size_t busiest = 0;
  for (const int bus : config.bus_of_joint) {
    std::size_t motors = 0;
    for (const int other : config.bus_of_joint) motors += other == bus;
    busiest = motors > busiest ? motors : busiest;
  }
  bus_load_ = motor::bus_load(busiest, rate_hz, config.reply_bytes, config.bitrate_bps);
  if (!(bus_load_ <= config.max_bus_load) ||
      (config.reply_bytes != motor::kReplySize && config.reply_bytes != motor::kReplyWithStatusSize) ||
      !fixed::check_actuators_fit(*weights, config).fits() ||
      (plan != nullptr && !calibration::check_plan_fit(*plan, *weights).fits())) {
    enter_safe(SafeCause::config_rejected);
    return state_;
  }
  use_weights(weights);
  state_ = State::arming;
  cause_ = SafeCause::none;
  return state_;
}

FrameVerdict FirmwareCore::on_frame(const can::Frame& frame) {
  if (frame.id == motor::kSyncCanId) return on_sync(frame);
  if (weights_ != nullptr) {
    for (int joint = 0; joint < kJointCount; ++joint) {
      if (frame.id != weights_->actuators[std::size_t(joint)].can_id) continue;
      if (frame.echo) {
        bus_echoes_ = true;
        unseen_frames_ &= ~(1u << joint);
        return FrameVerdict::own_command;
      }
      ++counters_.foreign_commands;
      raise(SafeCause::foreign_master);
      return FrameVerdict::foreign_command;
    }
  }
  if (weights_ == nullptr || frame.echo || frame.id != config_.reply_can_id) {
    ++counters_.ignored_frames;
    return FrameVerdict::ignored;
  }
  return on_reply(frame);
}

FrameVerdict FirmwareCore::on_sync(const can::Frame& frame) {
  if (frame.size != 0) {
    if (++counters_.bad_sync_frames >= config_.bad_sync_frames) raise(SafeCause::bad_sync);
    return FrameVerdict::bad_sync;
  }
  // One producer, one SYNC per command cycle. A second producer's SYNC comes before the last one
  // was acted on, or before this firmware's frames of its last tick were on the bus (their
  // echoes back, where the bus echoes), or between the replies and the plant's SYNC; and, where
  // frames carry time, too soon after the last. A motor's reply shows that its frame was on the
  // bus as well as the echo does: where the kernel loops frames back in software (vcan) on more
  // than one CPU, the answer to a frame can reach this socket before the frame's own echo.
  // Not before the first tick: the SYNCs that came while the firmware was still starting (its
  // bus was open, its loop not yet running) are the producer's ticks it was not there for,
  // however many queued up; the first tick starts at the oldest of them.
  const bool before_first_tick = ticks_ == 0;
  bool early = !before_first_tick && (sync_since_tick_ || (bus_echoes_ && unseen_frames_ != 0));
  early |= unanswered_between_answered();
  if (frame.timestamp_ns != 0) {
    if (last_sync_ns_ != 0 && weights_ != nullptr && !before_first_tick) {
      const double interval_ns = double(frame.timestamp_ns - last_sync_ns_);
      const double period_ns = 1e3 * double(weights_->control_period_us);
      early |= interval_ns < config_.early_sync_fraction * period_ns;
    }
    last_sync_ns_ = frame.timestamp_ns;
  }
  sync_since_tick_ = true;
  if (early) {
    ++counters_.early_syncs;
    raise(SafeCause::bad_sync);
  }
  return FrameVerdict::sync;
}

bool FirmwareCore::unanswered_between_answered() {
  if (state_ != State::run) return false;
  // In RUN every motor is commanded each tick, and a healthy plant answers before its next
  // SYNC. A SYNC that no motor has answered since the last tick happens alone on a healthy bus
  // (once, when replies start coming a tick late), and in a run when the motors fall silent
  // (the watchdog's to judge); between answered ones, twice in a while, it is a second producer.
  bool second_producer = false;
  if (!replies_since_tick_ && last_sync_answered_) {
    second_producer = ++unanswered_sync_gaps_ >= 2;
  } else if (replies_since_tick_ && ++answered_syncs_in_row_ > config_.feedback_timeout_ticks) {
    unanswered_sync_gaps_ = 0;  // "a while": the watchdog's ticks of answered SYNCs forget one
  }
  if (!replies_since_tick_) answered_syncs_in_row_ = 0;
  last_sync_answered_ = replies_since_tick_;
  return second_producer;
}

FrameVerdict FirmwareCore::on_reply(const can::Frame& frame) {
  motor::MotorReply reply;
  if (frame.size != config_.reply_bytes ||
      !motor::decode_reply(frame.bytes(), config_.ranges, reply)) {
    ++counters_.ignored_frames;
    return FrameVerdict::ignored;
  }
  for (int joint = 0; joint < kJointCount; ++joint) {
    if (weights_->actuators[std::size_t(joint)].can_id != reply.motor_id) continue;
    ReplyAccount& account = accounts_[std::size_t(joint)];
    SafeCause rejection = implausibility(joint, reply);
    if (rejection == SafeCause::none && account.unanswered == 0) {
      rejection = SafeCause::duplicate_feedback;
    }
    if (rejection != SafeCause::none) {
      ++(rejection == SafeCause::duplicate_feedback ? counters_.duplicate_replies
                                                    : counters_.implausible_replies);
      account.rejected_now = rejection;
      return FrameVerdict::rejected_reply;
    }
    // It answers the newest command still waiting for one: an older one whose reply was lost
    // keeps its bit until the window drops it, so a lost frame cannot hide a duplicate for long.
    account.unanswered &= account.unanswered - 1;
    take_reply(joint, reply);
    replies_since_tick_ = true;
    unseen_frames_ &= ~(1u << joint);
    return FrameVerdict::reply;
  }
  ++counters_.ignored_frames;
  return FrameVerdict::ignored;
}

SafeCause FirmwareCore::implausibility(int joint, const motor::MotorReply& reply) const {
  if (reply.at_encoding_end) return SafeCause::implausible_feedback;
  // One step of the velocity encoding of slack: a value at the no-load speed may round above.
  const float speed_limit = weights_->actuators[std::size_t(joint)].no_load_speed_rad_s +
                            motor::value_step(config_.ranges.velocity_rad_s, 12);
  if (!(std::abs(reply.velocity_rad_s) <= speed_limit)) return SafeCause::implausible_feedback;
  const JointFeedback& last = feedback_[std::size_t(joint)];
  if (!last.received) return SafeCause::none;
  // Since the last reply the motor can have turned at most its no-load speed for the ticks in
  // between, plus one period for when within its tick each reply was taken, plus a position step
  // of rounding at either end.
  const float elapsed_s =
      float(ticks_ - last.tick + 1) * 1e-6f * float(weights_->control_period_us);
  const float largest_move_rad =
      speed_limit * elapsed_s + 2.0f * motor::value_step(config_.ranges.position_rad, 16);
  if (!(std::abs(reply.position_rad - last.motor_position_rad) <= largest_move_rad)) {
    return SafeCause::implausible_feedback;
  }
  return SafeCause::none;
}

void FirmwareCore::take_reply(int joint, const motor::MotorReply& reply) {
  const fixed::JointActuator& actuator = weights_->actuators[std::size_t(joint)];
  const float direction = float(actuator.direction);
  JointFeedback& feedback = feedback_[std::size_t(joint)];
  const bool moving = std::abs(reply.velocity_rad_s) >= config_.encoder_stuck_velocity_rad_s;
  feedback.stuck_replies =
      feedback.received && moving && reply.position_rad == feedback.motor_position_rad
          ? feedback.stuck_replies + 1
          : 0;
  feedback.motor_position_rad = reply.position_rad;
  feedback.received = true;
  feedback.tick = ticks_;
  feedback.angle_rad = fixed::joint_angle_from_motor(
      actuator.direction, config_.zero_offset_rad[std::size_t(joint)], reply.position_rad);
  feedback.velocity_rad_s = direction * reply.velocity_rad_s;
  feedback.torque_nm = direction * reply.torque_nm;
  feedback.error_code = reply.error_code;
  feedback.temperature_c = reply.temperature_c;
}

void FirmwareCore::close_reply_cycle() {
  for (ReplyAccount& account : accounts_) {
    account.rejected_ticks =
        account.rejected_now != SafeCause::none ? account.rejected_ticks + 1 : 0;
    if (account.rejected_ticks >= config_.rejected_feedback_ticks) raise(account.rejected_now);
    account.rejected_now = SafeCause::none;
    account.unanswered = (account.unanswered << 1) & unanswered_window_;
  }
}

void FirmwareCore::send(int joint, const motor::CommandFrame& data) {
  accounts_[std::size_t(joint)].unanswered |= 1;
  frames_.frames[frames_.count++] = {std::uint8_t(joint),
                                     weights_->actuators[std::size_t(joint)].can_id, data};
}

void FirmwareCore::enter_safe(SafeCause cause) {
  if (state_ == State::safe) return;  // the first cause is the one reported
  state_ = State::safe;
  cause_ = cause;
  state_since_tick_ = ticks_;
  commanded_nm_ = {};
}

void FirmwareCore::use_weights(const fixed::ControllerWeights* weights) {
  weights_ = weights;
  scales_ = fixed::robot_scales(*weights);
  const float radians_per_step = 1.0f / scales_.input_steps_per_unit;
  const float margin = config_.joint_range_margin_rad;
  for (int joint = 0; joint < kJointCount; ++joint) {
    const fixed::JointActuator& actuator = weights->actuators[std::size_t(joint)];
    joint_bounds_[std::size_t(joint)] = {float(actuator.position_min) * radians_per_step - margin,
                                         float(actuator.position_max) * radians_per_step + margin};
  }
}

SafeCause FirmwareCore::run_checks() const {
  for (int joint = 0; joint < kJointCount; ++joint) {
    const JointFeedback& feedback = feedback_[std::size_t(joint)];
    if (feedback.error_code != 0) return SafeCause::motor_error;
    if (feedback.stuck_replies >= config_.encoder_stuck_replies) return SafeCause::encoder_stuck;
    if (!feedback.received || ticks_ - feedback.tick > config_.feedback_timeout_ticks) {
      return SafeCause::feedback_timeout;
    }
    const JointBounds& bounds = joint_bounds_[std::size_t(joint)];
    if (!(feedback.angle_rad >= bounds.min_rad && feedback.angle_rad <= bounds.max_rad)) {
      return SafeCause::joint_out_of_range;
    }
  }
  return SafeCause::none;
}

void FirmwareCore::run_controller_step() {
  fixed::JointFloats angle{}, velocity{};
  for (int joint = 0; joint < kJointCount; ++joint) {
    angle[std::size_t(joint)] = feedback_[std::size_t(joint)].angle_rad;
    velocity[std::size_t(joint)] = feedback_[std::size_t(joint)].velocity_rad_s;
  }
  fixed::robot_controller_step(*weights_, scales_, angle, velocity, observation_, step_,
                               commanded_nm_);
  send_commanded_torques();
}

void FirmwareCore::run_plan_step() {
  if (plan_ticks_ >= plan_->total_ticks()) {
    enter_safe(SafeCause::plan_complete);
    return;
  }
  fixed::JointFloats angle{}, velocity{};
  for (int joint = 0; joint < kJointCount; ++joint) {
    angle[std::size_t(joint)] = feedback_[std::size_t(joint)].angle_rad;
    velocity[std::size_t(joint)] = feedback_[std::size_t(joint)].velocity_rad_s;
  }
  // Within the envelope the weights carry, as the controller's torques are.
  std::array<motor::TorqueSpeedLimits<float>, kJointCount> limits{};
  for (int joint = 0; joint < kJointCount; ++joint) {
    const fixed::JointActuator& actuator = weights_->actuators[std::size_t(joint)];
    limits[std::size_t(joint)] = {float(actuator.torque_limit) * scales_.torque_nm_per_step,
                                  actuator.no_load_speed_rad_s};
  }
  calibration::plan_command(*plan_, plan_ticks_, limits, angle, velocity, commanded_nm_);
  ++plan_ticks_;
  send_commanded_torques();
}

void FirmwareCore::send_commanded_torques() {
  for (int joint = 0; joint < kJointCount; ++joint) {
    motor::MotorCommand command;
    command.torque_nm =
        float(weights_->actuators[std::size_t(joint)].direction) * commanded_nm_[std::size_t(joint)];
    send(joint, motor::encode_command(command, config_.ranges));
  }
}

const TickFrames& FirmwareCore::tick() {
  ++ticks_;
  frames_.count = 0;
  close_reply_cycle();
  sync_since_tick_ = false;
  replies_since_tick_ = false;
  if (state_ != State::safe && pending_cause_ != SafeCause::none) enter_safe(pending_cause_);
  if (state_ == State::arming) {
    bool all_replied = true;
    for (int joint = 0; joint < kJointCount; ++joint) {
      const JointFeedback& feedback = feedback_[std::size_t(joint)];
      if (feedback.received && feedback.error_code != 0) {
        enter_safe(SafeCause::motor_error);
        break;
      }
      // A motor counts once it answered after arming began; until then it is asked again.
      if (feedback.received && feedback.tick > state_since_tick_) continue;
      all_replied = false;
      send(joint, motor::kEnterMotorMode);
      motors_armed_ = true;
    }
    if (state_ == State::arming && all_replied) {
      state_ = State::run;
      state_since_tick_ = ticks_;
    } else if (state_ == State::arming &&
               ticks_ - state_since_tick_ > config_.arming_timeout_ticks) {
      enter_safe(SafeCause::arming_timeout);
    }
  }
  if (state_ == State::run) {
    const SafeCause cause = run_checks();
    if (cause == SafeCause::none) {
      if (plan_ != nullptr) {
        run_plan_step();
      } else {
        run_controller_step();
      }
    } else {
      enter_safe(cause);
    }
  }
  if (state_ == State::safe && weights_ != nullptr) {
    // First a tick of zero torque (motors in motor mode hold nothing), then exit motor mode.
    const std::uint64_t since = ticks_ - state_since_tick_;
    const bool zero_torque = motors_armed_ && since == 0;
    if (zero_torque || since <= kExitMotorModeTicks) {
      frames_.count = 0;
      for (int joint = 0; joint < kJointCount; ++joint) {
        send(joint, zero_torque ? motor::encode_command(motor::MotorCommand{}, config_.ranges)
                                : motor::kExitMotorMode);
      }
    }
  }
  unseen_frames_ = 0;
  for (std::size_t index = 0; index < frames_.count; ++index) {
    unseen_frames_ |= 1u << frames_.frames[index].joint;
  }
  return frames_;
}

WeightsReload FirmwareCore::replace_weights(const fixed::ControllerWeights* weights) {
  if (state_ != State::run && state_ != State::arming) return WeightsReload::not_running;
  if (plan_ != nullptr) return WeightsReload::calibrating;
  if (weights == nullptr || check_weights(*weights) != SafeCause::none) {
    return WeightsReload::unusable;
  }
  if (weights->output != weights_->output ||
      (weights->has_body() && weights->muscles != weights_->muscles)) {
    return WeightsReload::different_mode;
  }
  if (weights->control_period_us != weights_->control_period_us) {
    return WeightsReload::different_period;
  }
  for (int joint = 0; joint < kJointCount; ++joint) {
    const fixed::JointActuator& now = weights_->actuators[std::size_t(joint)];
    const fixed::JointActuator& next = weights->actuators[std::size_t(joint)];
    const double now_limit = now.torque_limit * fixed::scale_value(weights_->torque_scale);
    const double next_limit = next.torque_limit * fixed::scale_value(weights->torque_scale);
    if (now.can_id != next.can_id || now.direction != next.direction ||
        std::abs(now_limit - next_limit) > 1e-3 * now_limit ||
        now.no_load_speed_rad_s != next.no_load_speed_rad_s) {
      return WeightsReload::different_actuators;
    }
  }
  use_weights(weights);
  return WeightsReload::accepted;
}

}  // namespace ep::firmware
