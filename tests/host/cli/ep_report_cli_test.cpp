// `ep sweep`, `ep report`, `ep render` and `ep body` as users call them: what they write, that
// it parses, and their errors for bad input.
#include <fstream>

#include <gtest/gtest.h>

#include "host/common/file_hash.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/experiment/sweep_runner.h"
#include "tests/support/designs.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"
#include "tests/support/xml_check.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

std::string design_argument() { return test::hand_made_design_path().string(); }

// A sweep folder as `ep sweep` leaves it, with made-up logs and evaluations: 2 seeds of
// experiment A (or C), 4 iterations; only the first two sizes have finished, and A's [1] runs
// have a best design (the hand-made one).
void write_synthetic_sweep(const std::filesystem::path& folder,
                           experiment::Experiment kind = experiment::Experiment::embodied_sizes,
                           int control_steps = 5000) {
  RunConfig config = default_run_config();
  config.episode.control_steps = control_steps;
  const experiment::SweepPlan plan =
      experiment::make_sweep_plan(kind, experiment::Protocol::reduced, 2, 4);
  experiment::open_sweep(folder, plan, config, test::model_path(), true);
  for (const experiment::PlannedRun& run : plan.runs) {
    const std::filesystem::path run_folder = folder / "runs" / run.name;
    if (run.group > 1) continue;
    std::filesystem::create_directories(run_folder);
    std::ofstream log(run_folder / "log.jsonl");
    for (int iteration = 1; iteration <= 4; ++iteration) {
      log << nlohmann::json{{"iteration", iteration},
                            {"best_distance_m", 2.0 * iteration + double(run.seed)},
                            {"mean_distance_m", 1.0 * iteration},
                            {"wall_s", 10.0 * iteration}}
                 .dump()
          << "\n";
    }
    std::ofstream(run_folder / experiment::kEvaluationFileName) << nlohmann::json{
        {"mean_distance_m", 16.0 + double(run.seed)},
        {"min_distance_m", 15.5},
        {"success_rate", 1.0},
        {"fall_rate", 0.0},
        {"mean_motor_power_w", 40.0},
        {"rms_motor_torque_nm", {{"hip_l", 4.0 + double(run.seed)}, {"knee_l", 5.5}}},
        {"physics_step_s", 0.0005},
        {"training_wall_s", 40.0},
        {"iterations_run", 4},
        {"parameters", 87}}.dump();
    if (run.group == 0 && kind == experiment::Experiment::embodied_sizes) {
      write_design_file(run_folder / "best_design.json", test::hand_made_design(), config,
                        test::model_path(), sha256_file_hex(test::model_path()), "synthetic", "",
                        nullptr);
    }
  }
}

TEST(EpReport, WritesAPageAndFiguresThatParseFromASyntheticSweep) {
  test::TemporaryDirectory directory;
  write_synthetic_sweep(directory.path());
  const ProgramRun run = run_ep("report " + directory.path().string() + " --no-gif");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::string page = test::read_file(directory.path() / "report.html");
  const test::XmlCheck check = test::check_well_formed(page);
  EXPECT_TRUE(check.valid) << check.messages;
  for (const char* text : {"Experiment A", "N = [1] (2 seeds)", "Experiment B", "hip_knee_flexor",
                           "The paper's claims", "17.50 \u00b1 0.71", "2 / 2", "0 / 2",
                           "Training time of all runs"}) {
    EXPECT_NE(page.find(text), std::string::npos) << text;
  }
  // The same tables in Markdown, for results documents.
  const std::string summary = test::read_file(directory.path() / "summary.md");
  for (const char* text :
       {"## The paper's claims and this report",
        "| [1] | 87 | 2 / 2 | 17.50 \u00b1 0.71 | 15.50 | 100% | 0% | 40 | 6.00 | 80 s |",
        "| [4] | \u2013 | 0 / 2 | \u2013 |",
        "Final designs judged on 10 unseen postures at a 0.50 ms physics step.",
        "![training curves A](figures/training_curves_A.svg)",
        "![leg drawing](figures/leg_single_neuron.svg)", "```\nR [m]"}) {
    EXPECT_NE(summary.find(text), std::string::npos) << text;
  }
  EXPECT_EQ(page.find("data:image/gif"), std::string::npos);
  for (const char* figure : {"training_curves_A.svg", "size_summary.svg", "distance_by_size.svg",
                             "leg_single_neuron.svg"}) {
    const std::string svg = test::read_file(directory.path() / "figures" / figure);
    const test::XmlCheck figure_check = test::check_well_formed(svg);
    EXPECT_TRUE(figure_check.valid) << figure << ": " << figure_check.messages;
  }
  // The generation's mean distance beside its best, dotted.
  EXPECT_NE(test::read_file(directory.path() / "figures" / "training_curves_A.svg")
                .find("stroke-dasharray=\"2,2\""),
            std::string::npos);
}

// The page says what its runs were: the episode length they were judged over and the
// experiments it holds, from the sweeps, never a fixed sentence.
TEST(EpReport, TitleAndEpisodeLengthComeFromTheRunsItReports) {
  test::TemporaryDirectory directory;
  write_synthetic_sweep(directory.path(), experiment::Experiment::conventional_sizes, 200);
  const ProgramRun run = run_ep("report " + directory.path().string() + " --no-gif");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::string summary = test::read_file(directory.path() / "summary.md");
  EXPECT_NE(summary.find("# Embodied Perceptron: experiment C\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("Distances are q_T over 200 control steps"), std::string::npos)
      << summary;
  EXPECT_EQ(summary.find("5000"), std::string::npos) << summary;
  const std::string page = test::read_file(directory.path() / "report.html");
  EXPECT_NE(page.find("<h1>Embodied Perceptron: experiment C</h1>"), std::string::npos);
  EXPECT_NE(page.find("over 200 control steps"), std::string::npos);
}

TEST(EpReport, LabelsSweepsOfOneExperimentByTheirConditionFolders) {
  test::TemporaryDirectory directory;
  for (const char* condition : {"lifted", "paper"}) {
    write_synthetic_sweep(directory.path() / condition / "A");
    write_synthetic_sweep(directory.path() / condition / "C",
                          experiment::Experiment::conventional_sizes);
  }
  const ProgramRun run = run_ep("report " + directory.path().string() + " --no-gif");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("4 sweeps"), std::string::npos) << run.out;
  const std::string page = test::read_file(directory.path() / "report.html");
  EXPECT_TRUE(test::check_well_formed(page).valid);
  for (const char* text : {"Experiment A: embodied controllers, one hidden layer (lifted/A)",
                           "Experiment C: conventional controllers, two hidden layers (paper/C)",
                           "Distance against neurons per layer"}) {
    EXPECT_NE(page.find(text), std::string::npos) << text;
  }
  const std::string summary = test::read_file(directory.path() / "summary.md");
  EXPECT_NE(summary.find("![training curves paper/C](figures/training_curves_paper_C.svg)"),
            std::string::npos)
      << summary;
  // One table of every sweep's final designs, each row led by its sweep.
  EXPECT_NE(summary.find("## Final designs of every sweep"), std::string::npos);
  EXPECT_NE(summary.find("| lifted/C | [1,1] | 87 | 2 / 2 | 17.50"), std::string::npos);
  EXPECT_NE(summary.find("| paper/A | [1] | 87 | 2 / 2 | 17.50"), std::string::npos);
  // The claims table names every sweep's single neuron, not only the first sweep's.
  for (const char* claim :
       {"lifted/A [1]: 17.5 m, 100% success; paper/A [1]: 17.5 m", "lifted/C [1,1]: 17.5 m"}) {
    EXPECT_NE(summary.find(claim), std::string::npos) << claim;
  }
  for (const char* figure :
       {"training_curves_lifted_A.svg", "training_curves_lifted_C.svg",
        "training_curves_paper_A.svg", "training_curves_paper_C.svg", "distance_by_size.svg"}) {
    const std::string svg = test::read_file(directory.path() / "figures" / figure);
    EXPECT_TRUE(test::check_well_formed(svg).valid) << figure;
  }
  const std::string by_size =
      test::read_file(directory.path() / "figures" / "distance_by_size.svg");
  for (const char* series : {"lifted/A, embodied", "paper/C, conventional"}) {
    EXPECT_NE(by_size.find(series), std::string::npos) << series;
  }
}

TEST(EpReport, LabelsAConditionsLoneSweepOfAnExperimentToo) {
  test::TemporaryDirectory directory;
  write_synthetic_sweep(directory.path() / "paper" / "A");
  for (const char* condition : {"lifted", "paper"}) {
    write_synthetic_sweep(directory.path() / condition / "C",
                          experiment::Experiment::conventional_sizes);
  }
  const ProgramRun run = run_ep("report " + directory.path().string() + " --no-gif");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::string summary = test::read_file(directory.path() / "summary.md");
  for (const char* text : {"## Experiment A: embodied controllers, one hidden layer (paper/A)",
                           "| paper/A | [1] | 87 | 2 / 2 |", "| lifted/C | [1,1] | 87 |"}) {
    EXPECT_NE(summary.find(text), std::string::npos) << text;
  }
  EXPECT_TRUE(
      std::filesystem::exists(directory.path() / "figures" / "training_curves_paper_A.svg"));
}

TEST(EpReport, EmbedsAGifOfTheBestSingleNeuronDesign) {
  test::TemporaryDirectory directory;
  write_synthetic_sweep(directory.path());
  const ProgramRun run = run_ep("report " + directory.path().string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::string page = test::read_file(directory.path() / "report.html");
  // "GIF89a" in base64.
  EXPECT_NE(page.find("data:image/gif;base64,R0lGODlh"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(directory.path() / "figures" / "single_neuron_walking.gif"));
}

TEST(EpReport, RefusesAFolderWithoutASweep) {
  test::TemporaryDirectory directory;
  const ProgramRun run = run_ep("report " + directory.path().string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("holds no sweep"), std::string::npos) << run.error;
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "report.html"));
}

std::string file_start(const std::filesystem::path& path, std::size_t bytes) {
  return test::read_file(path).substr(0, bytes);
}

TEST(EpRender, WritesPngGifAndMp4) {
  test::TemporaryDirectory directory;
  const std::filesystem::path png = directory.path() / "frame.png";
  ProgramRun run = run_ep("render " + design_argument() + " --out " + png.string() +
                          " --width 320 --height 240");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("frames/s"), std::string::npos);
  EXPECT_EQ(file_start(png, 8), "\x89PNG\r\n\x1a\n");
  const std::filesystem::path gif = directory.path() / "clip.gif";
  run = run_ep("render " + design_argument() + " --out " + gif.string() +
               " --width 160 --height 120 --duration 0.5 --fps 10 --episode.control_steps 200");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("5 frames of 160x120"), std::string::npos) << run.out;
  EXPECT_EQ(file_start(gif, 6), "GIF89a");
  const std::filesystem::path mp4 = directory.path() / "clip.mp4";
  run = run_ep("render " + design_argument() + " --out " + mp4.string() +
               " --width 160 --height 120 --duration 0.5 --episode.control_steps 200");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_EQ(file_start(mp4, 8).substr(4), "ftyp");
  // Nothing but the outputs: no temporary files left beside them.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(directory.path())) {
    ++files;
  }
  EXPECT_EQ(files, 3);
}

TEST(EpRender, RejectsBadOutputsWithoutWritingAnything) {
  test::TemporaryDirectory directory;
  ProgramRun run =
      run_ep("render " + design_argument() + " --out " + (directory.path() / "clip.avi").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find(".mp4, .gif or .png"), std::string::npos) << run.error;
  run = run_ep("render " + design_argument() + " --out " +
               (directory.path() / "missing" / "clip.gif").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("does not exist"), std::string::npos) << run.error;
  run = run_ep("render " + design_argument() + " --out " + (directory.path() / "big.png").string() +
               " --width 4000");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("offwidth"), std::string::npos) << run.error;
  EXPECT_TRUE(std::filesystem::is_empty(directory.path()));
}

TEST(EpBody, PrintsRAndKAndDrawsTheLeg) {
  test::TemporaryDirectory directory;
  const std::filesystem::path svg = directory.path() / "leg.svg";
  const ProgramRun run = run_ep("body " + design_argument() + " --svg " + svg.string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  for (const char* text : {"R [m]", "hip_extensor", "ankle_flexor", "k [sqrt(N)/m]"}) {
    EXPECT_NE(run.out.find(text), std::string::npos) << text << "\n" << run.out;
  }
  const test::XmlCheck check = test::check_well_formed(test::read_file(svg));
  EXPECT_TRUE(check.valid) << check.messages;
  const ProgramRun latex = run_ep("body " + design_argument() + " --latex");
  ASSERT_EQ(latex.exit_code, 0) << latex.error;
  EXPECT_NE(latex.out.find("\\begin{bmatrix}"), std::string::npos);
}

// An `ep sweep` command line of one seed, one iteration and 30-step episodes into `folder`.
std::string tiny_sweep_command(const std::string& options, const std::filesystem::path& folder) {
  return "sweep " + options +
         " --protocol reduced --seeds 1 --iterations 1 --episode.control_steps 30 "
         "--train.validation_episodes 1 --out " +
         folder.string();
}

TEST(EpSweep, RunsAndContinuesAReducedGrid) {
  test::TemporaryDirectory directory;
  const std::string command = tiny_sweep_command("--experiment C", directory.path());
  ProgramRun run = run_ep(command);
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("run 6/6 conventional_32x32_seed1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("sweep done: 6 runs (0 done before)"), std::string::npos) << run.out;
  run = run_ep(command);
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("(6 done before)"), std::string::npos) << run.out;
  run = run_ep("sweep --experiment C --protocol reduced --seeds 2 --iterations 1 --out " +
               directory.path().string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("holds another sweep"), std::string::npos) << run.error;
}

TEST(EpSweep, JudgesEachFinalDesignAsEpEvalDoesAndJudgesOlderEvaluationsAgain) {
  test::TemporaryDirectory directory;
  const std::string command = tiny_sweep_command("--experiment A --sizes 1", directory.path());
  ProgramRun run = run_ep(command);
  ASSERT_EQ(run.exit_code, 0) << run.error;
  const std::filesystem::path folder = directory.path() / "runs" / "embodied_1_seed1";
  const nlohmann::json judged = nlohmann::json::parse(test::read_file(folder / "evaluation.json"));
  const double training_step_s = default_run_config().episode.physics_step_s;
  EXPECT_EQ(judged.at("judged_on"), "model");
  EXPECT_DOUBLE_EQ(judged.at("physics_step_s").get<double>(), training_step_s / 5);
  EXPECT_EQ(judged.at("episode_count"), 10);
  // The same figures as `ep eval` of the run's best design on the same seeds and step.
  const ProgramRun eval = run_ep("eval " + (folder / "best_design.json").string() +
                                 " --episodes 10 --seed 1000 --physics-step " +
                                 judged.at("physics_step_s").dump() + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.error;
  const nlohmann::json evaluated = nlohmann::json::parse(eval.out);
  for (const char* key : {"mean_distance_m", "min_distance_m", "mean_motor_power_w"}) {
    EXPECT_DOUBLE_EQ(judged.at(key).get<double>(), evaluated.at(key).get<double>()) << key;
  }
  EXPECT_EQ(judged.at("rms_motor_torque_nm"), evaluated.at("rms_motor_torque_nm"));

  // An evaluation as an older ep wrote it (at the training step) is judged again, without
  // training further.
  nlohmann::json older = judged;
  older.erase("judged_on");
  older["physics_step_s"] = training_step_s;
  older["mean_distance_m"] = -1.0;
  std::ofstream(folder / "evaluation.json") << older.dump(2);
  const std::string log_before = test::read_file(folder / "log.jsonl");
  run = run_ep(command);
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("embodied_1_seed1 (trained; judged again"), std::string::npos) << run.out;
  EXPECT_EQ(test::read_file(folder / "log.jsonl"), log_before);
  const nlohmann::json again = nlohmann::json::parse(test::read_file(folder / "evaluation.json"));
  EXPECT_EQ(again.at("judged_on"), "model");
  EXPECT_EQ(again.at("distances_m"), judged.at("distances_m"));
  EXPECT_DOUBLE_EQ(again.at("mean_distance_m").get<double>(),
                   judged.at("mean_distance_m").get<double>());
}

TEST(EpSweep, NamesMissingOrBadOptions) {
  ProgramRun run = run_ep("sweep --protocol reduced --out /tmp/never");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("--experiment"), std::string::npos) << run.error;
  run = run_ep("sweep --experiment B --protocol reduced --out /tmp/never");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("A (embodied sizes) or C"), std::string::npos) << run.error;
  run = run_ep("sweep --experiment C --protocol full --sizes 16,8 --out /tmp/never");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("must increase"), std::string::npos) << run.error;
  run = run_ep("sweep --experiment C --protocol full --sizes 8,x --out /tmp/never");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("'--sizes' expects comma-separated integers"), std::string::npos)
      << run.error;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never"));
}

TEST(EpSweep, TrainsOnlyTheChosenSizes) {
  test::TemporaryDirectory directory;
  const ProgramRun run = run_ep(tiny_sweep_command("--experiment A --sizes 1,4", directory.path()));
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("2 sizes x 1 seeds"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("run 2/2 embodied_4_seed1"), std::string::npos) << run.out;
  EXPECT_TRUE(std::filesystem::exists(directory.path() / "runs" / "embodied_4_seed1"));
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "runs" / "embodied_2_seed1"));
}

}  // namespace
}  // namespace ep
