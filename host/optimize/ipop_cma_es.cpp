#include "host/optimize/ipop_cma_es.h"

#include <cmath>

namespace ep::optimize {

IpopCmaEs::IpopCmaEs(const Eigen::VectorXd& initial_mean, double initial_sigma,
                     const CmaEsOptions& options, int max_restarts, std::uint64_t seed)
    : initial_mean_(initial_mean),
      initial_sigma_(initial_sigma),
      options_(options),
      max_restarts_(max_restarts),
      seed_(seed),
      best_x_(initial_mean) {
  current_.emplace(initial_mean_, initial_sigma_, options_for_run(0), seed_for_run(0));
}

IpopCmaEs::IpopCmaEs(const IpopState& state, const Eigen::VectorXd& initial_mean,
                     double initial_sigma, const CmaEsOptions& options, int max_restarts,
                     std::uint64_t seed)
    : initial_mean_(initial_mean),
      initial_sigma_(initial_sigma),
      options_(options),
      max_restarts_(max_restarts),
      seed_(seed),
      restarts_(state.restarts),
      evaluations_before_(state.evaluations_before),
      generations_before_(state.generations_before),
      best_x_(state.best_x),
      best_fitness_(state.best_fitness) {
  current_.emplace(state.current, options_for_run(restarts_));
}

CmaEsOptions IpopCmaEs::options_for_run(int restart) const {
  CmaEsOptions options = options_;
  const int default_lambda =
      options_.population_size > 0
          ? options_.population_size
          : 4 + int(std::floor(3.0 * std::log(double(initial_mean_.size()))));
  options.population_size = default_lambda << restart;
  // Budgets are global: give each run what the earlier runs left.
  if (options_.max_evaluations > 0) {
    options.max_evaluations = std::max(1L, options_.max_evaluations - evaluations_before_);
  }
  if (options_.max_generations > 0) {
    options.max_generations = std::max(1, options_.max_generations - generations_before_);
  }
  return options;
}

std::uint64_t IpopCmaEs::seed_for_run(int restart) const {
  return seed_ + std::uint64_t(restart) * 0x9E3779B97F4A7C15ull;
}

void IpopCmaEs::tell(std::span<const double> fitness) {
  current_->tell(fitness);
  if (current_->best_fitness() < best_fitness_) {
    best_fitness_ = current_->best_fitness();
    best_x_ = current_->best_x();
  }
  if (is_restartable(current_->termination())) restart();
}

bool IpopCmaEs::restart() {
  if (restarts_ >= max_restarts_) return false;
  evaluations_before_ += current_->evaluations();
  generations_before_ += current_->generation();
  ++restarts_;
  current_.emplace(initial_mean_, initial_sigma_, options_for_run(restarts_),
                   seed_for_run(restarts_));
  return true;
}

Termination IpopCmaEs::termination() const { return current_->termination(); }

IpopState IpopCmaEs::state() const {
  return {restarts_, evaluations_before_, generations_before_,
          best_x_,   best_fitness_,       current_->state()};
}

}  // namespace ep::optimize
