// The joint motors' torque-speed envelope (docs/design.md section 7.2): one definition for
// training, the HIL plant and the firmware's limits.
//
// Motoring (torque and velocity of the same sign): the available torque falls linearly from the
// peak at rest to zero at the no-load speed. Braking (opposite signs): the driver can hold the
// full peak, since back-EMF then helps the current rather than opposing it.
#pragma once

#include <algorithm>
#include <cmath>

namespace ep::motor {

template <typename Scalar>
struct TorqueSpeedLimits {
  Scalar peak_torque_nm;
  Scalar no_load_speed_rad_s;
};

// The torque the motor actually delivers for a commanded torque at joint velocity
// `velocity_rad_s`: the command clamped to the envelope.
template <typename Scalar>
Scalar deliverable_torque_nm(const TorqueSpeedLimits<Scalar>& limits, Scalar commanded_torque_nm,
                             Scalar velocity_rad_s) {
  const bool motoring = commanded_torque_nm * velocity_rad_s > Scalar(0);
  const Scalar available =
      motoring ? limits.peak_torque_nm *
                     std::max(Scalar(0),
                              Scalar(1) - std::abs(velocity_rad_s) / limits.no_load_speed_rad_s)
               : limits.peak_torque_nm;
  return std::clamp(commanded_torque_nm, -available, available);
}

}  // namespace ep::motor
