// `ep retune` as a builder runs it: the export's template filled with measurements, the
// controller re-trained for them with the spec's body kept, the robot file usable by ep eval,
// and measurements that are incomplete or that no robot could stand on refused before anything
// is written.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/json_file.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

// A quick problem: 0.6 s walks at the training step, two generations.
const std::string kSmall =
    " --iterations 2 --episode.control_steps 120 --physics-step 0.0025 --threads 2"
    " --train.validation_episodes 1 --train.confirmation_episodes 0";

class EpRetuneCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new test::TemporaryDirectory();
    const ProgramRun run =
        run_ep("export " + test::trained_design_path().string() +
               " --tolerance-robots 0 --linear-fit-postures 1 --out " + spec_folder().string());
    ASSERT_EQ(run.exit_code, 0) << run.error;
  }
  static void TearDownTestSuite() { delete directory_; }
  static std::filesystem::path spec_folder() { return directory_->path() / "export"; }

  // The spec's muscles as measured: rates times `rate`, natural lengths `length_mm` off.
  static std::filesystem::path measured(const std::string& name, double rate, double length_mm,
                                        const std::string& skip = "") {
    const nlohmann::json spec = read_json_file(spec_folder() / "muscles.json");
    std::ostringstream out;
    out.precision(17);
    out << "name,hip_radius_mm,knee_radius_mm,ankle_radius_mm,spring_coefficient_n_per_m2,"
           "natural_length_mm\n";
    for (const nlohmann::json& muscle : spec["muscles"]) {
      if (muscle["name"] == skip) continue;
      out << muscle["name"].get<std::string>();
      for (const char* joint : {"hip", "knee", "ankle"}) {
        out << ",";
        for (const nlohmann::json& pulley : muscle["pulleys"]) {
          if (pulley["joint"] == joint) out << pulley["radius_mm"].get<double>();
        }
      }
      out << "," << muscle["spring_coefficient_n_per_m2"].get<double>() * rate << ","
          << muscle["natural_length_mm"].get<double>() + length_mm << "\n";
    }
    return directory_->write(name, out.str());
  }
  static inline test::TemporaryDirectory* directory_ = nullptr;
};

TEST_F(EpRetuneCli, RetrainsTheControllerForTheMeasuredMusclesAndKeepsTheSpecsBody) {
  const std::string template_csv = test::read_file(spec_folder() / "measured_template.csv");
  EXPECT_EQ(std::count(template_csv.begin(), template_csv.end(), '\n'), 21);
  const auto out = directory_->path() / "retuned";
  const ProgramRun run =
      run_ep("retune " + test::trained_design_path().string() + " --measured " +
             measured("built.csv", 1.15, 0.8).string() + " --out " + out.string() + kSmall);
  ASSERT_EQ(run.exit_code, 0) << run.error << run.out;
  EXPECT_NE(run.out.find("before: the design on the robot as built: mean"), std::string::npos);
  EXPECT_NE(run.out.find("after: the re-tuned design on the robot as built: mean"),
            std::string::npos);
  // Each generation's progress line gives the episodes it ran per second, not a placeholder.
  const std::size_t rate = run.out.find("episodes_per_s ");
  ASSERT_NE(rate, std::string::npos) << run.out;
  EXPECT_GT(std::stod(run.out.substr(rate + std::string("episodes_per_s ").size())), 0.0);
  const nlohmann::json design = read_json_file(out / "best_design.json");
  const nlohmann::json original = read_json_file(test::trained_design_path());
  EXPECT_EQ(design["body"], original["body"]);
  const nlohmann::json report = read_json_file(out / "retune.json");
  EXPECT_EQ(report["before"]["distances_m"].size(), 10u);
  EXPECT_EQ(report["after"]["distances_m"].size(), 10u);
  EXPECT_EQ(read_json_file(out / "training" / "run.json")["parameters"], 87 - 34);
  // The robot file is a variations file of that robot: every spring 15% stiffer.
  const std::string robot = test::read_file(out / "robot.toml");
  const std::string entry = "{muscle = \"hip_extensor_l\", spring_rate_percent = ";
  const std::size_t at = robot.find(entry);
  ASSERT_NE(at, std::string::npos) << robot;
  EXPECT_NEAR(std::stod(robot.substr(at + entry.size())), 15.0, 1e-9);
  const ProgramRun eval =
      run_ep("eval " + (out / "best_design.json").string() + " --variations " +
             (out / "robot.toml").string() + " --episode.control_steps 120 --json");
  EXPECT_EQ(eval.exit_code, 0) << eval.error;
}

// An identified robot (ep identify's robot.toml) needs no measurements, and the before and
// after lines judge on the robots that file describes: what ep eval --variations gives.
TEST_F(EpRetuneCli, RetunesForAnIdentifiedRobotAndJudgesOnTheRobotsItsFileDescribes) {
  const auto robot_file = directory_->write("identified.toml", R"(format = "ep-variations"
version = 1
[joints]
damping_scale = [1.7, 1.9]
coulomb_friction_nm = [0.07, 0.08]
[motors]
torque_scale = [0.8, 0.85]
latency_periods = [1, 1]
[motors.knee_l]
torque_scale = [0.9, 0.91]
[mass]
torso_payload_kg = [0.5, 0.8]
[sensing]
quantize = true
)");
  const auto out = directory_->path() / "identified";
  const ProgramRun run = run_ep("retune " + test::trained_design_path().string() +
                                " --variations " + robot_file.string() + " --out " +
                                out.string() + kSmall);
  ASSERT_EQ(run.exit_code, 0) << run.error << run.out;
  EXPECT_NE(run.out.find("robots of identified.toml"), std::string::npos) << run.out;
  const nlohmann::json report = read_json_file(out / "retune.json");
  const ProgramRun eval = run_ep("eval " + test::trained_design_path().string() + " --variations " +
                                 (out / "robot.toml").string() +
                                 " --episodes 10 --seed 1000 --physics-step 0.0025"
                                 " --episode.control_steps 120 --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.error;
  const nlohmann::json judged = nlohmann::json::parse(eval.out);
  ASSERT_EQ(judged["episodes"].size(), 10u);
  for (std::size_t episode = 0; episode < 10; ++episode) {
    EXPECT_DOUBLE_EQ(report["before"]["distances_m"][episode].get<double>(),
                     judged["episodes"][episode]["distance_m"].get<double>())
        << "episode " << episode;
  }
  EXPECT_EQ(test::read_file(out / "robot.toml").find("measured"), std::string::npos);
}

TEST_F(EpRetuneCli, RefusesIncompleteOrImpossibleMeasurementsWritingNothing) {
  struct Case {
    std::filesystem::path csv;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {measured("missing.csv", 1.0, 0.0, "knee_flexor_r"), "knee_flexor_r is missing"},
      {measured("negative.csv", -1.0, 0.0), "not a positive number"},
      // Springs twenty times stiffer and 15 mm short: the legs fold at once.
      {measured("impossible.csv", 20.0, -15.0), "cannot stand"},
  };
  for (const Case& item : cases) {
    const auto out = directory_->path() / ("refused_" + item.csv.stem().string());
    const ProgramRun run =
        run_ep("retune " + test::trained_design_path().string() + " --measured " +
               item.csv.string() + " --out " + out.string() + kSmall);
    EXPECT_EQ(run.exit_code, 2) << item.csv;
    EXPECT_NE(run.error.find(item.expected), std::string::npos) << run.error;
    EXPECT_FALSE(std::filesystem::exists(out)) << out;
  }
  const ProgramRun no_measured =
      run_ep("retune " + test::trained_design_path().string() + " --out /tmp/x" + kSmall);
  EXPECT_EQ(no_measured.exit_code, 2);
  EXPECT_NE(no_measured.error.find("--variations ROBOT.toml"), std::string::npos)
      << no_measured.error;
}

}  // namespace
}  // namespace ep
