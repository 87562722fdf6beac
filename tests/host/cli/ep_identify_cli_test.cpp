// `ep calibration-plan` and `ep identify` as a builder runs them: a plan written and read back,
// a robot's stand recordings (made by the firmware's core against emulated drivers, tests/
// support/stand_bench.h) fitted into a robot.toml that the variations reader takes, an
// identify.json naming every quantity, a page and a figure; and recordings that are not
// candump, truncated, or made with another plan refused before anything is written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/json_file.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_file.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/stand_bench.h"
#include "tests/support/temporary_directory.h"
#include "tests/support/xml_check.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

class EpIdentifyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new test::TemporaryDirectory();
    const ProgramRun plan = run_ep("calibration-plan " + test::trained_design_path().string() +
                                   " --robots 1 --out " + path("plan.json").string());
    ASSERT_EQ(plan.exit_code, 0) << plan.error;
    plan_output_ = new std::string(plan.out);
    const DesignFile file = load_design_file(test::trained_design_path());
    const RobotModel stand = RobotModel::load(file.model_path, file.config, Mount::stand);
    directory_->write("prior.toml", test::kQuickFitPrior);
    const RobotVariations prior = read_variations_file(path("prior.toml"));
    BuiltRobot robot = draw_robot(prior, stand, robot_seed(77));
    const calibration::CalibrationPlan read = identify::read_plan_file(path("plan.json"));
    test::record_stand_run(file.design, file.config, stand, robot, read, path("stand.log"));
    robot.foot_load_kg = 0.5;
    test::record_stand_run(file.design, file.config, stand, robot, read, path("loaded.log"));
  }
  static void TearDownTestSuite() {
    delete plan_output_;
    delete directory_;
  }
  static std::filesystem::path path(const std::string& name) { return directory_->path() / name; }
  static std::string identify(const std::string& recording, const std::string& out,
                              const std::string& extra = "") {
    return "identify " + recording + " --design " + test::trained_design_path().string() +
           " --plan " + path("plan.json").string() + " --variations " +
           path("prior.toml").string() + " --out " + out + extra;
  }

  static test::TemporaryDirectory* directory_;
  static std::string* plan_output_;
};
test::TemporaryDirectory* EpIdentifyCli::directory_ = nullptr;
std::string* EpIdentifyCli::plan_output_ = nullptr;

TEST_F(EpIdentifyCli, CalibrationPlanStatesItsSegmentsDurationAndCheck) {
  EXPECT_NE(plan_output_->find("duration 90.0 s"), std::string::npos) << *plan_output_;
  EXPECT_NE(plan_output_->find("check      check"), std::string::npos) << *plan_output_;
  EXPECT_NE(plan_output_->find("checked on 2 robots"), std::string::npos) << *plan_output_;
  const calibration::CalibrationPlan plan = identify::read_plan_file(path("plan.json"));
  EXPECT_EQ(plan.total_ticks(), 18000u);
}

TEST_F(EpIdentifyCli, CalibrationPlanRefusesADesignWithoutBuiltSpringsOrAnUnwritableOut) {
  // The trained design with its muscles emulated by the motors: nothing is built to identify.
  nlohmann::json emulated = read_json_file(test::trained_design_path());
  emulated["config"]["episode"]["muscles"] = "emulated";
  emulated["model"] = test::model_path().string();
  const auto design = directory_->write("emulated.json", emulated.dump());
  const ProgramRun run =
      run_ep("calibration-plan " + design.string() + " --out " + path("never.json").string());
  EXPECT_EQ(run.exit_code, 2) << run.error;
  EXPECT_NE(run.error.find("physical muscles"), std::string::npos) << run.error;
  const ProgramRun missing = run_ep("calibration-plan " + test::trained_design_path().string() +
                                    " --robots 0 --out /nonexistent-folder/plan.json");
  EXPECT_EQ(missing.exit_code, 2) << missing.error;
  EXPECT_FALSE(std::filesystem::exists(path("never.json")));
}

TEST_F(EpIdentifyCli, WritesTheIdentifiedRobotAndEveryQuantity) {
  const std::string out = path("identified").string();
  const ProgramRun run =
      run_ep(identify(path("stand.log").string(), out,
                      " --loaded " + path("loaded.log").string() + " --load-kg 0.5"));
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("converged"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("check segment (not fitted)"), std::string::npos) << run.out;
  EXPECT_NE(run.error.find("ep identify: fit, iteration 1"), std::string::npos) << run.error;
  const RobotVariations robot = read_variations_file(path("identified") / "robot.toml");
  for (std::size_t joint = 0; joint < 6; ++joint) {
    ASSERT_TRUE(robot.joint_ranges[joint].damping_scale.has_value());
    EXPECT_LT(robot.joint_damping_scale_of(joint).max - robot.joint_damping_scale_of(joint).min,
              0.5 * 1.5);  // narrower than the prior's
  }
  const nlohmann::json report = read_json_file(path("identified") / "identify.json");
  EXPECT_TRUE(report.at("converged").get<bool>());
  bool saw_damping = false, saw_unseen = false;
  for (const nlohmann::json& quantity : report.at("quantities")) {
    if (quantity.at("name") == "joints.hip_l.damping_scale") {
      saw_damping = true;
      EXPECT_TRUE(quantity.contains("estimate"));
      EXPECT_TRUE(quantity.contains("uncertainty"));
    }
    if (quantity.at("name") == "ground.friction") {
      saw_unseen = true;
      EXPECT_FALSE(quantity.at("identified").get<bool>());
      EXPECT_TRUE(quantity.contains("why_not"));
    }
  }
  EXPECT_TRUE(saw_damping);
  EXPECT_TRUE(saw_unseen);
  EXPECT_LT(report.at("check").at("identified_rms_rad").get<double>(),
            report.at("check").at("nominal_rms_rad").get<double>());
  EXPECT_NE(test::read_file(path("identified") / "identify.md").find("| joints.hip_l.damping_scale"),
            std::string::npos);
  const test::XmlCheck svg = test::check_well_formed(test::read_file(path("identified") / "check_angles.svg"));
  EXPECT_TRUE(svg.valid) << svg.messages;
}

TEST_F(EpIdentifyCli, RefusesRecordingsItCannotTrustBeforeWritingAnything) {
  const std::string text = test::read_file(path("stand.log"));
  directory_->write("half.log", text.substr(0, text.size() / 2));
  directory_->write("notes.log", "the robot moved nicely\n");
  const std::pair<std::string, std::string> cases[] = {
      {path("notes.log").string(), "line 1"},
      {path("half.log").string(), "truncated"},
      {path("missing.log").string(), "cannot read"},
  };
  for (const auto& [recording, named] : cases) {
    const std::string out = path("refused").string();
    const ProgramRun run = run_ep(identify(recording, out));
    EXPECT_EQ(run.exit_code, 2) << run.error;
    EXPECT_NE(run.error.find(named), std::string::npos) << run.error;
    EXPECT_FALSE(std::filesystem::exists(out)) << recording;
  }
  // Another plan: the same recording against a plan with other gains.
  nlohmann::json other = read_json_file(path("plan.json"));
  other["stiffness_nm_per_rad"][0] = other["stiffness_nm_per_rad"][0].get<double>() * 2.0;
  directory_->write("other.json", other.dump());
  const ProgramRun run = run_ep("identify " + path("stand.log").string() + " --design " +
                                test::trained_design_path().string() + " --plan " +
                                path("other.json").string() + " --out " + path("refused").string());
  EXPECT_EQ(run.exit_code, 2) << run.error;
  EXPECT_NE(run.error.find("not made with this plan"), std::string::npos) << run.error;
  EXPECT_FALSE(std::filesystem::exists(path("refused")));
  const ProgramRun file_out = run_ep(identify(path("stand.log").string(), path("plan.json").string()));
  EXPECT_EQ(file_out.exit_code, 2);
  EXPECT_NE(file_out.error.find("is a file, not a folder"), std::string::npos) << file_out.error;
}

}  // namespace
}  // namespace ep
