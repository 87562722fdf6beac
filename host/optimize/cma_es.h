// CMA-ES, the covariance matrix adaptation evolution strategy, as in Hansen, "The CMA Evolution
// Strategy: A Tutorial" (arXiv:1604.00772, 2016 version), minimizing f: R^n -> R.
//
// Pinned parameter set: the tutorial's Table 1 defaults, including its negative recombination
// weights (active CMA-ES): lambda = 4 + floor(3 ln n), mu = floor(lambda / 2), weights
// w'_i = ln((lambda + 1) / 2) - ln i, alpha_cov = 2, c_m = 1, and the c_sigma, d_sigma, c_c, c_1,
// c_mu formulas of its equations (53)-(58). With CovarianceModel::diagonal it is sep-CMA-ES
// (Ros & Hansen 2008): C stays diagonal and c_1, c_mu are raised by (n + 2) / 3, which makes
// an iteration O(n lambda) instead of O(n^2 lambda) for problems with hundreds of parameters.
//
// Ask-tell: ask() returns lambda candidates, the caller evaluates them (in any order, on any
// number of threads or processes), tell() takes their fitness in candidate order. Everything is
// determined by the seed: the same seed and fitness values give the same candidates, bit for
// bit. state() / restore() capture the whole state for checkpoints.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "host/common/normal_random.h"

namespace ep::optimize {

enum class CovarianceModel { full, diagonal };

struct CmaEsOptions {
  int population_size = 0;  // lambda; 0: the default 4 + floor(3 ln n)
  CovarianceModel covariance = CovarianceModel::full;
  // Termination (any that is met stops the run; 0 disables a count).
  long max_evaluations = 0;
  int max_generations = 0;
  double target_fitness = -std::numeric_limits<double>::infinity();
  double tolerance_fitness = 1e-12;  // TolFun: range of recent and current fitness values
  double tolerance_x = 1e-11;        // TolX: sigma * max(p_c, sqrt(diag C)) in every coordinate
  double maximum_condition = 1e14;   // ConditionCov: condition number of C
};

enum class Termination {
  running,
  target_fitness,
  max_evaluations,
  max_generations,
  tolerance_fitness,
  tolerance_x,
  condition,
  no_effect_axis,
  no_effect_coordinate,
};

std::string_view termination_name(Termination termination);
// True for the criteria that mean "converged or stuck" rather than "budget or goal reached":
// the ones after which an IPOP restart makes sense.
bool is_restartable(Termination termination);

// Everything that determines the future of a run; restore(state()) continues it bit-identically.
struct CmaEsState {
  int dimension = 0;
  int population_size = 0;
  CovarianceModel covariance = CovarianceModel::full;
  Eigen::VectorXd mean;
  double sigma = 0;
  Eigen::MatrixXd covariance_matrix;     // (n x n); for diagonal, only the diagonal is used
  Eigen::MatrixXd eigenvectors;          // B (n x n)
  Eigen::VectorXd axis_lengths;          // D (n): sqrt of the eigenvalues of C
  Eigen::VectorXd evolution_path_c;      // p_c (n)
  Eigen::VectorXd evolution_path_sigma;  // p_sigma (n)
  int generation = 0;
  int eigen_generation = 0;  // generation of the last eigendecomposition
  long evaluations = 0;
  Eigen::VectorXd best_x;
  double best_fitness = std::numeric_limits<double>::infinity();
  std::vector<double> recent_best_fitness;  // per generation, newest last (TolFun history)
  std::vector<double> last_fitness;         // (lambda) of the last generation told
  NormalRandom::State random;
};

class CmaEs {
 public:
  CmaEs(const Eigen::VectorXd& initial_mean, double initial_sigma, const CmaEsOptions& options,
        std::uint64_t seed);
  CmaEs(const CmaEsState& state, const CmaEsOptions& options);

  // The generation's candidates, one per column (n x lambda). Calling ask() again before tell()
  // returns the same candidates.
  const Eigen::MatrixXd& ask();
  // Fitness of each candidate of the last ask(), in column order; NaN counts as worst. Ranks
  // them (ties keep column order) and updates mean, step size, paths and covariance.
  void tell(std::span<const double> fitness);
  // Why the run should stop, or Termination::running.
  Termination termination() const;

  int dimension() const { return state_.dimension; }
  int population_size() const { return state_.population_size; }
  int parent_count() const { return parent_count_; }
  const Eigen::VectorXd& mean() const { return state_.mean; }
  double sigma() const { return state_.sigma; }
  const Eigen::VectorXd& best_x() const { return state_.best_x; }
  double best_fitness() const { return state_.best_fitness; }
  long evaluations() const { return state_.evaluations; }
  int generation() const { return state_.generation; }
  // Square root of the ratio of the largest to the smallest eigenvalue of C (axis ratio).
  double axis_ratio() const;
  const CmaEsState& state() const { return state_; }

 private:
  void prepare_constants();
  void update_eigendecomposition_if_due();
  // The stages of tell() (Hansen's tutorial, section numbers of arXiv 1604.00772):
  // fitness -> last_fitness (NaN as +inf), evaluations, best so far, the TolFun history;
  // returns the candidates' order, best first.
  std::vector<int> rank(std::span<const double> fitness);
  // C^(-1/2) v = B D^-1 B^T v, with the (possibly stale) decomposition.
  Eigen::VectorXd inverse_sqrt(const Eigen::VectorXd& v) const;
  // The step-size path and generation count (eq. 43); returns ||p_sigma||, and h_sigma.
  double adapt_step_size_path(const Eigen::VectorXd& mean_step, bool& h_sigma);
  // The covariance path and the rank-one + rank-mu update with active weights (eq. 45-47).
  void adapt_covariance(const Eigen::MatrixXd& ranked, const Eigen::VectorXd& mean_step,
                        bool h_sigma);

  CmaEsOptions options_;
  CmaEsState state_;
  NormalRandom random_{0};
  // Strategy constants, derived from n and lambda.
  int parent_count_ = 0;         // mu
  std::vector<double> weights_;  // (lambda): positive for the mu best, negative after
  double mu_effective_ = 0;
  double c_sigma_ = 0, d_sigma_ = 0, c_c_ = 0, c_1_ = 0, c_mu_ = 0;
  double expected_norm_ = 0;  // E||N(0, I)||
  int eigen_interval_ = 1;    // generations between eigendecompositions
  int history_length_ = 0;    // generations of best-fitness history for TolFun
  // Per generation scratch.
  Eigen::MatrixXd normal_samples_;  // z (n x lambda)
  Eigen::MatrixXd steps_;           // y = B D z (n x lambda)
  Eigen::MatrixXd candidates_;      // x = m + sigma y (n x lambda)
  bool asked_ = false;
};

}  // namespace ep::optimize
