// The firmware's states and the causes that end in SAFE (docs/design.md section 8.4):
//
//   BOOT --(weights verified, configuration possible)--> ARMING --(every motor replied)--> RUN
//   RUN in calibrate mode --(the plan's last tick played)--> SAFE plan_complete
//   any state --(a cause below)--> SAFE: zero torque, exit motor mode, keep reporting the cause
//
// SAFE is latched: only a restart leaves it, so a fault is never papered over.
#pragma once

#include <cstdint>

namespace ep::firmware {

enum class State : std::uint8_t { boot = 0, arming = 1, run = 2, safe = 3 };

enum class SafeCause : std::uint8_t {
  none = 0,
  weights_rejected,     // no weights, or weights this firmware cannot run
  config_rejected,      // e.g. a bus load the configured buses cannot carry
  arming_timeout,       // not every motor answered "enter motor mode" in time
  feedback_timeout,     // a motor's replies stopped for too many ticks (the watchdog)
  motor_error,          // a motor reported an error code
  joint_out_of_range,   // a joint left its range (plus margin)
  stop_requested,       // SIGTERM / SIGINT or an operator's stop
  bus_error,            // a frame could not be sent or the bus went off
  encoder_stuck,        // a motor's position stood still while it reported motion
  sync_lost,            // lockstep: the SYNC frames stopped (the plant or the bus is gone)
  implausible_feedback, // a motor's replies were physically impossible, tick after tick
  duplicate_feedback,   // a motor answered more often than it was asked, tick after tick
  bad_sync,             // frames on the SYNC id that are no SYNC, or a second SYNC producer
  foreign_master,       // another node sent a command to one of this robot's motors
  plan_complete,        // calibration: the plan was played to its end (no fault: it stops)
};

// What RUN drives the motors with: the weights' controller, or a calibration plan on the stand
// (shared/calibration/calibration_plan.h) with the weights' envelope and joint ranges.
enum class Mode : std::uint8_t { control = 0, calibrate = 1 };

constexpr const char* mode_name(Mode mode) {
  return mode == Mode::calibrate ? "calibrate" : "control";
}

// The causes a program ends on without a fault: an operator's stop, a plan played out.
constexpr bool is_orderly_stop(SafeCause cause) {
  return cause == SafeCause::stop_requested || cause == SafeCause::plan_complete;
}

constexpr const char* state_name(State state) {
  switch (state) {
    case State::boot: return "BOOT";
    case State::arming: return "ARMING";
    case State::run: return "RUN";
    case State::safe: return "SAFE";
  }
  return "?";
}

constexpr const char* safe_cause_name(SafeCause cause) {
  switch (cause) {
    case SafeCause::none: return "none";
    case SafeCause::weights_rejected: return "weights_rejected";
    case SafeCause::config_rejected: return "config_rejected";
    case SafeCause::arming_timeout: return "arming_timeout";
    case SafeCause::feedback_timeout: return "feedback_timeout";
    case SafeCause::motor_error: return "motor_error";
    case SafeCause::joint_out_of_range: return "joint_out_of_range";
    case SafeCause::stop_requested: return "stop_requested";
    case SafeCause::bus_error: return "bus_error";
    case SafeCause::encoder_stuck: return "encoder_stuck";
    case SafeCause::sync_lost: return "sync_lost";
    case SafeCause::implausible_feedback: return "implausible_feedback";
    case SafeCause::duplicate_feedback: return "duplicate_feedback";
    case SafeCause::bad_sync: return "bad_sync";
    case SafeCause::foreign_master: return "foreign_master";
    case SafeCause::plan_complete: return "plan_complete";
  }
  return "?";
}

}  // namespace ep::firmware
