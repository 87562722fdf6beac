// `ep eval DESIGN.json`: one episode of a design on the model it names.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/cli/command_line.h"
#include "host/cli/commands.h"
#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/sim/episode_runner.h"
#include "host/sim/robot_model.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    {"json", "", "Print one JSON object instead of the report."},
    {"seed", "N", "Seed of the initial joint angles (default 0)."},
    {"seeds", "COUNT",
     "Evaluate COUNT episodes, seeds N .. N+COUNT-1, and add their mean, minimum, success and "
     "fall rates (DESIGN.md 3a: judge a design over at least 10 unseen seeds). Default 1."},
    {"record", "FILE.csv",
     "Also write every control step (time, angles, velocities, torques, f_a, torso position) as "
     "CSV."},
};

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string hidden_sizes_text(const MlpController& controller) {
  std::string text = "[";
  for (int size : controller.hidden_sizes())
    text += (text.size() > 1 ? "," : "") + std::to_string(size);
  return text + "]";
}

nlohmann::json result_json(const DesignFile& file, const EpisodeResult& result,
                           unsigned long long seed) {
  nlohmann::json rms = nlohmann::json::object();
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    rms[std::string(robot::kActuatedJointNames[std::size_t(joint)])] =
        result.rms_motor_torque_nm[std::size_t(joint)];
  }
  return {{"design", file.path.string()},
          {"model", file.model_path.string()},
          {"controller", controller_kind_name(file.design.kind)},
          {"hidden_sizes", file.design.controller.hidden_sizes()},
          {"seed", seed},
          {"distance_m", result.distance_m},
          {"lateral_drift_m", result.lateral_drift_m},
          {"reward", result.reward},
          {"energy_penalty", result.energy_penalty},
          {"negative_penalty", result.negative_penalty},
          {"l1_penalty", result.l1_penalty},
          {"steps", result.steps},
          {"fell", result.fell},
          {"diverged", result.diverged},
          {"success", result.success},
          {"mean_joint_power_w", result.mean_joint_power_w},
          {"mean_motor_power_w", result.mean_motor_power_w},
          {"peak_motor_power_w", result.peak_motor_power_w},
          {"rms_motor_torque_nm", rms},
          {"simulation_warnings", result.simulation_warnings}};
}

void print_report(const DesignFile& file, const RunConfig& config, const EpisodeResult& result,
                  unsigned long long seed, int substeps) {
  const EpisodeConfig& episode = config.episode;
  std::printf("design   %s%s%s\n", file.path.string().c_str(), file.name.empty() ? "" : ": ",
              file.name.c_str());
  std::printf("         %s controller, hidden %s\n",
              std::string(controller_kind_name(file.design.kind)).c_str(),
              hidden_sizes_text(file.design.controller).c_str());
  std::printf("model    %s\n", file.model_path.string().c_str());
  std::printf(
      "episode  %d control steps of %s ms (%d physics steps of %s ms each), seed %llu, "
      "%s muscles\n",
      episode.control_steps, fixed(episode.control_period_s * 1e3, 2).c_str(), substeps,
      fixed(episode.physics_step_s * 1e3, 3).c_str(), seed,
      episode.muscles == MuscleRealization::physical ? "physical" : "emulated");
  std::printf("walked   q_T = %s m forward, %s m sideways, in %d of %d steps%s\n",
              fixed(result.distance_m, 3).c_str(), fixed(result.lateral_drift_m, 3).c_str(),
              result.steps, episode.control_steps,
              result.diverged ? " (simulation diverged)"
              : result.fell   ? " (fell)"
                              : "");
  std::printf("success  %s (needs %s m without falling)\n", result.success ? "yes" : "no",
              fixed(config.reward.success_distance_m, 1).c_str());
  std::printf("reward   r = q_T - (P_E + P_neg + P_L1) = %s - (%s + %s + %s) = %s\n",
              fixed(result.distance_m, 3).c_str(), fixed(result.energy_penalty, 3).c_str(),
              fixed(result.negative_penalty, 3).c_str(), fixed(result.l1_penalty, 3).c_str(),
              fixed(result.reward, 3).c_str());
  std::printf("power    joints mean %s W; motors mean %s W, peak %s W\n",
              fixed(result.mean_joint_power_w, 1).c_str(),
              fixed(result.mean_motor_power_w, 1).c_str(),
              fixed(result.peak_motor_power_w, 1).c_str());
  std::printf("motors   RMS torque [N m] (rated):");
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    std::printf(" %s %s (%s)", std::string(robot::kActuatedJointNames[std::size_t(joint)]).c_str(),
                fixed(result.rms_motor_torque_nm[std::size_t(joint)], 2).c_str(),
                fixed(config.actuator.rated_torque_nm[std::size_t(joint)], 1).c_str());
  }
  std::printf("\n");
  if (result.simulation_warnings > 0) {
    std::printf("warning  MuJoCo raised %d warnings (contact or constraint overflow, bad state)\n",
                result.simulation_warnings);
  }
}

struct SeedSummary {
  double mean_distance_m = 0;
  double min_distance_m = 0;
  double mean_reward = 0;
  int successes = 0;
  int falls = 0;
};

SeedSummary summarize(const std::vector<EpisodeResult>& results) {
  SeedSummary summary;
  summary.min_distance_m = results.front().distance_m;
  for (const EpisodeResult& result : results) {
    summary.mean_distance_m += result.distance_m / double(results.size());
    summary.mean_reward += result.reward / double(results.size());
    summary.min_distance_m = std::min(summary.min_distance_m, result.distance_m);
    summary.successes += result.success;
    summary.falls += result.fell;
  }
  return summary;
}

void print_seed_table(const std::vector<EpisodeResult>& results, unsigned long long first_seed) {
  std::printf("\n%6s %9s %9s %6s %5s %9s %7s %9s\n", "seed", "q_T [m]", "drift [m]", "steps",
              "fell", "reward", "P_E", "motor [W]");
  for (std::size_t index = 0; index < results.size(); ++index) {
    const EpisodeResult& result = results[index];
    std::printf("%6llu %9.3f %9.3f %6d %5s %9.3f %7.3f %9.1f\n", first_seed + index,
                result.distance_m, result.lateral_drift_m, result.steps, result.fell ? "yes" : "no",
                result.reward, result.energy_penalty, result.mean_motor_power_w);
  }
  const SeedSummary summary = summarize(results);
  std::printf(
      "over %zu seeds: q_T mean %.3f m, min %.3f m; reward mean %.3f; success %d/%zu; "
      "fell %d/%zu\n",
      results.size(), summary.mean_distance_m, summary.min_distance_m, summary.mean_reward,
      summary.successes, results.size(), summary.falls, results.size());
}

std::string recording_csv(const EpisodeRecording& recording) {
  std::ostringstream out;
  out.precision(9);
  out << "step,time_s";
  const char* groups[] = {"angle_rad", "velocity_rad_s", "commanded_torque_nm", "motor_torque_nm",
                          "passive_torque_nm"};
  for (const char* group : groups) {
    for (std::string_view joint : robot::kActuatedJointNames) out << ',' << group << '.' << joint;
  }
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (std::string_view muscle : body::kMuscleNames) {
      out << ",active_force_n." << muscle << robot::kLegSuffixes[std::size_t(leg)];
    }
  }
  out << ",torso_x_m,torso_y_m,torso_z_m\n";
  for (const StepRecord& record : recording.steps) {
    out << record.step << ',' << record.time_s;
    for (const JointArray* values :
         {&record.angle_rad, &record.velocity_rad_s, &record.commanded_torque_nm,
          &record.motor_torque_nm, &record.passive_torque_nm}) {
      for (double value : *values) out << ',' << value;
    }
    for (double value : record.active_force_n) out << ',' << value;
    for (double value : record.torso_position_m) out << ',' << value;
    out << '\n';
  }
  return out.str();
}

}  // namespace

int run_eval(std::span<const std::string> arguments) {
  const ParsedCommandLine parsed = parse_command_line("eval", arguments, kOptions, true);
  if (parsed.help) {
    std::printf(
        "Usage: ep eval DESIGN.json [--json] [--seed N] [--seeds COUNT] [--record FILE.csv]\n"
        "               [--SETTING VALUE...]\n\n"
        "Runs one episode of the design on the model it names (initial joint angles drawn from\n"
        "the seed) and prints q_T and every reward term: r = q_T - (P_E + P_neg + P_L1).\n"
        "With --json, one object with distance_m, reward, energy_penalty, negative_penalty,\n"
        "l1_penalty, steps, fell, success and the power and torque figures; with --seeds,\n"
        "an object with \"episodes\" (one such object per seed) and their summary.\n\n%s",
        options_help(kOptions, true).c_str());
    return 0;
  }
  if (parsed.positional.size() != 1) {
    throw InputError("ep eval takes exactly one design file (see 'ep eval --help')");
  }
  const unsigned long long seed =
      parsed.value("seed") ? parse_unsigned("seed", *parsed.value("seed")) : 0;
  const unsigned long long seed_count =
      parsed.value("seeds") ? parse_unsigned("seeds", *parsed.value("seeds")) : 1;
  if (seed_count < 1 || seed_count > 100000) {
    throw InputError("option '--seeds' expects a count from 1 to 100000");
  }
  const std::string* record_path = parsed.value("record");
  if (record_path && seed_count > 1) {
    throw InputError("option '--record' records one episode; it cannot be combined with --seeds");
  }

  DesignFile file = load_design_file(parsed.positional[0]);
  RunConfig config = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  validate_run_config(config);

  RobotModel robot = RobotModel::load(file.model_path);
  robot.set_physics_step_s(config.episode.physics_step_s);
  EpisodeRunner runner(robot, config);
  EpisodeRecording recording;
  std::vector<EpisodeResult> results;
  for (unsigned long long index = 0; index < seed_count; ++index) {
    results.push_back(runner.run(file.design, seed + index, record_path ? &recording : nullptr));
  }
  if (record_path) write_file_atomically(*record_path, recording_csv(recording));

  if (parsed.has_flag("json")) {
    nlohmann::json output = result_json(file, results.front(), seed);
    if (seed_count > 1) {
      nlohmann::json episodes = nlohmann::json::array();
      for (std::size_t index = 0; index < results.size(); ++index) {
        episodes.push_back(result_json(file, results[index], seed + index));
      }
      const SeedSummary summary = summarize(results);
      output = {{"design", file.path.string()},
                {"model", file.model_path.string()},
                {"episodes", episodes},
                {"seed_count", seed_count},
                {"mean_distance_m", summary.mean_distance_m},
                {"min_distance_m", summary.min_distance_m},
                {"mean_reward", summary.mean_reward},
                {"success_rate", double(summary.successes) / double(seed_count)},
                {"fall_rate", double(summary.falls) / double(seed_count)}};
    }
    std::printf("%s\n", output.dump().c_str());
  } else {
    print_report(file, config, results.front(), seed, runner.physics_steps_per_control_step());
    if (seed_count > 1) print_seed_table(results, seed);
  }
  return 0;
}

}  // namespace ep::cli
