// The manufacturing spec of a scaled body (docs/design.md 5.7): per built muscle, its pulleys,
// its quadratic spring and its lengths, and whether the whole can be built within stated limits.
//
// Conventions. Extension z1 = R' theta + b' [m] (positive: stretched). A muscle's side at a
// joint follows the paper's sign convention (shared/body/leg_topology.h): "extensor" where
// R'_ij > 0 (its route lengthens as the joint extends), "flexor" where R'_ij < 0. The spring
// law is f = kappa' * max(0, z1)^2 with kappa' = k'^2 [N/m^2]. Natural length
// l_0 = l(0) - b', with l(0) the model's route length at the zero posture.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "host/config/pulley_limits.h"
#include "host/sim/muscle_tolerance.h"
#include "host/export/calibration.h"
#include "host/sim/linear_spring.h"
#include "host/sim/robot_model.h"
#include "shared/body/body_network.h"

namespace ep {

// What the parts may be; a design beyond any of these is refused.
struct SpringLimits {
  double max_pulley_radius_m = kDefaultMaxPulleyRadiusM;  // the transform scales the largest pulley to this
  double min_pulley_radius_m = 0.001;
  double max_force_n = std::numeric_limits<double>::infinity();      // over the joint ranges
  double max_extension_m = std::numeric_limits<double>::infinity();  // over the joint ranges
};

struct PulleySpec {
  int joint;         // 0 hip, 1 knee, 2 ankle
  double radius_m;   // |R'_ij|
  bool extensor;     // R'_ij > 0
};

// One row of a spring's force-extension table.
struct ForcePoint {
  double extension_m = 0;  // z1 beyond the natural length
  double force_n = 0;      // kappa' z1^2
};

struct MuscleSpec {
  std::string name;  // e.g. hip_knee_flexor_l
  int leg;           // 0 left, 1 right
  int row;           // row of R, 0..9
  bool biarticular;
  std::vector<PulleySpec> pulleys;
  double stiffness = 0;                    // k' [sqrt(N)/m]
  double spring_coefficient_n_per_m2 = 0;  // kappa' = k'^2
  double route_length_m = 0;               // l(0)
  double natural_length_m = 0;             // l_0 = l(0) - b'
  double pre_extension_m = 0;              // b' = z1 at the zero posture (< 0: slack by |b'|)
  // Worst case: max of z1 over the joint ranges, or over the walks where they reach further
  // (MuJoCo's joint limits are soft, so a walk can pass a range slightly).
  double max_extension_m = 0;
  double max_force_n = 0;  // kappa' max(0, max extension)^2
  // The same over the postures of the walks alone: what the spring meets in normal use.
  double walking_max_extension_m = 0;
  double walking_max_force_n = 0;
  // The force at evenly spaced extensions from 0 to max_extension_m: what a spring maker, or a
  // pull test of an elastic band, works to.
  std::vector<ForcePoint> force_table;
  // The linear spring nearest this one over the walks (host/export/linear_spring_fit.h), in
  // built units; none without walks.
  std::optional<LinearSpring> linear_fit;
  // +- within which the design still walks (host/experiment/muscle_tolerances.h), when the
  // export analysed it.
  std::optional<MuscleTolerance> tolerance;
};

// How the design walks with every spring replaced by its linear fit.
struct LinearFitWalk {
  int episodes = 0;
  double physics_step_s = 0;
  double success_rate = 0;
  double mean_distance_m = 0;
  double min_distance_m = 0;
};

struct ManufacturingSpec {
  double scale = 1;  // a of the transform that was applied
  SpringLimits limits;
  std::vector<MuscleSpec> muscles;    // both legs, left first, row order
  std::vector<std::string> problems;  // empty: buildable; else each reason, naming the muscle
  // Added by the export's analysis of the built muscles
  // (host/export_checks/built_muscle_checks.h).
  std::optional<ToleranceResult> tolerances;
  std::optional<LinearFitWalk> linear_fit_walk;
};

// Points of a force-extension table.
inline constexpr int kForceTablePoints = 6;

// `scaled_body`: R', K', b' after the transform with `scale`. Route lengths and joint ranges
// come from `robot`. `walks`: observations of simulated walks of the design (their first six
// values are the joint angles, host/control/observation.h), or none.
ManufacturingSpec manufacturing_spec(const body::BodyDesign<double>& scaled_body, double scale,
                                     const RobotModel& robot, const SpringLimits& limits,
                                     const ObservationSet* walks = nullptr);

}  // namespace ep
