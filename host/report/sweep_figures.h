// The paper's sweep figures from group statistics (host/experiment/sweep_results.h):
//   training curves: distance vs iteration, one panel per network size, the mean over seeds
//   with a +-1 standard deviation band and the generation's mean over its candidates (the
//   paper's Fig. 3 for A and Fig. 5 for C);
//   size summary: distance on unseen seeds at the last iteration and the success rate per
//   network size, experiments side by side;
//   distance by size: the same distances against neurons per layer, one line per sweep.
#pragma once

#include <span>
#include <string>

#include "host/experiment/sweep_results.h"

namespace ep::report {

// `success_distance_m` draws the success threshold as a dashed line.
std::string training_curves_svg(std::span<const experiment::GroupStatistics> groups,
                                const std::string& title, double success_distance_m);

struct NamedStatistics {
  std::string name;  // "A: embodied" or "C: conventional"
  std::span<const experiment::GroupStatistics> groups;
};

std::string size_summary_svg(std::span<const NamedStatistics> experiments,
                             double success_distance_m);

// The paper's Fig. 5 across sweeps: distance on unseen seeds at the last iteration against the
// neurons per hidden layer (log2 axis), one line per sweep (A and C of each condition).
std::string distance_by_size_svg(std::span<const NamedStatistics> experiments,
                                 double success_distance_m);

}  // namespace ep::report
