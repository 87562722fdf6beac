#include "host/identify/identification.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numeric>
#include <thread>

#include <Eigen/Dense>

#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/muscle_names.h"
#include "host/design/pulley_scale.h"
#include "host/identify/stand_simulator.h"
#include "shared/body/two_legs.h"

namespace ep::identify {
namespace {

constexpr int kJoints = robot::kActuatedJointCount;
const double kSqrt3 = std::sqrt(3.0);
// The angle scale the residuals are divided by while fitting [rad]: of the order of what a
// joint's encoder and the model's small errors leave, so the prior weighs little against data.
constexpr double kFitScaleRad = 0.002;
// A finite-difference step in a normalized parameter: at most this, and once the fit knows a
// parameter's posterior sigma, a tenth of it (a step wider than the posterior measures the
// slope over a stretch where it bends, and the steps built on it crawl), at least the least.
constexpr double kStepZ = 0.005;
constexpr double kLeastStepZ = 1e-5;
constexpr double kStepPerSigma = 0.1;
// An estimate within this of its prior's edge (normalized) sits at the edge.
constexpr double kEdgeZ = 0.02;
// The full fit's Jacobians sample every this many windows.
constexpr std::size_t kJacobianStride = 2;
// A posterior sigma below this fraction of the prior's counts as identified.
constexpr double kIdentifiedFraction = 0.5;

enum class Quantity {
  damping, coulomb, armature, torque, mass, spring_rate, natural_length, pulley_radius
};

// One fitted parameter: where it goes in a BuiltRobot, its prior, and how people name it.
struct Parameter {
  Quantity quantity;
  int leg = 0;
  int index = 0;  // actuated joint, model body, or muscle row
  int slot = 0;   // its place within its leg: joint, link or muscle row (pairs left and right)
  int joint = 0;  // pulley_radius: the joint of the muscle's pulley (in its leg)
  std::string name;
  std::string unit;
  ValueSpan prior{};
  double mean() const { return 0.5 * (prior.min + prior.max); }
  double sigma() const { return (prior.max - prior.min) / std::sqrt(12.0); }
};

const char* const kLegLinks[robot::kJointsPerLeg] = {"thigh", "shank", "foot"};

std::vector<Parameter> stand_parameters(const RobotModel& stand, const RobotVariations& prior,
                                        const body::BodyDesign<double>& design_body) {
  const body::MomentArmMatrix<double> arms = body::moment_arm_matrix(design_body.moment_arm_m);
  std::vector<Parameter> parameters;
  auto add = [&](Quantity quantity, int leg, int index, int slot, std::string name,
                 std::string unit, ValueSpan span) {
    if (span.fixed()) return;  // known: nothing to fit
    Parameter parameter;
    parameter.quantity = quantity;
    parameter.leg = leg;
    parameter.index = index;
    parameter.slot = slot;
    parameter.name = std::move(name);
    parameter.unit = std::move(unit);
    parameter.prior = span;
    parameters.push_back(std::move(parameter));
  };
  // Built units of the design's pulleys and slack: a design length times this is the robot's.
  const double built_scale_mm =
      1e3 * pulley_scale_for_radius(design_body, 1e-3 * prior.max_pulley_radius_mm);
  const bool pulleys_vary = !prior.measured_muscles && !prior.pulley_radius_mm.fixed();
  const double pulley_reach_mm =
      std::max(std::abs(prior.pulley_radius_mm.min), std::abs(prior.pulley_radius_mm.max));
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    const std::string suffix(robot::kLegSuffixes[std::size_t(leg)]);
    for (int in_leg = 0; in_leg < robot::kJointsPerLeg; ++in_leg) {
      const int joint = robot::actuated_joint_index(leg, in_leg);
      const std::size_t j = std::size_t(joint);
      const std::string name(robot::kActuatedJointNames[j]);
      add(Quantity::damping, leg, joint, in_leg, "joints." + name + ".damping_scale", "x",
          prior.joint_damping_scale_of(j));
      add(Quantity::coulomb, leg, joint, in_leg, "joints." + name + ".coulomb_friction_nm", "N m",
          prior.joint_coulomb_friction_nm_of(j));
      add(Quantity::armature, leg, joint, in_leg, "joints." + name + ".armature_scale", "x",
          prior.rotor_armature_scale_of(j));
      add(Quantity::torque, leg, joint, in_leg, "motors." + name + ".torque_scale", "x",
          prior.motor_torque_scale_of(j));
    }
    for (int link = 0; link < robot::kJointsPerLeg; ++link) {
      const std::string body = std::string(kLegLinks[link]) + suffix;
      const int id = mj_name2id(&stand.model(), mjOBJ_BODY, body.c_str());
      if (id <= 0) throw InputError("the stand model has no body '" + body + "'");
      add(Quantity::mass, leg, id, link, "mass.links." + body, "x", prior.link_mass_scale_of(body));
    }
    for (int row = 0; row < body::kMusclesPerLeg; ++row) {
      const std::string muscle = muscle_name(std::size_t(leg), std::size_t(row));
      ValueSpan rate = prior.spring_rate_percent, length = prior.natural_length_mm;
      if (prior.measured_muscles) {
        const MeasuredMuscle& measured = (*prior.measured_muscles)[std::size_t(leg)][std::size_t(row)];
        rate = {measured.spring_rate_percent - measured.spring_rate_spread_percent,
                measured.spring_rate_percent + measured.spring_rate_spread_percent};
        length = {measured.natural_length_mm - measured.natural_length_spread_mm,
                  measured.natural_length_mm + measured.natural_length_spread_mm};
      }
      int first = -1, second = -1;
      for (int joint = 0; joint < robot::kJointsPerLeg; ++joint) {
        if (body::moment_arm_sign(row, joint) == 0) continue;
        (first < 0 ? first : second) = joint;
      }
      if (pulleys_vary && first >= 0) {
        // The muscle's (first) pulley, r (1 + e), acts on its joints as the pulley as specified
        // with the spring's rate times (1 + e)^3 and its slack b / (1 + e): tau = r (1 + e)
        // (k (r (1 + e) theta + b))^2 = r (1 + e)^3 k^2 (r theta + b / (1 + e))^2. The fit
        // holds the pulley as specified, so the rate's and length's priors widen to hold e.
        const double radius_mm =
            std::abs(arms[std::size_t(row)][std::size_t(first)]) * built_scale_mm;
        const double e = std::min(pulley_reach_mm / std::max(radius_mm, 1e-12), 0.5);
        rate = {100.0 * ((1.0 + 0.01 * rate.min) * std::pow(1.0 - e, 3) - 1.0),
                100.0 * ((1.0 + 0.01 * rate.max) * std::pow(1.0 + e, 3) - 1.0)};
        // Natural length adds to b as -length: b / (1 + e) - b lies between -b e / (1 + e)
        // and b e / (1 - e).
        const double slack_mm = design_body.bias_m[std::size_t(row)] * built_scale_mm;
        const double low = slack_mm * e / (1.0 + e), high = slack_mm * e / (1.0 - e);
        length = {length.min - std::max(std::abs(low), std::abs(high)),
                  length.max + std::max(std::abs(low), std::abs(high))};
      }
      add(Quantity::spring_rate, leg, row, row, "muscles." + muscle + ".spring_rate_percent", "%", rate);
      add(Quantity::natural_length, leg, row, row, "muscles." + muscle + ".natural_length_mm",
          "mm", length);
      // A two-joint muscle's torques at its joints stand in the ratio of its pulleys: its second
      // pulley (its first as specified; a muscle's pulleys and spring trade against each other
      // as a whole) takes up both pulleys' deviations, r2' = (r2 + d2) r1 / (r1 + d1) about
      // r2, so its prior reaches d2 - (r2 / r1) d1 at the ends of both ranges.
      if (body::spanned_joint_count(row) == 2 && !prior.pulley_radius_mm.fixed()) {
        const double ratio = std::abs(arms[std::size_t(row)][std::size_t(second)]) /
                             std::max(std::abs(arms[std::size_t(row)][std::size_t(first)]), 1e-12);
        const ValueSpan pulley{prior.pulley_radius_mm.min - ratio * pulley_reach_mm,
                               prior.pulley_radius_mm.max + ratio * pulley_reach_mm};
        add(Quantity::pulley_radius, leg, row, body::kMusclesPerLeg + row,
            "muscles." + muscle + ".pulley_radius_mm." +
                std::string(robot::kLegJointNames[std::size_t(second)]),
            "mm", pulley);
        parameters.back().joint = second;
      }
    }
  }
  return parameters;
}

// The robot at the prior's middle for everything the fit does not move, latency 0 (the fit
// applies the latency to the commands).
BuiltRobot prior_middle(const RobotModel& stand, const RobotVariations& prior) {
  BuiltRobot built = nominal_robot(stand);
  auto middle = [](const ValueSpan& span) { return 0.5 * (span.min + span.max); };
  built.ground_friction = middle(prior.ground_friction);
  for (std::size_t body = 1; body < built.link_mass_scale.size(); ++body) {
    const char* name = mj_id2name(&stand.model(), mjOBJ_BODY, int(body));
    built.link_mass_scale[body] =
        middle(name ? prior.link_mass_scale_of(name) : prior.link_mass_scale);
  }
  built.torso_payload_kg = middle(prior.torso_payload_kg);
  for (std::size_t joint = 0; joint < std::size_t(kJoints); ++joint) {
    built.joint_damping_scale[joint] = middle(prior.joint_damping_scale_of(joint));
    built.joint_coulomb_friction_nm[joint] = middle(prior.joint_coulomb_friction_nm_of(joint));
    built.rotor_armature_scale[joint] = middle(prior.rotor_armature_scale_of(joint));
    built.motor_torque_scale[joint] = middle(prior.motor_torque_scale_of(joint));
  }
  built.max_pulley_radius_mm = prior.max_pulley_radius_mm;
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t row = 0; row < std::size_t(body::kMusclesPerLeg); ++row) {
      if (prior.measured_muscles) {
        const MeasuredMuscle& measured = (*prior.measured_muscles)[leg][row];
        built.spring_rate_percent[leg][row] = measured.spring_rate_percent;
        built.natural_length_mm[leg][row] = measured.natural_length_mm;
        built.pulley_radius_mm[leg][row] = measured.pulley_radius_mm;
      } else {
        built.spring_rate_percent[leg][row] = middle(prior.spring_rate_percent);
        built.natural_length_mm[leg][row] = middle(prior.natural_length_mm);
        built.pulley_radius_mm[leg][row].fill(middle(prior.pulley_radius_mm));
      }
    }
  }
  built.latency_periods = 0;
  return built;
}

void set_value(BuiltRobot& built, const Parameter& parameter, double value) {
  const std::size_t index = std::size_t(parameter.index);
  const std::size_t leg = std::size_t(parameter.leg);
  switch (parameter.quantity) {
    case Quantity::damping: built.joint_damping_scale[index] = value; break;
    case Quantity::coulomb: built.joint_coulomb_friction_nm[index] = value; break;
    case Quantity::armature: built.rotor_armature_scale[index] = value; break;
    case Quantity::torque: built.motor_torque_scale[index] = value; break;
    case Quantity::mass: built.link_mass_scale[index] = value; break;
    case Quantity::spring_rate: built.spring_rate_percent[leg][index] = value; break;
    case Quantity::natural_length: built.natural_length_mm[leg][index] = value; break;
    case Quantity::pulley_radius:
      built.pulley_radius_mm[leg][index][std::size_t(parameter.joint)] = value;
      break;
  }
}

// A rollout window: its recording, its first tick, and how many ticks it predicts.
struct Window {
  std::size_t start = 0;
  std::size_t length = 0;
  std::size_t recording = 0;
};

// Windows of `length` ticks tiling the segments of `use` (each needs the tick after its last).
std::vector<Window> windows_of(const calibration::CalibrationPlan& plan, calibration::SegmentUse use,
                               std::size_t length, std::size_t total_ticks,
                               std::size_t recording = 0) {
  std::vector<Window> windows;
  std::size_t start = 0;
  for (int index = 0; index < plan.segment_count; ++index) {
    const calibration::Segment& segment = plan.segments[std::size_t(index)];
    const std::size_t end = std::min<std::size_t>(start + segment.ticks, total_ticks - 1);
    if (segment.use == use) {
      for (std::size_t first = start; first + length <= end; first += length) {
        windows.push_back({first, length, recording});
      }
    }
    start += segment.ticks;
  }
  return windows;
}

// One window rolled out on `simulator`'s robot: from the state logged at its first tick, the
// logged commands applied `latency` ticks late (none before the plan's first); `angles[k]` the
// joint angles at the start of tick start + k + 1. `commands` is scratch.
void roll_out(const StandLog& log, const Window& window, int latency, StandSimulator& simulator,
              std::vector<JointArray>& commands, std::vector<JointArray>& angles) {
  commands.resize(window.length);
  angles.resize(window.length);
  for (std::size_t step = 0; step < window.length; ++step) {
    const long source = long(window.start + step) - long(latency);
    commands[step] = source >= 0 ? log.ticks[std::size_t(source)].command_nm : JointArray{};
  }
  const StandTick& first = log.ticks[window.start];
  simulator.rollout(first.angle_rad, first.velocity_rad_s, commands, angles);
}

// The fit's arithmetic over one recording: rollouts of a normalized parameter vector, on as
// many threads as asked, each with its own simulator.
class Problem {
 public:
  Problem(const std::vector<StandRecording>& recordings, const Design& design,
          const RobotModel& stand, const RunConfig& config, const RobotVariations& prior,
          std::vector<Parameter> parameters, const IdentifyOptions& options, int threads)
      : recordings_(recordings), parameters_(std::move(parameters)), options_(options),
        base_(prior_middle(stand, prior)) {
    for (int thread = 0; thread < threads; ++thread) {
      simulators_.push_back(std::make_unique<StandSimulator>(stand, config, *design.body));
    }
    // Each leg's modelled link masses, for the weighed-mass reference.
    for (const Parameter& parameter : parameters_) {
      if (parameter.quantity == Quantity::mass) {
        link_mass_kg_.push_back(stand.physics_model().body_mass[parameter.index]);
      } else {
        link_mass_kg_.push_back(0.0);
      }
    }
  }

  std::size_t size() const { return parameters_.size(); }
  // The weighed-mass rows at the end of every residual vector.
  Eigen::Index mass_rows() const { return options_.leg_mass_kg ? robot::kLegCount : 0; }
  const std::vector<Parameter>& parameters() const { return parameters_; }

  BuiltRobot robot_at(const Eigen::VectorXd& z) const {
    BuiltRobot built = base_;
    for (std::size_t index = 0; index < parameters_.size(); ++index) {
      const Parameter& parameter = parameters_[index];
      set_value(built, parameter, parameter.mean() + parameter.sigma() * z[Eigen::Index(index)]);
    }
    return built;
  }

  // The leg each residual row belongs to, for the paired Jacobian: rows of the windows' angles,
  // then the weighed-mass rows.
  int rows(const std::vector<Window>& windows) const {
    std::size_t ticks = 0;
    for (const Window& window : windows) ticks += window.length;
    return int(ticks) * kJoints + (options_.leg_mass_kg ? robot::kLegCount : 0);
  }
  int leg_of_row(const std::vector<Window>& windows, int row) const {
    const int angle_rows = rows(windows) - (options_.leg_mass_kg ? robot::kLegCount : 0);
    if (row >= angle_rows) return row - angle_rows;
    return (row % kJoints) / robot::kJointsPerLeg;
  }

  // The residuals at `z` with commands applied `latency` ticks late (divided by kFitScaleRad;
  // the weighed masses' by their uncertainty), computed on `simulator`.
  void residuals(const Eigen::VectorXd& z, int latency, const std::vector<Window>& windows,
                 StandSimulator& simulator, Eigen::VectorXd& out) const {
    out.resize(rows(windows));
    const BuiltRobot robot = robot_at(z);
    std::size_t loaded_for = recordings_.size();  // the recording the simulator's robot is for
    std::vector<JointArray> commands, angles;
    Eigen::Index row = 0;
    for (const Window& window : windows) {
      const StandRecording& recording = recordings_[window.recording];
      if (loaded_for != window.recording) {
        BuiltRobot loaded = robot;
        loaded.foot_load_kg = recording.foot_load_kg;
        simulator.set_robot(loaded);
        loaded_for = window.recording;
      }
      const StandLog& recorded = recording.log;
      roll_out(recorded, window, latency, simulator, commands, angles);
      for (std::size_t step = 0; step < window.length; ++step) {
        const JointArray& logged = recorded.ticks[window.start + step + 1].angle_rad;
        for (int joint = 0; joint < kJoints; ++joint) {
          out[row++] = (angles[step][std::size_t(joint)] - logged[std::size_t(joint)]) / kFitScaleRad;
        }
      }
    }
    if (options_.leg_mass_kg) {
      for (int leg = 0; leg < robot::kLegCount; ++leg) {
        double mass_kg = 0;
        for (std::size_t index = 0; index < parameters_.size(); ++index) {
          const Parameter& parameter = parameters_[index];
          if (parameter.quantity != Quantity::mass || parameter.leg != leg) continue;
          mass_kg += link_mass_kg_[index] *
                     (parameter.mean() + parameter.sigma() * z[Eigen::Index(index)]);
        }
        out[row++] = (mass_kg - (*options_.leg_mass_kg)[std::size_t(leg)]) /
                     options_.leg_mass_uncertainty_kg;
      }
    }
  }

  Eigen::VectorXd residuals(const Eigen::VectorXd& z, int latency,
                            const std::vector<Window>& windows) const {
    Eigen::VectorXd out;
    residuals(z, latency, windows, *simulators_.front(), out);
    return out;
  }

  // Forward-difference Jacobian of residuals() at `z` (whose residuals are `at`) with the
  // normalized `steps`: one rollout per group of a left and a right parameter of the same kind,
  // spread over the threads.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& z, int latency, const std::vector<Window>& windows,
                           const Eigen::VectorXd& at, const Eigen::VectorXd& steps) const {
    // Groups: a left parameter and the right one of the same quantity and place in the leg.
    std::vector<std::vector<std::size_t>> groups;
    std::vector<bool> grouped(parameters_.size(), false);
    for (std::size_t index = 0; index < parameters_.size(); ++index) {
      if (grouped[index]) continue;
      grouped[index] = true;
      std::vector<std::size_t> group{index};
      for (std::size_t other = index + 1; other < parameters_.size(); ++other) {
        if (grouped[other] || parameters_[other].leg == parameters_[index].leg ||
            parameters_[other].quantity != parameters_[index].quantity ||
            parameters_[other].slot != parameters_[index].slot) {
          continue;
        }
        grouped[other] = true;
        group.push_back(other);
        break;
      }
      groups.push_back(group);
    }
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(at.size(), Eigen::Index(parameters_.size()));
    std::vector<int> row_leg(std::size_t(at.size()));
    for (int row = 0; row < int(at.size()); ++row) row_leg[std::size_t(row)] = leg_of_row(windows, row);
    std::atomic<std::size_t> next{0};
    auto work = [&](StandSimulator& simulator) {
      Eigen::VectorXd perturbed;
      for (std::size_t group = next++; group < groups.size(); group = next++) {
        Eigen::VectorXd moved = z;
        for (const std::size_t index : groups[group]) {
          // Step inward at the upper bound, so the rollout stays within the prior.
          const double size = steps[Eigen::Index(index)];
          const double step = z[Eigen::Index(index)] + size > kSqrt3 ? -size : size;
          moved[Eigen::Index(index)] += step;
        }
        residuals(moved, latency, windows, simulator, perturbed);
        for (const std::size_t index : groups[group]) {
          const double step = moved[Eigen::Index(index)] - z[Eigen::Index(index)];
          const int leg = parameters_[index].leg;
          for (Eigen::Index row = 0; row < at.size(); ++row) {
            if (row_leg[std::size_t(row)] != leg) continue;
            jacobian(row, Eigen::Index(index)) = (perturbed[row] - at[row]) / step;
          }
        }
      }
    };
    std::vector<std::thread> workers;
    for (std::size_t thread = 1; thread < simulators_.size(); ++thread) {
      workers.emplace_back(work, std::ref(*simulators_[thread]));
    }
    work(*simulators_.front());
    for (std::thread& worker : workers) worker.join();
    return jacobian;
  }

 private:
  const std::vector<StandRecording>& recordings_;
  std::vector<Parameter> parameters_;
  const IdentifyOptions& options_;
  BuiltRobot base_;
  std::vector<std::unique_ptr<StandSimulator>> simulators_;
  std::vector<double> link_mass_kg_;
};

double cost_of(const Eigen::VectorXd& residuals, const Eigen::VectorXd& z) {
  return 0.5 * (residuals.squaredNorm() + z.squaredNorm());
}

struct FitState {
  Eigen::VectorXd z;
  Eigen::VectorXd steps;  // each parameter's finite-difference step (normalized)
  Eigen::VectorXd residuals;
  double cost = 0;
  double damping = 1e-3;  // Levenberg-Marquardt's lambda
  bool converged = false;
  int iterations = 0;
  int flat_iterations = 0;  // accepted steps in a row that lowered the cost by next to nothing
};

// The cost's unit of noise at `residuals` (angle rows, then `mass_rows` weighed-mass rows):
// the angle residuals' mean square, times the number of residuals that make one independent
// sample (from their lag-one correlation in time, each joint's residual `kJoints` rows apart).
double residual_noise(const Eigen::VectorXd& residuals, Eigen::Index mass_rows) {
  const Eigen::Index rows = residuals.size() - mass_rows;
  if (rows <= kJoints) return 1.0;
  const double mean_square = residuals.head(rows).squaredNorm() / double(rows);
  double lag = 0;
  for (Eigen::Index row = kJoints; row < rows; ++row) lag += residuals[row] * residuals[row - kJoints];
  const double correlation =
      std::clamp(lag / std::max(residuals.head(rows).squaredNorm(), 1e-300), 0.0, 0.99);
  return mean_square * (1.0 + correlation) / (1.0 - correlation);
}

// Every `stride`-th of `windows`: the Jacobian's sample (its rows stand for `stride` times as
// many residuals).
std::vector<Window> every(const std::vector<Window>& windows, std::size_t stride) {
  std::vector<Window> sample;
  for (std::size_t index = 0; index < windows.size(); index += stride) {
    sample.push_back(windows[index]);
  }
  return sample;
}

// Bounded Levenberg-Marquardt iterations on the prior-regularized cost, from `state` (its
// residuals over `windows`). The steps come from the Jacobian on every `stride`-th window,
// weighed as all of them; the cost that accepts a step is over every window.
void fit(const Problem& problem, int latency, const std::vector<Window>& windows,
         std::size_t stride, int iterations, FitState& state, const IdentifyOptions& options,
         const std::string& stage) {
  const Eigen::Index count = Eigen::Index(problem.size());
  const std::vector<Window> sample = every(windows, stride);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const Eigen::VectorXd sample_residuals =
        stride == 1 ? state.residuals : problem.residuals(state.z, latency, sample);
    if (state.steps.size() != count) state.steps = Eigen::VectorXd::Constant(count, kStepZ);
    Eigen::MatrixXd jacobian =
        problem.jacobian(state.z, latency, sample, sample_residuals, state.steps);
    Eigen::VectorXd weighted = sample_residuals;
    // The sample's angle rows stand for `stride` times as many; the weighed masses' for once.
    const Eigen::Index angle_rows = jacobian.rows() - problem.mass_rows();
    jacobian.topRows(angle_rows) *= std::sqrt(double(stride));
    weighted.head(angle_rows) *= std::sqrt(double(stride));
    const Eigen::MatrixXd normal =
        jacobian.transpose() * jacobian + Eigen::MatrixXd::Identity(count, count);
    const Eigen::VectorXd gradient = jacobian.transpose() * weighted + state.z;
    // Each parameter's posterior sigma at this point (the residuals' noise, their correlation in
    // time discounted, through the normal equations): a step far smaller than it changes
    // nothing the data can tell.
    const double noise = residual_noise(state.residuals, problem.mass_rows());
    const Eigen::VectorXd sigma =
        (noise * normal.ldlt().solve(Eigen::MatrixXd::Identity(count, count)).diagonal())
            .cwiseMax(0.0)
            .cwiseSqrt();
    state.steps = (kStepPerSigma * sigma).cwiseMax(kLeastStepZ).cwiseMin(kStepZ);
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += state.damping * normal.diagonal();
      // Bounds as an active set: a parameter at its prior's edge that the step would push out
      // is held there, and the step solved again for the others (clamping the whole step would
      // bend it away from the Gauss-Newton direction the others need).
      std::vector<bool> held(std::size_t(count), false);
      Eigen::VectorXd step;
      for (int pass = 0; pass < 4; ++pass) {
        Eigen::MatrixXd system = damped;
        Eigen::VectorXd right = -gradient;
        for (Eigen::Index index = 0; index < count; ++index) {
          if (!held[std::size_t(index)]) continue;
          system.row(index).setZero();
          system.col(index).setZero();
          system(index, index) = 1.0;
          right[index] = 0.0;
        }
        step = system.ldlt().solve(right);
        bool changed = false;
        for (Eigen::Index index = 0; index < count; ++index) {
          const double next = state.z[index] + step[index];
          if (!held[std::size_t(index)] && (next > kSqrt3 || next < -kSqrt3) &&
              std::abs(state.z[index]) >= kSqrt3 - 1e-9) {
            held[std::size_t(index)] = true;
            changed = true;
          }
        }
        if (!changed) break;
      }
      Eigen::VectorXd candidate = (state.z + step).cwiseMax(-kSqrt3).cwiseMin(kSqrt3);
      const Eigen::VectorXd residuals = problem.residuals(candidate, latency, windows);
      const double cost = cost_of(residuals, candidate);
      if (cost < state.cost) {
        const double decrease = state.cost - cost;
        const double moved = ((candidate - state.z).cwiseAbs().array() /
                              sigma.array().max(1e-12)).maxCoeff();
        state.z = candidate;
        state.residuals = residuals;
        state.cost = cost;
        state.damping = std::max(state.damping / 10.0, 1e-9);
        accepted = true;
        // Converged when no estimate moved by a fifth of its posterior sigma, or when three
        // steps in a row lowered the cost by less than 1e-4 of it (what is left is below what
        // finite-difference steps can resolve).
        state.flat_iterations = decrease < 1e-4 * (state.cost + decrease) ? state.flat_iterations + 1 : 0;
        if (moved < 0.2 || state.flat_iterations >= 3) state.converged = true;
      } else {
        state.damping *= 10.0;
      }
    }
    ++state.iterations;
    if (options.progress) options.progress(stage, state.iterations, state.cost);
    if (!accepted || state.converged) {
      // No step lowers the cost: a minimum within the bounds.
      state.converged = true;
      return;
    }
  }
}

// Rollouts over the check windows on `robot` with `latency`: the predicted angles, tick by tick.
std::vector<JointArray> predict(const StandLog& log, const std::vector<Window>& windows,
                                StandSimulator& simulator, const BuiltRobot& robot, int latency) {
  simulator.set_robot(robot);
  std::vector<JointArray> predicted, commands, angles;
  for (const Window& window : windows) {
    roll_out(log, window, latency, simulator, commands, angles);
    predicted.insert(predicted.end(), angles.begin(), angles.end());
  }
  return predicted;
}

void rms_of(const std::vector<JointArray>& predicted, const std::vector<JointArray>& logged,
            double& total, JointArray& per_joint) {
  per_joint = {};
  double sum = 0;
  for (std::size_t tick = 0; tick < logged.size(); ++tick) {
    for (std::size_t joint = 0; joint < std::size_t(kJoints); ++joint) {
      const double error = predicted[tick][joint] - logged[tick][joint];
      per_joint[joint] += error * error;
      sum += error * error;
    }
  }
  const double count = double(std::max<std::size_t>(logged.size(), 1));
  for (double& value : per_joint) value = std::sqrt(value / count);
  total = std::sqrt(sum / (count * kJoints));
}

}  // namespace

JointArray lumped_joint_stiffness(const body::BodyDesign<double>& design_body,
                                  const BuiltRobot& built, const JointArray& posture_rad) {
  const LegBodies legs = built_leg_bodies(design_body, built);
  constexpr double step_rad = 1e-5;
  JointArray stiffness{};
  for (int joint = 0; joint < kJoints; ++joint) {
    const int leg = joint / robot::kJointsPerLeg;
    const std::size_t in_leg = std::size_t(joint % robot::kJointsPerLeg);
    body::JointVector<double> angles = body::leg_joints(posture_rad, leg);
    angles[in_leg] += step_rad;
    const double above = body::passive_joint_torque_nm(legs[std::size_t(leg)], angles)[in_leg];
    angles[in_leg] -= 2 * step_rad;
    const double below = body::passive_joint_torque_nm(legs[std::size_t(leg)], angles)[in_leg];
    stiffness[std::size_t(joint)] = -(above - below) / (2 * step_rad);
  }
  return stiffness;
}

Identification identify_robot(const std::vector<StandRecording>& recordings,
                              const calibration::CalibrationPlan& plan, const Design& design,
                              const RobotModel& stand, const RunConfig& config,
                              const RobotVariations& prior, const IdentifyOptions& options) {
  if (!design.body) throw InputError("ep identify needs an embodied design (its springs)");
  if (recordings.empty()) throw InputError("ep identify needs a stand recording");
  for (const StandRecording& recording : recordings) {
    if (recording.log.ticks.size() != plan.total_ticks()) {
      throw InputError("a recording holds " + std::to_string(recording.log.ticks.size()) +
                       " ticks but the plan " + std::to_string(plan.total_ticks()));
    }
    const PlanReplay replay =
        replay_plan(recording.log, plan, config.actuator, motor::ActuatorRanges{});
    if (replay.first_mismatch_tick < 0) continue;
    throw InputError(
        "the recording was not made with this plan: at tick " +
        std::to_string(replay.first_mismatch_tick) + " the firmware commanded " +
        std::to_string(replay.logged_nm) + " N m to " +
        std::string(robot::kActuatedJointNames[std::size_t(replay.joint)]) + ", the plan " +
        std::to_string(replay.replayed_nm) + " N m from the same state");
  }
  const StandLog& log = recordings.front().log;
  const int threads =
      options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  Problem problem(recordings, design, stand, config, prior,
                  stand_parameters(stand, prior, *design.body), options, threads);
  if (problem.size() == 0) {
    throw InputError("the prior variations fix every quantity the stand can see: nothing to "
                     "identify");
  }
  const double period_s = config.episode.control_period_s;
  const std::size_t window_ticks = std::size_t(std::max(1L, std::lround(options.window_s / period_s)));
  std::vector<Window> fit_windows;
  for (std::size_t recording = 0; recording < recordings.size(); ++recording) {
    const std::vector<Window> windows = windows_of(plan, calibration::SegmentUse::fit, window_ticks,
                                                   log.ticks.size(), recording);
    fit_windows.insert(fit_windows.end(), windows.begin(), windows.end());
  }
  if (fit_windows.empty()) throw InputError("the plan has no fit segment long enough to fit on");
  // The latency stage fits on every third window of the first recording: enough to tell the
  // latencies apart.
  std::vector<Window> latency_windows;
  for (std::size_t index = 0; index < fit_windows.size(); index += 3) {
    if (fit_windows[index].recording == 0) latency_windows.push_back(fit_windows[index]);
  }

  Identification result;
  const int lowest = int(prior.latency_periods.min), highest = int(prior.latency_periods.max);
  FitState best;
  int best_latency = lowest;
  for (int latency = lowest; latency <= highest; ++latency) {
    FitState state;
    state.z = Eigen::VectorXd::Zero(Eigen::Index(problem.size()));
    state.residuals = problem.residuals(state.z, latency, latency_windows);
    state.cost = cost_of(state.residuals, state.z);
    if (lowest != highest) {
      fit(problem, latency, latency_windows, 1, options.latency_iterations, state, options,
          "latency " + std::to_string(latency));
    }
    result.latency_costs.push_back(state.cost);
    if (latency == lowest || state.cost < best.cost) {
      best = state;
      best_latency = latency;
    }
  }
  result.latency_periods = best_latency;

  // The full fit from the chosen latency's estimate.
  FitState state;
  state.z = best.z;
  state.steps = best.steps;
  state.residuals = problem.residuals(state.z, best_latency, fit_windows);
  state.cost = cost_of(state.residuals, state.z);
  fit(problem, best_latency, fit_windows, kJacobianStride, options.max_iterations, state, options,
      "fit");
  result.converged = state.converged;
  result.iterations = state.iterations;

  // Uncertainty: the residuals' own scale and their correlation in time.
  const Eigen::Index mass_rows = problem.mass_rows();
  const Eigen::Index angle_rows = state.residuals.size() - mass_rows;
  result.fit_rms_rad =
      kFitScaleRad * std::sqrt(state.residuals.head(angle_rows).squaredNorm() /
                               double(std::max<Eigen::Index>(angle_rows, 1)));
  const std::vector<Window> sample = every(fit_windows, kJacobianStride);
  const Eigen::VectorXd sample_residuals = problem.residuals(state.z, best_latency, sample);
  const Eigen::MatrixXd jacobian =
      problem.jacobian(state.z, best_latency, sample, sample_residuals, state.steps);
  const Eigen::Index sample_rows = jacobian.rows() - mass_rows;
  const Eigen::Index count = Eigen::Index(problem.size());
  Eigen::MatrixXd information = Eigen::MatrixXd::Identity(count, count);
  // The sample's rows stand for kJacobianStride times as many, each worth one over the noise
  // (the residuals' mean square with their correlation in time discounted, as the fit weighs it).
  const double noise = residual_noise(state.residuals, mass_rows);
  const double angle_weight =
      double(kJacobianStride) / std::max(noise, 1e-12 / (kFitScaleRad * kFitScaleRad));
  information += angle_weight * jacobian.topRows(sample_rows).transpose() * jacobian.topRows(sample_rows);
  if (mass_rows > 0) {
    information += jacobian.bottomRows(mass_rows).transpose() * jacobian.bottomRows(mass_rows);
  }
  const Eigen::MatrixXd covariance = information.ldlt().solve(Eigen::MatrixXd::Identity(count, count));

  result.robot = problem.robot_at(state.z);
  result.robot.latency_periods = best_latency;
  result.robot.quantize_sensing = prior.quantize_sensing;
  result.variations = prior;
  RobotVariations& identified = result.variations;
  MeasuredMuscles muscles{};
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t row = 0; row < std::size_t(body::kMusclesPerLeg); ++row) {
      MeasuredMuscle& muscle = muscles[leg][row];
      if (prior.measured_muscles) {
        muscle = (*prior.measured_muscles)[leg][row];
      } else {
        const auto middle = [](const ValueSpan& span) { return 0.5 * (span.min + span.max); };
        const auto half = [](const ValueSpan& span) { return 0.5 * (span.max - span.min); };
        muscle.spring_rate_percent = middle(prior.spring_rate_percent);
        muscle.spring_rate_spread_percent = half(prior.spring_rate_percent);
        muscle.natural_length_mm = middle(prior.natural_length_mm);
        muscle.natural_length_spread_mm = half(prior.natural_length_mm);
        // Pulleys as specified, but where the fit places a two-joint muscle's second one.
        muscle.pulley_radius_mm.fill(0.0);
      }
    }
  }
  for (std::size_t index = 0; index < problem.size(); ++index) {
    const Parameter& parameter = problem.parameters()[index];
    const double z = state.z[Eigen::Index(index)];
    const double sigma_z = std::sqrt(std::max(covariance(Eigen::Index(index), Eigen::Index(index)), 0.0));
    QuantityEstimate estimate;
    estimate.name = parameter.name;
    estimate.unit = parameter.unit;
    estimate.prior = parameter.prior;
    estimate.estimate = parameter.mean() + parameter.sigma() * z;
    estimate.uncertainty = parameter.sigma() * sigma_z;
    const bool at_edge = std::abs(z) >= kSqrt3 - kEdgeZ;
    if (!state.converged) {
      estimate.why = "the fit did not converge in " + std::to_string(options.max_iterations) +
                     " iterations";
    } else if (at_edge) {
      estimate.why = "the estimate sits at its prior's edge: the robot may lie outside the "
                     "prior range";
    } else if (sigma_z > kIdentifiedFraction) {
      estimate.why = "the stand's motion barely constrains it (posterior sigma " +
                     std::to_string(int(std::lround(100 * sigma_z))) + "% of the prior's)";
    }
    estimate.identified = estimate.why.empty();
    const ValueSpan range =
        estimate.identified
            ? ValueSpan{std::max(parameter.prior.min,
                                 estimate.estimate - options.range_sigmas * estimate.uncertainty),
                        std::min(parameter.prior.max,
                                 estimate.estimate + options.range_sigmas * estimate.uncertainty)}
            : parameter.prior;
    const std::size_t slot = std::size_t(parameter.index);
    switch (parameter.quantity) {
      case Quantity::damping: identified.joint_ranges[slot].damping_scale = range; break;
      case Quantity::coulomb: identified.joint_ranges[slot].coulomb_friction_nm = range; break;
      case Quantity::armature: identified.joint_ranges[slot].armature_scale = range; break;
      case Quantity::torque: identified.joint_ranges[slot].torque_scale = range; break;
      case Quantity::mass: {
        const char* body = mj_id2name(&stand.model(), mjOBJ_BODY, parameter.index);
        identified.link_mass_scale_of_body[body] = range;
        break;
      }
      case Quantity::spring_rate: {
        MeasuredMuscle& muscle = muscles[std::size_t(parameter.leg)][slot];
        muscle.spring_rate_percent = 0.5 * (range.min + range.max);
        muscle.spring_rate_spread_percent = 0.5 * (range.max - range.min);
        break;
      }
      case Quantity::natural_length: {
        MeasuredMuscle& muscle = muscles[std::size_t(parameter.leg)][slot];
        muscle.natural_length_mm = 0.5 * (range.min + range.max);
        muscle.natural_length_spread_mm = 0.5 * (range.max - range.min);
        break;
      }
      case Quantity::pulley_radius:
        // A measured pulley is exact: the estimate.
        muscles[std::size_t(parameter.leg)][slot].pulley_radius_mm[std::size_t(parameter.joint)] =
            estimate.identified ? estimate.estimate : 0.0;
        break;
    }
    result.quantities.push_back(estimate);
  }
  identified.measured_muscles = muscles;
  // The springs as the joints feel them: each joint's lumped stiffness about the plan's centre,
  // its uncertainty through the covariance (a numerical gradient in the normalized parameters).
  JointArray centre{};
  for (int joint = 0; joint < kJoints; ++joint) {
    centre[std::size_t(joint)] = double(plan.centre_rad[std::size_t(joint)]);
  }
  const JointArray stiffness = lumped_joint_stiffness(*design.body, result.robot, centre);
  Eigen::MatrixXd gradient(kJoints, count);
  for (Eigen::Index index = 0; index < count; ++index) {
    Eigen::VectorXd moved = state.z;
    moved[index] += 1e-4;
    const JointArray at = lumped_joint_stiffness(*design.body, problem.robot_at(moved), centre);
    for (int joint = 0; joint < kJoints; ++joint) {
      gradient(joint, index) = (at[std::size_t(joint)] - stiffness[std::size_t(joint)]) / 1e-4;
    }
  }
  const Eigen::MatrixXd stiffness_covariance = gradient * covariance * gradient.transpose();
  for (int joint = 0; joint < kJoints; ++joint) {
    QuantityEstimate lumped;
    lumped.name = "joints." + std::string(robot::kActuatedJointNames[std::size_t(joint)]) +
                  ".stiffness_nm_per_rad";
    lumped.unit = "N m/rad";
    lumped.estimate = stiffness[std::size_t(joint)];
    lumped.uncertainty = std::sqrt(std::max(stiffness_covariance(joint, joint), 0.0));
    lumped.identified = state.converged;
    if (!state.converged) lumped.why = "the fit did not converge";
    result.lumped_stiffness.push_back(lumped);
  }
  identified.spring_rate_percent = identified.natural_length_mm = identified.pulley_radius_mm =
      ValueSpan{0.0, 0.0};
  // The latency: identified when the next best candidate fits clearly worse.
  QuantityEstimate latency;
  latency.name = "motors.latency_periods";
  latency.unit = "periods";
  latency.prior = prior.latency_periods;
  latency.estimate = best_latency;
  double runner_up = 0;
  for (std::size_t index = 0; index < result.latency_costs.size(); ++index) {
    if (int(index) + lowest == best_latency) continue;
    runner_up = runner_up == 0 ? result.latency_costs[index]
                               : std::min(runner_up, result.latency_costs[index]);
  }
  if (lowest == highest) {
    latency.why = "fixed by the prior";
  } else if (!(runner_up > 1.5 * result.latency_costs[std::size_t(best_latency - lowest)])) {
    latency.why = "the candidates fit about equally well";
  }
  latency.identified = latency.why.empty() || lowest == highest;
  if (latency.identified) {
    identified.latency_periods = ValueSpan{double(best_latency), double(best_latency)};
  }
  result.quantities.push_back(latency);
  for (const char* unseen : {"ground.friction", "mass.torso_payload_kg", "mass.links.torso",
                             "mass.links.wheel_l", "mass.links.wheel_r",
                             "sensing.velocity_noise_rad_s"}) {
    QuantityEstimate estimate;
    estimate.name = unseen;
    estimate.why = "the stand cannot see it (the torso clamped, the feet off the ground): the "
                   "prior range is kept";
    result.quantities.push_back(estimate);
  }
  std::string references;
  for (std::size_t index = 1; index < recordings.size(); ++index) {
    references += (references.empty() ? "" : "; ") + std::string("a recording with ") +
                  fixed_text(recordings[index].foot_load_kg, 3) + " kg hung at each foot";
  }
  if (options.leg_mass_kg) {
    references += (references.empty() ? "" : "; ") + std::string("each leg's weighed mass (") +
                  fixed_text((*options.leg_mass_kg)[0], 3) + " and " +
                  fixed_text((*options.leg_mass_kg)[1], 3) + " kg)";
  }
  result.scale_reference =
      references.empty()
          ? "none given: the prior ranges of the link masses and motor torques fix the absolute "
            "scale as far as they go (record the plan again with a known mass hung at each foot "
            "and give --loaded, or weigh each leg and give --leg-mass-kg)"
          : references;

  // The check segments, which the fit did not use: the identified robot against the model.
  const std::size_t check_ticks =
      std::size_t(std::max(1L, std::lround(options.check_window_s / period_s)));
  const std::vector<Window> check_windows =
      windows_of(plan, calibration::SegmentUse::check, check_ticks, log.ticks.size());
  if (!check_windows.empty()) {
    StandSimulator simulator(stand, config, *design.body);
    CheckPrediction& check = result.check;
    const std::size_t first = check_windows.front().start;
    for (const Window& window : check_windows) {
      for (std::size_t step = 0; step < window.length; ++step) {
        const std::size_t tick = window.start + step + 1;
        check.time_s.push_back(double(tick - first) * period_s);
        check.logged_rad.push_back(log.ticks[tick].angle_rad);
      }
    }
    BuiltRobot nominal = nominal_robot(stand);
    nominal.max_pulley_radius_mm = prior.max_pulley_radius_mm;
    check.nominal_rad = predict(log, check_windows, simulator, nominal, 0);
    check.identified_rad = predict(log, check_windows, simulator, result.robot, best_latency);
    rms_of(check.nominal_rad, check.logged_rad, check.nominal_rms_rad,
           check.nominal_rms_per_joint_rad);
    rms_of(check.identified_rad, check.logged_rad, check.identified_rms_rad,
           check.identified_rms_per_joint_rad);
  }
  return result;
}

}  // namespace ep::identify
