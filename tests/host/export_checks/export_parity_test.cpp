// The exported fixed-point controller against the float design it came from (the export's targets):
// on at least 100k observations of simulated walks its torques are within 1% of each actuator's
// range, and in closed loop it walks at least 95% of the float distance over 5000 steps. Both
// figures are printed. Also: the design-level equivalence transform keeps every torque.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "host/common/input_error.h"
#include "host/design/design_file.h"
#include "host/export/calibration.h"
#include "host/export_checks/design_export.h"
#include "host/export_checks/fixed_point_command_source.h"
#include "host/export/scaled_design.h"
#include "host/sim/design_command_source.h"
#include "host/sim/design_model.h"
#include "tests/support/designs.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

constexpr std::size_t kParityObservations = 100000;

std::vector<std::uint64_t> seed_range(std::uint64_t first, int count) {
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(count));
  std::iota(seeds.begin(), seeds.end(), first);
  return seeds;
}

class ExportParity : public ::testing::TestWithParam<MuscleRealization> {};

TEST_P(ExportParity, FixedPointTorquesAndDistanceMatchTheFloatDesign) {
  const DesignFile file = load_design_file(test::trained_design_path());
  const RobotModel robot = load_design_model(file, file.config);
  ExportOptions options;
  options.muscles = GetParam();
  const DesignExport result = export_design(file, robot, options);

  // Walks the calibration never saw, until at least 100k control steps are collected.
  const int episodes =
      int((kParityObservations + std::size_t(file.config.episode.control_steps) - 1) /
          std::size_t(file.config.episode.control_steps));
  ObservationSet observations =
      simulated_observations(robot, result.config, file.design, seed_range(5000, episodes));
  for (int extra = 0; observations.rows() < kParityObservations; ++extra) {
    const ObservationSet more =
        simulated_observations(robot, result.config, file.design, {std::uint64_t(6000 + extra)});
    observations.values.insert(observations.values.end(), more.values.begin(), more.values.end());
  }
  const TorqueParity torque = torque_parity(file.design, result.config.episode.muscles,
                                            result.weights, result.config.actuator, observations);
  const ClosedLoopParity closed = closed_loop_parity(robot, result.config, file.design,
                                                     result.robot_design, result.weights,
                                                     seed_range(1000, 5));
  std::printf("mode %s: open loop %zu observations, largest torque error %.4f%% of range; "
              "closed loop 5 seeds x %d steps, worst fixed/float distance %.2f%%\n",
              body::muscle_realization_name(GetParam()), torque.observations,
              100.0 * torque.worst_error_of_range, result.config.episode.control_steps,
              100.0 * closed.worst_ratio);
  EXPECT_GE(torque.observations, kParityObservations);
  for (std::size_t joint = 0; joint < torque.largest_error_of_range.size(); ++joint) {
    EXPECT_LE(torque.largest_error_of_range[joint], kTorqueParityTarget)
        << robot::kActuatedJointNames[joint];
  }
  EXPECT_EQ(result.config.episode.control_steps, 5000);
  for (std::size_t index = 0; index < closed.seeds.size(); ++index) {
    EXPECT_GE(closed.fixed_distance_m[index], kDistanceParityTarget * closed.float_distance_m[index])
        << "seed " << closed.seeds[index];
    EXPECT_FALSE(closed.fixed_fell[index]) << "seed " << closed.seeds[index];
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, ExportParity,
                         ::testing::Values(MuscleRealization::physical,
                                           MuscleRealization::emulated),
                         [](const auto& mode) {
                           return std::string(body::muscle_realization_name(mode.param));
                         });

TEST(ScaledDesign, KeepsEveryTorqueForRandomStatesInBothMuscleModes) {
  const Design design = load_design_file(test::trained_design_path()).design;
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  std::uniform_real_distribution<double> velocity(-20.0, 20.0);
  std::uniform_real_distribution<double> scale(0.05, 5.0);
  for (const MuscleRealization muscles : {MuscleRealization::physical, MuscleRealization::emulated}) {
    for (int trial = 0; trial < 200; ++trial) {
      const double a = scale(random);
      const Design scaled = scaled_design(design, a);
      DesignCommandSource original(design, muscles);
      DesignCommandSource transformed(scaled, muscles);
      std::vector<double> observation(12);
      for (int joint = 0; joint < 6; ++joint) {
        observation[std::size_t(joint)] = angle(random);
        observation[std::size_t(joint + 6)] = velocity(random);
      }
      JointArray torque{};
      JointArray scaled_torque{};
      body::RobotMuscleVector<double> force{};
      body::RobotMuscleVector<double> scaled_force{};
      original.command(observation, torque, force);
      transformed.command(observation, scaled_torque, scaled_force);
      for (std::size_t joint = 0; joint < torque.size(); ++joint) {
        ASSERT_NEAR(scaled_torque[joint], torque[joint], 1e-9 * (1.0 + std::abs(torque[joint])));
      }
      EXPECT_NEAR(scaled_force[3], force[3] / a, 1e-9 * (1.0 + std::abs(force[3] / a)));
    }
  }
}

TEST(ScaledDesign, MakesTheLargestPulleyTheBound) {
  const Design design = load_design_file(test::trained_design_path()).design;
  const double a = pulley_scale_for_radius(*design.body, 0.025);
  EXPECT_NEAR(largest_moment_arm_m(*scaled_design(design, a).body), 0.025, 1e-15);
  EXPECT_THROW(pulley_scale_for_radius(*design.body, 0.0), InputError);
  EXPECT_THROW(scaled_design(test::random_conventional_design(1, 4, 1.0), 0.5), InputError);
}

TEST(ConventionalExport, DrivesTheJointsDirectlyWithinTheParityTarget) {
  DesignFile file = load_design_file(test::trained_design_path());
  file.design = test::random_conventional_design(3, 16, 4.0);
  file.config.episode.control_steps = 400;  // random weights: a short, falling walk suffices
  const RobotModel robot = load_design_model(file, file.config);
  const ObservationSet calibration =
      simulated_observations(robot, file.config, file.design, seed_range(3000, 4));
  const TensorRanges ranges =
      measure_tensor_ranges(file.design, file.config.episode.muscles, calibration);
  QuantizationRequest request{&file.design, &ranges, &file.config, &robot, ActuatorMap{}, {}, {}};
  const fixed::ControllerWeights weights = quantize_controller(request);
  EXPECT_EQ(weights.output, fixed::ControllerOutput::joint_torques);
  EXPECT_STREQ(weights.mode_name(), "direct");
  const TorqueParity torque =
      torque_parity(file.design, file.config.episode.muscles, weights, file.config.actuator,
                    simulated_observations(robot, file.config, file.design, seed_range(4000, 4)));
  EXPECT_GT(torque.observations, 0u);
  EXPECT_LE(torque.worst_error_of_range, kTorqueParityTarget);
}

TEST(DesignExport, RefusesADesignWithAPhaseClock) {
  DesignFile file = load_design_file(test::trained_design_path());
  const RobotModel robot = load_design_model(file, file.config);
  file.config.observation.phase_clock_hz = 1.5;
  EXPECT_THROW(export_design(file, robot, ExportOptions{}), InputError);
}

TEST(ControllerQuantizer, RefusesWhatTheFirmwareCannotRun) {
  DesignFile file = load_design_file(test::trained_design_path());
  const RobotModel robot = load_design_model(file, file.config);
  const Design wide = test::random_conventional_design(4, fixed::kMaxLayerWidth + 1, 1.0);
  TensorRanges ranges;
  ranges.observation = 10.0;
  ranges.layer_output = {1.0, 5.0};
  ranges.torque_nm = 5.0;
  QuantizationRequest request{&wide, &ranges, &file.config, &robot, ActuatorMap{}, {}, {}};
  EXPECT_THROW(quantize_controller(request), InputError);
  const Design narrow = test::random_conventional_design(4, 8, 1.0);
  request.design = &narrow;
  request.actuators.can_id = {1, 2, 3, 4, 5, 5};
  EXPECT_THROW(quantize_controller(request), InputError);
  request.actuators.can_id = {1, 2, 3, 4, 5, 6};
  request.actuators.direction = {1, 1, 0, 1, 1, 1};
  EXPECT_THROW(quantize_controller(request), InputError);
}

}  // namespace
}  // namespace ep
