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
#include "host/sim/muscle_tolerance.h"
#include "host/sim/robot_model.h"
#include "shared/body/leg_topology.h"

namespace ep::experiment {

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

}  // namespace ep::experiment
