// docs/output-keys.md against what the programs write: each command run once, small, and every
// JSON file it writes read against the page's list (tests/support/output_keys.h); then every key
// the page lists for those files must have been met. The HIL's report.json and actuators.json
// are checked by hil.report_keys (tests/hil/report_keys_test.cpp).
#include "tests/support/output_keys.h"

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/json_file.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_file.h"
#include "host/sim/built_robot.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/stand_bench.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

test::OutputKeyList key_list() {
  test::OutputKeyList list =
      test::read_output_key_list(test::source_dir() / "docs" / "output-keys.md");
  for (const SettingInfo& setting : setting_infos()) list.settings.insert(std::string(setting.key));
  return list;
}

// Every JSON file of one run of each command, by the file label of docs/output-keys.md.
class OutputKeys : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new test::TemporaryDirectory();
    files_ = new std::vector<std::pair<std::string, std::filesystem::path>>();
    const std::string design = test::trained_design_path().string();
    const std::string variations = test::default_variations_path().string();
    const std::string small = " --episode.control_steps 120 --threads 2";
    auto ep = [](const std::string& arguments, const std::filesystem::path& out = {}) {
      const ProgramRun run = run_ep(arguments);
      ASSERT_EQ(run.exit_code, 0) << arguments << ": " << run.error;
      if (!out.empty()) std::ofstream(out) << run.out;
    };
    // Training on drawn robots with validation, and on the model without.
    ep("train --seed 3 --iterations 3 --train.checkpoint_every 2 --out " + path("train") + small);
    ep("train --seed 3 --iterations 2 --train.variations none --train.validation_episodes 0 "
       "--out " +
       path("train_nominal") + small);
    // One episode, episodes on drawn robots, and linear springs.
    ep("eval " + design + " --json --episode.control_steps 100", path("eval.json"));
    ep("eval " + design + " --json --episode.control_steps 100 --episodes 2 --variations " +
           variations,
       path("eval_drawn.json"));
    ep("eval " + design + " --json --episode.control_steps 100 --muscle-law linear-fit",
       path("eval_linear.json"));
    ep("sweep --experiment A --sizes 1 --protocol reduced --seeds 1 --iterations 1 "
       "--episode.control_steps 30 --train.validation_episodes 1 --out " +
       path("sweep"));
    ep("robustness " + design +
       " --robots 2 --points 2 --postures 1 --episode.control_steps 100 "
       "--physics-step 0.0025 --out " +
       path("robustness"));
    ep("export " + design + " --out " + path("export") +
       " --tolerance-robots 4 --tolerance-postures 1 --physics-step 0.0025 --linear-fit-postures "
       "1");
    ep("calibration-plan " + design + " --robots 1 --out " + path("plan.json"));

    // The stand: the firmware's core against emulated drivers, with and without foot loads.
    const DesignFile file = load_design_file(test::trained_design_path());
    const RobotModel stand = RobotModel::load(file.model_path, file.config, Mount::stand);
    directory_->write("prior.toml", test::kQuickFitPrior);
    BuiltRobot robot = draw_robot(read_variations_file(path("prior.toml")), stand, robot_seed(77));
    const calibration::CalibrationPlan plan = identify::read_plan_file(path("plan.json"));
    test::record_stand_run(file.design, file.config, stand, robot, plan, path("stand.log"));
    robot.foot_load_kg = 0.5;
    test::record_stand_run(file.design, file.config, stand, robot, plan, path("loaded.log"));
    ep("identify " + path("stand.log") + " --design " + design + " --plan " + path("plan.json") +
       " --loaded " + path("loaded.log") + " --load-kg 0.5 --variations " + path("prior.toml") +
       " --out " + path("identified"));

    // A re-tune to a robot described to the last link and muscle.
    const RobotModel floor = RobotModel::load(file.model_path, file.config);
    const BuiltRobot built =
        draw_robot(read_variations_file(test::default_variations_path()), floor, robot_seed(5));
    directory_->write("robot.toml", variations_toml(exact_variations(built, floor)));
    ep("retune " + design + " --variations " + path("robot.toml") + " --out " + path("retune") +
       " --iterations 2 --physics-step 0.0025 --train.validation_episodes 1"
       " --train.confirmation_episodes 0" +
       small);

    for (const auto& entry : std::filesystem::recursive_directory_iterator(directory_->path())) {
      const std::filesystem::path& file_path = entry.path();
      const std::string name = file_path.filename().string();
      const std::string parent = file_path.parent_path().filename().string();
      std::string label;
      if (name == "best_design.json" || parent == "history")
        label = "design";
      else if (name == "run.json")
        label = "run.json";
      else if (name == "log.jsonl")
        label = "log.jsonl";
      else if (name == "sweep.json" || name == "evaluation.json" || name == "robustness.json" ||
               name == "muscles.json" || name == "identify.json" || name == "retune.json") {
        label = name;
      } else if (name.rfind("eval", 0) == 0) {
        label = "eval";
      } else if (name == "plan.json") {
        label = "plan";
      }
      if (!label.empty()) files_->push_back({label, file_path});
    }
    for (const auto& shipped :
         std::filesystem::directory_iterator(test::source_dir() / "models" / "designs")) {
      files_->push_back({"design", shipped.path()});
    }
    // The committed outputs: a plan, the board's drivers' description, the robustness studies.
    files_->push_back({"plan", test::source_dir() / "hil" / "plans" / "stand_plan.json"});
    files_->push_back({"actuators.json",
                       test::source_dir() / "firmware" / "linux" / "deploy" / "actuators.json"});
    for (const char* study : {"robustness-nominal", "robustness-shipped"}) {
      files_->push_back(
          {"robustness.json", test::source_dir() / "docs" / "figures" / study / "robustness.json"});
    }
  }
  static void TearDownTestSuite() {
    delete files_;
    delete directory_;
  }
  static std::string path(const std::string& name) { return (directory_->path() / name).string(); }

  static test::TemporaryDirectory* directory_;
  static std::vector<std::pair<std::string, std::filesystem::path>>* files_;
};
test::TemporaryDirectory* OutputKeys::directory_ = nullptr;
std::vector<std::pair<std::string, std::filesystem::path>>* OutputKeys::files_ = nullptr;

TEST(OutputKeyList, EachKeysUnitIsTheOneItsNameEndsIn) {
  const test::OutputKeyList list = key_list();
  for (const std::string& problem : test::output_key_list_problems(list)) ADD_FAILURE() << problem;
  EXPECT_EQ(test::unit_of_name(list, "rate_n_per_mm"), "N/mm");
  EXPECT_EQ(test::unit_of_name(list, "encoder_stuck_velocity_rad_s"), "rad/s");
  EXPECT_EQ(test::unit_of_name(list, "ticks"), "ticks");
  EXPECT_EQ(test::unit_of_name(list, "seed"), "—");
}

// The checker itself, on made-up files: each kind of mistake is named.
TEST(OutputKeyList, TheCheckNamesAnUnlistedKeyAKeyInTheWrongFileAndTextForAQuantity) {
  const test::OutputKeyList list = key_list();
  test::SeenKeys seen;
  const nlohmann::json document = {{"distance_m", "far"},
                                   {"invented_key", 1},
                                   {"judged_on", "model"},
                                   {"rms_motor_torque_nm", {{"hip_l", 1.0}, {"knee_l", true}}},
                                   {"config", {{"reward", {{"alpha", 1}, {"invented", 2}}}}}};
  const std::vector<std::string> problems = test::output_key_problems(document, "eval", list, seen);
  const auto named = [&](const std::string& text) {
    for (const std::string& problem : problems) {
      if (problem.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(named(".distance_m: holds \"far\""));
  EXPECT_TRUE(named("'invented_key' is not in docs/output-keys.md"));
  EXPECT_TRUE(named("'judged_on' is not listed for eval"));
  EXPECT_TRUE(named(".rms_motor_torque_nm.knee_l: holds true"));
  EXPECT_TRUE(named(".config.reward.invented: no such setting"));
  EXPECT_FALSE(named("alpha"));
  EXPECT_EQ(problems.size(), 5u);
  EXPECT_TRUE(seen.count({"distance_m", "eval"}));
  EXPECT_FALSE(test::unseen_output_keys(list, {"eval"}, seen).empty());
}

TEST_F(OutputKeys, EveryJsonTheCommandsWriteUsesOnlyListedKeysInTheirUnits) {
  const test::OutputKeyList list = key_list();
  test::SeenKeys seen;
  std::set<std::string> labels;
  for (const auto& [label, file_path] : *files_) {
    labels.insert(label);
    std::vector<nlohmann::json> documents;
    if (label == "log.jsonl") {
      std::ifstream log(file_path);
      for (std::string line; std::getline(log, line);) {
        documents.push_back(nlohmann::json::parse(line));
      }
    } else {
      documents.push_back(read_json_file(file_path));
    }
    for (const nlohmann::json& document : documents) {
      for (const std::string& problem : test::output_key_problems(document, label, list, seen)) {
        ADD_FAILURE() << file_path.string() << problem;
      }
    }
  }
  // Every file of the page but the HIL's was written.
  std::set<std::string> written = list.files;
  written.erase("report.json");
  written.erase("actuators.json");
  for (const std::string& file : written) EXPECT_TRUE(labels.count(file)) << file;
  // And the page lists nothing for them that no file holds.
  for (const std::string& unseen : test::unseen_output_keys(list, written, seen)) {
    ADD_FAILURE() << "docs/output-keys.md lists " << unseen << ", which no written file holds";
  }
}

}  // namespace
}  // namespace ep
