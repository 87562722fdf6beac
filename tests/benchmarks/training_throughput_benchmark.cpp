// Training throughput (its targets), measured in one run and printed as ratios:
//   1. evaluation throughput of the thread pool, in physics steps per second, against the bare
//      mj_step rate of one core times the worker count (target >= 0.9), measured in rounds
//      back to back and given as the median round; beside it the bare loop on every worker's
//      core at once (the machine's own scaling, for reference);
//   2. CMA-ES's own time per generation (ask + tell for the single neuron's 87 parameters,
//      lambda 17) against the wall time of that generation's episodes (target < 2%).
// The episodes run on robots drawn from a variations file, as training does by default; the
// bare loop steps each episode's robot too (its model copy, as built).
// Flags: --threads=N (default: every core), --generations=G (rounds, default 5),
//        --variations=FILE|none (default: the shipped models/variations/default.toml).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/optimize/cma_es.h"
#include "host/sim/built_robot.h"
#include "host/sim/robot_model.h"
#include "host/train/parameter_layout.h"
#include "host/train/population_evaluator.h"
#include "host/train/trainer.h"
#include "tests/support/benchmark_flags.h"
#include "tests/support/paths.h"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The middle value (the upper of the two middle ones for an even count).
double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  int generations = 5;
  std::string variations_file = ep::test::default_variations_path().string();
  for (int index = 1; index < argc; ++index) {
    if (const auto value = ep::test::flag_value(argv[index], "threads")) {
      threads = ep::test::integer_flag(*value, "threads", 1);
    }
    if (const auto value = ep::test::flag_value(argv[index], "generations")) {
      generations = ep::test::integer_flag(*value, "generations", 1);
    }
    if (const auto value = ep::test::flag_value(argv[index], "variations")) {
      variations_file = *value;
    }
  }
  std::optional<ep::RobotVariations> variations;
  if (variations_file != "none") variations = ep::read_variations_file(variations_file);
  ep::RunConfig config = ep::default_run_config();
  config.train.episodes_per_candidate = 1;
  ep::RobotModel robot = ep::RobotModel::load(ep::test::model_path(), config);
  const ep::train::ParameterLayout layout(config);

  // Candidates: the first generations CMA-ES would sample, fixed so both measurements run the
  // same episodes.
  ep::optimize::CmaEs optimizer(layout.initial_mean(), config.train.initial_sigma, {}, 1);
  const Eigen::MatrixXd candidates = optimizer.ask();
  std::vector<ep::Design> designs;
  for (int k = 0; k < candidates.cols(); ++k) {
    designs.push_back(layout.decode(
        std::span<const double>(candidates.col(k).data(), std::size_t(candidates.rows()))));
  }
  const std::vector<std::uint64_t> seeds = {ep::train::generation_episode_seed(1, 0, 0)};

  // The episode's robot, and its model as built for the bare loop.
  const ep::BuiltRobot built =
      variations ? ep::draw_robot(*variations, robot, ep::robot_seed(seeds[0]))
                 : ep::nominal_robot(robot);
  ep::ModelHandle built_model(mj_copyModel(nullptr, &robot.physics_model()));
  {
    ep::DataHandle scratch(mj_makeData(built_model.get()));
    ep::apply_to_model(built, robot, *built_model, *scratch);
  }

  // Each candidate's applied torques, to replay as a bare mj_step loop on one core.
  std::vector<ep::EpisodeRecording> recordings(designs.size());
  {
    ep::EpisodeRunner runner(robot, config);
    for (std::size_t k = 0; k < designs.size(); ++k)
      runner.run(designs[k], seeds[0], &recordings[k], nullptr, &built);
  }
  long physics_steps = 0;
  for (const ep::EpisodeRecording& recording : recordings) {
    physics_steps += long(recording.applied_torque_nm.size());
  }
  const mjModel& model = *built_model;
  // Every recorded episode as a bare mj_step loop on `data`.
  const auto replay = [&](mjData* data) {
    for (const ep::EpisodeRecording& recording : recordings) {
      mj_resetData(&model, data);
      std::copy(recording.initial_qpos.begin(), recording.initial_qpos.end(), data->qpos);
      mj_forward(&model, data);
      for (const ep::JointArray& torque : recording.applied_torque_nm) {
        for (std::size_t joint = 0; joint < torque.size(); ++joint) {
          data->qfrc_applied[robot.joints()[joint].dof_address] = torque[joint];
        }
        mj_step(&model, data);
      }
    }
  };
  // The same loop on every worker's core at once, without the pool: what the cores themselves
  // give when they all step (shared caches, memory and clock), to tell the pool's own cost from
  // the machine's.
  ep::DataHandle data(mj_makeData(&model));
  std::vector<ep::DataHandle> worker_data;
  for (int worker = 0; worker < threads; ++worker) worker_data.emplace_back(mj_makeData(&model));
  const auto replay_on_every_core = [&] {
    std::vector<std::thread> workers;
    for (int worker = 0; worker < threads; ++worker) {
      workers.emplace_back(
          [&replay, &worker_data, worker] { replay(worker_data[std::size_t(worker)].get()); });
    }
    for (std::thread& worker : workers) worker.join();
  };
  ep::train::PopulationEvaluator evaluator(robot, config, threads,
                                          variations ? &*variations : nullptr);

  // Rounds of the three measurements back to back, and the ratios within each round: this
  // shared machine's speed drifts over seconds, and a ratio of figures taken in one round
  // cancels what the round had in common. Printed: the median round.
  std::vector<double> bare_rates;
  std::vector<double> concurrent_rates;
  std::vector<double> pool_rates;
  std::vector<double> pool_ratios;
  std::vector<double> core_scalings;
  std::vector<double> pool_against_cores;
  double evaluation_seconds = 1e300;
  for (int round = 0; round < generations; ++round) {
    Clock::time_point start = Clock::now();
    replay(data.get());
    const double bare_rate = double(physics_steps) / seconds_since(start);
    start = Clock::now();
    replay_on_every_core();
    const double concurrent_rate = double(physics_steps) * threads / seconds_since(start);
    start = Clock::now();
    evaluator.evaluate(designs, seeds);
    const double seconds = seconds_since(start);
    evaluation_seconds = std::min(evaluation_seconds, seconds);
    const double pool_rate = double(physics_steps) / seconds;
    bare_rates.push_back(bare_rate);
    concurrent_rates.push_back(concurrent_rate);
    pool_rates.push_back(pool_rate);
    pool_ratios.push_back(pool_rate / (bare_rate * threads));
    core_scalings.push_back(concurrent_rate / (bare_rate * threads));
    pool_against_cores.push_back(pool_rate / concurrent_rate);
  }

  // CMA-ES alone: ask + tell on the same problem size, averaged over many generations.
  ep::optimize::CmaEs timing(layout.initial_mean(), config.train.initial_sigma, {}, 2);
  std::vector<double> fitness(std::size_t(timing.population_size()));
  const int optimizer_generations = 200;
  const Clock::time_point optimizer_start = Clock::now();
  for (int generation = 0; generation < optimizer_generations; ++generation) {
    const Eigen::MatrixXd& sampled = timing.ask();
    for (int k = 0; k < sampled.cols(); ++k) fitness[std::size_t(k)] = sampled.col(k).squaredNorm();
    timing.tell(fitness);
  }
  const double optimizer_seconds = seconds_since(optimizer_start) / optimizer_generations;

  std::printf(
      "single-neuron problem: %d parameters, lambda %zu, %ld physics steps per generation, "
      "robots %s\n",
      layout.size(), designs.size(), physics_steps,
      variations ? ("drawn from " + variations_file).c_str() : "as modelled");
  std::printf("bare mj_step on one core: %.0f steps/s (median of %d rounds)\n", median(bare_rates),
              generations);
  std::printf("thread pool with %d workers: %.0f steps/s\n", threads, median(pool_rates));
  std::printf(
      "evaluation throughput ratio (pool / (bare x %d)) = %.3f (target >= 0.9; rounds %.3f to "
      "%.3f)\n",
      threads, median(pool_ratios), *std::min_element(pool_ratios.begin(), pool_ratios.end()),
      *std::max_element(pool_ratios.begin(), pool_ratios.end()));
  std::printf(
      "bare mj_step on %d cores at once, no pool: %.0f steps/s: the cores' own scaling "
      "(/ (bare x %d)) = %.3f, the pool against it = %.3f\n",
      threads, median(concurrent_rates), threads, median(core_scalings),
      median(pool_against_cores));
  std::printf(
      "CMA-ES ask+tell: %.3f ms per generation, %.3f%% of the generation's %.2f s of "
      "episodes (target < 2%%)\n",
      optimizer_seconds * 1e3, 100.0 * optimizer_seconds / evaluation_seconds, evaluation_seconds);
  return 0;
}
