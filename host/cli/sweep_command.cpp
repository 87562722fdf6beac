// `ep sweep`: the paper's experiments A and C as a resumable grid of training runs
// (host/experiment/sweep_plan.h, sweep_runner.h).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <limits>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/cli/progress.h"
#include "host/cli/stop_signal.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/experiment/sweep_runner.h"
#include "host/train/process_evaluator.h"
#include "shared/util/exit_status.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("experiment", "A|C",
                "A: embodied controllers with one hidden layer of 1..32 neurons; C: conventional "
                "controllers [n,n], n = 1..32."),
    text_option("protocol", "reduced|full",
                "full: the paper's 10 seeds x 1000 iterations; reduced: 3 seeds x 30 iterations."),
    integer_option("seeds", "S", "Seeds per network size (default: the protocol's).", 1, 1000),
    integer_option("iterations", "I", "CMA-ES generations per run (default: the protocol's).", 1,
                   1'000'000),
    text_option("sizes", "N[,N...]", "Neurons per hidden layer to train, increasing (the paper's).",
                "1,2,4,8,16,32"),
    text_option("config", "FILE.toml",
                "Base settings of every run (the controller is set per run)."),
    kThreadsOption,
    text_option("model", "FILE.xml", "Robot model (default: the shipped models/wheel_leg.xml)."),
    text_option("out", "DIR",
                "Sweep folder; run the same command again to continue a stopped sweep."),
};

// The usage text, with the evaluation seeds it names.
std::string usage() {
  char text[1024];
  std::snprintf(
      text, sizeof text,
      "Usage: ep sweep --experiment A|C --protocol reduced|full [--seeds S] [--iterations I]\n"
      "                [--sizes N[,N...]] [--config FILE.toml] [--threads N] [--model FILE.xml]\n"
      "                [--SETTING VALUE...] --out DIR\n\n"
      "Trains every network size of the experiment from seeds 1..S, one run after another,\n"
      "each spread over the threads (and, under mpirun, the ranks). Each run's best design is\n"
      "then judged as 'ep eval' judges it: on the model itself, on %d unseen initial-angle\n"
      "seeds (%llu..%llu), at the training physics step / %g.\n"
      "DIR gets sweep.json and runs/NAME/ per run (log.jsonl, checkpoints, best_design.json,\n"
      "evaluation.json). Ctrl-C stops after the current generation; the same command\n"
      "continues where it stopped. 'ep report DIR' turns a sweep into plots and a page.\n",
      experiment::kEvaluationEpisodes,
      static_cast<unsigned long long>(experiment::kFirstEvaluationSeed),
      static_cast<unsigned long long>(experiment::kFirstEvaluationSeed +
                                      experiment::kEvaluationEpisodes - 1),
      kJudgingStepDivisor);
  return text;
}

// The sweep the command line asks for (options read in the order --help lists them).
struct SweepRequest {
  experiment::Experiment kind = experiment::Experiment::embodied_sizes;
  experiment::Protocol protocol = experiment::Protocol::reduced;
  std::filesystem::path folder;
  int seeds = 0;            // 0: the protocol's
  int iterations = 0;       // 0: the protocol's
  std::vector<int> widths;  // empty: the paper's 1..32
  int threads = 0;          // 0: every hardware thread
  RunConfig base;
  std::filesystem::path model;
};

SweepRequest sweep_request(const ParsedCommandLine& parsed) {
  SweepRequest request;
  request.kind = experiment::parse_experiment(parsed.required("experiment", "A|C"));
  request.protocol = experiment::parse_protocol(parsed.required("protocol", "reduced|full"));
  request.folder = parsed.required("out", "DIR");
  require_output_folder("--out", request.folder);
  // 0: the protocol's.
  request.seeds = parsed.given("seeds") ? int(parsed.integer("seeds")) : 0;
  request.iterations = parsed.given("iterations") ? int(parsed.integer("iterations")) : 0;
  // make_sweep_plan refuses widths out of range; the clamp only keeps them ints.
  for (long long width : parse_integer_list("sizes", parsed.text("sizes"), std::nullopt)) {
    request.widths.push_back(int(std::clamp<long long>(width, std::numeric_limits<int>::min(),
                                                       std::numeric_limits<int>::max())));
  }
  request.threads = int(parsed.integer("threads"));
  request.base = run_config_from_options(parsed, {});
  request.model =
      parsed.value("model") ? std::filesystem::path(*parsed.value("model")) : default_model_path();
  return request;
}

// What the terminal shows while the sweep runs: each run's start, a progress line per
// generation (on a terminal), each run's judgement. `current`: the run in progress.
experiment::SweepObserver sweep_observer(const experiment::SweepPlan& plan, Progress& progress,
                                         std::size_t& current) {
  experiment::SweepObserver observer;
  observer.run_started = [&plan, &current](std::size_t index, experiment::RunStart start) {
    current = index;
    const char* how = start == experiment::RunStart::resumed ? " (resumed)"
                      : start == experiment::RunStart::judged_again
                          ? " (trained; judged again on the model at the judging step)"
                          : "";
    std::printf("run %zu/%zu %s%s\n", index + 1, plan.runs.size(), plan.runs[index].name.c_str(),
                how);
    std::fflush(stdout);
  };
  if (progress.terminal()) {
    // Rates from consecutive generations of the run in progress.
    long last_episodes = -1;
    double last_wall_s = 0;
    observer.generation = [&plan, &progress, last_episodes, last_wall_s](
                              const train::GenerationSummary& summary, double wall_s) mutable {
      const double elapsed_s = wall_s - last_wall_s;
      const bool known = last_episodes >= 0 && summary.episodes > last_episodes && elapsed_s > 0;
      const double rate = known ? double(summary.episodes - last_episodes) / elapsed_s : 0.0;
      progress.update({summary.iteration, plan.iterations, summary.best_distance_m,
                       summary.mean_distance_m, summary.best_ever_reward,
                       summary.best_ever_validated, summary.sigma, rate,
                       known ? elapsed_s * (plan.iterations - summary.iteration) : -1.0});
      last_episodes = summary.episodes;
      last_wall_s = wall_s;
    };
  }
  observer.run_finished = [&progress](std::size_t, const nlohmann::json& evaluation) {
    progress.finish();
    std::printf(
        "  done in %s; judged on %d unseen postures at %g ms: mean %.2f m, min %.2f m, success "
        "%.0f%%, fell %.0f%%\n",
        format_duration(evaluation.at("training_wall_s").get<double>()).c_str(),
        evaluation.at("episode_count").get<int>(), 1000 * evaluation.at("physics_step_s").get<double>(),
        evaluation.at("mean_distance_m").get<double>(),
        evaluation.at("min_distance_m").get<double>(),
        100.0 * evaluation.at("success_rate").get<double>(),
        100.0 * evaluation.at("fall_rate").get<double>());
    std::fflush(stdout);
  };
  return observer;
}

}  // namespace

int run_sweep(std::span<const std::string> arguments) {
  const std::string usage_text = usage();
  const CommandSpec command{"sweep", usage_text, kOptions, kSweepSettingGroups, 0};
  const std::optional<ParsedCommandLine> command_line = parse_command(command, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const SweepRequest request = sweep_request(parsed);
  const std::filesystem::path& folder = request.folder;
  const bool primary = train::is_primary_process();
  const experiment::SweepSetup setup = experiment::open_sweep(
      folder,
      experiment::make_sweep_plan(request.kind, request.protocol, request.seeds, request.iterations,
                                  request.widths),
      request.base, request.model, primary);
  const experiment::SweepPlan& plan = setup.plan;
  if (primary) {
    std::printf("sweep: experiment %s, %s protocol, %zu sizes x %d seeds x %d iterations -> %s\n",
                std::string(experiment::experiment_letter(plan.experiment)).c_str(),
                std::string(experiment::protocol_name(plan.protocol)).c_str(), plan.groups.size(),
                plan.seeds, plan.iterations, folder.string().c_str());
  }
  const std::atomic<bool>& stop_requested = install_stop_handlers();
  Progress progress(stdout);
  std::size_t current = 0;
  const experiment::SweepObserver observer = sweep_observer(plan, progress, current);
  const experiment::SweepProgress result =
      experiment::run_sweep(folder, setup, request.threads, primary, stop_requested, observer);
  progress.finish();
  if (!primary) return result.finished ? 0 : 130;
  if (!result.finished) {
    std::printf("stopped during run %zu (%s); run the same command to continue\n", current + 1,
                plan.runs[current].name.c_str());
    return util::kExitInterrupted;
  }
  std::printf("sweep done: %zu runs (%d done before); make the report with: ep report %s\n",
              plan.runs.size(), result.runs_skipped, folder.string().c_str());
  return 0;
}

}  // namespace ep::cli
