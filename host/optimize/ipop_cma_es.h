// CMA-ES with IPOP restarts (Auger and Hansen 2005): when a run converges or stalls (a
// restartable termination), start again from the initial mean and step size with the
// population doubled, until a restart budget or a non-restartable criterion (target fitness,
// evaluation or generation budget) ends it. With max_restarts = 0 it is plain CMA-ES.
//
// Evaluation and generation budgets count over all restarts. Restart r uses the seed
// seed + r * 0x9E3779B97F4A7C15 so that runs never share a random stream.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "host/optimize/cma_es.h"

namespace ep::optimize {

struct IpopState {
  int restarts = 0;
  long evaluations_before = 0;  // evaluations of the finished runs
  int generations_before = 0;   // generations of the finished runs
  Eigen::VectorXd best_x;       // best over all runs
  double best_fitness = std::numeric_limits<double>::infinity();
  CmaEsState current;
};

class IpopCmaEs {
 public:
  IpopCmaEs(const Eigen::VectorXd& initial_mean, double initial_sigma, const CmaEsOptions& options,
            int max_restarts, std::uint64_t seed);
  // Continues from a checkpoint; the other arguments must be those the run started with.
  IpopCmaEs(const IpopState& state, const Eigen::VectorXd& initial_mean, double initial_sigma,
            const CmaEsOptions& options, int max_restarts, std::uint64_t seed);

  const Eigen::MatrixXd& ask() { return current_->ask(); }
  // Tells the current run, then restarts it if it converged and restarts remain.
  void tell(std::span<const double> fitness);
  // Ends the current run and starts the next one (doubled population) if restarts remain,
  // for a caller that sees it stalled by a measure of its own; returns whether it did.
  bool restart();
  Termination termination() const;

  const CmaEs& current() const { return *current_; }
  int restarts() const { return restarts_; }
  long evaluations() const { return evaluations_before_ + current_->evaluations(); }
  int generation() const { return generations_before_ + current_->generation(); }
  // Generations of the runs before the current one: when the current run started.
  int generations_before() const { return generations_before_; }
  const Eigen::VectorXd& best_x() const { return best_x_; }
  double best_fitness() const { return best_fitness_; }
  IpopState state() const;

 private:
  CmaEsOptions options_for_run(int restart) const;
  std::uint64_t seed_for_run(int restart) const;

  Eigen::VectorXd initial_mean_;
  double initial_sigma_;
  CmaEsOptions options_;
  int max_restarts_;
  std::uint64_t seed_;
  int restarts_ = 0;
  long evaluations_before_ = 0;
  int generations_before_ = 0;
  Eigen::VectorXd best_x_;
  double best_fitness_ = std::numeric_limits<double>::infinity();
  std::optional<CmaEs> current_;
};

}  // namespace ep::optimize
