// The `ep` program as users and scripts call it: output, JSON fields, exit codes, --help.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/config/settings.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

std::string design_argument() { return test::hand_made_design_path().string(); }

TEST(EpCli, EvalJsonHasEveryRewardTerm) {
  const ProgramRun run =
      run_ep("eval " + design_argument() + " --json --episode.control_steps 400");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  for (const char* key : {"distance_m", "reward", "energy_penalty", "negative_penalty",
                          "l1_penalty", "steps", "fell", "success"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  EXPECT_EQ(result["steps"], 400);
  EXPECT_DOUBLE_EQ(result["reward"].get<double>(),
                   result["distance_m"].get<double>() - (result["energy_penalty"].get<double>() +
                                                         result["negative_penalty"].get<double>() +
                                                         result["l1_penalty"].get<double>()));
}

TEST(EpCli, EvalReportPrintsDistanceAndEveryTerm) {
  const ProgramRun run = run_ep("eval " + design_argument() + " --episode.control_steps 400");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  for (const char* text : {"q_T =", "P_E", "P_neg", "P_L1", "success", "RMS torque"}) {
    EXPECT_NE(run.out.find(text), std::string::npos) << text << "\n" << run.out;
  }
}

TEST(EpCli, SeedChangesTheEpisodeAndIsReproducible) {
  const std::string base = "eval " + design_argument() + " --json --episode.control_steps 300";
  const auto a = nlohmann::json::parse(run_ep(base + " --seed 1").out);
  const auto b = nlohmann::json::parse(run_ep(base + " --seed 1").out);
  const auto c = nlohmann::json::parse(run_ep(base + " --seed 2").out);
  EXPECT_EQ(a, b);
  EXPECT_NE(a["distance_m"], c["distance_m"]);
}

TEST(EpCli, EpisodesSummarizeOneEpisodePerSeed) {
  const std::string base = "eval " + design_argument() + " --json --episode.control_steps 300";
  const auto summary = nlohmann::json::parse(run_ep(base + " --seed 4 --episodes 3").out);
  ASSERT_EQ(summary["episodes"].size(), 3u);
  ASSERT_EQ(summary["distances_m"].size(), 3u);
  double mean = 0.0;
  double minimum = 1e9;
  for (int index = 0; index < 3; ++index) {
    const auto single =
        nlohmann::json::parse(run_ep(base + " --seed " + std::to_string(4 + index)).out);
    EXPECT_EQ(summary["episodes"][std::size_t(index)]["distance_m"], single["distance_m"]);
    EXPECT_EQ(summary["distances_m"][std::size_t(index)], single["distance_m"]);
    EXPECT_EQ(summary["episodes"][std::size_t(index)]["seed"], 4 + index);
    mean += single["distance_m"].get<double>() / 3.0;
    minimum = std::min(minimum, single["distance_m"].get<double>());
  }
  EXPECT_NEAR(summary["mean_distance_m"].get<double>(), mean, 1e-12);
  EXPECT_EQ(summary["min_distance_m"].get<double>(), minimum);
  for (const char* key : {"success_rate", "mean_abs_lateral_drift_m", "max_abs_lateral_drift_m",
                          "mean_motor_power_w", "peak_motor_power_w", "distance_m", "reward",
                          "energy_penalty", "steps", "fell", "success"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["rms_motor_torque_nm"].size(), 6u);
  // One name, one meaning: a summary's figure of a quantity an episode also has carries the
  // episode's name with what was done to it (mean_abs_, max_abs_), never the same name for a
  // different figure (the drift is signed per episode; its size is what a summary averages).
  for (const nlohmann::json& episode : summary["episodes"]) {
    EXPECT_TRUE(episode.contains("lateral_drift_m"));
    EXPECT_TRUE(episode.contains("rms_motor_torque_nm"));
    EXPECT_TRUE(episode.contains("peak_motor_power_w"));
  }
  for (const char* old_name : {"rms_torque_nm", "mean_power_w", "peak_power_w"}) {
    EXPECT_FALSE(summary.contains(old_name)) << old_name;
  }
  const double signed_drift = summary["episodes"][0]["lateral_drift_m"].get<double>();
  EXPECT_GE(summary["max_abs_lateral_drift_m"].get<double>(), std::abs(signed_drift));
}

TEST(EpCli, PhysicsStepOptionChangesTheIntegrationStep) {
  const std::string base = "eval " + design_argument() + " --json --episode.control_steps 200";
  const auto fine = nlohmann::json::parse(run_ep(base + " --physics-step 0.0005").out);
  const auto coarse = nlohmann::json::parse(run_ep(base).out);
  EXPECT_EQ(fine["physics_step_s"], 0.0005);
  EXPECT_EQ(coarse["physics_step_s"], 0.0025);
  EXPECT_NE(fine["distance_m"], coarse["distance_m"]);
}

TEST(EpCli, RecordWritesOneCsvRowPerControlStep) {
  test::TemporaryDirectory directory;
  const auto csv = directory.path() / "steps.csv";
  const ProgramRun run =
      run_ep("eval " + design_argument() + " --episode.control_steps 250 --record " + csv.string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::string content = test::read_file(csv);
  EXPECT_EQ(std::count(content.begin(), content.end(), '\n'), 251);
  EXPECT_EQ(content.rfind("step,time_s,angle_rad.hip_l", 0), 0u);
  // "-" is standard output, which then holds the CSV alone (no file named "-").
  const ProgramRun piped =
      run_ep("eval " + design_argument() + " --episode.control_steps 250 --record -");
  ASSERT_EQ(piped.exit_code, 0) << piped.error;
  EXPECT_EQ(piped.out, content);
  EXPECT_FALSE(std::filesystem::exists("-"));
  EXPECT_EQ(run_ep("eval " + design_argument() + " --record - --json").exit_code, 2);
}

TEST(EpCli, BadInputExitsWithTwoAndNamesTheProblem) {
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"eval /nonexistent/design.json", "/nonexistent/design.json"},
      {"eval", "exactly one design file"},
      {"eval " + design_argument() + " --bogus 1", "unknown option '--bogus'"},
      {"eval " + design_argument() + " --episode.control_steps -5", "episode.control_steps"},
      {"eval " + design_argument() + " --episode.physics_step_s 0.003", "whole number"},
      {"eval " + design_argument() + " --seed minus", "--seed"},
      {"eval " + design_argument() +
           " --record /nonexistent/folder/x.csv --episode.control_steps 5",
       "/nonexistent/folder/x.csv"},
      {"frobnicate", "unknown command 'frobnicate'"},
      {"eval " + design_argument() + " --episodes 0", "--episodes"},
      {"eval " + design_argument() + " --episodes 2 --record /tmp/x.csv", "--record"},
      {"eval " + design_argument() + " --physics-step 0.003", "whole number"},
      {"eval " + design_argument() + " --variations /nonexistent/v.toml", "/nonexistent/v.toml"},
  };
  for (const Case& item : cases) {
    const ProgramRun run = run_ep(item.arguments);
    EXPECT_EQ(run.exit_code, 2) << item.arguments;
    EXPECT_NE(run.error.find(item.expected), std::string::npos)
        << item.arguments << " printed: " << run.error;
    EXPECT_EQ(run.error.rfind("ep: error: ", 0), 0u) << run.error;
  }
}

// Every command checks the files it names before any work (host/common/file_paths.h): a file
// where a folder must be, a path whose folders do not exist, a folder where a file must be.
TEST(EpCli, OutputsAndInputsAreCheckedBeforeAnyWork) {
  test::TemporaryDirectory directory;
  const std::string file = directory.write("afile", "not a folder").string();
  const std::string folder = directory.path().string();
  const std::string missing = (directory.path() / "no" / "such" / "x").string();
  const std::string trained = test::trained_design_path().string();
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"robustness " + trained + " --robots 1 --points 2 --postures 1 --out " + file,
       "--out '" + file + "' is a file, not a folder"},
      {"robustness " + trained + " --robots 1 --points 2 --postures 1 --out " + missing,
       "does not exist (only the last folder of the path is created)"},
      {"retune " + trained + " --variations " +
           (test::source_dir() / "models/variations/default.toml").string() + " --out " + file,
       "--out '" + file + "' is a file, not a folder"},
      {"export " + trained + " --out " + file, "--out '" + file + "' is a file, not a folder"},
      {"train --out " + missing + " --iterations 1", "its folder"},
      {"render " + trained + " --out " + file + "/x.png", "'" + file + "' is a file, not a folder"},
      {"eval " + trained + " --record " + folder, "is a folder, not a file"},
      {"eval " + trained + " --variations nope.toml", "variations file 'nope.toml' does not exist"},
      {"eval " + folder, "is a folder, not a design file"},
      {"inspect " + folder, "is a folder, not a weights file"},
      {"eval " + trained + " --seed --episodes 2", "option '--seed' needs a value"},
      {"eval " + trained + " --seed 99999999999999999999",
       "option '--seed' is out of range: 99999999999999999999 is not in [0, 2^53]"},
  };
  for (const Case& item : cases) {
    const ProgramRun run = run_ep(item.arguments);
    EXPECT_EQ(run.exit_code, 2) << item.arguments;
    EXPECT_NE(run.error.find(item.expected), std::string::npos)
        << item.arguments << " printed: " << run.error;
    // Refused before any walk: no progress line, nothing written.
    EXPECT_EQ(run.error.find("done"), std::string::npos) << item.arguments << ": " << run.error;
  }
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "no"));
}

TEST(EpCli, EvalOnDrawnRobotsGivesEachEpisodesRobotAndRefusesABadVariationsFile) {
  const std::string variations = (test::source_dir() / "models/variations/default.toml").string();
  const std::string base = "eval " + test::trained_design_path().string() +
                           " --json --episode.control_steps 200 --seed 10 --variations " +
                           variations;
  const ProgramRun run = run_ep(base + " --episodes 3");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const auto drawn = nlohmann::json::parse(run.out);
  EXPECT_EQ(drawn["variations"], variations);
  ASSERT_EQ(drawn["episodes"].size(), 3u);
  for (const auto& episode : drawn["episodes"]) {
    // The robot in the variations file's sections and names.
    const nlohmann::json& robot = episode["robot"];
    EXPECT_TRUE(robot["ground"]["friction"].is_number());
    EXPECT_TRUE(robot["mass"]["links"]["thigh_l"].is_number());
    EXPECT_TRUE(robot["mass"]["torso_payload_kg"].is_number());
    EXPECT_TRUE(robot["joints"]["knee_r"]["damping_scale"].is_number());
    EXPECT_TRUE(robot["motors"]["hip_l"]["torque_scale"].is_number());
    EXPECT_TRUE(robot["motors"]["latency_periods"].is_number_integer());
    EXPECT_EQ(robot["muscles"]["measured"].size(), 20u);
  }
  EXPECT_NE(drawn["episodes"][0]["robot"], drawn["episodes"][1]["robot"]);
  // One episode alone runs on the same robot as in the batch: the seed names it.
  const auto single = nlohmann::json::parse(run_ep(base + " --episodes 1").out);
  EXPECT_EQ(single["episodes"][0]["robot"], drawn["episodes"][0]["robot"]);
  EXPECT_EQ(single["distance_m"], drawn["episodes"][0]["distance_m"]);
  // And the nominal file is today's episode.
  const auto nominal =
      nlohmann::json::parse(run_ep("eval " + test::trained_design_path().string() +
                                   " --json --episode.control_steps 200 --seed 10 --variations " +
                                   (test::source_dir() / "models/variations/nominal.toml").string())
                                .out);
  const auto today = nlohmann::json::parse(run_ep("eval " + test::trained_design_path().string() +
                                                  " --json --episode.control_steps 200 --seed 10")
                                               .out);
  EXPECT_EQ(nominal["distance_m"], today["distance_m"]);
  test::TemporaryDirectory directory;
  const auto bad = directory.write("bad.toml",
                                   "format = \"ep-variations\"\nversion = 1\n"
                                   "[ground]\nfriction = [1.5, 0.5]\n");
  const ProgramRun refused = run_ep(base + " --variations " + bad.string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.error.find("ground.friction"), std::string::npos) << refused.error;
  EXPECT_NE(refused.error.find("bad.toml"), std::string::npos) << refused.error;
}

// The springs a workshop can buy: every muscle's linear fit, each with no negative rate or
// preload, and the walk on them is not the quadratic springs' walk.
TEST(EpCli, EvalWithLinearFitSpringsRunsTheDesignOnThemAndRefusesEmulatedMuscles) {
  const std::string base = "eval " + test::trained_design_path().string() +
                           " --json --episode.control_steps 400 --seed 10";
  const ProgramRun run = run_ep(base + " --muscle-law linear-fit --episodes 2");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const auto linear = nlohmann::json::parse(run.out);
  EXPECT_EQ(linear["muscle_law"], "linear-fit");
  ASSERT_EQ(linear["linear_springs"].size(), 20u);
  for (const auto& spring : linear["linear_springs"]) {
    EXPECT_GE(spring["rate_n_per_m"].get<double>(), 0.0);
    EXPECT_GE(spring["preload_n"].get<double>(), 0.0);
  }
  const auto quadratic = nlohmann::json::parse(run_ep(base + " --episodes 2").out);
  EXPECT_EQ(quadratic["muscle_law"], "quadratic");
  EXPECT_NE(linear["distances_m"], quadratic["distances_m"]);
  // One episode alone is the batch's first.
  const auto single = nlohmann::json::parse(run_ep(base + " --muscle-law linear-fit").out);
  EXPECT_EQ(single["distance_m"], linear["distances_m"][0]);

  const ProgramRun emulated = run_ep(base + " --muscle-law linear-fit --episode.muscles emulated");
  EXPECT_EQ(emulated.exit_code, 2);
  EXPECT_NE(emulated.error.find("physical muscles"), std::string::npos) << emulated.error;
  const ProgramRun unknown = run_ep(base + " --muscle-law cubic");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.error.find("quadratic or linear-fit"), std::string::npos) << unknown.error;
}

TEST(EpCli, RobustnessWritesItsTableFiguresAndJsonAndReportIncludesThem) {
  test::TemporaryDirectory directory;
  const std::string out = (directory.path() / "study").string();
  const ProgramRun run =
      run_ep("robustness " + test::trained_design_path().string() +
             " --robots 2 --points 2 --postures 1 --episode.control_steps 100 --physics-step "
             "0.0025 --out " +
             out);
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("ground.friction"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("monte carlo: 2 robots"), std::string::npos) << run.out;
  EXPECT_NE(run.error.find("ep robustness: monte carlo done"), std::string::npos) << run.error;
  const nlohmann::json study = nlohmann::json::parse(test::read_file(out + "/robustness.json"));
  EXPECT_EQ(study["monte_carlo"]["robots"], 2);
  EXPECT_EQ(study["quantities"].size(), 12u);
  for (const char* key :
       {"name", "unit", "values", "mean_distance_m", "min_distance_m", "passing_range"}) {
    EXPECT_TRUE(study["quantities"][0].contains(key)) << key;
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/robustness.md"));
  EXPECT_TRUE(std::filesystem::exists(out + "/robustness-ground-friction.svg"));
  const ProgramRun report = run_ep("report " + out + " --no-gif");
  ASSERT_EQ(report.exit_code, 0) << report.error;
  EXPECT_NE(test::read_file(out + "/summary.md").find("## Robustness of"), std::string::npos);
  EXPECT_NE(test::read_file(out + "/report.html").find("on built robots"), std::string::npos);
  const ProgramRun refused =
      run_ep("robustness " + test::trained_design_path().string() + " --points 1");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.error.find("--points"), std::string::npos) << refused.error;
}

// Each command's help lists the settings that act on what it runs and no other, and a setting
// that does not act is refused instead of being accepted and ignored.
TEST(EpCli, HelpListsExactlyTheSettingsThatActOnTheCommand) {
  const ProgramRun train = run_ep("train --help");
  ASSERT_EQ(train.exit_code, 0);
  for (const SettingInfo& info : setting_infos()) {
    EXPECT_NE(train.out.find("  --" + std::string(info.key) + " "), std::string::npos) << info.key;
  }
  for (const char* command : {"eval", "render", "robustness"}) {
    const ProgramRun run = run_ep(std::string(command) + " --help");
    ASSERT_EQ(run.exit_code, 0) << command;
    for (const SettingInfo& info : setting_infos()) {
      const std::string key(info.key);
      const bool acts =
          key.starts_with("episode.") || key.starts_with("reward.") || key.starts_with("actuator.");
      EXPECT_EQ(run.out.find("  --" + key + " ") != std::string::npos, acts)
          << command << " " << key;
    }
  }
  const ProgramRun ignored =
      run_ep("eval " + design_argument() + " --train.iterations 5 --episode.control_steps 20");
  EXPECT_EQ(ignored.exit_code, 2);
  EXPECT_NE(ignored.error.find("setting '--train.iterations' does not act on ep eval"),
            std::string::npos)
      << ignored.error;
  EXPECT_EQ(run_ep("eval " + design_argument() + " --search.stiffness 1").exit_code, 2);
  EXPECT_EQ(
      run_ep("export " + design_argument() + " --out /tmp --episode.control_steps 5").exit_code, 2);
}

TEST(EpCli, HelpCommandPrintsThatCommandsHelp) {
  const ProgramRun help = run_ep("help train");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out, run_ep("train --help").out);
  EXPECT_NE(help.out.find("Usage: ep train"), std::string::npos) << help.out;
  const ProgramRun unknown = run_ep("help frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.error.find("unknown command 'frobnicate'"), std::string::npos);
}

TEST(EpCli, TopLevelHelpListsCommands) {
  const ProgramRun run = run_ep("--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("eval"), std::string::npos);
  EXPECT_EQ(run_ep("").exit_code, 2);
}

}  // namespace
}  // namespace ep
