// Sweeps: the plans of experiments A and C, a sweep folder's bookkeeping, a small real sweep
// that, stopped midway and started again, ends exactly where an uninterrupted one does, and the
// statistics read back from run folders.
#include <fstream>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/experiment/sweep_results.h"
#include "host/experiment/sweep_runner.h"
#include "host/train/training_run.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep::experiment {
namespace {

TEST(SweepPlan, ExperimentAGridsTheEmbodiedHiddenWidth) {
  const SweepPlan plan = make_sweep_plan(Experiment::embodied_sizes, Protocol::full, 0, 0);
  EXPECT_EQ(plan.seeds, 10);
  EXPECT_EQ(plan.iterations, 1000);
  ASSERT_EQ(plan.groups.size(), 6u);
  const std::vector<std::string> labels = {"[1]", "[2]", "[4]", "[8]", "[16]", "[32]"};
  for (std::size_t group = 0; group < labels.size(); ++group) {
    EXPECT_EQ(plan.groups[group].label, labels[group]);
    EXPECT_EQ(plan.groups[group].kind, ControllerKind::embodied);
  }
  ASSERT_EQ(plan.runs.size(), 60u);
  EXPECT_EQ(plan.runs[0].name, "embodied_1_seed1");
  EXPECT_EQ(plan.runs[59].name, "embodied_32_seed10");
}

TEST(SweepPlan, ExperimentCGridsTwoEqualConventionalLayers) {
  const SweepPlan plan = make_sweep_plan(Experiment::conventional_sizes, Protocol::reduced, 2, 7);
  EXPECT_EQ(plan.seeds, 2);
  EXPECT_EQ(plan.iterations, 7);
  ASSERT_EQ(plan.groups.size(), 6u);
  EXPECT_EQ(plan.groups[4].label, "[16,16]");
  EXPECT_EQ(plan.groups[4].hidden_sizes, (std::vector<int>{16, 16}));
  EXPECT_EQ(plan.groups[0].kind, ControllerKind::conventional);
  EXPECT_EQ(plan.runs[3].name, "conventional_2x2_seed2");
  const RunConfig config = planned_run_config(plan, plan.runs[3], default_run_config());
  EXPECT_EQ(config.controller.kind, ControllerKind::conventional);
  EXPECT_EQ(config.controller.hidden_sizes, (std::vector<int>{2, 2}));
  EXPECT_EQ(config.train.iterations, 7);
}

TEST(SweepPlan, ChosenWidthsReplaceThePapersAndMustIncreaseWithinRange) {
  const std::vector<int> widths = {4, 8, 16};
  const SweepPlan plan =
      make_sweep_plan(Experiment::conventional_sizes, Protocol::full, 1, 300, widths);
  ASSERT_EQ(plan.groups.size(), 3u);
  EXPECT_EQ(plan.groups[2].hidden_sizes, (std::vector<int>{16, 16}));
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(plan.runs[0].name, "conventional_4x4_seed1");
  EXPECT_EQ(plan.runs[2].name, "conventional_16x16_seed1");
  EXPECT_EQ(sweep_plan_json(sweep_plan_from_json(sweep_plan_json(plan), "test")),
            sweep_plan_json(plan));
  for (const std::vector<int>& bad : {std::vector<int>{8, 4}, std::vector<int>{4, 4},
                                      std::vector<int>{0}, std::vector<int>{kMaxSweepWidth + 1}}) {
    EXPECT_THROW(make_sweep_plan(Experiment::embodied_sizes, Protocol::full, 1, 1, bad),
                 InputError);
  }
}

TEST(SweepPlan, RoundTripsThroughJsonAndRejectsUnknownNames) {
  const SweepPlan plan = make_sweep_plan(Experiment::conventional_sizes, Protocol::reduced, 0, 0);
  EXPECT_EQ(sweep_plan_json(sweep_plan_from_json(sweep_plan_json(plan), "test")),
            sweep_plan_json(plan));
  EXPECT_THROW(parse_experiment("B"), InputError);
  EXPECT_THROW(parse_protocol("quick"), InputError);
  nlohmann::json broken = sweep_plan_json(plan);
  broken["runs"][0]["group"] = 17;
  EXPECT_THROW(sweep_plan_from_json(broken, "test"), InputError);
  nlohmann::json no_widths = sweep_plan_json(plan);
  no_widths["groups"][0]["hidden_sizes"] = nlohmann::json::array();
  EXPECT_THROW(sweep_plan_from_json(no_widths, "test"), InputError);
}

TEST(SweepFolder, RefusesToContinueADifferentSweep) {
  test::TemporaryDirectory directory;
  const RunConfig config = default_run_config();
  const SweepPlan plan = make_sweep_plan(Experiment::embodied_sizes, Protocol::reduced, 1, 2);
  open_sweep(directory.path(), plan, config, test::model_path(), true);
  EXPECT_NO_THROW(open_sweep(directory.path(), plan, config, test::model_path(), true));
  const SweepPlan other = make_sweep_plan(Experiment::embodied_sizes, Protocol::reduced, 1, 3);
  EXPECT_THROW(open_sweep(directory.path(), other, config, test::model_path(), true), InputError);
  RunConfig changed = config;
  changed.reward.alpha *= 2;
  EXPECT_THROW(open_sweep(directory.path(), plan, changed, test::model_path(), true), InputError);
  EXPECT_THROW(read_sweep(directory.path() / "runs"), InputError);
}

// On drawn robots, so that a resumed sweep is shown to draw the same robots again.
RunConfig tiny_config() {
  RunConfig config = default_run_config();
  config.train.variations = test::default_variations_path().string();
  config.episode.control_steps = 40;
  config.train.checkpoint_every = 1;
  config.train.validation_episodes = 1;
  return config;
}

// The evaluation files of every run, without their wall times.
std::vector<nlohmann::json> evaluations(const std::filesystem::path& folder,
                                        const SweepPlan& plan) {
  std::vector<nlohmann::json> result;
  for (const PlannedRun& run : plan.runs) {
    std::ifstream stream(folder / "runs" / run.name / kEvaluationFileName);
    nlohmann::json json = nlohmann::json::parse(stream);
    json.erase("training_wall_s");
    result.push_back(json);
  }
  return result;
}

TEST(SweepRun, StoppedAndStartedAgainEndsAsAnUninterruptedSweep) {
  const SweepPlan plan = make_sweep_plan(Experiment::conventional_sizes, Protocol::reduced, 1, 3);
  const RunConfig config = tiny_config();
  test::TemporaryDirectory whole;
  test::TemporaryDirectory interrupted;
  std::atomic<bool> never{false};
  const SweepSetup setup = open_sweep(whole.path(), plan, config, test::model_path(), true);
  const SweepProgress done = run_sweep(whole.path(), setup, 2, true, never, {});
  EXPECT_TRUE(done.finished);
  EXPECT_EQ(done.runs_done, 6);

  // Stop after 8 generations: inside the third run (3 generations per run).
  std::atomic<bool> stop{false};
  int generations = 0;
  SweepObserver observer;
  observer.generation = [&](const train::GenerationSummary&, double) {
    if (++generations == 8) stop = true;
  };
  const SweepSetup setup_b = open_sweep(interrupted.path(), plan, config, test::model_path(), true);
  const SweepProgress first = run_sweep(interrupted.path(), setup_b, 2, true, stop, observer);
  EXPECT_FALSE(first.finished);
  EXPECT_EQ(first.runs_done, 2);
  std::atomic<bool> go_on{false};
  std::vector<std::size_t> started;
  std::vector<bool> resumed;
  SweepObserver watcher;
  watcher.run_started = [&](std::size_t index, RunStart start) {
    started.push_back(index);
    resumed.push_back(start == RunStart::resumed);
  };
  const SweepProgress second =
      run_sweep(interrupted.path(), read_sweep(interrupted.path()), 2, true, go_on, watcher);
  EXPECT_TRUE(second.finished);
  EXPECT_EQ(second.runs_skipped, 2);
  ASSERT_EQ(started.size(), 4u);
  EXPECT_EQ(started.front(), 2u);
  EXPECT_TRUE(resumed.front());
  EXPECT_EQ(evaluations(interrupted.path(), plan), evaluations(whole.path(), plan));

  const SweepResults results = load_sweep_results(whole.path());
  const std::vector<GroupStatistics> groups = group_statistics(results);
  ASSERT_EQ(groups.size(), 6u);
  for (const GroupStatistics& group : groups) {
    EXPECT_EQ(group.runs, 1);
    EXPECT_EQ(group.runs_evaluated, 1);
    EXPECT_EQ(group.iteration, (std::vector<int>{1, 2, 3}));
    EXPECT_EQ(group.final_distance_std_m, 0.0);  // one seed
  }
  EXPECT_EQ(results.runs[0].curve.iteration.size(), 3u);
  EXPECT_EQ(groups[0].final_distance_mean_m, results.runs[0].evaluation->mean_distance_m);
}

// A run folder written by hand: one log line per generation, {validated distance [m], within
// the rated torque}, and an evaluation of the final design that walked `final_m`.
void write_run(const std::filesystem::path& folder, const PlannedRun& run,
               const std::vector<std::pair<double, bool>>& validations, double final_m) {
  const std::filesystem::path run_folder = folder / "runs" / run.name;
  std::filesystem::create_directories(run_folder);
  std::ofstream log(run_folder / train::kLogFileName);
  int iteration = 0;
  for (const auto& [distance_m, within_rating] : validations) {
    log << nlohmann::json{{"iteration", ++iteration},
                          {"best_distance_m", distance_m},
                          {"mean_distance_m", 0.5},
                          {"wall_s", iteration},
                          {"validation_distance_m", distance_m},
                          {"validation_within_rated_torque", within_rating}}
               .dump()
        << "\n";
  }
  std::ofstream(run_folder / kEvaluationFileName) << nlohmann::json{
      {"mean_distance_m", final_m},  {"min_distance_m", final_m},
      {"success_rate", 0.0},         {"fall_rate", 0.0},
      {"mean_power_w", 10.0},        {"training_wall_s", 3.0},
      {"iterations_run", iteration}, {"parameters", 100}}.dump();
}

TEST(GroupStatistics, NameTheFartherCandidateAboveTheRatingThatTheSelectionSetAside) {
  const SweepPlan plan = make_sweep_plan(Experiment::conventional_sizes, Protocol::reduced, 1, 3);
  RunConfig config = default_run_config();
  config.train.validation_episodes = 2;
  test::TemporaryDirectory validated;
  open_sweep(validated.path(), plan, config, test::model_path(), true);
  // Group 0 kept a 1.5 m design and passed over 9 m and 7 m above the rating; group 1's only
  // candidate above the rating walked less far than its design; group 2 stayed within it.
  // Group 3's candidate above the rating validated farther than the kept design was judged
  // (6 m against 4.6 m) but less far than the kept design validated (7 m): not passed over.
  write_run(validated.path(), plan.runs[0], {{2.0, true}, {9.0, false}, {7.0, false}}, 1.5);
  write_run(validated.path(), plan.runs[1], {{4.0, true}, {1.0, false}, {3.5, true}}, 3.0);
  write_run(validated.path(), plan.runs[2], {{4.0, true}, {12.0, true}, {3.5, true}}, 3.0);
  write_run(validated.path(), plan.runs[3], {{7.0, true}, {6.0, false}, {5.0, true}}, 4.6);
  const std::vector<GroupStatistics> groups =
      group_statistics(load_sweep_results(validated.path()));
  ASSERT_TRUE(groups[0].passed_over.has_value());
  EXPECT_EQ(groups[0].passed_over->validation_distance_m, 9.0);
  EXPECT_EQ(groups[0].passed_over->iteration, 2);
  EXPECT_FALSE(groups[1].passed_over.has_value());
  EXPECT_FALSE(groups[2].passed_over.has_value());
  EXPECT_FALSE(groups[3].passed_over.has_value());
  EXPECT_FALSE(groups[4].passed_over.has_value());  // not run

  // Chosen by training reward, without validation: the logs' validation fields mean nothing.
  config.train.validation_episodes = 0;
  test::TemporaryDirectory unvalidated;
  open_sweep(unvalidated.path(), plan, config, test::model_path(), true);
  write_run(unvalidated.path(), plan.runs[0], {{2.0, true}, {9.0, false}, {7.0, false}}, 1.5);
  EXPECT_FALSE(group_statistics(load_sweep_results(unvalidated.path()))[0].passed_over);
}

}  // namespace
}  // namespace ep::experiment
