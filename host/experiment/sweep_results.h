// What a sweep folder holds, read back for reports: each run's training curve (log.jsonl) and
// its evaluation on unseen seeds, and per network size the statistics over seeds that the
// paper's figures show. Reads a sweep in progress too: runs not started have empty curves and
// no evaluation.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "host/experiment/sweep_runner.h"

namespace ep::experiment {

struct RunCurve {
  std::vector<int> iteration;
  std::vector<double> best_distance_m;  // this generation's best candidate
  std::vector<double> mean_distance_m;  // mean over the generation's candidates
  std::vector<double> wall_s;
  // The validation of the generation's best candidate, where the log records one (empty when
  // the log lacks the fields): its mean distance on the validation postures, and whether every
  // joint's RMS torque stayed within the rated torque there.
  std::vector<double> validation_distance_m;
  std::vector<bool> validation_within_rated_torque;
};

// A candidate the validated selection passed over: validated farther than the design it kept,
// but with a joint's RMS torque above the rated torque.
struct PassedOverCandidate {
  double validation_distance_m = 0;
  int iteration = 0;
};

struct RunEvaluation {
  double mean_distance_m = 0;
  double min_distance_m = 0;
  double success_rate = 0;
  double fall_rate = 0;
  double mean_power_w = 0;
  double training_wall_s = 0;
  int iterations_run = 0;
  int parameters = 0;
  // Absent from evaluations written before they were recorded.
  std::optional<double> max_rms_torque_nm;  // the largest joint's RMS motor torque [N m]
  std::optional<double> physics_step_s;     // the step it was judged at [s]
};

struct RunResult {
  PlannedRun planned;
  RunCurve curve;
  std::optional<RunEvaluation> evaluation;
};

// Over the seeds of one network size.
struct GroupStatistics {
  std::string label;
  int neurons_per_layer = 0;  // the first hidden layer's width (every layer's, in A and C)
  int runs = 0;            // planned
  int runs_evaluated = 0;  // with evaluation.json
  int parameters = 0;      // of one run (0 if none evaluated)
  // Per iteration 1..n where every seed's log reached it: mean and standard deviation over
  // seeds of the generation's best distance.
  std::vector<int> iteration;
  std::vector<double> best_distance_mean_m;
  std::vector<double> best_distance_std_m;
  // The same iterations: mean over seeds of the generation's mean distance over its candidates
  // (figures draw it where it has a value).
  std::vector<double> generation_mean_distance_m;
  // Evaluation on unseen seeds, over the evaluated runs: mean and standard deviation of each
  // run's mean distance, the shortest episode of any run, the mean success, fall rate and
  // motor power, and the largest RMS joint torque of any run (absent when a run lacks it).
  double final_distance_mean_m = 0;
  double final_distance_std_m = 0;
  double final_distance_min_m = 0;
  double success_rate = 0;
  double fall_rate = 0;
  double mean_power_w = 0;
  std::optional<double> max_rms_torque_nm;
  // The judging step when every evaluated run was judged at the same recorded step.
  std::optional<double> physics_step_s;
  double training_wall_s = 0;  // summed over runs
  // Of any run, the farthest validated candidate above the rated torque, when the runs
  // validated (train.validation_episodes > 0) and it walked farther on the validation postures
  // than every candidate of its run within the rating: what the selection, which prefers
  // designs within the rating, set aside.
  std::optional<PassedOverCandidate> passed_over;
};

struct SweepResults {
  std::filesystem::path folder;
  SweepSetup setup;
  std::vector<RunResult> runs;  // in plan order
};

// Throws InputError for a folder without a readable sweep.json, or a malformed log/evaluation.
SweepResults load_sweep_results(const std::filesystem::path& folder);

std::vector<GroupStatistics> group_statistics(const SweepResults& results);

}  // namespace ep::experiment
