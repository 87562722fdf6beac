#include "host/train/population_evaluator.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace ep::train {

PopulationEvaluator::PopulationEvaluator(const RobotModel& robot, const RunConfig& config,
                                         int threads, const RobotVariations* variations)
    : robot_(robot) {
  if (variations) variations_ = *variations;
  if (threads < 1) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  runners_.reserve(std::size_t(threads));
  for (int index = 0; index < threads; ++index) runners_.emplace_back(robot, config);
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate(std::span<const Design> designs,
                                                         std::span<const std::uint64_t> seeds) {
  std::vector<std::size_t> jobs(designs.size() * seeds.size());
  for (std::size_t job = 0; job < jobs.size(); ++job) jobs[job] = job;
  return evaluate_jobs(designs, seeds, jobs);
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate_jobs(std::span<const Design> designs,
                                                              std::span<const std::uint64_t> seeds,
                                                              std::span<const std::size_t> jobs) {
  std::vector<EpisodeResult> results(jobs.size());
  run_parallel(jobs.size(), [&](EpisodeRunner& runner, std::size_t slot) {
    const std::size_t job = jobs[slot];
    const std::uint64_t seed = seeds[job % seeds.size()];
    if (variations_) {
      const BuiltRobot built = draw_robot(*variations_, robot_, robot_seed(seed));
      results[slot] = runner.run(designs[job / seeds.size()], seed, nullptr, nullptr, &built);
    } else {
      results[slot] = runner.run(designs[job / seeds.size()], seed);
    }
  });
  return results;
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate_on_robots(
    const Design& design, std::span<const BuiltRobot> robots, std::span<const std::uint64_t> seeds) {
  std::vector<EpisodeResult> results(robots.size() * seeds.size());
  run_parallel(results.size(), [&](EpisodeRunner& runner, std::size_t slot) {
    results[slot] = runner.run(design, seeds[slot % seeds.size()], nullptr, nullptr,
                               &robots[slot / seeds.size()]);
  });
  return results;
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate_each_robot(
    const Design& design, std::span<const BuiltRobot> robots,
    std::span<const std::uint64_t> seeds) {
  if (robots.size() != seeds.size()) {
    throw std::invalid_argument("evaluate_each_robot: one seed per robot");
  }
  std::vector<EpisodeResult> results(robots.size());
  run_parallel(results.size(), [&](EpisodeRunner& runner, std::size_t slot) {
    results[slot] = runner.run(design, seeds[slot], nullptr, nullptr, &robots[slot]);
  });
  return results;
}

void PopulationEvaluator::run_parallel(
    std::size_t count, const std::function<void(EpisodeRunner&, std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](EpisodeRunner& runner) {
    for (std::size_t slot = next++; slot < count; slot = next++) {
      try {
        job(runner, slot);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const std::size_t workers = std::min(runners_.size(), count);
  std::vector<std::thread> threads;
  for (std::size_t index = 1; index < workers; ++index) {
    threads.emplace_back(work, std::ref(runners_[index]));
  }
  if (workers > 0) work(runners_[0]);  // the calling thread is worker 0
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace ep::train
