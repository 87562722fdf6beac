// How a built robot may differ from the model (a variations file, TOML): each quantity's range,
// from which host/sim/built_robot.h draws one robot per episode. A range [min, max] with
// min == max fixes the quantity; the nominal robot is every quantity at the model's own value.
//
//   format = "ep-variations"
//   version = 1
//   [ground]  friction = [0.5, 1.25]               sliding friction of every contact [-]
//   [mass]    link_scale = [0.8, 1.2]              each link's mass and inertia, independently [x]
//             torso_payload_kg = [0.0, 1.0]        added at the torso's centre of mass [kg]
//   [joints]  damping_scale = [0.5, 2.0]           each leg joint's damping [x]
//             coulomb_friction_nm = [0.0, 0.1]     each leg joint's dry friction [N m]
//             armature_scale = [0.8, 1.25]         each leg joint's rotor inertia [x]
//   [motors]  torque_scale = [0.8, 1.2]            each motor's torque per commanded torque [x]
//             latency_periods = [0, 2]             commands applied this many periods late [-]
//   [sensing] quantize = true                      16-bit position, 12-bit velocity (MIT)
//             velocity_noise_rad_s = [0.0, 0.05]   standard deviation of each velocity reading
//   [muscles] max_pulley_radius_mm = 30            the spec's largest pulley: fixes the scale a
//             spring_rate_percent = [-10, 10]      each built spring's kappa', independently
//             natural_length_mm = [-1, 1]          each built spring's natural length
//             pulley_radius_mm = [-0.2, 0.2]       each built pulley's radius
//             measured = [ {muscle = "hip_extensor_l", spring_rate_percent = 3.1,
//                           natural_length_mm = -0.4, pulley_radius_mm = [0.05, 0, 0]}, ... ]
//                                                  one built robot's muscles as measured (ep
//                                                  retune) or identified (ep identify): all 20,
//                                                  each off the spec in the same built units; a
//                                                  spring's rate or natural length may be a
//                                                  range [min, max] (each robot draws it) in
//                                                  place of a number; in place of the three
//                                                  ranges above, which must then be absent
//
// One joint's, motor's or link's own range, in place of the common one (ep identify writes
// them; joints and motors by their names hip_l knee_l ankle_l hip_r knee_r ankle_r, links by the
// model's body names):
//   [joints.hip_l]   damping_scale = [1.21, 1.25]  and coulomb_friction_nm, armature_scale
//   [motors.hip_l]   torque_scale = [0.86, 0.87]
//   [mass.links]     thigh_l = [0.93, 0.95]        that body's link_scale
//
// Every key is optional (missing: the nominal value). The muscles' ranges are in built units,
// the exported spec's, and mapped back through a (host/sim/built_robot.h).
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "host/config/pulley_limits.h"
#include "shared/body/leg_topology.h"
#include "shared/robot/robot_layout.h"

namespace ep {

// One built muscle as measured, off the spec in built units: its spring's rate [%], its natural
// length [mm] and its pulleys' radii [mm] at hip, knee and ankle (0 where it has none). The
// spreads, when not 0, make the rate and the length ranges about these values (an
// identification's uncertainty): each robot draws them uniformly within value +- spread.
struct MeasuredMuscle {
  double spring_rate_percent = 0;
  double natural_length_mm = 0;
  std::array<double, body::kJointsPerLeg> pulley_radius_mm{};
  double spring_rate_spread_percent = 0;
  double natural_length_spread_mm = 0;
};

// Per leg (left, right) and muscle row.
using MeasuredMuscles =
    std::array<std::array<MeasuredMuscle, body::kMusclesPerLeg>, robot::kLegCount>;

// [min, max] of one quantity.
struct ValueSpan {
  double min = 0;
  double max = 0;
  bool fixed() const { return min == max; }
  bool operator==(const ValueSpan&) const = default;
};

// One joint's own ranges (joints and motors sections), where given in place of the common ones.
struct JointRanges {
  std::optional<ValueSpan> damping_scale;
  std::optional<ValueSpan> coulomb_friction_nm;
  std::optional<ValueSpan> armature_scale;
  std::optional<ValueSpan> torque_scale;
};

struct RobotVariations {
  ValueSpan ground_friction{1.0, 1.0};
  ValueSpan link_mass_scale{1.0, 1.0};
  ValueSpan torso_payload_kg{0.0, 0.0};
  ValueSpan joint_damping_scale{1.0, 1.0};
  ValueSpan joint_coulomb_friction_nm{0.0, 0.0};
  ValueSpan rotor_armature_scale{1.0, 1.0};
  ValueSpan motor_torque_scale{1.0, 1.0};
  ValueSpan latency_periods{0.0, 0.0};  // whole periods, each equally likely
  bool quantize_sensing = false;
  ValueSpan velocity_noise_rad_s{0.0, 0.0};
  double max_pulley_radius_mm = 1e3 * kDefaultMaxPulleyRadiusM;
  ValueSpan spring_rate_percent{0.0, 0.0};
  ValueSpan natural_length_mm{0.0, 0.0};
  ValueSpan pulley_radius_mm{0.0, 0.0};
  // One robot's muscles as measured: every drawn robot has exactly these.
  std::optional<MeasuredMuscles> measured_muscles;
  // Per joint (actuated order), and per link by body name: in place of the common ranges.
  std::array<JointRanges, robot::kActuatedJointCount> joint_ranges{};
  std::map<std::string, ValueSpan, std::less<>> link_mass_scale_of_body;

  // The range each joint's quantity is drawn from: its own, else the common one.
  ValueSpan joint_damping_scale_of(std::size_t joint) const {
    return joint_ranges[joint].damping_scale.value_or(joint_damping_scale);
  }
  ValueSpan joint_coulomb_friction_nm_of(std::size_t joint) const {
    return joint_ranges[joint].coulomb_friction_nm.value_or(joint_coulomb_friction_nm);
  }
  ValueSpan rotor_armature_scale_of(std::size_t joint) const {
    return joint_ranges[joint].armature_scale.value_or(rotor_armature_scale);
  }
  ValueSpan motor_torque_scale_of(std::size_t joint) const {
    return joint_ranges[joint].torque_scale.value_or(motor_torque_scale);
  }
  ValueSpan link_mass_scale_of(std::string_view body) const {
    const auto found = link_mass_scale_of_body.find(body);
    return found == link_mass_scale_of_body.end() ? link_mass_scale : found->second;
  }
};

// The largest latency a variations file may ask for [control periods].
inline constexpr int kMaxLatencyPeriods = 8;

// Throws InputError naming the file and the key: unknown keys, a range with min > max, values
// outside physical sense (negative friction, mass or damping, a spring rate below -100%).
RobotVariations read_variations_file(const std::filesystem::path& path);

// The same checks on a variations file already read into JSON (the TOML's tables as objects):
// how a training run's checkpoint keeps the variations it was started with. `where` names the
// file in error messages.
RobotVariations read_variations_document(const nlohmann::json& document, std::string_view where);

// The variations as a file that read_variations_file reads back to the same values (every key
// written; muscle names as the model's tendons, "<name>_l" / "<name>_r").
std::string variations_toml(const RobotVariations& variations);

}  // namespace ep
