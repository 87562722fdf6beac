// The manufacturing spec of a scaled body (DESIGN.md section 2): per built muscle, its pulleys,
// its quadratic spring and its lengths, and whether the whole can be built within stated limits.
//
// Conventions. Extension z1 = R' theta + b' [m] (positive: stretched). A muscle's side at a
// joint follows the paper's sign convention (shared/body/leg_topology.h): "extensor" where
// R'_ij > 0 (its route lengthens as the joint extends), "flexor" where R'_ij < 0. The spring
// law is f = kappa' * max(0, z1)^2 with kappa' = k'^2 [N/m^2]. Natural length
// l_0 = l(0) - b', with l(0) the model's route length at the zero posture.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "host/export/calibration.h"
#include "host/sim/robot_model.h"
#include "shared/body/body_network.h"

namespace ep {

// What the parts may be; a design beyond any of these is refused.
struct SpringLimits {
  double max_pulley_radius_m = 0.03;  // the transform scales the largest pulley to this
  double min_pulley_radius_m = 0.001;
  double max_force_n = std::numeric_limits<double>::infinity();      // over the joint ranges
  double max_extension_m = std::numeric_limits<double>::infinity();  // over the joint ranges
};

struct PulleySpec {
  int joint;         // 0 hip, 1 knee, 2 ankle
  double radius_m;   // |R'_ij|
  bool extensor;     // R'_ij > 0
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
};

struct ManufacturingSpec {
  double scale = 1;  // a of the transform that was applied
  SpringLimits limits;
  std::vector<MuscleSpec> muscles;    // both legs, left first, row order
  std::vector<std::string> problems;  // empty: buildable; else each reason, naming the muscle
};

// `scaled_body`: R', K', b' after the transform with `scale`. Route lengths and joint ranges
// come from `robot`. `walks`: observations of simulated walks of the design (their first six
// values are the joint angles, host/control/observation.h), or none.
ManufacturingSpec manufacturing_spec(const body::BodyDesign<double>& scaled_body, double scale,
                                     const RobotModel& robot, const SpringLimits& limits,
                                     const ObservationSet* walks = nullptr);

}  // namespace ep
