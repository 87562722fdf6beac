// `ep eval DESIGN.json`: one episode of a design on the model it names.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <span>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/common/atomic_file.h"
#include "host/config/muscle_names.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/export/calibration.h"
#include "host/export/linear_spring_fit.h"
#include "host/export_checks/design_export.h"
#include "host/sim/built_robot.h"
#include "host/sim/design_model.h"
#include "host/sim/episode_result_json.h"
#include "host/sim/episode_runner.h"
#include "host/sim/episode_summary.h"
#include "host/sim/robot_model.h"
#include "host/train/population_evaluator.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    flag_option("json", "Print one JSON object instead of the report."),
    integer_option("seed", "N", "Seed of the (first) episode's initial joint angles.", 0,
                   util::kLargestExactInteger, 0),
    integer_option("episodes", "N",
                   "Evaluate N episodes, seeds S .. S+N-1, and summarize them: mean and minimum "
                   "distance, success and fall rates, drift, power, RMS torques (judge a design "
                   "on at least 10 unseen seeds).",
                   1, 100000, 1),
    with_unit(text_option("physics-step", "DT",
                          "MuJoCo time step (the setting episode.physics_step_s; default the "
                          "design's own); re-evaluate at a 5x finer step to catch designs that "
                          "exploit the integrator."),
              "s"),
    kThreadsOption,
    text_option("variations", "FILE.toml",
                "Run each episode on its own robot drawn from this variations file (e.g. "
                "models/variations/default.toml), the robot fixed by the episode's seed; the "
                "JSON gives each episode's drawn parameters."),
    text_option("muscle-law", "quadratic|linear-fit",
                "quadratic: the design's springs, f = kappa max(0, z)^2; linear-fit: each "
                "replaced by the linear spring with preload nearest it over the design's walks, "
                "as the export's muscle spec lists them (physical muscles only).",
                "quadratic"),
    text_option("record", "FILE.csv",
                "Also write every control step (time, angles, velocities, torques, f_a, torso "
                "position) as CSV; - writes it to standard output in place of the report. One "
                "episode only."),
};

constexpr CommandSpec kCommand{
    "eval",
    "Usage: ep eval DESIGN.json [--json] [--seed S] [--episodes N] [--physics-step DT]\n"
    "               [--variations FILE.toml] [--muscle-law quadratic|linear-fit]\n"
    "               [--threads N] [--record FILE.csv]\n"
    "               [--SETTING VALUE...]\n\n"
    "Runs the design on the model it names, from initial joint angles drawn from seeds\n"
    "S .. S+N-1, and prints q_T and every reward term, r = q_T - (P_E + P_neg + P_L1 + P_T +\n"
    "P_R), and with several episodes their summary. With --json, one object: distance_m,\n"
    "reward, energy_penalty, negative_penalty, l1_penalty, torque_penalty,\n"
    "pulley_ratio_penalty, steps, fell, success (over several\n"
    "episodes: the means, fell if any fell, success if all succeeded), the summary\n"
    "(mean_distance_m, min_distance_m, success_rate, mean_abs_lateral_drift_m,\n"
    "mean_motor_power_w, peak_motor_power_w, rms_motor_torque_nm per joint, ...), distances_m,\n"
    "and \"episodes\" with each\n"
    "episode's own figures (and with --variations its robot). A design that names the hash of\n"
    "its model is refused on any other model.\n",
    kOptions,
    kJudgingSettingGroups,
    1,
    "one design file"};

void print_report(const DesignFile& file, const RunConfig& config, const EpisodeResult& result,
                  unsigned long long seed, int substeps) {
  const EpisodeConfig& episode = config.episode;
  std::printf("design   %s%s%s\n", file.path.string().c_str(), file.name.empty() ? "" : ": ",
              file.name.c_str());
  std::printf("         %s controller, hidden %s\n",
              std::string(controller_kind_name(file.design.kind)).c_str(),
              hidden_sizes_text(file.design.controller.hidden_sizes()).c_str());
  std::printf("model    %s\n", file.model_path.string().c_str());
  std::printf(
      "episode  %d control steps of %s ms (%d physics steps of %s ms each), seed %llu, "
      "%s muscles\n",
      episode.control_steps, fixed_text(episode.control_period_s * 1e3, 2).c_str(), substeps,
      fixed_text(episode.physics_step_s * 1e3, 3).c_str(), seed,
      episode.muscles == MuscleRealization::physical ? "physical" : "emulated");
  std::printf("walked   q_T = %s m forward, %s m sideways, in %d of %d steps%s\n",
              fixed_text(result.distance_m, 3).c_str(),
              fixed_text(result.lateral_drift_m, 3).c_str(), result.steps, episode.control_steps,
              result.diverged ? " (simulation diverged)"
              : result.fell   ? " (fell)"
                              : "");
  std::printf("success  %s (needs %s m without falling)\n", result.success ? "yes" : "no",
              fixed_text(config.reward.success_distance_m, 1).c_str());
  if (config.reward.torque_weight > 0 || config.reward.pulley_ratio_weight > 0) {
    std::printf(
        "reward   r = q_T - (P_E + P_neg + P_L1 + P_T + P_R) = %s - (%s + %s + %s + %s + %s) = "
        "%s\n",
        fixed_text(result.distance_m, 3).c_str(), fixed_text(result.energy_penalty, 3).c_str(),
        fixed_text(result.negative_penalty, 3).c_str(), fixed_text(result.l1_penalty, 3).c_str(),
        fixed_text(result.torque_penalty, 3).c_str(),
        fixed_text(result.pulley_ratio_penalty, 3).c_str(), fixed_text(result.reward, 3).c_str());
  } else {
    std::printf("reward   r = q_T - (P_E + P_neg + P_L1) = %s - (%s + %s + %s) = %s\n",
                fixed_text(result.distance_m, 3).c_str(),
                fixed_text(result.energy_penalty, 3).c_str(),
                fixed_text(result.negative_penalty, 3).c_str(),
                fixed_text(result.l1_penalty, 3).c_str(), fixed_text(result.reward, 3).c_str());
  }
  std::printf("power    joints mean %s W; motors mean %s W, peak %s W\n",
              fixed_text(result.mean_joint_power_w, 1).c_str(),
              fixed_text(result.mean_motor_power_w, 1).c_str(),
              fixed_text(result.peak_motor_power_w, 1).c_str());
  std::printf("motors   RMS torque [N m] (rated):");
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    std::printf(" %s %s (%s)", std::string(robot::kActuatedJointNames[std::size_t(joint)]).c_str(),
                fixed_text(result.rms_motor_torque_nm[std::size_t(joint)], 2).c_str(),
                fixed_text(config.actuator.rated_torque_nm[std::size_t(joint)], 1).c_str());
  }
  std::printf("\n");
  if (result.simulation_warnings > 0) {
    std::printf("warning  MuJoCo raised %d warnings (contact or constraint overflow, bad state)\n",
                result.simulation_warnings);
  }
}

void print_episode_table(std::span<const EpisodeResult> results, unsigned long long first_seed,
                         const EpisodeSummary& summary, const RunConfig& config) {
  std::printf("\n%6s %9s %9s %6s %5s %9s %7s %9s\n", "seed", "q_T [m]", "drift [m]", "steps",
              "fell", "reward", "P_E", "motor [W]");
  for (std::size_t index = 0; index < results.size(); ++index) {
    const EpisodeResult& result = results[index];
    std::printf("%6llu %9.3f %9.3f %6d %5s %9.3f %7.3f %9.1f\n", first_seed + index,
                result.distance_m, result.lateral_drift_m, result.steps, result.fell ? "yes" : "no",
                result.reward, result.energy_penalty, result.mean_motor_power_w);
  }
  std::printf(
      "over %d episodes: q_T mean %.3f m, min %.3f m; success %.0f%%, fell %.0f%%; "
      "|drift| mean %.3f m, max %.3f m\n",
      summary.episodes, summary.mean_distance_m, summary.min_distance_m,
      100.0 * summary.success_rate, 100.0 * summary.fall_rate, summary.mean_lateral_drift_m,
      summary.max_lateral_drift_m);
  std::printf("motors: mean power %.1f W, peak %.1f W; RMS torque [N m] (rated):",
              summary.mean_power_w, summary.peak_power_w);
  for (std::size_t joint = 0; joint < summary.rms_torque_nm.size(); ++joint) {
    std::printf(" %s %.2f (%.1f)", std::string(robot::kActuatedJointNames[joint]).c_str(),
                summary.rms_torque_nm[joint], config.actuator.rated_torque_nm[joint]);
  }
  std::printf("%s\n", summary.within_rated_torque ? "" : "  ABOVE RATED");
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

// What the command line asks ep eval for.
struct EvalRequest {
  unsigned long long seed = 0;
  unsigned long long episode_count = 1;
  int threads = 0;  // 0: every hardware thread
  const std::string* record_path = nullptr;
  bool json = false;
  const std::string* variations_path = nullptr;
  std::optional<RobotVariations> variations;  // each episode on a drawn robot
  bool linear_fit = false;                    // linear springs in place of the quadratic ones
};

// The seeds of the calibration walks the linear springs are fitted over: the export's.
const std::vector<std::uint64_t> kFitWalkSeeds = ExportOptions{}.calibration_seeds;

// The linear springs nearest the design's quadratic ones over its walks, fitted as the export
// fits them (the same walks at the design's own settings), so that the distance ep eval reports
// is the one the spec states.
LegLinearSprings linear_springs_of(const DesignFile& file, const RunConfig& config) {
  if (!file.design.body || config.episode.muscles != MuscleRealization::physical ||
      file.config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "--muscle-law linear-fit replaces built springs: it needs an embodied "
        "design with physical muscles");
  }
  const RobotModel robot = load_design_model(file, file.config);
  return fit_linear_springs(*file.design.body,
                            simulated_observations(robot, file.config, file.design, kFitWalkSeeds));
}

EvalRequest eval_request(const ParsedCommandLine& parsed) {
  EvalRequest request;
  request.seed = std::uint64_t(parsed.integer("seed"));
  request.episode_count = std::uint64_t(parsed.integer("episodes"));
  request.threads = int(parsed.integer("threads"));
  request.record_path = parsed.value("record");
  // "-": the CSV on standard output, which then holds nothing else.
  const bool record_to_stdout = request.record_path && *request.record_path == "-";
  if (request.record_path && !record_to_stdout) {
    require_output_file("--record", *request.record_path);
  }
  if (request.record_path && request.episode_count > 1) {
    throw InputError("option '--record' records one episode; drop --episodes");
  }
  request.json = parsed.has_flag("json");
  if (record_to_stdout && request.json) {
    throw InputError("--record - and --json would both write to standard output: record to a file");
  }
  request.variations_path = parsed.value("variations");
  if (request.variations_path) request.variations = read_variations_file(*request.variations_path);
  const std::string law = parsed.text("muscle-law");
  if (law != "quadratic" && law != "linear-fit") {
    throw InputError("--muscle-law expects quadratic or linear-fit, got '" + law + "'");
  }
  request.linear_fit = law == "linear-fit";
  return request;
}

// The design's config with --physics-step and the setting overrides applied.
RunConfig eval_config(const DesignFile& file, const ParsedCommandLine& parsed) {
  RunConfig config = file.config;
  if (const std::string* step = parsed.value("physics-step")) {
    apply_setting_text(config, "episode.physics_step_s", *step);
  }
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  validate_run_config(config);
  return config;
}

// The robot of the episode from `seed`: drawn from the variations, with the linear springs;
// none when neither is asked for (the model itself, exactly as without a robot).
std::optional<BuiltRobot> episode_robot(const EvalRequest& request, const RobotModel& robot,
                                        const std::optional<LegLinearSprings>& springs,
                                        std::uint64_t seed) {
  if (!request.variations && !springs) return std::nullopt;
  BuiltRobot built = request.variations ? draw_robot(*request.variations, robot, robot_seed(seed))
                                        : nominal_robot(robot);
  built.linear_springs = springs;
  return built;
}

// One episode (recorded when asked) on this thread, or several on a thread pool.
std::vector<EpisodeResult> run_episodes(const EvalRequest& request, const DesignFile& file,
                                        const RobotModel& robot, const RunConfig& config,
                                        const std::optional<LegLinearSprings>& springs,
                                        EpisodeRecording& recording) {
  if (request.episode_count == 1) {
    EpisodeRunner runner(robot, config);
    EpisodeRecording* record = request.record_path ? &recording : nullptr;
    const std::optional<BuiltRobot> built = episode_robot(request, robot, springs, request.seed);
    return {runner.run(file.design, request.seed, record, nullptr, built ? &*built : nullptr)};
  }
  std::vector<std::uint64_t> seeds;
  std::vector<BuiltRobot> robots;
  for (unsigned long long index = 0; index < request.episode_count; ++index) {
    seeds.push_back(request.seed + index);
    if (std::optional<BuiltRobot> built = episode_robot(request, robot, springs, seeds.back())) {
      robots.push_back(std::move(*built));
    }
  }
  const int hardware_threads = int(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min<int>(request.threads > 0 ? request.threads : hardware_threads,
                                    int(request.episode_count));
  train::PopulationEvaluator evaluator(robot, config, threads);
  // In slices of a few episodes per thread, so that a terminal sees how far it is (20 episodes
  // at the judging step take many seconds); each episode depends on its seed alone, so the
  // slices give the same results as one pass.
  const std::size_t slice = std::size_t(4 * threads);
  const bool terminal = isatty(fileno(stderr)) == 1;
  const auto start = std::chrono::steady_clock::now();
  std::vector<EpisodeResult> results;
  for (std::size_t first = 0; first < seeds.size(); first += slice) {
    const std::size_t count = std::min(slice, seeds.size() - first);
    const std::span<const std::uint64_t> some_seeds = std::span(seeds).subspan(first, count);
    const std::vector<EpisodeResult> some =
        robots.empty()
            ? evaluator.evaluate(std::span<const Design>(&file.design, 1), some_seeds)
            : evaluator.evaluate_each_robot(
                  file.design, std::span<const BuiltRobot>(robots).subspan(first, count),
                  some_seeds);
    results.insert(results.end(), some.begin(), some.end());
    if (terminal) {
      const double elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\rep eval: %zu of %zu episodes, %.0f s", results.size(),
                   seeds.size(), elapsed_s);
    }
  }
  if (terminal) std::fprintf(stderr, "\n");
  return results;
}

nlohmann::json linear_springs_json(const LegLinearSprings& springs) {
  nlohmann::json muscles = nlohmann::json::array();
  for (std::size_t leg = 0; leg < springs.size(); ++leg) {
    for (std::size_t row = 0; row < springs[leg].size(); ++row) {
      const LinearSpring& spring = springs[leg][row];
      muscles.push_back(
          {{"name", muscle_name(leg, row)},
           {"rate_n_per_m", spring.rate_n_per_m},
           {"preload_n", spring.preload_n},
           {"free_extension_m", spring.free_extension_m}});
    }
  }
  return muscles;
}

nlohmann::json eval_json(const EvalRequest& request, const DesignFile& file,
                         const RobotModel& robot, const RunConfig& config,
                         const std::optional<LegLinearSprings>& springs,
                         const std::vector<EpisodeResult>& results, const EpisodeSummary& summary) {
  nlohmann::json output = {{"design", file.path.string()},
                           {"model", file.model_path.string()},
                           {"controller_kind", controller_kind_name(file.design.kind)},
                           {"hidden_sizes", file.design.controller.hidden_sizes()},
                           {"seed", request.seed},
                           {"episode_count", request.episode_count},
                           {"physics_step_s", config.episode.physics_step_s}};
  output["variations"] =
      request.variations_path ? nlohmann::json(*request.variations_path) : nlohmann::json(nullptr);
  output["muscle_law"] = springs ? "linear-fit" : "quadratic";
  if (springs) output["linear_springs"] = linear_springs_json(*springs);
  if (results.size() == 1) {
    output.update(episode_result_json(results.front()));
  } else {
    output.update({{"distance_m", summary.mean_distance_m},
                   {"reward", summary.mean_reward},
                   {"energy_penalty", summary.mean_energy_penalty},
                   {"negative_penalty", results.front().negative_penalty},
                   {"l1_penalty", results.front().l1_penalty},
                   {"torque_penalty", summary.mean_torque_penalty},
                   {"pulley_ratio_penalty", results.front().pulley_ratio_penalty},
                   {"steps", summary.mean_steps},
                   {"fell", summary.any_fell},
                   {"success", summary.all_succeeded}});
  }
  output.update(episode_summary_json(summary));
  nlohmann::json distances = nlohmann::json::array();
  nlohmann::json episodes = nlohmann::json::array();
  for (std::size_t index = 0; index < results.size(); ++index) {
    distances.push_back(results[index].distance_m);
    const std::uint64_t seed = request.seed + index;
    nlohmann::json episode = {{"seed", seed}};
    episode.update(episode_result_json(results[index]));
    if (request.variations) {
      // Drawn again from the seed: the same robot the episode ran on.
      episode["robot"] =
          built_robot_json(draw_robot(*request.variations, robot, robot_seed(seed)), robot);
    }
    episodes.push_back(episode);
  }
  output["distances_m"] = distances;
  output["episodes"] = episodes;
  return output;
}

}  // namespace

int run_eval(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const EvalRequest request = eval_request(parsed);
  const DesignFile file = load_design_file(parsed.positional[0]);
  const RunConfig config = eval_config(file, parsed);
  const RobotModel robot = load_design_model(file, config);
  const std::optional<LegLinearSprings> springs =
      request.linear_fit ? std::optional(linear_springs_of(file, config)) : std::nullopt;
  EpisodeRecording recording;
  const std::vector<EpisodeResult> results =
      run_episodes(request, file, robot, config, springs, recording);
  const EpisodeSummary summary = summarize_episodes(results, config.actuator);
  if (request.record_path && *request.record_path == "-") {
    std::fputs(recording_csv(recording).c_str(), stdout);
    return 0;
  }
  if (request.record_path) write_file_atomically(*request.record_path, recording_csv(recording));
  if (request.json) {
    const nlohmann::json output =
        eval_json(request, file, robot, config, springs, results, summary);
    std::printf("%s\n", output.dump().c_str());
  } else {
    const int substeps = EpisodeRunner(robot, config).physics_steps_per_control_step();
    print_report(file, config, results.front(), request.seed, substeps);
    if (request.variations) {
      std::printf("robots   each episode on its own robot drawn from %s\n",
                  request.variations_path->c_str());
    }
    if (springs) {
      std::printf(
          "springs  linear, each the nearest to the design's quadratic spring over its "
          "walks (seeds %llu-%llu)\n",
          static_cast<unsigned long long>(kFitWalkSeeds.front()),
          static_cast<unsigned long long>(kFitWalkSeeds.back()));
    }
    if (results.size() > 1) print_episode_table(results, request.seed, summary, config);
  }
  return 0;
}

}  // namespace ep::cli
