// Calibration of the fixed-point formats: the observations a design meets when it walks in
// simulation, and the largest magnitude every tensor of its forward pass takes on them.
#pragma once

#include <cstdint>
#include <vector>

#include "host/config/run_config.h"
#include "host/design/design.h"
#include "host/sim/robot_model.h"

namespace ep {

// Observations, one row of `size` values per control step (host/control/observation.h).
struct ObservationSet {
  int size = 0;
  std::vector<double> values;  // (rows x size), row-major
  std::size_t rows() const { return size ? values.size() / std::size_t(size) : 0; }
  std::span<const double> row(std::size_t index) const {
    return std::span(values).subspan(index * std::size_t(size), std::size_t(size));
  }
};

// Runs `design` for one episode per seed (all its control steps, or until it falls) and
// collects the observation of every control step.
ObservationSet simulated_observations(const RobotModel& robot, const RunConfig& config,
                                      const Design& design, const std::vector<std::uint64_t>& seeds);

// Largest |value| of each tensor over a set of observations.
struct TensorRanges {
  double observation = 0;
  std::vector<double> layer_output;  // per layer, after its activation
  // Embodied designs: the body network at the observed angles (both legs).
  double extension_m = 0;     // z1 = R theta + b
  double stretch = 0;         // u = ReLU(K z1) [sqrt(N)]
  double tension_n = 0;       // p = u^2
  double muscle_force_n = 0;  // f_a - p, and f_a itself
  double torque_nm = 0;       // the commanded joint torque before the motor limits
};

// The ranges of `design`'s tensors on `observations`; `muscles` decides what the commanded
// torque includes (physical: R^T f_a; emulated: the whole body network).
TensorRanges measure_tensor_ranges(const Design& design, MuscleRealization muscles,
                                   const ObservationSet& observations);

}  // namespace ep
