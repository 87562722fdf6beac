// The variations file (host/config/variations_file.h): the shipped files read, every key lands
// where it says, and bad files are refused naming the file and the key.
#include "host/config/variations_file.h"

#include <string>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

const std::filesystem::path kVariations = test::source_dir() / "models" / "variations";
const std::string kHeader = "format = \"ep-variations\"\nversion = 1\n";

TEST(VariationsFile, TheShippedDefaultHoldsTheRangesItDocuments) {
  const RobotVariations variations = read_variations_file(kVariations / "default.toml");
  EXPECT_EQ(variations.ground_friction.min, 0.5);
  EXPECT_EQ(variations.ground_friction.max, 1.25);
  EXPECT_EQ(variations.link_mass_scale.max, 1.2);
  EXPECT_EQ(variations.torso_payload_kg.max, 1.0);
  EXPECT_EQ(variations.joint_damping_scale.min, 0.5);
  EXPECT_EQ(variations.joint_coulomb_friction_nm.max, 0.1);
  EXPECT_EQ(variations.rotor_armature_scale.max, 1.25);
  EXPECT_EQ(variations.motor_torque_scale.min, 0.8);
  EXPECT_EQ(variations.latency_periods.max, 2.0);
  EXPECT_TRUE(variations.quantize_sensing);
  EXPECT_EQ(variations.spring_rate_percent.min, -10.0);
  EXPECT_EQ(variations.natural_length_mm.max, 1.0);
  EXPECT_EQ(variations.pulley_radius_mm.min, -0.2);
  EXPECT_EQ(variations.max_pulley_radius_mm, 30.0);
}

TEST(VariationsFile, TheNominalFileFixesEveryQuantityAtTheModelsValue) {
  const RobotVariations nominal = read_variations_file(kVariations / "nominal.toml");
  const RobotVariations defaults{};
  for (const auto& [read, expected] : {std::pair{nominal.ground_friction, defaults.ground_friction},
                                       {nominal.link_mass_scale, defaults.link_mass_scale},
                                       {nominal.joint_damping_scale, defaults.joint_damping_scale},
                                       {nominal.motor_torque_scale, defaults.motor_torque_scale},
                                       {nominal.latency_periods, defaults.latency_periods},
                                       {nominal.natural_length_mm, defaults.natural_length_mm}}) {
    EXPECT_TRUE(read.fixed());
    EXPECT_EQ(read.min, expected.min);
  }
  EXPECT_FALSE(nominal.quantize_sensing);
}

TEST(VariationsFile, MissingKeysKeepTheNominalValue) {
  test::TemporaryDirectory directory;
  const RobotVariations variations = read_variations_file(
      directory.write("v.toml", kHeader + "[ground]\nfriction = [0.4, 0.6]\n"));
  EXPECT_EQ(variations.ground_friction.min, 0.4);
  EXPECT_TRUE(variations.link_mass_scale.fixed());
  EXPECT_EQ(variations.link_mass_scale.min, 1.0);
}

void expect_refused(const std::string& body, const std::string& named) {
  test::TemporaryDirectory directory;
  const std::filesystem::path path = directory.write("bad.toml", body);
  try {
    read_variations_file(path);
    FAIL() << "accepted:\n" << body;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(named), std::string::npos) << message;
    EXPECT_NE(message.find("bad.toml"), std::string::npos) << message;
  }
}

TEST(VariationsFile, RefusesBadFilesNamingTheFileAndTheKey) {
  expect_refused("version = 1\n", "format");
  // The header alone would be the model itself, silently.
  expect_refused(kHeader, "names no quantity");
  expect_refused(kHeader + "[ground]\nfriction = [1.2, 0.5]\n", "ground.friction has min");
  expect_refused(kHeader + "[ground]\nfriction = [-0.1, 0.5]\n", "ground.friction must lie");
  expect_refused(kHeader + "[mass]\nlink_scale = [-1.0, 1.0]\n", "mass.link_scale");
  expect_refused(kHeader + "[mass]\ntorso_payload_kg = [-1.0, 0.0]\n", "mass.torso_payload_kg");
  expect_refused(kHeader + "[joints]\ndamping_scale = [-1.0, 1.0]\n", "joints.damping_scale");
  expect_refused(kHeader + "[joints]\nstiffness = [1, 2]\n", "unknown key 'joints.stiffness'");
  expect_refused(kHeader + "[wind]\nspeed = [0, 1]\n", "unknown key 'wind'");
  expect_refused(kHeader + "[motors]\nlatency_periods = [0, 1.5]\n", "latency_periods");
  expect_refused(kHeader + "[motors]\ntorque_scale = 1.0\n", "motors.torque_scale must be a range");
  expect_refused(kHeader + "[sensing]\nquantize = 1\n", "sensing.quantize");
  expect_refused(kHeader + "[muscles]\nspring_rate_percent = [-100, 10]\n", "spring_rate_percent");
  expect_refused(kHeader + "[muscles]\nmax_pulley_radius_mm = 0\n", "max_pulley_radius_mm");
  expect_refused(kHeader + "[ground\n", "line");
}

// What ep retune writes: the shipped ranges and one robot's measured muscles, read back to the
// same values (every number printed with all its digits).
TEST(VariationsFile, WritesAFileThatReadsBackToTheSameVariations) {
  RobotVariations written = read_variations_file(kVariations / "default.toml");
  written.spring_rate_percent = written.natural_length_mm = written.pulley_radius_mm = {0, 0};
  MeasuredMuscles measured{};
  double value = 0.1;
  for (auto& leg : measured) {
    for (MeasuredMuscle& muscle : leg) {
      muscle = {value, -value / 3.0, {value / 7.0, 0.0, -value / 11.0}};
      value += 0.37;
    }
  }
  written.measured_muscles = measured;
  test::TemporaryDirectory directory;
  const auto path = directory.write("robot.toml", variations_toml(written));
  const RobotVariations read = read_variations_file(path);
  EXPECT_EQ(read.ground_friction.max, written.ground_friction.max);
  EXPECT_EQ(read.latency_periods.max, written.latency_periods.max);
  EXPECT_EQ(read.quantize_sensing, written.quantize_sensing);
  ASSERT_TRUE(read.measured_muscles.has_value());
  for (std::size_t leg = 0; leg < measured.size(); ++leg) {
    for (std::size_t row = 0; row < measured[leg].size(); ++row) {
      const MeasuredMuscle& got = (*read.measured_muscles)[leg][row];
      EXPECT_EQ(got.spring_rate_percent, measured[leg][row].spring_rate_percent);
      EXPECT_EQ(got.natural_length_mm, measured[leg][row].natural_length_mm);
      EXPECT_EQ(got.pulley_radius_mm, measured[leg][row].pulley_radius_mm);
    }
  }
  // Without measured muscles the ranges are written instead.
  const RobotVariations shipped = read_variations_file(kVariations / "default.toml");
  const RobotVariations again =
      read_variations_file(directory.write("ranges.toml", variations_toml(shipped)));
  EXPECT_FALSE(again.measured_muscles.has_value());
  EXPECT_EQ(again.quantize_sensing, shipped.quantize_sensing);
  EXPECT_EQ(again.max_pulley_radius_mm, shipped.max_pulley_radius_mm);
  for (ValueSpan RobotVariations::*span :
       {&RobotVariations::ground_friction, &RobotVariations::link_mass_scale,
        &RobotVariations::torso_payload_kg, &RobotVariations::joint_damping_scale,
        &RobotVariations::joint_coulomb_friction_nm, &RobotVariations::rotor_armature_scale,
        &RobotVariations::motor_torque_scale, &RobotVariations::latency_periods,
        &RobotVariations::velocity_noise_rad_s, &RobotVariations::spring_rate_percent,
        &RobotVariations::natural_length_mm, &RobotVariations::pulley_radius_mm}) {
    EXPECT_EQ((again.*span).min, (shipped.*span).min);
    EXPECT_EQ((again.*span).max, (shipped.*span).max);
  }
}

TEST(VariationsFile, RefusesMeasuredMusclesThatAreIncompleteUnknownOrBesideRanges) {
  std::string all;
  for (const char* side : {"_l", "_r"}) {
    for (const char* name : {"hip_extensor", "knee_extensor", "ankle_extensor", "hip_knee_extensor",
                             "hip_knee_flexor", "knee_ankle_extensor", "knee_ankle_flexor",
                             "hip_flexor", "knee_flexor", "ankle_flexor"}) {
      all += std::string(all.empty() ? "" : ",\n") + "  {muscle = \"" + name + side +
             "\", spring_rate_percent = 1.0, natural_length_mm = 0.5, "
             "pulley_radius_mm = [0.1, 0.0, 0.0]}";
    }
  }
  const std::string complete = kHeader + "[muscles]\nmeasured = [\n" + all + "\n]\n";
  test::TemporaryDirectory directory;
  EXPECT_TRUE(read_variations_file(directory.write("ok.toml", complete)).measured_muscles);
  const std::size_t last = all.rfind(",\n");
  expect_refused(kHeader + "[muscles]\nmeasured = [\n" + all.substr(0, last) + "\n]\n",
                 "ankle_flexor_r is missing");
  expect_refused(kHeader + "[muscles]\nmeasured = [{muscle = \"tail_l\"}]\n",
                 "unknown muscle 'tail_l'");
  expect_refused(kHeader + "[muscles]\nnatural_length_mm = [-1, 1]\nmeasured = [\n" + all + "\n]\n",
                 "drop the muscles' ranges");
  std::string twice = all;
  twice.replace(twice.find("knee_extensor_l"), 15, "hip_extensor_l");
  expect_refused(kHeader + "[muscles]\nmeasured = [\n" + twice + "\n]\n", "given twice");
}

TEST(VariationsFile, ReadsEachJointsMotorsAndLinksOwnRanges) {
  test::TemporaryDirectory directory;
  const RobotVariations variations = read_variations_file(directory.write(
      "own.toml", kHeader +
                      "[joints]\ndamping_scale = [0.5, 2.0]\n"
                      "[joints.knee_r]\ndamping_scale = [1.2, 1.3]\ncoulomb_friction_nm = "
                      "[0.07, 0.08]\n[motors]\ntorque_scale = [0.8, 1.2]\n"
                      "[motors.hip_l]\ntorque_scale = [0.86, 0.87]\n"
                      "[mass.links]\nthigh_l = [0.93, 0.95]\n"));
  EXPECT_EQ(variations.joint_damping_scale_of(4).min, 1.2);
  EXPECT_EQ(variations.joint_damping_scale_of(0).min, 0.5);  // the common range
  EXPECT_EQ(variations.joint_coulomb_friction_nm_of(4).max, 0.08);
  EXPECT_EQ(variations.joint_coulomb_friction_nm_of(3).max, 0.0);
  EXPECT_EQ(variations.motor_torque_scale_of(0).max, 0.87);
  EXPECT_EQ(variations.motor_torque_scale_of(1).max, 1.2);
  EXPECT_EQ(variations.link_mass_scale_of("thigh_l").min, 0.93);
  EXPECT_EQ(variations.link_mass_scale_of("torso").min, 1.0);
  // Written and read back to the same ranges.
  const RobotVariations again =
      read_variations_file(directory.write("again.toml", variations_toml(variations)));
  for (std::size_t joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    EXPECT_EQ(again.joint_ranges[joint].damping_scale.has_value(),
              variations.joint_ranges[joint].damping_scale.has_value());
    EXPECT_EQ(again.joint_damping_scale_of(joint).max, variations.joint_damping_scale_of(joint).max);
    EXPECT_EQ(again.motor_torque_scale_of(joint).min, variations.motor_torque_scale_of(joint).min);
  }
  EXPECT_EQ(again.link_mass_scale_of_body, variations.link_mass_scale_of_body);
}

TEST(VariationsFile, RefusesOwnRangesOfUnknownKeysOrOutOfBounds) {
  expect_refused(kHeader + "[joints.knee_r]\ntorque_scale = [1, 1]\n",
                 "unknown key 'joints.knee_r.torque_scale'");
  expect_refused(kHeader + "[motors.knee_r]\nlatency_periods = [1, 1]\n",
                 "unknown key 'motors.knee_r.latency_periods'");
  expect_refused(kHeader + "[joints.elbow_l]\ndamping_scale = [1, 1]\n",
                 "unknown key 'joints.elbow_l'");
  expect_refused(kHeader + "[joints.knee_r]\ndamping_scale = [-1, 1]\n",
                 "joints.knee_r.damping_scale must lie");
  expect_refused(kHeader + "[mass.links]\nthigh_l = [1.2, 0.9]\n", "mass.links.thigh_l has min");
}

TEST(VariationsFile, MeasuredMusclesMayGiveARangeAboutTheirValue) {
  RobotVariations written;
  MeasuredMuscles measured{};
  measured[1][3] = {2.0, -0.25, {0.1, 0.0, 0.0}, 0.5, 0.125};
  written.measured_muscles = measured;
  test::TemporaryDirectory directory;
  const std::string text = variations_toml(written);
  EXPECT_NE(text.find("spring_rate_percent = [1.5, 2.5]"), std::string::npos) << text;
  const RobotVariations read = read_variations_file(directory.write("spread.toml", text));
  const MeasuredMuscle& got = (*read.measured_muscles)[1][3];
  EXPECT_EQ(got.spring_rate_percent, 2.0);
  EXPECT_EQ(got.spring_rate_spread_percent, 0.5);
  EXPECT_EQ(got.natural_length_mm, -0.25);
  EXPECT_EQ(got.natural_length_spread_mm, 0.125);
  EXPECT_EQ((*read.measured_muscles)[0][0].spring_rate_spread_percent, 0.0);
}

}  // namespace
}  // namespace ep
