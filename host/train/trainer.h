// The co-design training loop: CMA-ES (with optional IPOP restarts) over the parameter layout's
// search vector, each candidate scored by the mean reward of its episodes (docs/design.md 6.3).
//
// Per generation: ask lambda candidates -> decode each into a design -> evaluate them all on the
// generation's initial-angle seeds (shared by all candidates, new every generation) -> fitness
// = -mean reward -> tell. With a validator, the generation's best candidate is then re-run on
// held-out seeds at a finer step (train.validation_episodes to screen it, and when it wins the
// screen train.confirmation_episodes more) and the run keeps the best validated design
// (host/train/validated_selection.h); without one, the best training candidate.
//
// Deterministic: the run is a function of the config and the seed, whatever evaluates the
// candidates (threads, processes). checkpoint() / the checkpoint constructor continue it
// bit-identically.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "host/config/run_config.h"
#include "host/optimize/ipop_cma_es.h"
#include "host/train/parameter_layout.h"
#include "host/train/population_evaluator.h"
#include "host/train/validated_selection.h"

namespace ep::train {

// What a generation did, for the progress line and the JSONL log.
struct GenerationSummary {
  int iteration = 0;             // generations done, 1-based
  double best_distance_m = 0;    // q_T of this generation's best candidate (mean over episodes)
  double mean_distance_m = 0;    // mean over candidates
  double median_distance_m = 0;  // median over candidates
  double best_reward = 0;  // fitness (train.worst_fraction) of this generation's best candidate
  double mean_reward = 0;  // mean fitness over candidates
  double best_energy_penalty = 0;  // reward terms of this generation's best candidate
  double best_negative_penalty = 0;
  double best_l1_penalty = 0;
  double best_pulley_ratio_penalty = 0;
  double best_mean_motor_power_w = 0;
  double best_success_rate = 0;  // of its episodes
  // Its validation (train.validation_episodes > 0 and a validator): mean reward and distance
  // on the held-out screening seeds at the finer step; 0 without validation.
  double validation_reward = 0;
  double validation_distance_m = 0;
  bool validation_within_rated_torque = false;  // every joint's RMS torque within rated
  bool validation_meets_target = false;         // that, and every screening episode a success
  // Confirmation episodes it ran: 0 when it lost the screen, fewer than
  // train.confirmation_episodes when it lost on the way.
  int confirmation_episodes = 0;
  double sigma = 0;
  long evaluations = 0;  // candidates evaluated so far (each on episodes_per_candidate seeds)
  long episodes = 0;     // episodes run so far
  int restarts = 0;
  // The run's kept design's reward: on its validation postures and confirmations at the
  // judging step when the run validates (best_ever_validated), else on its training episodes.
  double best_ever_reward = 0;
  bool best_ever_validated = false;
  int best_ever_iteration = 0;
  // Whether the run's best design meets the walking target on its validation episodes (then
  // a stall no longer restarts CMA-ES).
  bool best_ever_meets_target = false;
  double optimizer_seconds = 0;   // CMA-ES's own time this generation (ask + tell)
  double evaluation_seconds = 0;  // episodes' wall time this generation
  double validation_seconds = 0;  // validation episodes' wall time this generation
};

struct TrainerCheckpoint {
  std::uint64_t seed = 0;
  int iteration = 0;
  long episodes = 0;
  optimize::IpopState optimizer;
  std::vector<double> best_x;
  double best_reward = 0;
  int best_iteration = 0;
  std::vector<EpisodeResult> best_results;
};

// Initial-angle seed of episode `episode` in generation `generation` (0-based) of a run.
std::uint64_t generation_episode_seed(std::uint64_t run_seed, int generation, int episode);
// Initial-angle seed of validation episode `episode` of a run: the same for every generation,
// and never a training seed of the run.
std::uint64_t validation_episode_seed(std::uint64_t run_seed, int episode);

class Trainer {
 public:
  // `validator` runs validation episodes (an evaluator on the model at the finer step, see
  // TrainConfig::validation_episodes); without one the best design is the best training
  // candidate. `start`, when given, is the design the search starts from (its coordinates
  // are the initial mean, and IPOP restarts return to it); with train.body fixed its body is
  // every candidate's. Throws InputError when `start` does not fit the layout, or train.body
  // is fixed without a start.
  Trainer(const RunConfig& config, std::uint64_t seed, CandidateEvaluator& evaluator,
          CandidateEvaluator* validator = nullptr, const Design* start = nullptr);
  Trainer(const RunConfig& config, const TrainerCheckpoint& checkpoint,
          CandidateEvaluator& evaluator, CandidateEvaluator* validator = nullptr,
          const Design* start = nullptr);

  // Runs one generation.
  GenerationSummary step();
  // True once train.iterations generations ran or CMA-ES stopped for good.
  bool finished() const;

  int iteration() const { return iteration_; }
  long episodes() const { return episodes_; }  // training episodes run so far
  const ParameterLayout& layout() const { return layout_; }
  const optimize::IpopCmaEs& optimizer() const { return optimizer_; }
  // The best candidate so far, its reward and per-episode results (of its validation when
  // validating, else of its training episodes), and when it was found.
  Design best_design() const { return layout_.decode(best_x_); }
  const std::vector<double>& best_x() const { return best_x_; }
  double best_reward() const { return best_reward_; }
  // Whether best_reward() and best_results() come from validation postures and confirmations
  // at the judging step (train.validation_episodes > 0), not from training episodes.
  bool validates() const { return validator_ && config_.train.validation_episodes > 0; }
  int best_iteration() const { return best_iteration_; }
  const std::vector<EpisodeResult>& best_results() const { return best_results_; }
  // True when the run validates and its best design meets the walking target on every
  // validation episode it ran (ValidationLevel::meets_target).
  bool best_meets_target() const;
  TrainerCheckpoint checkpoint() const;

 private:
  // One generation as step() goes through it.
  struct Generation {
    Eigen::MatrixXd candidates;            // (parameters x population) search vectors
    std::vector<Design> designs;           // decoded, one per candidate
    std::vector<EpisodeResult> results;    // (population x episodes_per_candidate), row-major
    std::vector<double> reward;            // each candidate's fitness (candidate_fitness.h)
    std::vector<double> distance;          // [m], mean over each candidate's episodes
    int best = 0;                          // the candidate of the highest fitness
    double optimizer_seconds = 0;          // ask and tell
    double evaluation_seconds = 0;
  };
  // The stages of step(), in order.
  // optimizer -> candidates and their designs.
  Generation ask();
  // designs, the generation's episode seeds -> results, mean reward and distance, best.
  void evaluate(Generation& generation);
  // rewards -> optimizer (fitness = -reward); the generation and episode counts.
  void tell(Generation& generation);
  // The generation's best -> the run's best: by validation when the run validates, else by
  // training reward.
  void keep_best(const Generation& generation, GenerationSummary& summary);
  // An IPOP restart when the best design has stalled (train.stagnation_generations).
  void restart_if_stalled(bool best_meets_target);
  // The generation and the run's state -> the log row.
  void summarize(const Generation& generation, bool best_meets_target,
                 GenerationSummary& summary) const;
  static std::span<const double> candidate_x(const Generation& generation, int candidate);

  // Runs the generation's best candidate (`design`, search vector `x`) on the validation seeds
  // and keeps it as the run's best when it is preferred (host/train/validated_selection.h).
  void validate(const Design& design, std::span<const double> x, GenerationSummary& summary);
  // Validation seeds first .. first + count - 1 of the run.
  // A design's standing from its validation episodes, ranked by the run's fitness.
  ValidationStanding standing_of(std::span<const EpisodeResult> validation) const;
  std::vector<std::uint64_t> validation_seeds(int first, int count) const;

  RunConfig config_;
  std::uint64_t seed_;
  ParameterLayout layout_;
  Eigen::VectorXd initial_mean_;  // the layout's, or the start design's coordinates
  CandidateEvaluator& evaluator_;
  CandidateEvaluator* validator_;
  optimize::IpopCmaEs optimizer_;
  int iteration_ = 0;
  long episodes_ = 0;
  std::vector<double> best_x_;
  double best_reward_;
  int best_iteration_ = 0;
  std::vector<EpisodeResult> best_results_;
};

}  // namespace ep::train
