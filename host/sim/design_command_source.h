// A design's own controller, in double precision, as the command source of an episode: what
// training and evaluation run (host/sim/episode_runner.h has the data flow), and the float
// reference the fixed-point controller is checked against.
#pragma once

#include <span>
#include <vector>

#include "host/design/design.h"
#include "host/sim/command_source.h"

namespace ep {

class DesignCommandSource final : public CommandSource {
 public:
  // `design` must outlive this. Throws InputError for an embodied design without a body.
  DesignCommandSource(const Design& design, MuscleRealization muscles);

  // embodied:     f_a (20) -> per leg R^T f_a (physical muscles) or the whole body network
  //               R^T(-ReLU2(K(R theta + b)) + f_a) at the observed angles (emulated)
  // conventional: the controller's output is the torque.
  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override;

 private:
  const Design& design_;
  bool physical_muscles_;
  body::LegBody<double> leg_body_{};
  std::vector<double> output_;
  std::vector<double> scratch_;
};

}  // namespace ep
