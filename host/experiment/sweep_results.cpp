#include "host/experiment/sweep_results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "host/train/training_run.h"

namespace ep::experiment {
namespace {

RunCurve read_curve(const std::filesystem::path& path) {
  RunCurve curve;
  std::ifstream stream(path);
  if (!stream) return curve;
  std::string line;
  int number = 0;
  while (std::getline(stream, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      const nlohmann::json json = nlohmann::json::parse(line);
      curve.iteration.push_back(json.at("iteration").get<int>());
      curve.best_distance_m.push_back(json.at("best_distance_m").get<double>());
      curve.mean_distance_m.push_back(json.at("mean_distance_m").get<double>());
      curve.wall_s.push_back(json.at("wall_s").get<double>());
      if (json.contains("validation_distance_m") &&
          json.contains("validation_within_rated_torque")) {
        curve.validation_distance_m.push_back(json.at("validation_distance_m").get<double>());
        curve.validation_within_rated_torque.push_back(
            json.at("validation_within_rated_torque").get<bool>());
      }
    } catch (const nlohmann::json::exception& error) {
      throw InputError("'" + path.string() + "' line " + std::to_string(number) +
                       " is not a training log line (" + error.what() + ")");
    }
  }
  return curve;
}

// `key`, or in an evaluation written before the summary's figures were renamed, `old_key`.
const nlohmann::json& key_or_old(const nlohmann::json& json, const char* key, const char* old_key) {
  return json.contains(key) ? json.at(key) : json.at(old_key);
}

std::optional<RunEvaluation> read_evaluation(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  const nlohmann::json json = read_json_file(path);
  try {
    RunEvaluation evaluation{json.at("mean_distance_m").get<double>(),
                             json.at("min_distance_m").get<double>(),
                             json.at("success_rate").get<double>(),
                             json.at("fall_rate").get<double>(),
                             key_or_old(json, "mean_motor_power_w", "mean_power_w").get<double>(),
                             json.at("training_wall_s").get<double>(),
                             json.at("iterations_run").get<int>(),
                             json.at("parameters").get<int>(),
                             std::nullopt,
                             std::nullopt};
    if (json.contains("rms_motor_torque_nm") || json.contains("rms_torque_nm")) {
      double largest = 0;
      for (const nlohmann::json& torque : key_or_old(json, "rms_motor_torque_nm", "rms_torque_nm")) {
        largest = std::max(largest, torque.get<double>());
      }
      evaluation.max_rms_torque_nm = largest;
    }
    if (json.contains("physics_step_s")) {
      evaluation.physics_step_s = json.at("physics_step_s").get<double>();
    }
    return evaluation;
  } catch (const nlohmann::json::exception& error) {
    throw InputError("'" + path.string() + "' is not a run evaluation (" + error.what() + ")");
  }
}

struct MeanStd {
  double mean = 0;
  double std = 0;
};

// Sample standard deviation (n - 1), 0 for a single value.
MeanStd mean_std(const std::vector<double>& values) {
  MeanStd result;
  if (values.empty()) return result;
  for (double value : values) result.mean += value / double(values.size());
  if (values.size() < 2) return result;
  double squares = 0;
  for (double value : values) squares += (value - result.mean) * (value - result.mean);
  result.std = std::sqrt(squares / double(values.size() - 1));
  return result;
}

// Over the runs' logs, the validated candidate above the rated torque that walked farthest.
std::optional<PassedOverCandidate> farthest_above_rating(
    const std::vector<const RunResult*>& runs) {
  std::optional<PassedOverCandidate> farthest;
  for (const RunResult* run : runs) {
    const RunCurve& curve = run->curve;
    if (curve.validation_distance_m.size() != curve.iteration.size()) continue;
    // Like with like: a candidate above the rating counts as passed over only when it walked
    // farther on the validation postures than every candidate of its run within the rating,
    // the kept design included (the judged final distance is on other postures and a finer step).
    double farthest_within_m = -std::numeric_limits<double>::infinity();
    for (std::size_t index = 0; index < curve.iteration.size(); ++index) {
      if (curve.validation_within_rated_torque[index]) {
        farthest_within_m = std::max(farthest_within_m, curve.validation_distance_m[index]);
      }
    }
    for (std::size_t index = 0; index < curve.iteration.size(); ++index) {
      const double distance_m = curve.validation_distance_m[index];
      if (curve.validation_within_rated_torque[index] || distance_m <= farthest_within_m) continue;
      if (!farthest || distance_m > farthest->validation_distance_m) {
        farthest = PassedOverCandidate{distance_m, curve.iteration[index]};
      }
    }
  }
  return farthest;
}

}  // namespace

SweepResults load_sweep_results(const std::filesystem::path& folder) {
  SweepResults results{folder, read_sweep(folder), {}};
  for (const PlannedRun& planned : results.setup.plan.runs) {
    const std::filesystem::path run = folder / "runs" / planned.name;
    results.runs.push_back({planned, read_curve(run / train::kLogFileName),
                            read_evaluation(run / kEvaluationFileName)});
  }
  return results;
}

std::vector<GroupStatistics> group_statistics(const SweepResults& results) {
  std::vector<GroupStatistics> groups;
  for (std::size_t group = 0; group < results.setup.plan.groups.size(); ++group) {
    GroupStatistics statistics;
    statistics.label = results.setup.plan.groups[group].label;
    statistics.neurons_per_layer = results.setup.plan.groups[group].hidden_sizes.front();
    std::vector<const RunResult*> members;
    for (const RunResult& run : results.runs) {
      if (run.planned.group == int(group)) members.push_back(&run);
    }
    statistics.runs = int(members.size());
    std::size_t common = members.empty() ? 0 : members.front()->curve.iteration.size();
    for (const RunResult* run : members) common = std::min(common, run->curve.iteration.size());
    for (std::size_t index = 0; index < common; ++index) {
      std::vector<double> best;
      std::vector<double> mean;
      for (const RunResult* run : members) {
        best.push_back(run->curve.best_distance_m[index]);
        mean.push_back(run->curve.mean_distance_m[index]);
      }
      const MeanStd figure = mean_std(best);
      statistics.iteration.push_back(members.front()->curve.iteration[index]);
      statistics.best_distance_mean_m.push_back(figure.mean);
      statistics.best_distance_std_m.push_back(figure.std);
      statistics.generation_mean_distance_m.push_back(mean_std(mean).mean);
    }
    std::vector<const RunEvaluation*> evaluated;
    for (const RunResult* run : members) {
      if (run->evaluation) evaluated.push_back(&*run->evaluation);
    }
    std::vector<double> finals;
    for (const RunEvaluation* evaluation : evaluated) {
      finals.push_back(evaluation->mean_distance_m);
      statistics.final_distance_min_m =
          finals.size() == 1
              ? evaluation->min_distance_m
              : std::min(statistics.final_distance_min_m, evaluation->min_distance_m);
      statistics.success_rate += evaluation->success_rate;
      statistics.fall_rate += evaluation->fall_rate;
      statistics.mean_power_w += evaluation->mean_power_w;
      statistics.training_wall_s += evaluation->training_wall_s;
      statistics.parameters = evaluation->parameters;
    }
    statistics.runs_evaluated = int(evaluated.size());
    if (!evaluated.empty()) {
      statistics.success_rate /= double(evaluated.size());
      statistics.fall_rate /= double(evaluated.size());
      statistics.mean_power_w /= double(evaluated.size());
    }
    const auto has_torque = [](const RunEvaluation* evaluation) {
      return evaluation->max_rms_torque_nm.has_value();
    };
    if (!evaluated.empty() && std::all_of(evaluated.begin(), evaluated.end(), has_torque)) {
      statistics.max_rms_torque_nm = 0.0;
      for (const RunEvaluation* evaluation : evaluated) {
        statistics.max_rms_torque_nm =
            std::max(*statistics.max_rms_torque_nm, *evaluation->max_rms_torque_nm);
      }
    }
    const auto same_step = [&evaluated](const RunEvaluation* evaluation) {
      return evaluation->physics_step_s == evaluated.front()->physics_step_s;
    };
    if (!evaluated.empty() && std::all_of(evaluated.begin(), evaluated.end(), same_step)) {
      statistics.physics_step_s = evaluated.front()->physics_step_s;
    }
    const MeanStd final_figure = mean_std(finals);
    statistics.final_distance_mean_m = final_figure.mean;
    statistics.final_distance_std_m = final_figure.std;
    if (!evaluated.empty() && results.setup.base_config.train.validation_episodes > 0) {
      statistics.passed_over = farthest_above_rating(members);
    }
    groups.push_back(std::move(statistics));
  }
  return groups;
}

}  // namespace ep::experiment
