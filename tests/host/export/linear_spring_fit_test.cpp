// The linear spring nearest a quadratic one (host/export/linear_spring_fit.h): never a negative
// rate or preload, never worse than the secant through the origin, slack where the quadratic
// spring is slack in every sample, and the same spring in any units of the equivalence
// transform (so the spec's built springs and ep eval's design-unit springs agree).
#include "host/export/linear_spring_fit.h"

#include <cmath>

#include <gtest/gtest.h>

#include "host/common/random.h"

namespace ep {
namespace {

double squared_error(const LinearSpring& spring, double kappa, const std::vector<double>& samples) {
  double error = 0;
  for (double z : samples) {
    const double quadratic = z > 0.0 ? kappa * z * z : 0.0;
    const double residual = quadratic - spring.tension_n(z);
    error += residual * residual;
  }
  return error;
}

std::vector<double> random_walk_extensions(Random& random, double low_m, double high_m) {
  std::vector<double> samples(400);
  for (double& z : samples) z = random.uniform(low_m, high_m);
  return samples;
}

TEST(LinearSpringFit, IsNeverNegativeAndNeverWorseThanTheSecantThroughTheOrigin) {
  Random random(5);
  for (int trial = 0; trial < 200; ++trial) {
    const double stiffness = random.uniform(50, 2000);
    const double kappa = stiffness * stiffness;
    const double top_m = random.uniform(0.001, 0.03);
    const std::vector<double> samples = random_walk_extensions(random, -0.01, top_m);
    const LinearSpring fit = fit_linear_spring(stiffness, samples);
    EXPECT_GE(fit.rate_n_per_m, 0.0);
    EXPECT_GE(fit.preload_n, 0.0);
    const LinearSpring secant{kappa * top_m, 0.0, 0.0};
    EXPECT_LE(squared_error(fit, kappa, samples), squared_error(secant, kappa, samples) * 1.000001)
        << trial;
  }
}

TEST(LinearSpringFit, AQuadraticSpringSlackInEveryWalkStaysSlack) {
  const std::vector<double> samples = {-0.02, -0.01, -0.005, 0.0};
  const LinearSpring fit = fit_linear_spring(300.0, samples);
  for (double z : samples) EXPECT_EQ(fit.tension_n(z), 0.0);
}

// The equivalence transform with pulley scale a: z' = a z and f' = f / a (kappa' = kappa /
// a^3), so rate' = rate / a^2, preload' = preload / a and free extension' = a free extension.
TEST(LinearSpringFit, GivesTheSameSpringInTheUnitsOfAnyPulleyScale) {
  Random random(9);
  for (int trial = 0; trial < 50; ++trial) {
    const double stiffness = random.uniform(50, 2000);
    const double scale = random.uniform(0.1, 3.0);
    const std::vector<double> samples = random_walk_extensions(random, -0.01, 0.02);
    std::vector<double> scaled_samples;
    for (double z : samples) scaled_samples.push_back(scale * z);
    const LinearSpring fit = fit_linear_spring(stiffness, samples);
    const LinearSpring scaled =
        fit_linear_spring(stiffness * std::pow(scale, -1.5), scaled_samples);
    EXPECT_NEAR(scaled.rate_n_per_m, fit.rate_n_per_m / (scale * scale),
                1e-9 * (1.0 + fit.rate_n_per_m));
    EXPECT_NEAR(scaled.preload_n, fit.preload_n / scale, 1e-9 * (1.0 + fit.preload_n));
    EXPECT_NEAR(scaled.free_extension_m, scale * fit.free_extension_m, 1e-12);
  }
}

}  // namespace
}  // namespace ep
