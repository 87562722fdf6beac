// The HIL's bit-exact control check: for every lockstep tick in which the firmware ran its
// controller, the command frames it sent must equal what shared/fixed/robot_controller_step.h
// computes from the replies it had received by that tick's SYNC, taken from the bus recording.
// Equal bytes: the only difference allowed is none at all, since the reference quantizes the
// torque to the protocol's 12 bits exactly as the firmware does.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "host/common/candump_file.h"
#include "hil/plant/emulated_motor.h"
#include "shared/fixed/controller_weights.h"
#include "shared/fixed/robot_controller_step.h"

namespace ep::hil {

struct BitExactResult {
  std::uint64_t ticks_checked = 0;   // ticks with a full set of motion commands
  std::uint64_t ticks_matching = 0;
  std::optional<std::uint64_t> first_mismatch_tick;  // counted in SYNC frames
  double max_torque_difference_nm = 0;  // over all checked commands, decoded
  bool passed() const { return ticks_checked > 0 && ticks_matching == ticks_checked; }
};

// `frames`: a lockstep recording (SYNC frames mark the ticks). `motors`: mounting and ranges
// of each joint's motor, as the firmware's actuators file says. The torque-speed envelope is
// the weights' own.
BitExactResult check_bit_exact(const std::vector<LoggedFrame>& frames,
                               const fixed::ControllerWeights& weights,
                               const std::array<MotorSetup, 6>& motors);

}  // namespace ep::hil
