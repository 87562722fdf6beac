#include "host/train/trainer.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/sim/episode_summary.h"
#include "host/train/candidate_fitness.h"
#include "host/train/validated_selection.h"

namespace ep::train {
namespace {

using Clock = std::chrono::steady_clock;

// Confirmation episodes run this many at a time: enough to keep a few workers busy, few enough
// that a candidate that fails early stops early.
constexpr int kConfirmationChunk = 4;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

optimize::CmaEsOptions options_from(const RunConfig& config) {
  optimize::CmaEsOptions options;
  options.population_size = config.train.population_size;
  options.covariance = config.train.covariance == CovarianceKind::diagonal
                           ? optimize::CovarianceModel::diagonal
                           : optimize::CovarianceModel::full;
  options.max_generations = config.train.iterations;
  return options;
}

}  // namespace

std::uint64_t generation_episode_seed(std::uint64_t run_seed, int generation, int episode) {
  Random mixer(run_seed ^ (0xD1B54A32D192ED03ull * std::uint64_t(generation + 1)) ^
               (0x8CB92BA72F3D8DD7ull * std::uint64_t(episode + 1)));
  return mixer.next_u64();
}

std::uint64_t validation_episode_seed(std::uint64_t run_seed, int episode) {
  // A mixing of its own: a validation seed equals a training seed with probability ~2^-64.
  Random mixer(run_seed ^ 0x9E3779B97F4A7C15ull ^
               (0xC2B2AE3D27D4EB4Full * std::uint64_t(episode + 1)));
  return mixer.next_u64();
}

namespace {

// The run's layout: the body searched, or the start design's kept (train.body fixed).
ParameterLayout layout_for(const RunConfig& config, const Design* start) {
  if (config.train.body != BodyTraining::fixed) return ParameterLayout(config);
  if (!start || !start->body) {
    throw InputError("train.body = fixed keeps the body of train.initial_design: name an "
                     "embodied design to start from");
  }
  return ParameterLayout(config, start->body);
}

}  // namespace

Trainer::Trainer(const RunConfig& config, std::uint64_t seed, CandidateEvaluator& evaluator,
                 CandidateEvaluator* validator, const Design* start)
    : config_(config),
      seed_(seed),
      layout_(layout_for(config, start)),
      initial_mean_(start ? layout_.encode(*start) : layout_.initial_mean()),
      evaluator_(evaluator),
      validator_(validator),
      optimizer_(initial_mean_, config.train.initial_sigma, options_from(config),
                 config.train.restarts, seed),
      best_reward_(-std::numeric_limits<double>::infinity()) {
  best_x_.assign(initial_mean_.data(), initial_mean_.data() + initial_mean_.size());
}

Trainer::Trainer(const RunConfig& config, const TrainerCheckpoint& checkpoint,
                 CandidateEvaluator& evaluator, CandidateEvaluator* validator,
                 const Design* start)
    : config_(config),
      seed_(checkpoint.seed),
      layout_(layout_for(config, start)),
      initial_mean_(start ? layout_.encode(*start) : layout_.initial_mean()),
      evaluator_(evaluator),
      validator_(validator),
      optimizer_(checkpoint.optimizer, initial_mean_, config.train.initial_sigma,
                 options_from(config), config.train.restarts, checkpoint.seed),
      iteration_(checkpoint.iteration),
      episodes_(checkpoint.episodes),
      best_x_(checkpoint.best_x),
      best_reward_(checkpoint.best_reward),
      best_iteration_(checkpoint.best_iteration),
      best_results_(checkpoint.best_results) {}

bool Trainer::finished() const {
  if (iteration_ >= config_.train.iterations) return true;
  const optimize::Termination termination = optimizer_.termination();
  return termination != optimize::Termination::running &&
         !(optimize::is_restartable(termination) && optimizer_.restarts() < config_.train.restarts);
}

Trainer::Generation Trainer::ask() {
  Generation generation;
  const Clock::time_point ask_start = Clock::now();
  generation.candidates = optimizer_.ask();
  const int population = int(generation.candidates.cols());
  generation.designs.reserve(std::size_t(population));
  for (int k = 0; k < population; ++k) {
    generation.designs.push_back(layout_.decode(candidate_x(generation, k)));
  }
  generation.optimizer_seconds = seconds_since(ask_start);
  return generation;
}

std::span<const double> Trainer::candidate_x(const Generation& generation, int candidate) {
  return std::span<const double>(generation.candidates.col(candidate).data(),
                                 std::size_t(generation.candidates.rows()));
}

void Trainer::evaluate(Generation& generation) {
  const int episodes = config_.train.episodes_per_candidate;
  std::vector<std::uint64_t> seeds;
  for (int episode = 0; episode < episodes; ++episode) {
    seeds.push_back(generation_episode_seed(seed_, iteration_, episode));
  }
  const Clock::time_point evaluation_start = Clock::now();
  generation.results = evaluator_.evaluate(generation.designs, seeds);
  generation.evaluation_seconds = seconds_since(evaluation_start);

  const std::size_t population = generation.designs.size();
  generation.reward.assign(population, 0.0);
  generation.distance.assign(population, 0.0);
  std::vector<double> rewards(std::size_t(episodes), 0.0);
  for (std::size_t k = 0; k < population; ++k) {
    for (int episode = 0; episode < episodes; ++episode) {
      const EpisodeResult& result =
          generation.results[k * std::size_t(episodes) + std::size_t(episode)];
      rewards[std::size_t(episode)] = result.reward;
      generation.distance[k] += result.distance_m / episodes;
    }
    generation.reward[k] = candidate_fitness(rewards, config_.train.worst_fraction);
  }
  generation.best = int(std::max_element(generation.reward.begin(), generation.reward.end()) -
                        generation.reward.begin());
}

void Trainer::tell(Generation& generation) {
  std::vector<double> fitness(generation.reward.size());
  for (std::size_t k = 0; k < fitness.size(); ++k) fitness[k] = -generation.reward[k];
  const Clock::time_point tell_start = Clock::now();
  optimizer_.tell(fitness);
  generation.optimizer_seconds += seconds_since(tell_start);
  ++iteration_;
  episodes_ += long(generation.designs.size()) * config_.train.episodes_per_candidate;
}

void Trainer::keep_best(const Generation& generation, GenerationSummary& summary) {
  const int best = generation.best;
  const int episodes = config_.train.episodes_per_candidate;
  const int validation_episodes = validator_ ? config_.train.validation_episodes : 0;
  if (validation_episodes > 0) {
    validate(generation.designs[std::size_t(best)], candidate_x(generation, best), summary);
  } else if (generation.reward[std::size_t(best)] > best_reward_) {
    best_reward_ = generation.reward[std::size_t(best)];
    best_iteration_ = iteration_;
    const std::span<const double> x = candidate_x(generation, best);
    best_x_.assign(x.begin(), x.end());
    best_results_.assign(generation.results.begin() + best * episodes,
                         generation.results.begin() + (best + 1) * episodes);
  }
}

void Trainer::restart_if_stalled(bool best_meets_target) {
  // A search that has not improved the run's best design for train.stagnation_generations
  // (since it found it, or since this CMA-ES run started) has stalled, though its step size
  // may be far from converged in a landscape this noisy: start the next IPOP run. Once the
  // best design meets the walking target there is no basin to escape, and a restart would
  // double the cost of every generation left, so the search goes on refining.
  const int stagnation = config_.train.stagnation_generations;
  if (stagnation > 0 && !best_meets_target &&
      iteration_ - std::max(best_iteration_, optimizer_.generations_before()) >= stagnation) {
    optimizer_.restart();
  }
}

void Trainer::summarize(const Generation& generation, bool best_meets_target,
                        GenerationSummary& summary) const {
  const int best = generation.best;
  const int episodes = config_.train.episodes_per_candidate;
  const int population = int(generation.designs.size());
  summary.iteration = iteration_;
  summary.best_distance_m = generation.distance[std::size_t(best)];
  summary.best_reward = generation.reward[std::size_t(best)];
  std::vector<double> sorted = generation.distance;
  std::sort(sorted.begin(), sorted.end());
  summary.median_distance_m = sorted[sorted.size() / 2];
  for (int k = 0; k < population; ++k) {
    summary.mean_distance_m += generation.distance[std::size_t(k)] / population;
    summary.mean_reward += generation.reward[std::size_t(k)] / population;
  }
  for (int episode = 0; episode < episodes; ++episode) {
    const EpisodeResult& result = generation.results[std::size_t(best * episodes + episode)];
    summary.best_energy_penalty += result.energy_penalty / episodes;
    summary.best_negative_penalty += result.negative_penalty / episodes;
    summary.best_l1_penalty += result.l1_penalty / episodes;
    summary.best_pulley_ratio_penalty += result.pulley_ratio_penalty / episodes;
    summary.best_mean_motor_power_w += result.mean_motor_power_w / episodes;
    summary.best_success_rate += result.success ? 1.0 : 0.0;
  }
  summary.best_success_rate /= episodes;  // from the count, so "all" is exactly 1
  summary.sigma = optimizer_.current().sigma();
  summary.evaluations = optimizer_.evaluations();
  summary.episodes = episodes_;
  summary.restarts = optimizer_.restarts();
  summary.best_ever_reward = best_reward_;
  summary.best_ever_validated = validates();
  summary.best_ever_iteration = best_iteration_;
  summary.best_ever_meets_target = best_meets_target;
  summary.optimizer_seconds = generation.optimizer_seconds;
  summary.evaluation_seconds = generation.evaluation_seconds;
}

GenerationSummary Trainer::step() {
  Generation generation = ask();
  evaluate(generation);
  tell(generation);
  GenerationSummary summary;
  keep_best(generation, summary);
  const bool best_meets = best_meets_target();
  restart_if_stalled(best_meets);
  summarize(generation, best_meets, summary);
  return summary;
}

void Trainer::validate(const Design& design, std::span<const double> x,
                       GenerationSummary& summary) {
  const int validation_episodes = config_.train.validation_episodes;
  const Clock::time_point validation_start = Clock::now();
  const std::span<const Design> candidate(&design, 1);
  std::vector<EpisodeResult> validation =
      validator_->evaluate(candidate, validation_seeds(0, validation_episodes));
  for (const EpisodeResult& result : validation) {
    summary.validation_reward += result.reward / validation_episodes;
    summary.validation_distance_m += result.distance_m / validation_episodes;
  }
  const ValidationStanding screened = standing_of(validation);
  summary.validation_within_rated_torque = screened.level >= ValidationLevel::within_rated_torque;
  summary.validation_meets_target = screened.level == ValidationLevel::meets_target;
  // The screen compares like with like: the incumbent's episodes on the same seeds. A
  // candidate that wins there and meets the target on it must meet it again on the
  // confirmation seeds before it can replace the incumbent; the others are judged on the
  // screen, as confirming designs that do not walk would cost much and decide little. The
  // optimizer never sees these episodes: they cost time but do not change the search.
  const std::span<const EpisodeResult> incumbent(best_results_);
  const bool wins_screen =
      best_results_.empty() ||
      is_preferred(screened, standing_of(incumbent.first(std::size_t(validation_episodes))));
  // Against an incumbent that meets the target, a candidate that fails one episode has lost:
  // confirmation runs in chunks and stops there, so designs that fall from some postures
  // cost little.
  std::optional<ValidationStanding> incumbent_standing;
  if (!best_results_.empty()) incumbent_standing = standing_of(best_results_);
  const bool incumbent_meets_target = best_meets_target();
  bool lost = !wins_screen;
  if (wins_screen && screened.level == ValidationLevel::meets_target) {
    const int confirmation_end = validation_episodes + config_.train.confirmation_episodes;
    for (int first = validation_episodes; !lost && first < confirmation_end;
         first += kConfirmationChunk) {
      const std::vector<EpisodeResult> chunk = validator_->evaluate(
          candidate,
          validation_seeds(first, std::min(kConfirmationChunk, confirmation_end - first)));
      validation.insert(validation.end(), chunk.begin(), chunk.end());
      summary.confirmation_episodes += int(chunk.size());
      lost = incumbent_meets_target && !summarize_episodes(chunk, config_.actuator).all_succeeded;
    }
  }
  summary.validation_seconds = seconds_since(validation_start);
  const ValidationStanding standing = standing_of(validation);
  if (!lost && (!incumbent_standing || is_preferred(standing, *incumbent_standing))) {
    best_reward_ = standing.reward;
    best_iteration_ = iteration_;
    best_x_.assign(x.begin(), x.end());
    best_results_ = std::move(validation);
  }
}

ValidationStanding Trainer::standing_of(std::span<const EpisodeResult> validation) const {
  return validation_standing(validation, config_.actuator, config_.train.worst_fraction);
}

bool Trainer::best_meets_target() const {
  return validator_ && config_.train.validation_episodes > 0 && !best_results_.empty() &&
         standing_of(best_results_).level ==
             ValidationLevel::meets_target;
}

std::vector<std::uint64_t> Trainer::validation_seeds(int first, int count) const {
  std::vector<std::uint64_t> seeds;
  for (int episode = first; episode < first + count; ++episode) {
    seeds.push_back(validation_episode_seed(seed_, episode));
  }
  return seeds;
}

TrainerCheckpoint Trainer::checkpoint() const {
  return {seed_,   iteration_,   episodes_,       optimizer_.state(),
          best_x_, best_reward_, best_iteration_, best_results_};
}

}  // namespace ep::train
