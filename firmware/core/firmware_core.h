// The robot's controller between the bus and the motors, one tick at a time (docs/design.md
// section 8): the state machine, the watchdog and limits around the fixed-point controller of
// shared/fixed. Portable C++: no heap, no exceptions, no RTTI, no OS calls; the Linux program
// (firmware/linux) owns the sockets, the clock and the threads, and calls this.
//
// Per tick in RUN: newest motor replies -> joint angles and velocities (mounting applied) ->
// observation at the weights' input scale -> fixed-point controller -> torque clamped to the
// torque-speed envelope -> one MIT torque command per motor (kp = kd = 0).
//
// It trusts only what a healthy bus can say (shared/motor/actuator_description.h): replies a
// motor could physically send, one per command; SYNC as an empty frame from one producer at the
// control rate; commands to its motors from itself alone. Anything else is counted, and the
// faults among it end in SAFE with a cause that names them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/core/safety.h"
#include "shared/calibration/calibration_plan.h"
#include "shared/can/can_frame.h"
#include "shared/fixed/controller_weights.h"
#include "shared/fixed/fixed_controller.h"
#include "shared/fixed/robot_controller_step.h"
#include "shared/motor/actuators_config.h"
#include "shared/motor/mit_protocol.h"

namespace ep::firmware {

inline constexpr int kJointCount = robot::kActuatedJointCount;
// Ticks of "exit motor mode" frames sent in SAFE, after the tick of zero torque.
inline constexpr std::uint32_t kExitMotorModeTicks = 3;

struct OutgoingFrame {
  std::uint8_t joint = 0;  // actuated order, for the bus the motor is on
  std::uint8_t can_id = 0;
  motor::CommandFrame data{};
};

// A tick's frames to send, one per motor at most.
struct TickFrames {
  std::array<OutgoingFrame, kJointCount> frames{};
  std::size_t count = 0;
};

// The newest reply of one joint's motor, in the joint's frame (extension positive).
struct JointFeedback {
  bool received = false;
  std::uint64_t tick = 0;  // ticks completed when it arrived
  float angle_rad = 0;
  float velocity_rad_s = 0;
  float torque_nm = 0;
  std::uint8_t error_code = 0;
  std::int16_t temperature_c = 0;
  float motor_position_rad = 0;      // as decoded, before mounting: to spot a stuck encoder
  std::uint32_t stuck_replies = 0;   // replies in a row: same position, yet moving
};

// What the core made of a received frame.
enum class FrameVerdict : std::uint8_t {
  reply,            // a motor's reply, taken as its newest state
  rejected_reply,   // a motor's reply no healthy motor sends: implausible, or one too many
  sync,             // an empty frame on the SYNC id: in lockstep, the start of a tick
  bad_sync,         // any other frame on the SYNC id
  own_command,      // the loopback of a command this firmware sent
  foreign_command,  // a command to one of the robot's motors that this firmware did not send
  ignored,          // anything else: wrong size, unknown motor, unrelated id
};

// Frames the core did not take as the robot's state, counted since start.
struct BusCounters {
  std::uint32_t ignored_frames = 0;       // FrameVerdict::ignored
  std::uint32_t implausible_replies = 0;  // rejected: impossible values
  std::uint32_t duplicate_replies = 0;    // rejected: more replies than commands
  std::uint32_t bad_sync_frames = 0;      // non-empty frames on the SYNC id
  std::uint32_t early_syncs = 0;          // SYNCs far sooner than the control period
  std::uint32_t foreign_commands = 0;     // commands to our motors from another node
};

// The ids the core reads: SYNC, the drivers' reply id and each motor's command id (to see
// another master). What the Linux program asks the kernel to filter for.
inline constexpr std::size_t kListenedIdCount = 2 + std::size_t(kJointCount);
std::array<can::IdFilter, kListenedIdCount> listened_ids(const fixed::ControllerWeights& weights,
                                                         const motor::ActuatorsConfig& config);

enum class WeightsReload : std::uint8_t {
  accepted,
  not_running,         // only in ARMING or RUN
  unusable,            // the firmware cannot run them (see check_weights)
  different_actuators, // the CAN map, directions or limits changed: restart instead
  different_mode,      // physical <-> emulated changes what the robot needs: restart instead
  different_period,    // the loop rate would change: restart instead
  calibrating,         // a calibration plan is playing: the weights only bound it
};

const char* weights_reload_name(WeightsReload result);

// Whether this firmware can run `weights`: 12 inputs (angles and velocities; the weights file
// carries no phase clock frequency). SafeCause::none when it can.
SafeCause check_weights(const fixed::ControllerWeights& weights);

// One core drives one robot: copying it would give two owners of the same motors, so it is
// neither copyable nor movable (the program keeps its one core in static storage).
class FirmwareCore {
 public:
  FirmwareCore() = default;
  FirmwareCore(const FirmwareCore&) = delete;
  FirmwareCore& operator=(const FirmwareCore&) = delete;

  // BOOT -> ARMING, or SAFE (weights_rejected; config_rejected: a bus load above the limit,
  // drivers that cannot carry the weights' limits, fixed::check_actuators_fit, or a plan that
  // does not fit the weights, calibration::check_plan_fit). `weights` (already verified by the
  // reader) must outlive the core, and so must `plan`: with one, RUN plays the plan (calibrate
  // mode: its PD torques within the weights' envelope, every check and SAFE cause as with the
  // controller) and ends in SAFE plan_complete after its last tick.
  State start(const fixed::ControllerWeights* weights, const motor::ActuatorsConfig& config,
              const calibration::CalibrationPlan* plan = nullptr);

  // A frame received from the bus (ids as listened_ids). Replies are matched to joints by the
  // motor id in their first byte and checked before they are believed: a reply with a position
  // or velocity at the ends of the encoding, a speed beyond the motor's no-load speed, a jump in
  // position faster than that speed allows, or one more reply than the motor was sent commands
  // is rejected; a motor with rejected replies in config.rejected_feedback_ticks ticks in a row
  // goes SAFE implausible_feedback or duplicate_feedback. A frame on the SYNC id that is not
  // empty counts towards bad_sync (config.bad_sync_frames). A SYNC from a second producer is
  // bad_sync: one that comes before the last SYNC's tick, or before that tick's frames were on
  // the bus (where the bus echoes: a frame neither echoed nor answered by its motor yet); in RUN, the second SYNC in a while that
  // no motor had answered since the tick before, coming after one that had been answered; or
  // one sooner than config.early_sync_fraction of the period after the last (by the frames'
  // timestamps). SYNCs before the first tick (queued while the firmware started) are none of
  // these.
  // A command to one of the motors that is not this firmware's own echo: foreign_master.
  // Causes raised here take effect at the next tick.
  FrameVerdict on_frame(const can::Frame& frame);

  // One control period: the checks, the controller step in RUN, the frames to send.
  const TickFrames& tick();

  void request_stop() { raise(SafeCause::stop_requested); }
  void report_bus_error() { raise(SafeCause::bus_error); }
  // Lockstep: the tick was forced because no SYNC came (the loop's sync timeout).
  void report_sync_lost() { raise(SafeCause::sync_lost); }

  // New weights between ticks (a reload): taken only when compatible with the running ones.
  WeightsReload replace_weights(const fixed::ControllerWeights* weights);

  State state() const { return state_; }
  Mode mode() const { return plan_ != nullptr ? Mode::calibrate : Mode::control; }
  // Calibrate mode: the plan's ticks played so far.
  std::uint64_t plan_ticks() const { return plan_ticks_; }
  SafeCause cause() const { return cause_; }
  std::uint64_t ticks() const { return ticks_; }
  double bus_load() const { return bus_load_; }
  const fixed::ControllerWeights* weights() const { return weights_; }
  const motor::ActuatorsConfig& config() const { return config_; }
  const std::array<JointFeedback, kJointCount>& feedback() const { return feedback_; }
  // The torques commanded this tick [N m], joint frame (0 outside RUN).
  const std::array<float, kJointCount>& commanded_torque_nm() const { return commanded_nm_; }
  const fixed::ControllerStep& controller_step() const { return step_; }
  const BusCounters& bus_counters() const { return counters_; }

 private:
  // Takes accepted weights: their scales and the joint bounds the checks use.
  void use_weights(const fixed::ControllerWeights* weights);
  // A cause for the next tick; the first one raised is kept.
  void raise(SafeCause cause) {
    if (pending_cause_ == SafeCause::none) pending_cause_ = cause;
  }
  void enter_safe(SafeCause cause);
  FrameVerdict on_sync(const can::Frame& frame);
  // The reply rule for a second SYNC producer, at each SYNC: whether this one is the second
  // unanswered SYNC between answered ones within a while.
  bool unanswered_between_answered();
  FrameVerdict on_reply(const can::Frame& frame);
  // Why `reply` cannot be `joint`'s motor's state (none: it can).
  SafeCause implausibility(int joint, const motor::MotorReply& reply) const;
  void take_reply(int joint, const motor::MotorReply& reply);
  // The replies between the last tick and this one: each motor's rejection streak, and the age
  // of its unanswered commands.
  void close_reply_cycle();
  void send(int joint, const motor::CommandFrame& data);
  SafeCause run_checks() const;
  void run_controller_step();
  // Calibrate mode's step in place of the controller's: the plan's torque for this tick.
  void run_plan_step();
  // The torques of commanded_nm_ (joint frame) as one command frame per motor.
  void send_commanded_torques();

  const fixed::ControllerWeights* weights_ = nullptr;
  const calibration::CalibrationPlan* plan_ = nullptr;
  std::uint64_t plan_ticks_ = 0;
  motor::ActuatorsConfig config_{};
  State state_ = State::boot;
  SafeCause cause_ = SafeCause::none;
  SafeCause pending_cause_ = SafeCause::none;
  bool motors_armed_ = false;  // enter-motor-mode frames have been sent
  std::uint64_t ticks_ = 0;
  std::uint64_t state_since_tick_ = 0;
  double bus_load_ = 0;
  fixed::RobotScales scales_{};
  // Each joint's allowed angle [rad, joint frame]: its range in the weights, widened by
  // config_.joint_range_margin_rad.
  struct JointBounds {
    float min_rad = 0;
    float max_rad = 0;
  };
  std::array<JointBounds, kJointCount> joint_bounds_{};
  std::array<JointFeedback, kJointCount> feedback_{};
  std::array<float, kJointCount> commanded_nm_{};
  std::array<std::int16_t, fixed::kMaxInputs> observation_{};
  fixed::ControllerStep step_{};
  TickFrames frames_{};
  // Per motor, what its replies are checked against.
  struct ReplyAccount {
    // Bit k: the command sent k ticks ago has had no reply yet. A reply answers the newest one;
    // a command older than the watchdog allows no longer expects one (its reply was lost).
    std::uint64_t unanswered = 0;
    SafeCause rejected_now = SafeCause::none;  // a reply rejected since the last tick, and why
    std::uint32_t rejected_ticks = 0;          // ticks in a row with a rejected reply
  };
  std::array<ReplyAccount, kJointCount> accounts_{};
  std::uint64_t unanswered_window_ = 0;  // mask of the bits of ReplyAccount::unanswered in use
  std::int64_t last_sync_ns_ = 0;        // timestamp of the last SYNC (0: none yet)
  bool sync_since_tick_ = false;         // a SYNC came since the last tick
  bool bus_echoes_ = false;              // the bus loops this firmware's frames back
  // Bit j: joint j's frame of the last tick is not known to have been on the bus yet (neither
  // its echo nor a reply from its motor came).
  std::uint32_t unseen_frames_ = 0;
  bool replies_since_tick_ = false;      // a reply was believed since the last tick
  bool last_sync_answered_ = true;       // RUN: replies had come before the last SYNC
  std::uint32_t unanswered_sync_gaps_ = 0;   // unanswered SYNCs after answered ones, lately
  std::uint32_t answered_syncs_in_row_ = 0;
  BusCounters counters_{};
};

}  // namespace ep::firmware
