// The joint motors' torque-speed envelope (DESIGN.md section 3a), the same in training, in the
// HIL plant and in the firmware's limits.
//
// Motoring (torque and velocity of the same sign): the available torque falls linearly from the
// peak at rest to zero at the no-load speed. Braking (opposite signs): the driver can hold the
// full peak, since back-EMF then helps the current rather than opposing it.
#pragma once

#include <algorithm>
#include <cmath>

namespace ep {

struct MotorLimits {
  double peak_torque_nm;
  double no_load_speed_rad_s;
};

// The torque the motor actually delivers for a commanded torque at joint velocity
// `velocity_rad_s`: the command clamped to the envelope.
inline double deliverable_torque_nm(const MotorLimits& limits, double commanded_torque_nm,
                                    double velocity_rad_s) {
  const bool motoring = commanded_torque_nm * velocity_rad_s > 0.0;
  const double available =
      motoring ? limits.peak_torque_nm *
                     std::max(0.0, 1.0 - std::abs(velocity_rad_s) / limits.no_load_speed_rad_s)
               : limits.peak_torque_nm;
  return std::clamp(commanded_torque_nm, -available, available);
}

}  // namespace ep
