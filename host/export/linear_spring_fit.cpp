#include "host/export/linear_spring_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/robot/robot_layout.h"

namespace ep {
namespace {

// Free extensions tried: this many quantiles of the stretched samples, and 0.
constexpr int kFreeExtensionCandidates = 200;

struct Fit {
  LinearSpring spring;
  double squared_error = std::numeric_limits<double>::infinity();
};

// The best rate and initial tension for a fixed free extension, with both kept >= 0, and the
// squared error of the force over every sample.
Fit fit_at(double kappa, std::span<const double> extensions_m, double free_extension_m) {
  double count = 0, sum_u = 0, sum_y = 0, sum_uu = 0, sum_uy = 0, slack_error = 0;
  for (double z : extensions_m) {
    const double y = z > 0.0 ? kappa * z * z : 0.0;
    if (z > free_extension_m) {
      const double u = z - free_extension_m;
      count += 1;
      sum_u += u;
      sum_y += y;
      sum_uu += u * u;
      sum_uy += u * y;
    } else {
      slack_error += y * y;
    }
  }
  Fit fit;
  fit.spring.free_extension_m = free_extension_m;
  if (count == 0) {
    fit.squared_error = slack_error;
    return fit;
  }
  const double determinant = count * sum_uu - sum_u * sum_u;
  double rate = determinant > 0.0 ? (count * sum_uy - sum_u * sum_y) / determinant : 0.0;
  double preload = (sum_y - rate * sum_u) / count;
  if (preload < 0.0) {  // no negative initial tension: a line through the free extension
    preload = 0.0;
    rate = sum_uu > 0.0 ? sum_uy / sum_uu : 0.0;
  }
  if (rate < 0.0) {
    rate = 0.0;
    preload = std::max(0.0, sum_y / count);
  }
  fit.spring.rate_n_per_m = rate;
  fit.spring.preload_n = preload;
  double error = slack_error;
  for (double z : extensions_m) {
    if (z <= free_extension_m) continue;
    const double y = z > 0.0 ? kappa * z * z : 0.0;
    const double residual = y - fit.spring.tension_n(z);
    error += residual * residual;
  }
  fit.squared_error = error;
  return fit;
}

}  // namespace

LegExtensions walking_extensions_m(const body::LegBody<double>& leg_body,
                                   const ObservationSet& walks) {
  LegExtensions extensions;
  for (std::size_t row = 0; row < walks.rows(); ++row) {
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      body::JointVector<double> angle{};
      std::copy_n(walks.row(row).begin() + robot::actuated_joint_index(leg, 0), angle.size(),
                  angle.begin());
      const body::MuscleVector<double> extension = body::muscle_extension_m(leg_body, angle);
      for (std::size_t muscle = 0; muscle < extension.size(); ++muscle) {
        extensions[std::size_t(leg)][muscle].push_back(extension[muscle]);
      }
    }
  }
  return extensions;
}

LinearSpring fit_linear_spring(double stiffness, std::span<const double> extensions_m) {
  const double kappa = stiffness * stiffness;
  std::vector<double> stretched;
  for (double z : extensions_m) {
    if (z > 0.0) stretched.push_back(z);
  }
  if (stretched.empty()) return {};
  std::sort(stretched.begin(), stretched.end());
  Fit best = fit_at(kappa, extensions_m, 0.0);
  for (int candidate = 0; candidate < kFreeExtensionCandidates; ++candidate) {
    const std::size_t index =
        std::size_t(double(candidate) / kFreeExtensionCandidates * double(stretched.size()));
    const Fit fit = fit_at(kappa, extensions_m, stretched[index]);
    if (fit.squared_error < best.squared_error) best = fit;
  }
  return best.spring;
}

LegLinearSprings fit_linear_springs(const body::BodyDesign<double>& body,
                                    const ObservationSet& walks) {
  const LegExtensions extensions = walking_extensions_m(body::make_leg_body(body), walks);
  LegLinearSprings springs{};
  for (std::size_t leg = 0; leg < springs.size(); ++leg) {
    for (std::size_t row = 0; row < springs[leg].size(); ++row) {
      springs[leg][row] = fit_linear_spring(body.stiffness[row], extensions[leg][row]);
    }
  }
  return springs;
}

}  // namespace ep
