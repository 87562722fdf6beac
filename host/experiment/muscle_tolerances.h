// How precisely each built muscle must be made (`ep export`'s tolerances): for each muscle of
// the leg, the +- on its spring's rate [%], its natural length [mm] and its pulleys' radii [mm],
// in the exported spec's built units, within which the design still walks.
//
//   1. Each muscle alone: that muscle's quantity, on both legs alike (parts of one kind come
//      from one batch), is set to +t and to -t with the rest of the robot as modelled, on the
//      same initial postures; t climbs a ladder of workshop tolerances while the design walks
//      past the success distance from every posture at both signs, and the tolerance is the
//      largest such t (0: the part must be exact, the design failing at the ladder's finest).
//   2. Jointly: a Monte Carlo of robots as modelled (the design's own robot, as a spring maker's
//      tolerance is stated: the parts within it, the rest as specified) with every muscle of
//      both legs drawn uniformly and independently within its stated tolerances, each from its
//      own initial posture. When fewer than the required share walk, the check runs with exact
//      muscles (factor 0): if those fail too, no tolerance can pass (the design fails from
//      those postures) and the swept tolerances are stated as not met; else every tolerance is
//      tightened by the same factor and checked again, on the same postures, until it passes or
//      the tightening reaches its limit. The result says which.
//   3. Beside it, what the stated tolerances cost where everything else varies too: robots
//      drawn from the variations file, once with exact muscles and once with every muscle
//      within the stated tolerances.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/sim/built_robot.h"
#include "host/sim/robot_model.h"
#include "shared/body/leg_topology.h"

namespace ep::experiment {

// +- of one muscle's parts, in built units.
struct MuscleTolerance {
  double spring_rate_percent = 0;
  double natural_length_mm = 0;
  double pulley_radius_mm = 0;
};

using LegTolerances = std::array<MuscleTolerance, body::kMusclesPerLeg>;  // (10) row order

struct ToleranceOptions {
  int postures = 4;                         // initial postures per swept value
  std::uint64_t first_posture_seed = 1000;  // unseen in training
  int robots = 100;                         // joint Monte Carlo
  std::uint64_t first_robot_seed = 5000;    // their episode seeds (robot and posture)
  double required_success_rate = 0.95;
  double tightening_factor = 0.75;  // applied to every tolerance per failed check
  int max_tightenings = 8;
  int threads = 0;  // 0: every core
};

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

// The ladders t climbs, finest first [%, mm, mm].
std::vector<double> spring_rate_ladder_percent();
std::vector<double> natural_length_ladder_mm();
std::vector<double> pulley_radius_ladder_mm();

// `robot` with every muscle of both legs drawn uniformly within +-`tolerances` from a stream
// of its own under `seed`: the muscles of a robot drawn from the variations file replaced.
void draw_muscles_within(BuiltRobot& robot, const LegTolerances& tolerances, std::uint64_t seed);

// Called as the analysis goes: what is done, episodes done so far.
using ToleranceProgress = std::function<void(const std::string& what, long episodes)>;

// `design` and `config` as the design walks (its judging physics step); `variations` for the
// pulley scale a (max_pulley_radius_mm), the sensing, and the drawn robots of the comparison.
// Throws InputError for a design without a body or options out of sense.
ToleranceResult analyse_muscle_tolerances(const Design& design, const RobotModel& robot,
                                          const RunConfig& config,
                                          const RobotVariations& variations,
                                          const ToleranceOptions& options,
                                          const ToleranceProgress& progress = {});

// {"swept": [...], "stated": [...] (per muscle row: name, spring_rate_percent,
// natural_length_mm, pulley_radius_mm), "checks": [{factor, success_rate, mean_distance_m,
// min_distance_m}] (robots as modelled), "on_drawn_robots": {"exact_muscles": {...},
// "stated_tolerances": {...}} (each as a check), "robots", "first_robot_seed",
// "required_success_rate", "met"}
nlohmann::json tolerance_result_json(const ToleranceResult& result);

}  // namespace ep::experiment
