// The stand through the unmodified firmware on CAN: the HIL's stand and stand_loaded scenarios
// (hil/scenarios/stand*.json, run before this test) recorded the firmware playing the plan on a
// hidden robot; ep identify, reading only those recordings, the design, the plan and the prior,
// lands within the identification's targets on the robot the plant was (its report.json).
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/json_file.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"

namespace ep {
namespace {

const std::filesystem::path kRuns = EP_HIL_RUNS_DIR;

TEST(HilStandIdentification, TheFirmwaresStandRecordingsIdentifyThePlantsRobot) {
  const std::filesystem::path out = kRuns / "stand_identification";
  const test::ProgramRun run = test::run_ep(
      "identify " + (kRuns / "stand" / "seed-1000.log").string() + " --design " +
      test::trained_design_path().string() + " --plan " +
      (test::source_dir() / "hil" / "plans" / "stand_plan.json").string() + " --loaded " +
      (kRuns / "stand_loaded" / "seed-1000.log").string() + " --load-kg 0.5 --weights " +
      (kRuns / "weights" / "controller.epw").string() + " --actuators " +
      (kRuns / "stand" / "actuators.json").string() + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const nlohmann::json truth = read_json_file(kRuns / "stand" / "report.json").at("robot");
  const nlohmann::json identified = read_json_file(out / "identify.json");
  EXPECT_TRUE(identified.at("converged").get<bool>());
  EXPECT_EQ(identified.at("latency_periods"), truth.at("motors").at("latency_periods"));
  const nlohmann::json& check = identified.at("check");
  EXPECT_LE(check.at("identified_rms_rad").get<double>(),
            0.5 * check.at("nominal_rms_rad").get<double>());
  int checked = 0;
  for (const nlohmann::json& quantity : identified.at("quantities")) {
    if (!quantity.contains("estimate")) continue;
    const std::string name = quantity.at("name");
    const double estimate = quantity.at("estimate");
    for (const std::string joint : {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"}) {
      if (name == "motors." + joint + ".torque_scale") {
        const double value = truth.at("motors").at(joint).at("torque_scale");
        EXPECT_NEAR(estimate, value, 0.03 * value) << name;
        ++checked;
      } else if (name == "joints." + joint + ".damping_scale") {
        const double value = truth.at("joints").at(joint).at("damping_scale");
        EXPECT_NEAR(estimate, value, 0.15 * value) << name;
        ++checked;
      } else if (name == "joints." + joint + ".armature_scale") {
        const double value = truth.at("joints").at(joint).at("armature_scale");
        EXPECT_NEAR(estimate, value, 0.15 * value) << name;
        ++checked;
      } else if (name == "joints." + joint + ".coulomb_friction_nm") {
        EXPECT_NEAR(estimate, truth.at("joints").at(joint).at("coulomb_friction_nm").get<double>(), 0.01)
            << name;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 24);
}

}  // namespace
}  // namespace ep
