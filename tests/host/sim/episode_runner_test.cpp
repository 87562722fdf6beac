// The episode runner (host/sim/episode_runner.h): reproducibility, the reward's bookkeeping,
// the actuator envelope, the two muscle realizations, falls, and bad designs.
#include "host/sim/episode_runner.h"

#include <cmath>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/control/observation.h"
#include "shared/motor/torque_speed_envelope.h"
#include "tests/support/designs.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

RunConfig short_config(int control_steps) {
  RunConfig config = default_run_config();
  config.episode.control_steps = control_steps;
  return config;
}

RobotModel load_robot(const RunConfig& config) {
  RobotModel robot = RobotModel::load(test::model_path(), config);
  return robot;
}

// Bitwise comparison: "bit-identical" means every double is the same bit pattern.
template <typename T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_results(const EpisodeResult& a, const EpisodeResult& b) {
  return same_bits(a.distance_m, b.distance_m) && same_bits(a.lateral_drift_m, b.lateral_drift_m) &&
         same_bits(a.reward, b.reward) && same_bits(a.energy_penalty, b.energy_penalty) &&
         same_bits(a.negative_penalty, b.negative_penalty) &&
         same_bits(a.l1_penalty, b.l1_penalty) && a.steps == b.steps && a.fell == b.fell &&
         a.success == b.success && same_bits(a.mean_joint_power_w, b.mean_joint_power_w) &&
         same_bits(a.peak_motor_power_w, b.peak_motor_power_w) &&
         same_bits(a.rms_motor_torque_nm, b.rms_motor_torque_nm);
}

TEST(EpisodeRunner, SameSeedGivesBitIdenticalResultsAndRecordings) {
  const RunConfig config = short_config(1500);
  const RobotModel robot = load_robot(config);
  const Design design = test::hand_made_design();
  EpisodeRunner first(robot, config);
  EpisodeRunner second(robot, config);
  EpisodeRecording recording_a;
  EpisodeRecording recording_b;
  const EpisodeResult a = first.run(design, 42, &recording_a);
  first.run(design, 7);  // a different episode in between must leave no trace
  const EpisodeResult b = first.run(design, 42, &recording_b);
  const EpisodeResult c = second.run(design, 42);
  EXPECT_TRUE(same_results(a, b));
  EXPECT_TRUE(same_results(a, c));
  ASSERT_EQ(recording_a.steps.size(), recording_b.steps.size());
  EXPECT_TRUE(recording_a.steps == recording_b.steps);
  EXPECT_EQ(recording_a.applied_torque_nm, recording_b.applied_torque_nm);
}

TEST(EpisodeRunner, ResultsAreBitIdenticalAcrossThreads) {
  const RunConfig config = short_config(1000);
  const RobotModel robot = load_robot(config);
  const Design design = test::hand_made_design();
  constexpr int kSeeds = 4;
  std::vector<EpisodeResult> sequential;
  {
    EpisodeRunner runner(robot, config);
    for (int seed = 0; seed < kSeeds; ++seed) sequential.push_back(runner.run(design, seed));
  }
  // Four threads share the model and the design; each runs all seeds, in its own order.
  std::vector<std::vector<EpisodeResult>> threaded(4, std::vector<EpisodeResult>(kSeeds));
  std::vector<std::thread> threads;
  for (int thread = 0; thread < 4; ++thread) {
    threads.emplace_back([&, thread] {
      EpisodeRunner runner(robot, config);
      for (int index = 0; index < kSeeds; ++index) {
        const int seed = (index + thread) % kSeeds;
        threaded[std::size_t(thread)][std::size_t(seed)] = runner.run(design, std::uint64_t(seed));
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int thread = 0; thread < 4; ++thread) {
    for (int seed = 0; seed < kSeeds; ++seed) {
      EXPECT_TRUE(same_results(sequential[std::size_t(seed)],
                               threaded[std::size_t(thread)][std::size_t(seed)]))
          << "thread " << thread << " seed " << seed;
    }
  }
}

TEST(EpisodeRunner, SeedsDrawInitialAnglesInsideTheConfiguredRanges) {
  RunConfig config = short_config(1);
  config.episode.initial_angle_min_rad = {-0.3, -0.2, -0.1, 0.0, 0.1, -0.5};
  config.episode.initial_angle_max_rad = {-0.1, 0.2, 0.1, 0.3, 0.4, 0.5};
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const Design design = test::hand_made_design();
  std::vector<JointArray> starts;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    EpisodeRecording recording;
    runner.run(design, seed, &recording);
    JointArray start{};
    for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
      start[std::size_t(joint)] =
          recording.initial_qpos[std::size_t(robot.joints()[std::size_t(joint)].qpos_address)];
      EXPECT_GE(start[std::size_t(joint)],
                config.episode.initial_angle_min_rad[std::size_t(joint)]);
      EXPECT_LE(start[std::size_t(joint)],
                config.episode.initial_angle_max_rad[std::size_t(joint)]);
    }
    for (const JointArray& earlier : starts) EXPECT_NE(earlier, start) << "seed " << seed;
    starts.push_back(start);
  }
}

TEST(EpisodeRunner, StartsAboveTheFloorWhateverTheInitialAngles) {
  RunConfig config = short_config(1);
  config.episode.initial_angle_min_rad = {-0.6, -0.6, -0.6, -0.6, -0.6, -0.6};
  config.episode.initial_angle_max_rad = {0.6, 0.6, 0.6, 0.6, 0.6, 0.6};
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  DataHandle data(mj_makeData(&robot.model()));
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    EpisodeRecording recording;
    runner.run(test::hand_made_design(), seed, &recording);
    std::copy(recording.initial_qpos.begin(), recording.initial_qpos.end(), data->qpos);
    mj_forward(&robot.model(), data.get());
    for (int contact = 0; contact < data->ncon; ++contact) {
      EXPECT_GE(data->contact[contact].dist, -1e-9) << "seed " << seed;
    }
  }
}

TEST(EpisodeRunner, RewardIsDistanceMinusItsPenalties) {
  const RunConfig config = short_config(2000);
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const EpisodeResult result = runner.run(test::hand_made_design(), 0);
  ASSERT_FALSE(result.fell);
  EXPECT_DOUBLE_EQ(
      result.reward,
      result.distance_m - (result.energy_penalty + result.negative_penalty + result.l1_penalty));
  // Without a fall, P_E = alpha/T * sum_t power_t is alpha times the mean power.
  EXPECT_NEAR(result.energy_penalty, config.reward.alpha * result.mean_joint_power_w,
              1e-9 * result.energy_penalty);
  EXPECT_GT(result.energy_penalty, 0.0);
  EXPECT_EQ(result.negative_penalty, 0.0);          // all magnitudes positive in the shipped design
  EXPECT_DOUBLE_EQ(result.l1_penalty, 0.1 * 0.37);  // gamma * sum r_i
}

TEST(EpisodeRunner, HandMadeDesignWalksForward) {
  const RunConfig config = short_config(2000);  // 10 s
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const EpisodeResult result = runner.run(test::hand_made_design(), 0);
  EXPECT_FALSE(result.fell);
  EXPECT_GT(result.distance_m, 2.0);
  EXPECT_LT(std::abs(result.lateral_drift_m), 0.5 * result.distance_m);
}

TEST(EpisodeRunner, MotorTorqueStaysInsideTheTorqueSpeedEnvelope) {
  RunConfig config = short_config(1500);
  config.actuator.peak_torque_nm = {4, 4, 4, 3, 3, 3};
  config.actuator.rated_torque_nm.fill(2.0);
  config.actuator.no_load_speed_rad_s.fill(10.0);
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  EpisodeRecording recording;
  const EpisodeResult result =
      runner.run(test::random_conventional_design(3, 8, 30.0), 3, &recording);
  ASSERT_GT(result.steps, 100);
  int limited = 0;
  for (const StepRecord& record : recording.steps) {
    for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
      const std::size_t j = std::size_t(joint);
      const motor::TorqueSpeedLimits<double> limits{config.actuator.peak_torque_nm[j],
                               config.actuator.no_load_speed_rad_s[j]};
      EXPECT_EQ(
          record.motor_torque_nm[j],
          motor::deliverable_torque_nm(limits, record.commanded_torque_nm[j], record.velocity_rad_s[j]));
      EXPECT_LE(std::abs(record.motor_torque_nm[j]), limits.peak_torque_nm);
      limited += record.motor_torque_nm[j] != record.commanded_torque_nm[j];
    }
  }
  EXPECT_GT(limited, 100) << "the test should drive the motors into their limits";
}

TEST(EpisodeRunner, PhysicalMusclesAddTheSpringTorqueOutsideTheMotors) {
  const RunConfig config = short_config(500);
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const Design design = test::hand_made_design();
  EpisodeRecording recording;
  runner.run(design, 1, &recording);
  const body::LegBody<double> leg = body::make_leg_body(*design.body);
  ASSERT_EQ(recording.applied_torque_nm.size(), recording.steps.size() * 2);
  for (const StepRecord& record : recording.steps) {
    const JointArray& applied = recording.applied_torque_nm[std::size_t(record.step) * 2];
    JointArray passive{};
    JointArray driven{};
    for (int side = 0; side < robot::kLegCount; ++side) {
      const auto active = body::leg_muscles(record.active_force_n, side);
      body::set_leg_joints(
          passive, side,
          body::passive_joint_torque_nm(leg, body::leg_joints(record.angle_rad, side)));
      body::set_leg_joints(driven, side, body::joint_torque_from_muscle_force_nm(leg, active));
    }
    EXPECT_EQ(record.passive_torque_nm, passive);
    EXPECT_EQ(record.commanded_torque_nm, driven);
    for (std::size_t joint = 0; joint < applied.size(); ++joint) {
      EXPECT_EQ(applied[joint], record.motor_torque_nm[joint] + record.passive_torque_nm[joint]);
    }
  }
}

TEST(EpisodeRunner, EmulatedMusclesSendTheWholeBodyNetworkThroughTheMotors) {
  RunConfig config = short_config(500);
  config.episode.muscles = MuscleRealization::emulated;
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const Design design = test::hand_made_design();
  EpisodeRecording recording;
  runner.run(design, 1, &recording);
  const body::LegBody<double> leg = body::make_leg_body(*design.body);
  for (const StepRecord& record : recording.steps) {
    JointArray whole{};
    for (int side = 0; side < robot::kLegCount; ++side) {
      body::set_leg_joints(whole, side,
                           body::joint_torque_nm(leg, body::leg_joints(record.angle_rad, side),
                                                 body::leg_muscles(record.active_force_n, side)));
    }
    EXPECT_EQ(record.commanded_torque_nm, whole);
    EXPECT_EQ(record.passive_torque_nm, JointArray{});
  }
}

TEST(EpisodeRunner, SlackBodyWithNoActiveForceDoesNoWork) {
  const RunConfig config = short_config(800);
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const EpisodeResult result =
      runner.run(test::constant_force_design(test::slack_body(), std::vector<double>(20, 0.0)), 0);
  EXPECT_EQ(result.mean_joint_power_w, 0.0);
  EXPECT_EQ(result.energy_penalty, 0.0);
  EXPECT_EQ(result.peak_motor_power_w, 0.0);
  EXPECT_LT(std::abs(result.distance_m), 0.2) << "an unpowered robot should not travel";
}

TEST(EpisodeRunner, FallingEndsTheEpisodeEarly) {
  RunConfig config = short_config(1000);
  config.episode.fall_torso_height_m = 0.5;  // above the standing height: fallen at once
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const EpisodeResult result = runner.run(test::hand_made_design(), 0);
  EXPECT_TRUE(result.fell);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.steps, 1);
}

TEST(EpisodeRunner, TiltingPastTheLimitIsAFall) {
  RunConfig config = short_config(1000);
  config.episode.fall_tilt_rad = 0.05;
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  // Unpowered with no springs the legs fold and the torso pitches back by more than 0.05 rad.
  const EpisodeResult result =
      runner.run(test::constant_force_design(test::slack_body(), std::vector<double>(20, 0.0)), 0);
  EXPECT_TRUE(result.fell);
  EXPECT_LT(result.steps, 1000);
  EXPECT_GT(result.steps, 1);
}

TEST(EpisodeRunner, RejectsADesignThatDoesNotFitTheObservation) {
  RunConfig config = short_config(10);
  config.observation.phase_clock_hz = 1.5;  // 14 inputs
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  EXPECT_THROW(runner.run(test::hand_made_design(), 0), InputError);
}

TEST(EpisodeRunner, RejectsAModelSetToAnotherPhysicsStep) {
  const RunConfig config = short_config(10);
  RunConfig other_step = config;
  other_step.episode.physics_step_s = 0.001;
  const RobotModel robot = RobotModel::load(test::model_path(), other_step);
  EXPECT_THROW(EpisodeRunner(robot, config), InputError);
}

TEST(EpisodeRunner, ConventionalDesignHasNoBodyPenalties) {
  const RunConfig config = short_config(300);
  const RobotModel robot = load_robot(config);
  EpisodeRunner runner(robot, config);
  const EpisodeResult result = runner.run(test::random_conventional_design(1, 4, 2.0), 0);
  EXPECT_EQ(result.negative_penalty, 0.0);
  EXPECT_EQ(result.l1_penalty, 0.0);
  EXPECT_GT(result.mean_motor_power_w, 0.0);
}

}  // namespace
}  // namespace ep
