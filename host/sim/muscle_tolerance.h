// What a manufacturing spec states of its built muscles' tolerances, and the checks behind the
// statement: plain results, written by the tolerance analysis (host/experiment/
// muscle_tolerances.h, which says how they are found) and read by the exporter's spec files.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "shared/body/leg_topology.h"

namespace ep {

// +- of one muscle's parts, in built units.
struct MuscleTolerance {
  double spring_rate_percent = 0;
  double natural_length_mm = 0;
  double pulley_radius_mm = 0;
};

using LegTolerances = std::array<MuscleTolerance, body::kMusclesPerLeg>;  // (10) row order

// One run of the joint check (or of its comparison on drawn robots).
struct ToleranceCheck {
  double factor = 1;  // of the single-muscle tolerances (0: exact muscles)
  double success_rate = 0;
  double mean_distance_m = 0;
  double min_distance_m = 0;
};

struct ToleranceResult {
  LegTolerances swept{};   // from the single-muscle sweeps
  LegTolerances stated{};  // swept x the last factor checked (1 when exact muscles fail)
  // The joint check on robots as modelled, in order; the last one is the stated tolerances'.
  std::vector<ToleranceCheck> checks;
  // On the same number of robots drawn from the variations file: exact muscles (factor 0), and
  // every muscle within the stated tolerances (the last check's factor).
  ToleranceCheck drawn_exact_muscles;
  ToleranceCheck drawn_stated_tolerances;
  int postures = 0;  // per swept value
  int robots = 0;
  std::uint64_t first_robot_seed = 0;
  double required_success_rate = 0;
  bool met = false;  // the last check passed
  long episodes = 0;
};

// {"swept": [...], "stated": [...] (per muscle row: name, spring_rate_percent,
// natural_length_mm, pulley_radius_mm), "checks": [{factor, success_rate, mean_distance_m,
// min_distance_m}] (robots as modelled), "on_drawn_robots": {"exact_muscles": {...},
// "stated_tolerances": {...}} (each as a check), "robots", "first_robot_seed",
// "required_success_rate", "met"}
nlohmann::json tolerance_result_json(const ToleranceResult& result);

}  // namespace ep
