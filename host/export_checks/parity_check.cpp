#include "host/export_checks/parity_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/export_checks/fixed_point_command_source.h"
#include "host/sim/design_command_source.h"
#include "host/sim/episode_runner.h"
#include "shared/motor/torque_speed_envelope.h"

namespace ep {

TorqueParity torque_parity(const Design& design, MuscleRealization muscles,
                           const fixed::ControllerWeights& weights, const ActuatorConfig& actuator,
                           const ObservationSet& observations) {
  DesignCommandSource float_command(design, muscles);
  FixedPointCommandSource fixed_command(weights);
  TorqueParity parity;
  parity.observations = observations.rows();
  JointArray float_torque{};
  JointArray fixed_torque{};
  body::RobotMuscleVector<double> active{};
  for (std::size_t row = 0; row < observations.rows(); ++row) {
    float_command.command(observations.row(row), float_torque, active);
    fixed_command.command(observations.row(row), fixed_torque, active);
    // Both as the motors would deliver them: the float torque within the design's envelope at
    // the observed velocity; the fixed one is already (robot_controller_step).
    const std::span<const double> velocity =
        observations.row(row).subspan(float_torque.size(), float_torque.size());
    for (std::size_t joint = 0; joint < float_torque.size(); ++joint) {
      const motor::TorqueSpeedLimits<double> limits{actuator.peak_torque_nm[joint],
                                                    actuator.no_load_speed_rad_s[joint]};
      const double error = std::abs(
          motor::deliverable_torque_nm(limits, float_torque[joint], velocity[joint]) -
          fixed_torque[joint]);
      parity.largest_error_nm[joint] = std::max(parity.largest_error_nm[joint], error);
    }
  }
  for (std::size_t joint = 0; joint < parity.largest_error_nm.size(); ++joint) {
    parity.largest_error_of_range[joint] =
        parity.largest_error_nm[joint] / (2.0 * actuator.peak_torque_nm[joint]);
    parity.worst_error_of_range =
        std::max(parity.worst_error_of_range, parity.largest_error_of_range[joint]);
  }
  return parity;
}

ClosedLoopParity closed_loop_parity(const RobotModel& robot, const RunConfig& config,
                                    const Design& design, const Design& plant_design,
                                    const fixed::ControllerWeights& weights,
                                    const std::vector<std::uint64_t>& seeds) {
  EpisodeRunner runner(robot, config);
  FixedPointCommandSource fixed_command(weights);
  ClosedLoopParity parity;
  parity.seeds = seeds;
  parity.worst_ratio = std::numeric_limits<double>::infinity();
  for (const std::uint64_t seed : seeds) {
    const EpisodeResult reference = runner.run(design, seed);
    const EpisodeResult fixed_result = runner.run(plant_design, seed, nullptr, &fixed_command);
    parity.float_distance_m.push_back(reference.distance_m);
    parity.fixed_distance_m.push_back(fixed_result.distance_m);
    parity.fixed_fell.push_back(fixed_result.fell);
    parity.worst_ratio =
        std::min(parity.worst_ratio, fixed_result.distance_m / reference.distance_m);
  }
  return parity;
}

}  // namespace ep
