// `ep train` as users run it: outputs, the log, resume after a kill, refusals of bad input.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

// A quick problem: 0.6 s episodes, 9 generations, checkpoints every 2.
const std::string kSmallRun =
    " --episode.control_steps 120 --iterations 9 --train.checkpoint_every 2 --threads 2";

using test::ProgramRun;
using test::run_ep;

std::vector<nlohmann::json> read_log(const std::filesystem::path& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream stream(path);
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// The log without its timing fields, which are the only ones allowed to differ between runs.
std::vector<nlohmann::json> log_without_timing(const std::filesystem::path& path) {
  std::vector<nlohmann::json> lines = read_log(path);
  for (nlohmann::json& line : lines) {
    for (const char* key : {"wall_s", "optimizer_s", "evaluation_s", "validation_s"}) line.erase(key);
  }
  return lines;
}

TEST(EpTrainCli, WritesBestDesignLogAndCheckpoint) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "run";
  const ProgramRun run = run_ep("train --seed 3 --out " + out.string() + kSmallRun);
  ASSERT_EQ(run.exit_code, 0) << run.error << run.out;
  EXPECT_NE(run.out.find("best design:"), std::string::npos) << run.out;
  const std::vector<nlohmann::json> log = read_log(out / "log.jsonl");
  ASSERT_EQ(log.size(), 9u);
  for (std::size_t index = 0; index < log.size(); ++index) {
    EXPECT_EQ(log[index]["iteration"], index + 1);
    for (const char* key :
         {"best_distance_m", "mean_distance_m", "median_distance_m", "sigma", "evaluations",
          "wall_s", "best_energy_penalty", "best_negative_penalty", "best_l1_penalty",
          "best_pulley_ratio_penalty",
          "best_ever_meets_target"}) {
      EXPECT_TRUE(log[index].contains(key)) << key;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoint.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "run.json"));
  const ProgramRun eval = run_ep("eval " + (out / "best_design.json").string() + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.error;
  const nlohmann::json result = nlohmann::json::parse(eval.out);
  EXPECT_EQ(result["steps"], 120);
  const nlohmann::json design = nlohmann::json::parse(test::read_file(out / "best_design.json"));
  EXPECT_EQ(design["model_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(design["training"]["seed"], 3);
}

// Each figure is named by what it was measured on: the kept design's reward is a validation
// reward when the run validates and a training reward when it does not, in the console, the
// log and best_design.json alike, and the rate counts training episodes.
TEST(EpTrainCli, FiguresAreNamedByWhatTheyWereMeasuredOn) {
  test::TemporaryDirectory directory;
  for (const bool validated : {true, false}) {
    const auto out = directory.path() / (validated ? "validated" : "plain");
    const ProgramRun run = run_ep("train --seed 3 --out " + out.string() + kSmallRun +
                                  (validated ? "" : " --train.validation_episodes 0"));
    ASSERT_EQ(run.exit_code, 0) << run.error << run.out;
    const std::string kept = validated ? "validation" : "training";
    const std::string other = validated ? "training" : "validation";
    EXPECT_NE(run.out.find("best_ever_" + kept + "_reward "), std::string::npos) << run.out;
    EXPECT_EQ(run.out.find("best_ever_" + other + "_reward "), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("kept design's " + kept + " reward"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find(" episodes_per_s "), std::string::npos) << run.out;
    EXPECT_EQ(run.out.find("evaluations_per_s"), std::string::npos) << run.out;
    const std::vector<nlohmann::json> log = read_log(out / "log.jsonl");
    ASSERT_FALSE(log.empty());
    const nlohmann::json training =
        nlohmann::json::parse(test::read_file(out / "best_design.json"))["training"];
    ASSERT_TRUE(training.contains(kept + "_reward")) << training.dump();
    EXPECT_FALSE(training.contains(other + "_reward")) << training.dump();
    EXPECT_EQ(training[kept + "_reward"], log.back()["best_ever_" + kept + "_reward"]);
    if (validated) {
      // The kept iteration's validation, as its log line recorded it.
      const nlohmann::json& found = log[training["found_at_iteration"].get<std::size_t>() - 1];
      EXPECT_EQ(training["validation_reward"], found["validation_reward"]);
      EXPECT_EQ(training["validation_distance_m"], found["validation_distance_m"]);
    }
  }
}

// A restart changes the population, and so the cost of every generation after it: the
// progress output says when it happened, as the log records.
TEST(EpTrainCli, AnnouncesAnIpopRestartWhenTheLogRecordsIt) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "run";
  const ProgramRun run = run_ep("train --seed 3 --out " + out.string() + kSmallRun +
                                " --train.restarts 1 --train.stagnation_generations 2");
  ASSERT_EQ(run.exit_code, 0) << run.error << run.out;
  const std::vector<nlohmann::json> log = read_log(out / "log.jsonl");
  const auto restarted = std::find_if(log.begin(), log.end(), [](const nlohmann::json& line) {
    return line["restarts"] == 1;
  });
  ASSERT_NE(restarted, log.end()) << "no restart in the log: nothing was tested";
  const std::string expected = "IPOP restart 1 of 1 after iteration " +
                               std::to_string((*restarted)["iteration"].get<int>()) +
                               ": population 34, best design still iteration " +
                               std::to_string((*restarted)["best_ever_iteration"].get<int>()) +
                               "'s\n";
  EXPECT_NE(run.out.find(expected), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("IPOP restart", run.out.find(expected) + 1), std::string::npos);
}

// On drawn robots from a copy of the variations file that is gone before the run resumes: the
// run keeps the file's contents and draws the same robots again.
TEST(EpTrainCli, ResumeAfterAKillEndsBitIdenticalToAnUninterruptedRun) {
  test::TemporaryDirectory directory;
  const auto variations = directory.path() / "robots.toml";
  std::filesystem::copy_file(test::default_variations_path(), variations);
  const auto whole = directory.path() / "whole";
  ASSERT_EQ(run_ep("train --seed 5 --out " + whole.string() + kSmallRun +
                   " --train.variations " + variations.string())
                .exit_code,
            0);

  const auto killed = directory.path() / "killed";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string out = killed.string();
    execl(EP_PROGRAM, EP_PROGRAM, "train", "--seed", "5", "--out", out.c_str(),
          "--episode.control_steps", "120", "--iterations", "9", "--train.checkpoint_every", "2",
          "--threads", "2", "--train.variations", variations.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it hard somewhere after its first checkpoint and before it finishes.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(killed / "log.jsonl") && read_log(killed / "log.jsonl").size() >= 3)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_TRUE(std::filesystem::exists(killed / "checkpoint.json"));
  std::filesystem::remove(variations);

  const ProgramRun resumed = run_ep("train --resume " + killed.string() + " --threads 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.error;
  EXPECT_EQ(test::read_file(killed / "best_design.json"),
            test::read_file(whole / "best_design.json"));
  EXPECT_EQ(log_without_timing(killed / "log.jsonl"), log_without_timing(whole / "log.jsonl"));
  nlohmann::json whole_checkpoint =
      nlohmann::json::parse(test::read_file(whole / "checkpoint.json"));
  nlohmann::json killed_checkpoint =
      nlohmann::json::parse(test::read_file(killed / "checkpoint.json"));
  EXPECT_EQ(killed_checkpoint["optimizer"], whole_checkpoint["optimizer"]);
  EXPECT_EQ(killed_checkpoint["best"], whole_checkpoint["best"]);
}

TEST(EpTrainCli, TrainsOnRobotsDrawnFromTheShippedVariationsUnlessToldNone) {
  test::TemporaryDirectory directory;
  const auto drawn = directory.path() / "drawn";
  const auto nominal = directory.path() / "nominal";
  const ProgramRun drawn_run = run_ep("train --seed 3 --out " + drawn.string() + kSmallRun);
  ASSERT_EQ(drawn_run.exit_code, 0) << drawn_run.error;
  EXPECT_NE(drawn_run.out.find("robots: drawn per episode from "), std::string::npos);
  const ProgramRun nominal_run =
      run_ep("train --seed 3 --out " + nominal.string() + kSmallRun + " --train.variations none");
  ASSERT_EQ(nominal_run.exit_code, 0) << nominal_run.error;
  EXPECT_NE(nominal_run.out.find("robots: the model itself"), std::string::npos);

  const nlohmann::json run = nlohmann::json::parse(test::read_file(drawn / "run.json"));
  EXPECT_EQ(std::filesystem::path(run["config"]["train"]["variations"].get<std::string>()),
            std::filesystem::absolute(test::default_variations_path()).lexically_normal());
  EXPECT_EQ(run["variations_document"]["ground"]["friction"], nlohmann::json({0.5, 1.25}));
  const nlohmann::json design = nlohmann::json::parse(test::read_file(drawn / "best_design.json"));
  EXPECT_EQ(design["training"]["variations_document"], run["variations_document"]);

  const nlohmann::json nominal_file = nlohmann::json::parse(test::read_file(nominal / "run.json"));
  EXPECT_TRUE(nominal_file["variations_document"].is_null());
  EXPECT_EQ(nominal_file["config"]["train"]["variations"], "none");
  // The same seeds on other robots: other episodes from the first generation on.
  EXPECT_NE(read_log(drawn / "log.jsonl")[0]["mean_distance_m"],
            read_log(nominal / "log.jsonl")[0]["mean_distance_m"]);
}

// A config file names its variations file relative to its own folder, as a design names its
// model; the run does not depend on the folder it was started from.
TEST(EpTrainCli, ConfigNamesItsVariationsFileRelativeToItself) {
  test::TemporaryDirectory directory;
  std::filesystem::create_directories(directory.path() / "configs");
  directory.write("configs/smooth_floor.toml",
                  "format = \"ep-variations\"\nversion = 1\n[ground]\nfriction = [0.5, 0.5]\n");
  const auto config =
      directory.write("configs/run.toml", "[train]\nvariations = \"smooth_floor.toml\"\n");
  const auto out = directory.path() / "run";
  const ProgramRun run = run_ep("train --config " + config.string() + " --out " + out.string() +
                                " --episode.control_steps 60 --iterations 1");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const nlohmann::json run_file = nlohmann::json::parse(test::read_file(out / "run.json"));
  EXPECT_EQ(run_file["variations_document"]["ground"]["friction"], nlohmann::json({0.5, 0.5}));
  EXPECT_EQ(run_file["config"]["train"]["variations"],
            (directory.path() / "configs" / "smooth_floor.toml").lexically_normal().string());
}

// Re-tuning from a design: its body stays exactly as it is, the run keeps the design, and the
// first generation's candidates are spread around it (they walk as it does, not from zero).
TEST(EpTrainCli, StartsFromADesignAndKeepsItsBodyWhenTheBodyIsFixed) {
  test::TemporaryDirectory directory;
  const auto start = directory.path() / "start.json";
  std::filesystem::copy_file(test::trained_design_path(), start);
  const auto out = directory.path() / "run";
  const ProgramRun run =
      run_ep("train --seed 4 --out " + out.string() + kSmallRun +
             " --train.variations none --train.initial_design " + start.string() +
             " --train.body fixed --iterations 2 --train.initial_sigma 0.05");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const nlohmann::json design = nlohmann::json::parse(test::read_file(out / "best_design.json"));
  const nlohmann::json original = nlohmann::json::parse(test::read_file(start));
  EXPECT_EQ(design["body"], original["body"]);
  EXPECT_NE(design["controller"], original["controller"]);
  EXPECT_EQ(design["training"]["started_from"], start.lexically_normal().string());
  const nlohmann::json run_file = nlohmann::json::parse(test::read_file(out / "run.json"));
  EXPECT_EQ(run_file["parameters"], 87 - 34);
  const nlohmann::json checkpoint =
      nlohmann::json::parse(test::read_file(out / "checkpoint.json"));
  EXPECT_EQ(checkpoint["start_design"]["body"], original["body"]);
  // Candidates a small sigma away from the trained design walk about as it does (0.17 m in
  // these 0.6 s), twice as far as a run's first candidates from the layout's own mean.
  const auto scratch = directory.path() / "scratch";
  ASSERT_EQ(run_ep("train --seed 4 --out " + scratch.string() + kSmallRun +
                   " --train.variations none --iterations 1")
                .exit_code,
            0);
  EXPECT_GT(read_log(out / "log.jsonl")[0]["mean_distance_m"].get<double>(),
            1.5 * read_log(scratch / "log.jsonl")[0]["mean_distance_m"].get<double>());

  const ProgramRun no_start =
      run_ep("train --out " + (directory.path() / "refused").string() + kSmallRun +
             " --train.body fixed");
  EXPECT_EQ(no_start.exit_code, 2);
  EXPECT_NE(no_start.error.find("train.initial_design"), std::string::npos) << no_start.error;
}

TEST(EpTrainCli, TomlConfigSetsTheRunAndFlagsOverrideIt) {
  test::TemporaryDirectory directory;
  const auto config = directory.write("run.toml",
                                      "[episode]\ncontrol_steps = 100\n"
                                      "[controller]\nkind = \"conventional\"\nhidden = [2, 2]\n"
                                      "[train]\niterations = 3\n");
  const auto out = directory.path() / "run";
  const ProgramRun run =
      run_ep("train --config " + config.string() + " --iterations 2 --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const nlohmann::json design = nlohmann::json::parse(test::read_file(out / "best_design.json"));
  EXPECT_EQ(design["controller"]["kind"], "conventional");
  EXPECT_EQ(design["config"]["controller"]["hidden"], nlohmann::json({2, 2}));
  EXPECT_EQ(design["config"]["episode"]["control_steps"], 100);
  EXPECT_EQ(read_log(out / "log.jsonl").size(), 2u);
  EXPECT_FALSE(design.contains("body"));
}

TEST(EpTrainCli, BadInputIsRefusedWithExitCodeTwoAndNothingWritten) {
  test::TemporaryDirectory directory;
  const auto bad_toml = directory.write("bad.toml", "[episode\ncontrol_steps = 1\n");
  const auto unknown_key = directory.write("unknown.toml", "[episode]\nsteps = 100\n");
  const auto bad_variations = directory.write(
      "robots.toml", "format = \"ep-variations\"\nversion = 1\n[ground]\ngrip = [0.5, 1.0]\n");
  const auto out = directory.path() / "out";
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"train --config " + bad_toml.string() + " --out " + out.string(), "line 1"},
      {"train --config " + unknown_key.string() + " --out " + out.string(), "episode.steps"},
      {"train --config /nonexistent.toml --out " + out.string(), "/nonexistent.toml"},
      {"train --hidden 0 --out " + out.string(), "controller.hidden"},
      {"train --controller wheels --out " + out.string(), "controller.kind"},
      {"train --model /nonexistent/robot.xml --out " + out.string(), "/nonexistent/robot.xml"},
      {"train --iterations 3", "--out"},
      {"train --train.variations /nonexistent/robots.toml --out " + out.string(),
       "/nonexistent/robots.toml"},
      {"train --train.variations " + bad_variations.string() + " --out " + out.string(),
       "ground.grip"},
      {"train --resume " + (directory.path() / "nothing").string(), "checkpoint"},
  };
  for (const Case& item : cases) {
    const ProgramRun run = run_ep(item.arguments);
    EXPECT_EQ(run.exit_code, 2) << item.arguments;
    EXPECT_NE(run.error.find(item.expected), std::string::npos)
        << item.arguments << " printed: " << run.error;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "checkpoint.json"));
  EXPECT_FALSE(std::filesystem::exists(out / "best_design.json"));
}

TEST(EpTrainCli, RefusesToOverwriteARunAndResumeRefusesNewSettings) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "run";
  ASSERT_EQ(run_ep("train --out " + out.string() + " --episode.control_steps 60 --iterations 2")
                .exit_code,
            0);
  const std::string before = test::read_file(out / "best_design.json");
  const ProgramRun again = run_ep("train --out " + out.string() + " --iterations 2");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.error.find("--resume"), std::string::npos) << again.error;
  const ProgramRun changed = run_ep("train --resume " + out.string() + " --reward.alpha 1");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_EQ(test::read_file(out / "best_design.json"), before);
}

TEST(EpTrainCli, EvalRefusesADesignForAnotherModel) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "run";
  ASSERT_EQ(run_ep("train --out " + out.string() + " --episode.control_steps 60 --iterations 1")
                .exit_code,
            0);
  EXPECT_EQ(run_ep("eval " + (out / "best_design.json").string()).exit_code, 0);
  // The same design claiming to be trained on a model with another hash.
  nlohmann::json design = nlohmann::json::parse(test::read_file(out / "best_design.json"));
  design["model_sha256"] = std::string(64, '0');
  design["model"] = test::model_path().string();
  const ProgramRun run = run_ep("eval " + directory.write("foreign.json", design.dump()).string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("SHA-256"), std::string::npos) << run.error;
}

}  // namespace
}  // namespace ep
