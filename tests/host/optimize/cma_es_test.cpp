// CMA-ES (host/optimize/cma_es.h) against published behaviour on standard test functions, and
// its determinism and checkpointing.
//
// Published figures (docs/design.md 6.3; Hansen's tutorial, arXiv:1604.00772): the default
// (active) CMA-ES reaches f = 1e-8 on the sphere in about 1500 evaluations in 10-D and about 3000
// in 20-D. Started here from x0 = (3, ..., 3) with sigma0 = 2; medians over 51 seeds must fall
// within +-25% of those figures.
#include "host/optimize/cma_es.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "host/optimize/ipop_cma_es.h"

namespace ep::optimize {
namespace {

using Function = std::function<double(const Eigen::VectorXd&)>;

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

// Ellipsoid with condition number 1e6: sum 10^(6 (i-1)/(n-1)) x_i^2.
double ellipsoid(const Eigen::VectorXd& x) {
  const int n = int(x.size());
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += std::pow(1e6, i / (n - 1.0)) * x(i) * x(i);
  return sum;
}

double rosenbrock(const Eigen::VectorXd& x) {
  double sum = 0;
  for (int i = 0; i + 1 < int(x.size()); ++i) {
    sum += 100.0 * std::pow(x(i) * x(i) - x(i + 1), 2) + std::pow(x(i) - 1.0, 2);
  }
  return sum;
}

struct RunResult {
  long evaluations;
  double best_fitness;
  Termination termination;
  double axis_ratio;
};

template <typename Optimizer>
RunResult minimize(Optimizer& optimizer, const Function& function) {
  std::vector<double> fitness;
  while (optimizer.termination() == Termination::running) {
    const Eigen::MatrixXd& candidates = optimizer.ask();
    fitness.resize(std::size_t(candidates.cols()));
    for (int k = 0; k < candidates.cols(); ++k)
      fitness[std::size_t(k)] = function(candidates.col(k));
    optimizer.tell(fitness);
  }
  return {optimizer.evaluations(), optimizer.best_fitness(), optimizer.termination(), 0.0};
}

RunResult run_to_target(const Function& function, int dimension, double start, double sigma,
                        std::uint64_t seed, CovarianceModel covariance = CovarianceModel::full) {
  CmaEsOptions options;
  options.target_fitness = 1e-8;
  options.max_evaluations = 500000;
  options.covariance = covariance;
  CmaEs optimizer(Eigen::VectorXd::Constant(dimension, start), sigma, options, seed);
  RunResult result = minimize(optimizer, function);
  result.axis_ratio = optimizer.axis_ratio();
  return result;
}

long median_evaluations(const Function& function, int dimension, int seeds,
                        CovarianceModel covariance = CovarianceModel::full) {
  std::vector<long> evaluations;
  for (int seed = 0; seed < seeds; ++seed) {
    const RunResult result =
        run_to_target(function, dimension, 3.0, 2.0, std::uint64_t(seed), covariance);
    EXPECT_EQ(result.termination, Termination::target_fitness) << "seed " << seed;
    evaluations.push_back(result.evaluations);
  }
  std::sort(evaluations.begin(), evaluations.end());
  return evaluations[evaluations.size() / 2];
}

TEST(CmaEs, DefaultPopulationAndParentsFollowTheTutorial) {
  const CmaEs ten(Eigen::VectorXd::Zero(10), 1.0, {}, 1);
  EXPECT_EQ(ten.population_size(), 10);  // 4 + floor(3 ln 10)
  EXPECT_EQ(ten.parent_count(), 5);
  const CmaEs ninety(Eigen::VectorXd::Zero(90), 1.0, {}, 1);
  EXPECT_EQ(ninety.population_size(), 17);  // 4 + floor(3 ln 90), docs/design.md 6.3
}

TEST(CmaEs, SphereTenDimensionsMatchesThePublishedEvaluationCount) {
  const long median = median_evaluations(sphere, 10, 51);
  RecordProperty("median_evaluations", std::to_string(median));
  EXPECT_GE(median, 1125);
  EXPECT_LE(median, 1875);
}

TEST(CmaEs, SphereTwentyDimensionsMatchesThePublishedEvaluationCount) {
  const long median = median_evaluations(sphere, 20, 51);
  RecordProperty("median_evaluations", std::to_string(median));
  EXPECT_GE(median, 2250);
  EXPECT_LE(median, 3750);
}

// On a convex quadratic, C learns the inverse Hessian: the axis ratio of C approaches
// sqrt(1e6) = 1000 for the ellipsoid, and the cost is a small multiple of the sphere's.
TEST(CmaEs, EllipsoidLearnsTheConditionNumber) {
  for (int dimension : {10, 20}) {
    std::vector<long> evaluations;
    for (int seed = 0; seed < 11; ++seed) {
      const RunResult result = run_to_target(ellipsoid, dimension, 3.0, 2.0, std::uint64_t(seed));
      ASSERT_EQ(result.termination, Termination::target_fitness);
      EXPECT_GT(result.axis_ratio, 300.0) << dimension << "-D seed " << seed;
      EXPECT_LT(result.axis_ratio, 3000.0) << dimension << "-D seed " << seed;
      evaluations.push_back(result.evaluations);
    }
    std::sort(evaluations.begin(), evaluations.end());
    EXPECT_LT(evaluations[5], (dimension == 10 ? 6 : 8) * median_evaluations(sphere, dimension, 5))
        << dimension << "-D";
  }
}

TEST(CmaEs, IpopRestartsSolveRosenbrockFromEveryStart) {
  for (int dimension : {10, 20}) {
    for (int seed = 0; seed < 11; ++seed) {
      CmaEsOptions options;
      options.target_fitness = 1e-8;
      options.max_evaluations = 400000;
      IpopCmaEs optimizer(Eigen::VectorXd::Zero(dimension), 0.5, options, 9, std::uint64_t(seed));
      const RunResult result = minimize(optimizer, rosenbrock);
      EXPECT_EQ(result.termination, Termination::target_fitness)
          << dimension << "-D seed " << seed << " best " << result.best_fitness;
      EXPECT_NEAR(optimizer.best_x()(0), 1.0, 1e-3);
    }
  }
}

TEST(CmaEs, PlainRunsMostlySolveRosenbrockTenDimensions) {
  int solved = 0;
  for (int seed = 0; seed < 21; ++seed) {
    solved += run_to_target(rosenbrock, 10, 0.0, 0.5, std::uint64_t(seed)).termination ==
              Termination::target_fitness;
  }
  EXPECT_GE(solved, 15) << "the rest end in Rosenbrock's local minimum near x_1 = -1";
}

TEST(CmaEs, SeparableVariantSolvesSeparableProblemsFaster) {
  const long full = median_evaluations(ellipsoid, 20, 11, CovarianceModel::full);
  const long separable = median_evaluations(ellipsoid, 20, 11, CovarianceModel::diagonal);
  EXPECT_LT(separable, full / 2);
}

TEST(CmaEs, SameSeedGivesBitIdenticalCandidates) {
  CmaEs a(Eigen::VectorXd::Constant(8, 1.0), 0.5, {}, 99);
  CmaEs b(Eigen::VectorXd::Constant(8, 1.0), 0.5, {}, 99);
  CmaEs c(Eigen::VectorXd::Constant(8, 1.0), 0.5, {}, 100);
  std::vector<double> fitness;
  for (int generation = 0; generation < 30; ++generation) {
    const Eigen::MatrixXd candidates = a.ask();
    ASSERT_TRUE(candidates == b.ask()) << "generation " << generation;
    if (generation == 0) {
      EXPECT_FALSE(candidates == c.ask());
    }
    fitness.clear();
    for (int k = 0; k < candidates.cols(); ++k) fitness.push_back(rosenbrock(candidates.col(k)));
    a.tell(fitness);
    b.tell(fitness);
  }
  EXPECT_EQ(a.sigma(), b.sigma());
}

TEST(CmaEs, RestoringAStateContinuesBitIdentically) {
  for (const CovarianceModel covariance : {CovarianceModel::full, CovarianceModel::diagonal}) {
    CmaEsOptions options;
    options.covariance = covariance;
    CmaEs original(Eigen::VectorXd::Constant(12, 2.0), 1.0, options, 5);
    std::vector<double> fitness;
    auto step = [&](CmaEs& optimizer) {
      const Eigen::MatrixXd& candidates = optimizer.ask();
      fitness.clear();
      for (int k = 0; k < candidates.cols(); ++k) fitness.push_back(ellipsoid(candidates.col(k)));
      optimizer.tell(fitness);
    };
    for (int generation = 0; generation < 17; ++generation) step(original);
    CmaEs restored(original.state(), options);
    for (int generation = 0; generation < 40; ++generation) {
      step(original);
      step(restored);
    }
    EXPECT_TRUE(original.mean() == restored.mean());
    EXPECT_EQ(original.sigma(), restored.sigma());
    EXPECT_EQ(original.best_fitness(), restored.best_fitness());
  }
}

TEST(CmaEs, NanFitnessRanksWorst) {
  CmaEs optimizer(Eigen::VectorXd::Zero(4), 1.0, {}, 3);
  for (int generation = 0; generation < 50; ++generation) {
    const Eigen::MatrixXd& candidates = optimizer.ask();
    std::vector<double> fitness;
    for (int k = 0; k < candidates.cols(); ++k) {
      fitness.push_back(k % 3 == 0 ? std::nan("") : sphere(candidates.col(k)));
    }
    optimizer.tell(fitness);
  }
  EXPECT_LT(optimizer.best_fitness(), 1e-3);
  EXPECT_TRUE(std::isfinite(optimizer.sigma()));
}

TEST(CmaEs, StopsOnTheGenerationBudget) {
  CmaEsOptions options;
  options.max_generations = 7;
  CmaEs optimizer(Eigen::VectorXd::Zero(5), 1.0, options, 1);
  const RunResult result = minimize(optimizer, sphere);
  EXPECT_EQ(result.termination, Termination::max_generations);
  EXPECT_EQ(optimizer.generation(), 7);
}

TEST(CmaEs, ConvergedRunStopsOnAToleranceCriterion) {
  CmaEs optimizer(Eigen::VectorXd::Constant(6, 1.0), 1.0, {}, 2);
  const RunResult result = minimize(optimizer, sphere);
  EXPECT_TRUE(is_restartable(result.termination)) << termination_name(result.termination);
  EXPECT_LT(result.best_fitness, 1e-11);  // TolFun 1e-12 stops once f has stopped changing
}

}  // namespace
}  // namespace ep::optimize
