// The joint actuator, declared once (docs/design.md 7.2 and 8.6): an AK80-6-class motor with an
// MIT-protocol driver. The host trains within its torque-speed envelope, the exporter writes
// the envelope into the weights file, the firmware limits the motors to it, and the HIL plant
// emulates the same drivers. Every value has its unit, default, range and meaning here and
// nowhere else; the host's settings table, the actuators file and the plant read them.
//
// Three groups:
//   motor       peak and rated torque, no-load speed (per joint in the host's settings and in
//               the weights file; these are the defaults)
//   encoding    the MIT ranges a driver packs its values over (ActuatorRanges)
//   bus timing  the SYNC id, the reply id, and the firmware's watchdog and stuck-encoder rule
#pragma once

#include <cstdint>
#include <string_view>

namespace ep::motor {

// One declared value: what it means, in which unit, its default and the range a
// configuration may set it to (inclusive).
struct ActuatorParameter {
  std::string_view key;
  std::string_view unit;
  double default_value;
  double min;
  double max;
  std::string_view description;
};

// The motor.
inline constexpr ActuatorParameter kPeakTorque{
    "peak_torque_nm", "N m", 12.0, 0.0, 1000.0,
    "Peak motor torque at rest (AK80-6 class: 12 N m)."};
inline constexpr ActuatorParameter kRatedTorque{
    "rated_torque_nm", "N m", 6.0, 0.0, 1000.0,
    "Rated (continuous, thermal) motor torque, compared with each joint's RMS torque "
    "(AK80-6 class: 6 N m)."};
inline constexpr ActuatorParameter kNoLoadSpeed{
    "no_load_speed_rad_s", "rad/s", 38.0, 0.1, 10000.0,
    "Joint speed at which the available motoring torque reaches zero (AK80-6 class at 24 V: "
    "38 rad/s)."};

// The MIT encoding of an AK80-6-class driver (bgkatz motorcontrol defaults): each value is
// packed as an unsigned integer over [min, max].
struct ValueRange {
  float min;
  float max;
};

struct ActuatorRanges {
  ValueRange position_rad{-12.5f, 12.5f};
  ValueRange velocity_rad_s{-50.0f, 50.0f};
  ValueRange kp{0.0f, 500.0f};          // [N m / rad]
  ValueRange kd{0.0f, 5.0f};            // [N m s / rad]
  ValueRange torque_nm{-12.0f, 12.0f};  // command feed-forward and reply torque
};

// Bus timing. SYNC (CANopen: an empty frame on id 0x080) starts a tick in lockstep; drivers
// answer on their host's id (bgkatz: 0).
inline constexpr std::uint32_t kSyncCanId = 0x080;
inline constexpr ActuatorParameter kReplyCanId{
    "reply_can_id", "", 0.0, 0.0, 2047.0,
    "Standard CAN id the drivers answer on (their host id; bgkatz: 0); not SYNC's 0x080."};
inline constexpr ActuatorParameter kReplyBytes{
    "reply_bytes", "bytes", 6.0, 6.0, 8.0,
    "Size of a driver's reply: 6, or 8 with temperature and error code (newer CubeMars "
    "firmware)."};
inline constexpr ActuatorParameter kBitrate{
    "bitrate_bps", "bit/s", 1e6, 1e4, 1e6, "Bitrate of each bus (classic CAN)."};
inline constexpr ActuatorParameter kMaxBusLoad{
    "max_bus_load", "", 0.8, 0.01, 1.0,
    "Share of a bus's bitrate above which the firmware refuses a configuration."};
inline constexpr ActuatorParameter kArmingTimeout{
    "arming_timeout_ticks", "ticks", 200.0, 1.0, 1e6,
    "Ticks every motor has to answer 'enter motor mode' before the firmware gives up (1 s at "
    "200 Hz)."};
inline constexpr ActuatorParameter kFeedbackTimeout{
    "feedback_timeout_ticks", "ticks", 5.0, 1.0, 1e6,
    "The watchdog: a motor whose newest reply is older than this goes SAFE feedback_timeout "
    "(25 ms at 200 Hz; real drivers answer within a millisecond)."};
inline constexpr ActuatorParameter kEncoderStuckReplies{
    "encoder_stuck_replies", "replies", 3.0, 1.0, 1e6,
    "A stuck encoder: this many replies in a row with the same position while the motor "
    "reports at least encoder_stuck_velocity_rad_s."};
// At 0.5 rad/s and 200 Hz a joint moves 2.5 mrad a tick, about 6.5 steps of the 16-bit
// position over +-12.5 rad, so an unchanged position cannot be motion.
inline constexpr ActuatorParameter kEncoderStuckVelocity{
    "encoder_stuck_velocity_rad_s", "rad/s", 0.5, 1e-3, 1e4,
    "The speed above which an unchanged reported position means a stuck encoder."};
// What a healthy bus can say (the firmware rejects the rest): a driver answers each command once,
// with a velocity within its no-load speed, a position and velocity inside the encoding (never at
// its ends: those are clamped values) and a position that moved no faster than that speed; SYNC is
// an empty frame from one producer, once per control period.
inline constexpr ActuatorParameter kRejectedFeedbackTicks{
    "rejected_feedback_ticks", "ticks", 2.0, 1.0, 1e6,
    "A motor with a rejected reply (implausible, or more than one per command) in this many ticks "
    "in a row goes SAFE implausible_feedback or duplicate_feedback."};
inline constexpr ActuatorParameter kBadSyncFrames{
    "bad_sync_frames", "frames", 2.0, 1.0, 1e6,
    "Frames on the SYNC id that are not empty (no SYNC) after which the firmware goes SAFE "
    "bad_sync."};
inline constexpr ActuatorParameter kEarlySyncFraction{
    "early_sync_fraction", "", 0.25, 0.0, 1.0,
    "A SYNC that follows the previous one sooner than this fraction of the control period comes "
    "from a second SYNC producer: SAFE bad_sync (0: never)."};
inline constexpr ActuatorParameter kJointRangeMargin{
    "joint_range_margin_rad", "rad", 0.1, 0.0, 3.2,
    "How far beyond the weights' joint range a joint may go before the firmware goes SAFE "
    "joint_out_of_range."};
inline constexpr ActuatorParameter kDriverTimeout{
    "driver_timeout_ticks", "ticks", 20.0, 1.0, 1e6,
    "A driver zeroes its torque after this long without a command (the drivers' own "
    "watchdog, emulated by the HIL plant)."};

}  // namespace ep::motor
