#include "host/export/calibration.h"

#include <algorithm>
#include <cmath>

#include "host/control/observation.h"
#include "host/sim/design_command_source.h"
#include "host/sim/episode_runner.h"

namespace ep {
namespace {

void widen(double& range, double value) { range = std::max(range, std::abs(value)); }

}  // namespace

ObservationSet simulated_observations(const RobotModel& robot, const RunConfig& config,
                                      const Design& design,
                                      const std::vector<std::uint64_t>& seeds) {
  EpisodeRunner runner(robot, config);
  ObservationSet set;
  set.size = observation_size(config.observation);
  EpisodeRecording recording;
  std::vector<double> observation(std::size_t(set.size));
  for (const std::uint64_t seed : seeds) {
    runner.run(design, seed, &recording);
    for (const StepRecord& step : recording.steps) {
      build_observation(config.observation, step.angle_rad, step.velocity_rad_s, step.time_s,
                        observation);
      set.values.insert(set.values.end(), observation.begin(), observation.end());
    }
  }
  return set;
}

TensorRanges measure_tensor_ranges(const Design& design, MuscleRealization muscles,
                                   const ObservationSet& observations) {
  const std::vector<DenseLayer>& layers = design.controller.layers();
  TensorRanges ranges;
  ranges.layer_output.assign(layers.size(), 0.0);
  DesignCommandSource command(design, muscles);
  const bool embodied = design.kind == ControllerKind::embodied;
  const body::LegBody<double> leg_body =
      embodied ? body::make_leg_body(*design.body) : body::LegBody<double>{};
  std::vector<double> input;
  std::vector<double> output;
  for (std::size_t row = 0; row < observations.rows(); ++row) {
    const std::span<const double> observation = observations.row(row);
    for (const double value : observation) widen(ranges.observation, value);
    input.assign(observation.begin(), observation.end());
    for (std::size_t index = 0; index < layers.size(); ++index) {
      output.resize(std::size_t(layers[index].outputs));
      evaluate_dense_layer(layers[index], input, output);
      for (const double value : output) widen(ranges.layer_output[index], value);
      input.swap(output);
    }
    JointArray torque{};
    body::RobotMuscleVector<double> active{};
    command.command(observation, torque, active);
    for (const double value : torque) widen(ranges.torque_nm, value);
    if (!embodied) continue;
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      body::JointVector<double> angle{};
      std::copy_n(observation.begin() + robot::actuated_joint_index(leg, 0), angle.size(),
                  angle.begin());
      const auto extension = body::muscle_extension_m(leg_body, angle);
      const auto tension = body::passive_tension_n(leg_body, extension);
      const auto leg_active = body::leg_muscles(active, leg);
      for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
        const std::size_t index = std::size_t(muscle);
        widen(ranges.extension_m, extension[index]);
        widen(ranges.stretch, std::max(0.0, leg_body.stiffness[index] * extension[index]));
        widen(ranges.tension_n, tension[index]);
        widen(ranges.muscle_force_n, leg_active[index]);
        widen(ranges.muscle_force_n, leg_active[index] - tension[index]);
      }
    }
  }
  return ranges;
}

}  // namespace ep
