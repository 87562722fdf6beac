// Evaluates a generation's candidate designs in parallel: one worker thread per EpisodeRunner
// (one mjData each) on one shared, read-only RobotModel. Work is handed out by an atomic
// counter, and each (candidate, episode) result lands in its own slot, so the results do not
// depend on the thread count or on scheduling: bit-identical for 1 or N threads.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_runner.h"
#include "host/sim/robot_model.h"

namespace ep::train {

// Runs (candidate, episode) pairs; results[candidate * seeds.size() + episode]. Implementations
// must give results that depend only on the designs and seeds (threads, MPI ranks).
class CandidateEvaluator {
 public:
  virtual ~CandidateEvaluator() = default;
  virtual std::vector<EpisodeResult> evaluate(std::span<const Design> designs,
                                              std::span<const std::uint64_t> seeds) = 0;
  // Whether the run should stop, agreed by every process taking part (a stop request may
  // reach MPI ranks in different generations). The local answer for a single process.
  virtual bool agree_to_stop(bool requested_here) { return requested_here; }
};

class PopulationEvaluator final : public CandidateEvaluator {
 public:
  // threads < 1 means one per hardware thread. With `variations`, each episode runs on the
  // robot drawn for its seed (host/sim/built_robot.h: robot_seed), the same for every design.
  PopulationEvaluator(const RobotModel& robot, const RunConfig& config, int threads,
                      const RobotVariations* variations = nullptr);

  int thread_count() const { return int(runners_.size()); }

  // results[candidate * seeds.size() + episode] = episode of designs[candidate] from
  // seeds[episode].
  std::vector<EpisodeResult> evaluate(std::span<const Design> designs,
                                      std::span<const std::uint64_t> seeds) override;

  // Only the listed jobs (indices into designs x seeds, as above), results in list order.
  std::vector<EpisodeResult> evaluate_jobs(std::span<const Design> designs,
                                           std::span<const std::uint64_t> seeds,
                                           std::span<const std::size_t> jobs);

  // One design on given robots: results[robot * seeds.size() + episode].
  std::vector<EpisodeResult> evaluate_on_robots(const Design& design,
                                                std::span<const BuiltRobot> robots,
                                                std::span<const std::uint64_t> seeds);

  // One design, each robot on its own episode: results[i] = robots[i] from seeds[i] (a Monte
  // Carlo of robots drawn otherwise than from this evaluator's variations).
  std::vector<EpisodeResult> evaluate_each_robot(const Design& design,
                                                 std::span<const BuiltRobot> robots,
                                                 std::span<const std::uint64_t> seeds);

 private:
  // Runs job(runner, slot) for every slot in [0, count) on the worker threads; the first
  // exception is rethrown once all have stopped.
  void run_parallel(std::size_t count,
                    const std::function<void(EpisodeRunner&, std::size_t)>& job);

  const RobotModel& robot_;
  std::optional<RobotVariations> variations_;
  std::vector<EpisodeRunner> runners_;
};

}  // namespace ep::train
