#include "host/cli/training_progress.h"

#include <algorithm>

namespace ep::cli {

TrainingProgress::TrainingProgress(const train::Trainer& trainer, int episodes_per_candidate,
                                   double wall_before_s)
    : trainer_(trainer),
      episodes_per_candidate_(episodes_per_candidate),
      wall_before_s_(wall_before_s),
      first_episodes_(trainer.episodes()),
      episodes_before_(trainer.episodes()) {}

ProgressLine TrainingProgress::line(const train::GenerationSummary& summary, double wall_s,
                                    int iterations) {
  const long generation_episodes = summary.episodes - episodes_before_;
  episodes_before_ = summary.episodes;
  // The time left scales with the episodes left: a restart doubles the episodes of every later
  // generation.
  const double per_episode_s =
      (wall_s - wall_before_s_) / double(std::max(1L, summary.episodes - first_episodes_));
  const long episodes_left = long(trainer_.optimizer().current().population_size()) *
                             episodes_per_candidate_ * (iterations - summary.iteration);
  return {summary.iteration,
          iterations,
          summary.best_distance_m,
          summary.mean_distance_m,
          summary.best_ever_reward,
          summary.best_ever_validated,
          summary.sigma,
          double(generation_episodes) / std::max(1e-9, summary.evaluation_seconds),
          per_episode_s * double(episodes_left)};
}

}  // namespace ep::cli
