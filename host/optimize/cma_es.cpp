#include "host/optimize/cma_es.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace ep::optimize {

std::string_view termination_name(Termination termination) {
  switch (termination) {
    case Termination::running:
      return "running";
    case Termination::target_fitness:
      return "target_fitness";
    case Termination::max_evaluations:
      return "max_evaluations";
    case Termination::max_generations:
      return "max_generations";
    case Termination::tolerance_fitness:
      return "tolerance_fitness";
    case Termination::tolerance_x:
      return "tolerance_x";
    case Termination::condition:
      return "condition";
    case Termination::no_effect_axis:
      return "no_effect_axis";
    case Termination::no_effect_coordinate:
      return "no_effect_coordinate";
  }
  return "unknown";
}

bool is_restartable(Termination termination) {
  return termination == Termination::tolerance_fitness || termination == Termination::tolerance_x ||
         termination == Termination::condition || termination == Termination::no_effect_axis ||
         termination == Termination::no_effect_coordinate;
}

CmaEs::CmaEs(const Eigen::VectorXd& initial_mean, double initial_sigma, const CmaEsOptions& options,
             std::uint64_t seed)
    : options_(options), random_(seed) {
  const int n = int(initial_mean.size());
  if (n < 1) throw std::invalid_argument("CMA-ES needs at least one dimension");
  if (!(initial_sigma > 0.0)) throw std::invalid_argument("CMA-ES needs sigma > 0");
  state_.dimension = n;
  state_.population_size = options.population_size > 0 ? options.population_size
                                                       : 4 + int(std::floor(3.0 * std::log(n)));
  if (state_.population_size < 2) throw std::invalid_argument("CMA-ES needs lambda >= 2");
  state_.covariance = options.covariance;
  state_.mean = initial_mean;
  state_.sigma = initial_sigma;
  state_.covariance_matrix = Eigen::MatrixXd::Identity(n, n);
  state_.eigenvectors = Eigen::MatrixXd::Identity(n, n);
  state_.axis_lengths = Eigen::VectorXd::Ones(n);
  state_.evolution_path_c = Eigen::VectorXd::Zero(n);
  state_.evolution_path_sigma = Eigen::VectorXd::Zero(n);
  state_.best_x = initial_mean;
  prepare_constants();
}

CmaEs::CmaEs(const CmaEsState& state, const CmaEsOptions& options)
    : options_(options), state_(state) {
  random_.restore(state.random);
  prepare_constants();
}

void CmaEs::prepare_constants() {
  const int n = state_.dimension;
  const int lambda = state_.population_size;
  const double dimension = n;
  parent_count_ = lambda / 2;

  // Tutorial eq. (49)-(55): raw weights, then positive ones summing to 1 and negative ones
  // scaled by min(alpha_mu^-, alpha_mueff^-, alpha_posdef^-).
  std::vector<double> raw(static_cast<std::size_t>(lambda));
  for (int i = 0; i < lambda; ++i) {
    raw[std::size_t(i)] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  }
  double positive_sum = 0, positive_square_sum = 0, negative_sum = 0, negative_square_sum = 0;
  for (double w : raw) {
    if (w > 0) {
      positive_sum += w;
      positive_square_sum += w * w;
    } else {
      negative_sum += -w;
      negative_square_sum += w * w;
    }
  }
  mu_effective_ = positive_sum * positive_sum / positive_square_sum;
  const double mu_effective_negative =
      negative_square_sum > 0 ? negative_sum * negative_sum / negative_square_sum : 0.0;

  const double alpha_cov = 2.0;
  c_sigma_ = (mu_effective_ + 2.0) / (dimension + mu_effective_ + 5.0);
  d_sigma_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_effective_ - 1.0) / (dimension + 1.0)) - 1.0) +
             c_sigma_;
  c_c_ = (4.0 + mu_effective_ / dimension) / (dimension + 4.0 + 2.0 * mu_effective_ / dimension);
  c_1_ = alpha_cov / ((dimension + 1.3) * (dimension + 1.3) + mu_effective_);
  c_mu_ = std::min(1.0 - c_1_,
                   alpha_cov * (mu_effective_ - 2.0 + 1.0 / mu_effective_) /
                       ((dimension + 2.0) * (dimension + 2.0) + alpha_cov * mu_effective_ / 2.0));
  if (state_.covariance == CovarianceModel::diagonal) {
    // sep-CMA-ES: the diagonal learns faster (Ros and Hansen 2008).
    const double factor = (dimension + 2.0) / 3.0;
    c_1_ *= factor;
    c_mu_ = std::min(1.0 - c_1_, c_mu_ * factor);
  }
  const double alpha_mu_negative = 1.0 + c_1_ / c_mu_;
  const double alpha_mu_effective_negative =
      1.0 + 2.0 * mu_effective_negative / (mu_effective_ + 2.0);
  const double alpha_positive_definite = (1.0 - c_1_ - c_mu_) / (dimension * c_mu_);
  const double negative_scale =
      std::min({alpha_mu_negative, alpha_mu_effective_negative, alpha_positive_definite});
  weights_.resize(std::size_t(lambda));
  for (int i = 0; i < lambda; ++i) {
    const double w = raw[std::size_t(i)];
    weights_[std::size_t(i)] = w > 0 ? w / positive_sum : negative_scale * w / negative_sum;
  }

  expected_norm_ =
      std::sqrt(dimension) * (1.0 - 1.0 / (4.0 * dimension) + 1.0 / (21.0 * dimension * dimension));
  eigen_interval_ = std::max(1, int(std::floor(1.0 / (10.0 * dimension * (c_1_ + c_mu_)))));
  history_length_ = 10 + int(std::ceil(30.0 * dimension / lambda));
  normal_samples_.resize(n, lambda);
  steps_.resize(n, lambda);
  candidates_.resize(n, lambda);
  asked_ = false;
}

void CmaEs::update_eigendecomposition_if_due() {
  if (state_.covariance == CovarianceModel::diagonal) {
    state_.axis_lengths = state_.covariance_matrix.diagonal().cwiseMax(0.0).cwiseSqrt();
    state_.eigen_generation = state_.generation;
    return;
  }
  if (state_.generation - state_.eigen_generation < eigen_interval_ && state_.generation > 0) {
    return;
  }
  // Decompose the symmetric matrix given by C's upper triangle (rounding may leave the two
  // triangles a few ulps apart).
  const Eigen::MatrixXd symmetric = state_.covariance_matrix.selfadjointView<Eigen::Upper>();
  state_.covariance_matrix = symmetric;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  state_.eigenvectors = solver.eigenvectors();
  const double largest = solver.eigenvalues().maxCoeff();
  Eigen::VectorXd eigenvalues = solver.eigenvalues().cwiseMax(largest * 1e-300);
  state_.axis_lengths = eigenvalues.cwiseSqrt();
  state_.eigen_generation = state_.generation;
}

const Eigen::MatrixXd& CmaEs::ask() {
  if (asked_) return candidates_;
  update_eigendecomposition_if_due();
  const int n = state_.dimension;
  const int lambda = state_.population_size;
  for (int k = 0; k < lambda; ++k) {
    for (int i = 0; i < n; ++i) normal_samples_(i, k) = random_.next();
  }
  if (state_.covariance == CovarianceModel::diagonal) {
    steps_ = state_.axis_lengths.asDiagonal() * normal_samples_;
  } else {
    steps_ = state_.eigenvectors * (state_.axis_lengths.asDiagonal() * normal_samples_);
  }
  candidates_ = (state_.sigma * steps_).colwise() + state_.mean;
  asked_ = true;
  return candidates_;
}

std::vector<int> CmaEs::rank(std::span<const double> fitness) {
  const int lambda = state_.population_size;
  state_.last_fitness.assign(fitness.begin(), fitness.end());
  for (double& value : state_.last_fitness) {
    if (std::isnan(value)) value = std::numeric_limits<double>::infinity();
  }
  std::vector<int> order(static_cast<std::size_t>(lambda));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return state_.last_fitness[std::size_t(a)] < state_.last_fitness[std::size_t(b)];
  });
  state_.evaluations += lambda;
  const int best = order.front();
  if (state_.last_fitness[std::size_t(best)] < state_.best_fitness) {
    state_.best_fitness = state_.last_fitness[std::size_t(best)];
    state_.best_x = candidates_.col(best);
  }
  state_.recent_best_fitness.push_back(state_.last_fitness[std::size_t(best)]);
  if (int(state_.recent_best_fitness.size()) > history_length_) {
    state_.recent_best_fitness.erase(state_.recent_best_fitness.begin());
  }
  return order;
}

Eigen::VectorXd CmaEs::inverse_sqrt(const Eigen::VectorXd& v) const {
  if (state_.covariance == CovarianceModel::diagonal) return v.cwiseQuotient(state_.axis_lengths);
  return state_.eigenvectors *
         (state_.eigenvectors.transpose() * v).cwiseQuotient(state_.axis_lengths);
}

double CmaEs::adapt_step_size_path(const Eigen::VectorXd& mean_step, bool& h_sigma) {
  const int n = state_.dimension;
  state_.evolution_path_sigma =
      (1.0 - c_sigma_) * state_.evolution_path_sigma +
      std::sqrt(c_sigma_ * (2.0 - c_sigma_) * mu_effective_) * inverse_sqrt(mean_step);
  const double path_norm = state_.evolution_path_sigma.norm();
  state_.generation += 1;
  const double correction = std::sqrt(1.0 - std::pow(1.0 - c_sigma_, 2.0 * state_.generation));
  h_sigma = path_norm / correction < (1.4 + 2.0 / (n + 1.0)) * expected_norm_;
  return path_norm;
}

void CmaEs::adapt_covariance(const Eigen::MatrixXd& ranked, const Eigen::VectorXd& mean_step,
                             bool h_sigma) {
  const int n = state_.dimension;
  const int lambda = state_.population_size;
  state_.evolution_path_c =
      (1.0 - c_c_) * state_.evolution_path_c +
      (h_sigma ? std::sqrt(c_c_ * (2.0 - c_c_) * mu_effective_) : 0.0) * mean_step;
  const double delta_h = (h_sigma ? 0.0 : 1.0) * c_c_ * (2.0 - c_c_);
  double weight_sum = 0.0;
  Eigen::VectorXd adjusted(lambda);
  for (int i = 0; i < lambda; ++i) {
    const double w = weights_[std::size_t(i)];
    weight_sum += w;
    if (w >= 0) {
      adjusted(i) = w;
    } else {
      const double squared = inverse_sqrt(ranked.col(i)).squaredNorm();
      adjusted(i) = squared > 0 ? w * n / squared : 0.0;
    }
  }
  const double keep = 1.0 + c_1_ * delta_h - c_1_ - c_mu_ * weight_sum;
  Eigen::MatrixXd& covariance = state_.covariance_matrix;
  if (state_.covariance == CovarianceModel::diagonal) {
    Eigen::VectorXd diagonal = keep * covariance.diagonal() +
                               c_1_ * state_.evolution_path_c.cwiseAbs2() +
                               c_mu_ * (ranked.cwiseAbs2() * adjusted);
    covariance.diagonal() = diagonal;
  } else {
    covariance *= keep;
    covariance.noalias() += c_1_ * state_.evolution_path_c * state_.evolution_path_c.transpose();
    covariance.noalias() += c_mu_ * (ranked * adjusted.asDiagonal()) * ranked.transpose();
  }
}

void CmaEs::tell(std::span<const double> fitness) {
  const int n = state_.dimension;
  const int lambda = state_.population_size;
  if (!asked_) throw std::logic_error("CmaEs::tell() without ask()");
  if (int(fitness.size()) != lambda) throw std::invalid_argument("CmaEs::tell(): wrong size");
  const std::vector<int> order = rank(fitness);

  // Ranked steps y_{i:lambda} and the weighted mean step <y>_w over the mu best.
  Eigen::MatrixXd ranked(n, lambda);
  for (int i = 0; i < lambda; ++i) ranked.col(i) = steps_.col(order[std::size_t(i)]);
  Eigen::VectorXd mean_step = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < parent_count_; ++i) mean_step += weights_[std::size_t(i)] * ranked.col(i);
  state_.mean += state_.sigma * mean_step;  // c_m = 1

  bool h_sigma = false;
  const double path_norm = adapt_step_size_path(mean_step, h_sigma);
  adapt_covariance(ranked, mean_step, h_sigma);
  state_.sigma *= std::exp((c_sigma_ / d_sigma_) * (path_norm / expected_norm_ - 1.0));
  state_.random = random_.state();
  asked_ = false;
}

double CmaEs::axis_ratio() const {
  return state_.axis_lengths.maxCoeff() / state_.axis_lengths.minCoeff();
}

Termination CmaEs::termination() const {
  const int n = state_.dimension;
  if (state_.best_fitness <= options_.target_fitness) return Termination::target_fitness;
  if (options_.max_evaluations > 0 && state_.evaluations >= options_.max_evaluations) {
    return Termination::max_evaluations;
  }
  if (options_.max_generations > 0 && state_.generation >= options_.max_generations) {
    return Termination::max_generations;
  }
  if (state_.generation == 0) return Termination::running;
  if (int(state_.recent_best_fitness.size()) >= history_length_) {
    const auto [history_min, history_max] =
        std::minmax_element(state_.recent_best_fitness.begin(), state_.recent_best_fitness.end());
    const auto [current_min, current_max] =
        std::minmax_element(state_.last_fitness.begin(), state_.last_fitness.end());
    if (*history_max - *history_min < options_.tolerance_fitness &&
        *current_max - *current_min < options_.tolerance_fitness) {
      return Termination::tolerance_fitness;
    }
  }
  bool below_tolerance_x = true;
  for (int i = 0; i < n; ++i) {
    const double spread = state_.sigma * std::max(std::abs(state_.evolution_path_c(i)),
                                                  std::sqrt(state_.covariance_matrix(i, i)));
    below_tolerance_x = below_tolerance_x && spread < options_.tolerance_x;
  }
  if (below_tolerance_x) return Termination::tolerance_x;
  if (axis_ratio() * axis_ratio() > options_.maximum_condition) return Termination::condition;
  const int axis = state_.generation % n;
  const Eigen::VectorXd shift = 0.1 * state_.sigma * state_.axis_lengths(axis) *
                                (state_.covariance == CovarianceModel::diagonal
                                     ? Eigen::VectorXd(Eigen::VectorXd::Unit(n, axis))
                                     : Eigen::VectorXd(state_.eigenvectors.col(axis)));
  if ((state_.mean + shift).cwiseEqual(state_.mean).all()) return Termination::no_effect_axis;
  for (int i = 0; i < n; ++i) {
    if (state_.mean(i) + 0.2 * state_.sigma * std::sqrt(state_.covariance_matrix(i, i)) ==
        state_.mean(i)) {
      return Termination::no_effect_coordinate;
    }
  }
  return Termination::running;
}

}  // namespace ep::optimize
