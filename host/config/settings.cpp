#include "host/config/settings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "shared/motor/actuator_description.h"

namespace ep {
namespace {

struct RealField {
  double& (*access)(RunConfig&);
  double default_value;
  double min;
  double max;
};
struct IntegerField {
  int& (*access)(RunConfig&);
  int default_value;
  int min;
  int max;
};
struct JointRealField {
  JointArray& (*access)(RunConfig&);
  JointArray default_value;
  double min;
  double max;
};
struct ChoiceField {
  int (*get)(const RunConfig&);
  void (*set)(RunConfig&, int);
  std::span<const std::string_view> choices;
  int default_index;
};
// A word or a file path; `keywords` are the words with a meaning of their own (the reader of
// the setting gives them theirs), anything else names a file.
struct TextField {
  std::string& (*access)(RunConfig&);
  std::string_view default_value;
  std::span<const std::string_view> keywords;
};
struct IntegerListField {
  std::vector<int>& (*access)(RunConfig&);
  std::array<int, 2> default_value;  // the first default_count entries
  int default_count;
  int min;
  int max;
  int max_count;
};

constexpr std::array<std::string_view, 2> kMuscleChoices = {"physical", "emulated"};
constexpr std::array<std::string_view, 2> kControllerChoices = {"embodied", "conventional"};
constexpr std::array<std::string_view, 2> kCovarianceChoices = {"full", "diagonal"};
constexpr std::array<std::string_view, 2> kConstraintChoices = {"soft", "hard"};
constexpr std::array<std::string_view, 2> kVariationsKeywords = {"default", "none"};
constexpr std::array<std::string_view, 1> kStartKeywords = {"none"};
constexpr std::array<std::string_view, 2> kBodyChoices = {"trained", "fixed"};

struct SettingSpec {
  std::string_view key;
  std::string_view unit;
  std::string_view description;
  std::variant<RealField, IntegerField, JointRealField, ChoiceField, IntegerListField, TextField>
      field;
};

constexpr JointArray all_joints(double value) { return {value, value, value, value, value, value}; }

// A per-joint setting "actuator.KEY" from the actuator's declaration.
template <const motor::ActuatorParameter& parameter>
SettingSpec actuator_setting(JointArray& (*access)(RunConfig&)) {
  static const std::string key = "actuator." + std::string(parameter.key);
  return {key, parameter.unit, parameter.description,
          JointRealField{access, all_joints(parameter.default_value), parameter.min,
                         parameter.max}};
}

// The table. Defaults and their reasons live here and nowhere else (the actuator's: in
// shared/motor/actuator_description.h).
const std::array<SettingSpec, 47> kSettings = {{
    {"episode.control_period_s", "s",
     "Control period: the controller runs and a command is sent once per period (paper: 5 ms).",
     RealField{[](RunConfig& c) -> double& { return c.episode.control_period_s; }, 0.005, 1e-4,
               0.1}},
    {"episode.physics_step_s", "s",
     "MuJoCo time step; must divide the control period. At most 2.5 ms by default: coarser "
     "steps let the optimizer exploit the integrator (docs/design.md 7.1).",
     RealField{[](RunConfig& c) -> double& { return c.episode.physics_step_s; }, 0.0025, 1e-5,
               0.01}},
    {"episode.control_steps", "",
     "Episode length T in control steps (paper: 5000, i.e. 25 s at 5 ms).",
     IntegerField{[](RunConfig& c) -> int& { return c.episode.control_steps; }, 5000, 1,
                  10'000'000}},
    {"episode.initial_angle_min_rad", "rad",
     "Lower end of the uniform range each joint's initial angle is drawn from (seeded).",
     JointRealField{[](RunConfig& c) -> JointArray& { return c.episode.initial_angle_min_rad; },
                    all_joints(-0.2), -3.2, 3.2}},
    {"episode.initial_angle_max_rad", "rad",
     "Upper end of the uniform range each joint's initial angle is drawn from (seeded).",
     JointRealField{[](RunConfig& c) -> JointArray& { return c.episode.initial_angle_max_rad; },
                    all_joints(0.2), -3.2, 3.2}},
    {"episode.fall_torso_height_m", "m",
     "The robot has fallen when the torso centre drops below this height (it stands at 0.38 m "
     "and rests folded at about 0.27 m).",
     RealField{[](RunConfig& c) -> double& { return c.episode.fall_torso_height_m; }, 0.15, 0.0,
               1.0}},
    {"episode.fall_tilt_rad", "rad",
     "The robot has fallen when the torso's up axis tilts more than this from vertical (pi or "
     "more: never).",
     RealField{[](RunConfig& c) -> double& { return c.episode.fall_tilt_rad; }, 1.0, 0.05, 3.15}},
    {"episode.muscles", "",
     "physical: built springs act at every physics step, motors render R^T f_a; emulated: "
     "motors render the whole body network once per control period.",
     ChoiceField{[](const RunConfig& c) { return int(c.episode.muscles); },
                 [](RunConfig& c, int index) { c.episode.muscles = MuscleRealization(index); },
                 kMuscleChoices, 0}},
    {"observation.phase_clock_hz", "Hz",
     "Frequency of an optional sin/cos phase clock appended to the observation; 0 leaves it "
     "out (observation = 6 joint angles and 6 velocities, as the motor drivers report).",
     RealField{[](RunConfig& c) -> double& { return c.observation.phase_clock_hz; }, 0.0, 0.0,
               50.0}},
    // The motor's envelope: declared with the firmware's and the plant's view of the same
    // actuator in shared/motor/actuator_description.h.
    actuator_setting<motor::kPeakTorque>(
        [](RunConfig& c) -> JointArray& { return c.actuator.peak_torque_nm; }),
    actuator_setting<motor::kRatedTorque>(
        [](RunConfig& c) -> JointArray& { return c.actuator.rated_torque_nm; }),
    actuator_setting<motor::kNoLoadSpeed>(
        [](RunConfig& c) -> JointArray& { return c.actuator.no_load_speed_rad_s; }),
    {"reward.alpha", "1/W",
     "Energy penalty weight: P_E = alpha/T * sum_t sum_i |tau_i v_i| (paper Eq. 12). 0.01 as "
     "in the prototype; 0.1 made standing still a trap (docs/design.md 7.4).",
     RealField{[](RunConfig& c) -> double& { return c.reward.alpha; }, 0.01, 0.0, 1000.0}},
    {"reward.beta1", "1/m",
     "Penalty per metre of negative moment-arm magnitude r_i < 0 (paper Eq. 13); 10 makes a "
     "typical violation (r = -0.05 m) cost 0.5 m of reward.",
     RealField{[](RunConfig& c) -> double& { return c.reward.beta1; }, 10.0, 0.0, 1e6}},
    {"reward.beta2", "m/sqrt(N)",
     "Penalty per unit of negative stiffness k_i < 0 (paper Eq. 13); 0.001 makes a typical "
     "violation (k = -500) cost 0.5 m of reward.",
     RealField{[](RunConfig& c) -> double& { return c.reward.beta2; }, 0.001, 0.0, 1e6}},
    {"reward.gamma", "1/m",
     "L1 weight on positive moment-arm magnitudes (paper Eq. 14): keeps pulleys small; 0.1 "
     "costs about 0.07 m for a typical design.",
     RealField{[](RunConfig& c) -> double& { return c.reward.gamma; }, 0.1, 0.0, 1e6}},
    {"reward.torque_weight", "1/(N m)",
     "Thermal penalty, not in the paper: P_T = this * sum_i max(0, RMS torque_i - rated "
     "torque_i) is added to the penalties so that trained gaits respect the motors' thermal "
     "limit (docs/design.md 7.2; without it designs run the motors at about 10 N m RMS; with "
     "5, 3 of 5 seeds still ended above rated). 0 gives the paper's reward exactly "
     "(models/configs/paper_reward.toml).",
     RealField{[](RunConfig& c) -> double& { return c.reward.torque_weight; }, 20.0, 0.0, 1e6}},
    {"reward.pulley_ratio_weight", "1/m",
     "Buildability penalty, not in the paper: P_R = this * sum_i max(0, max_j r_j / "
     "reward.max_pulley_ratio - r_i) over the magnitudes r_i > 0, so that no pulley is too "
     "small beside the largest to be made once ep export scales the largest to 30 mm (without "
     "it refined designs had knee pulleys of 0.78 mm, below the 1 mm the export accepts). "
     "1000: 1 mm short costs 1 m of reward. 0: off (the paper's reward).",
     RealField{[](RunConfig& c) -> double& { return c.reward.pulley_ratio_weight; }, 1000.0, 0.0,
               1e9}},
    {"reward.max_pulley_ratio", "",
     "The largest pulley radius over the smallest that P_R allows: a tenth inside the 30 of "
     "ep export's limits (30 mm largest, 1 mm smallest), since the optimum of a soft penalty "
     "lies a little beyond its limit (at 30, a refinement ended with a 0.96 mm pulley).",
     RealField{[](RunConfig& c) -> double& { return c.reward.max_pulley_ratio; }, 27.0, 1.0,
               1e6}},
    {"reward.success_distance_m", "m",
     "An episode succeeds when it ends unfallen past this forward distance (paper: 15 m).",
     RealField{[](RunConfig& c) -> double& { return c.reward.success_distance_m; }, 15.0, 0.0,
               1e6}},
    {"controller.kind", "",
     "embodied: obs -> hidden -> f_a (20) -> body network -> tau; conventional: obs -> hidden "
     "-> tau (6), no body (the paper's baseline).",
     ChoiceField{[](const RunConfig& c) { return int(c.controller.kind); },
                 [](RunConfig& c, int index) { c.controller.kind = ControllerKind(index); },
                 kControllerChoices, 0}},
    {"controller.hidden", "",
     "Widths of the tanh hidden layers, e.g. [1] (the single neuron) or [16, 16].",
     IntegerListField{[](RunConfig& c) -> std::vector<int>& { return c.controller.hidden_sizes; },
                      {1, 0},
                      1,
                      1,
                      1024,
                      8}},
    {"train.iterations", "",
     "CMA-ES generations to run, over all restarts (150: room for the two restarts one seed "
     "in five needs, docs/training-targets.md).",
     IntegerField{[](RunConfig& c) -> int& { return c.train.iterations; }, 150, 1, 1'000'000}},
    {"train.population", "",
     "CMA-ES population lambda; 0 takes the default 4 + floor(3 ln n) (17 for the single "
     "neuron's 87 parameters).",
     IntegerField{[](RunConfig& c) -> int& { return c.train.population_size; }, 0, 0, 100000}},
    {"train.initial_sigma", "",
     "CMA-ES initial step size in search coordinates (0.4 in the prototype).",
     RealField{[](RunConfig& c) -> double& { return c.train.initial_sigma; }, 0.4, 1e-6, 100.0}},
    {"train.covariance", "",
     "full: CMA-ES with a full covariance matrix; diagonal: sep-CMA-ES, O(n) per sample, for "
     "controllers with hundreds of parameters.",
     ChoiceField{[](const RunConfig& c) { return int(c.train.covariance); },
                 [](RunConfig& c, int index) { c.train.covariance = CovarianceKind(index); },
                 kCovarianceChoices, 0}},
    {"train.restarts", "",
     "IPOP restarts with doubled population when CMA-ES converges or stalls before "
     "train.iterations; 0: plain CMA-ES.",
     IntegerField{[](RunConfig& c) -> int& { return c.train.restarts; }, 2, 0, 20}},
    {"train.stagnation_generations", "",
     "Also restart (while train.restarts remain) when the run's best design has not changed "
     "for this many generations of the current CMA-ES run and does not meet the walking "
     "target on its validation episodes: with new postures every generation the step size "
     "need not shrink, so a stalled search may never converge. 0: restart on convergence "
     "only.",
     IntegerField{[](RunConfig& c) -> int& { return c.train.stagnation_generations; }, 20, 0,
                  1'000'000}},
    {"train.constraints", "",
     "hard: moment arms and stiffnesses are exp() of the search coordinates, always positive, "
     "so every trained body can be built; soft: they may go negative and pay P_neg (the "
     "paper, which notes that this can yield infeasible bodies).",
     ChoiceField{[](const RunConfig& c) { return int(c.train.constraints); },
                 [](RunConfig& c, int index) { c.train.constraints = ConstraintMode(index); },
                 kConstraintChoices, 1}},
    {"train.episodes_per_candidate", "",
     "Episodes per candidate and generation, from initial-angle seeds that change every "
     "generation and are shared by all candidates; the fitness is their mean reward (2: "
     "robust to the initial posture at twice the cost; the paper used 1).",
     IntegerField{[](RunConfig& c) -> int& { return c.train.episodes_per_candidate; }, 2, 1, 1000}},
    {"train.worst_fraction", "",
     "The fitness CMA-ES ranks a candidate by is the mean reward of this fraction of its "
     "episodes, the worst ones (the conditional value at risk, as EPOpt trains on the robots "
     "it finds hardest; at least one episode); 1: the mean of all. With train.variations, a "
     "fraction below 1 ranks designs by the drawn robots they walk worst on.",
     RealField{[](RunConfig& c) -> double& { return c.train.worst_fraction; }, 1.0, 0.01, 1.0}},
    {"train.checkpoint_every", "",
     "Write a checkpoint (and the best design so far) every this many generations.",
     IntegerField{[](RunConfig& c) -> int& { return c.train.checkpoint_every; }, 10, 1, 1'000'000}},
    {"train.validation_episodes", "",
     "Episodes on fixed held-out seeds, at a finer physics step, that each generation's best "
     "candidate is re-run on to screen it; the run's best design is the best validated one, "
     "those that walk past reward.success_distance_m from every posture within the motors' "
     "rated torque first, then those within rated torque. 0 keeps the best training reward "
     "instead, which a candidate can win by exploiting the coarse step or a lucky posture.",
     IntegerField{[](RunConfig& c) -> int& { return c.train.validation_episodes; }, 2, 0, 1000}},
    {"train.confirmation_episodes", "",
     "Further held-out episodes a candidate that beats the best design on the screening "
     "episodes must also pass before it replaces it; against a best design that meets the "
     "target they stop at its first failure. 28: thirty postures in all, so that a design "
     "that fails from 15% of postures (and would pass ten with p = 0.20) gets through with "
     "p = 0.008.",
     IntegerField{[](RunConfig& c) -> int& { return c.train.confirmation_episodes; }, 28, 0,
                  1000}},
    {"train.validation_step_divisor", "",
     "Validation episodes run at episode.physics_step_s divided by this (5: the finer step "
     "designs are judged at).",
     IntegerField{[](RunConfig& c) -> int& { return c.train.validation_step_divisor; }, 5, 1, 100}},
    {"train.variations", "",
     "How the robots of training episodes differ from the model: a variations file (TOML, "
     "host/config/variations_file.h), default (the shipped models/variations/default.toml) "
     "or none (every episode on the model itself, as the paper trained). Each training "
     "episode draws its robot from its seed, so the candidates of a generation share robots "
     "as they share postures, and validation runs on robots no candidate trained on. The run "
     "keeps the file's contents, so a resumed run or a moved folder needs no file.",
     TextField{[](RunConfig& c) -> std::string& { return c.train.variations; }, "default",
               kVariationsKeywords}},
    {"train.initial_design", "",
     "A design file to start from: CMA-ES's initial mean is its search coordinates (its "
     "controller must have the run's shape), so training refines it, e.g. on robots drawn "
     "from train.variations; none starts from the layout's own initial mean (search.*). The "
     "run keeps the design, so a resumed run needs no file.",
     TextField{[](RunConfig& c) -> std::string& { return c.train.initial_design; }, "none",
               kStartKeywords}},
    {"train.body", "",
     "trained: the body (R, K, b) is searched with the controller; fixed: the body of "
     "train.initial_design is kept and only the controller is searched (re-tuning a built "
     "robot, ep retune).",
     ChoiceField{[](const RunConfig& c) { return int(c.train.body); },
                 [](RunConfig& c, int index) { c.train.body = BodyTraining(index); },
                 kBodyChoices, 0}},
    {"search.hidden_weight", "", "Hidden-layer weights and biases = this * x.",
     RealField{[](RunConfig& c) -> double& { return c.search.hidden_weight; }, 1.0, 1e-9, 1e9}},
    {"search.velocity_weight_factor", "",
     "The first layer's weights on joint velocities = search.hidden_weight * this * x: the "
     "velocities [rad/s] span about 10 times the angles [rad], so 0.1 puts both inputs on one "
     "footing at the start of the search. 1: the same scale as the angles'.",
     RealField{[](RunConfig& c) -> double& { return c.search.velocity_weight_factor; }, 1.0,
               1e-6, 1e3}},
    {"search.active_force_weight_n", "N", "f_a output weights = this * x (prototype: 200 N).",
     RealField{[](RunConfig& c) -> double& { return c.search.active_force_weight_n; }, 50.0, 1e-9,
               1e9}},
    {"search.active_force_bias_n", "N", "f_a output biases = this * x (prototype: 50 N).",
     RealField{[](RunConfig& c) -> double& { return c.search.active_force_bias_n; }, 15.0, 1e-9,
               1e9}},
    {"search.torque_weight_nm", "N m",
     "Conventional controllers' torque output weights = this / sqrt(hidden width) * x.",
     RealField{[](RunConfig& c) -> double& { return c.search.torque_weight_nm; }, 6.0, 1e-9, 1e9}},
    {"search.torque_bias_nm", "N m", "Conventional controllers' torque output biases = this * x.",
     RealField{[](RunConfig& c) -> double& { return c.search.torque_bias_nm; }, 2.0, 1e-9, 1e9}},
    {"search.moment_arm_m", "m",
     "Moment arms r = this * x in soft mode (x0 = 1), this * exp(x) in hard mode (x0 = 0).",
     RealField{[](RunConfig& c) -> double& { return c.search.moment_arm_m; }, 0.05, 1e-9, 10.0}},
    {"search.stiffness", "sqrt(N)/m",
     "Stiffnesses k = this * x in soft mode (x0 = 1), this * exp(x) in hard mode (x0 = 0).",
     RealField{[](RunConfig& c) -> double& { return c.search.stiffness; }, 300.0, 1e-9, 1e9}},
    {"search.bias_m", "m", "Muscle biases b = this * x (x0 = 0).",
     RealField{[](RunConfig& c) -> double& { return c.search.bias_m; }, 0.02, 1e-9, 10.0}},
}};

std::string format_number(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

std::string choices_text(std::span<const std::string_view> choices, std::string_view quote,
                         std::string_view separator) {
  std::string text;
  for (std::string_view choice : choices) {
    if (!text.empty()) text += separator;
    text += std::string(quote) + std::string(choice) + std::string(quote);
  }
  return text;
}

std::string describe_json(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

const SettingSpec& find_setting(std::string_view key) {
  for (const SettingSpec& spec : kSettings) {
    if (spec.key == key) return spec;
  }
  std::string known;
  for (const SettingSpec& spec : kSettings) {
    known += known.empty() ? "" : ", ";
    known += spec.key;
  }
  throw InputError("unknown setting '" + std::string(key) + "' (known settings: " + known + ")");
}

double read_real(const SettingSpec& spec, const nlohmann::json& value, double min, double max,
                 std::string_view what) {
  if (!value.is_number()) {
    throw InputError("setting '" + std::string(spec.key) + "'" + std::string(what) +
                     ": expected a number, got " + describe_json(value));
  }
  const double number = value.get<double>();
  if (!std::isfinite(number) || number < min || number > max) {
    throw InputError("setting '" + std::string(spec.key) + "'" + std::string(what) + " = " +
                     format_number(number) + " is outside [" + format_number(min) + ", " +
                     format_number(max) + "]" +
                     (spec.unit.empty() ? "" : " " + std::string(spec.unit)));
  }
  return number;
}

struct ApplyVisitor {
  RunConfig& config;
  const SettingSpec& spec;
  const nlohmann::json& value;

  void operator()(const RealField& field) const {
    field.access(config) = read_real(spec, value, field.min, field.max, "");
  }
  void operator()(const IntegerField& field) const {
    if (!value.is_number_integer()) {
      throw InputError("setting '" + std::string(spec.key) + "': expected an integer, got " +
                       describe_json(value));
    }
    const long long number = value.get<long long>();
    if (number < field.min || number > field.max) {
      throw InputError("setting '" + std::string(spec.key) + "' = " + std::to_string(number) +
                       " is outside [" + std::to_string(field.min) + ", " +
                       std::to_string(field.max) + "]");
    }
    field.access(config) = int(number);
  }
  void operator()(const JointRealField& field) const {
    JointArray& target = field.access(config);
    if (value.is_number()) {
      target = all_joints(read_real(spec, value, field.min, field.max, ""));
      return;
    }
    if (!value.is_array() || value.size() != target.size()) {
      throw InputError("setting '" + std::string(spec.key) +
                       "': expected a number or an array of 6 numbers (hip_l knee_l ankle_l "
                       "hip_r knee_r ankle_r), got " +
                       describe_json(value));
    }
    JointArray parsed{};
    for (std::size_t joint = 0; joint < parsed.size(); ++joint) {
      parsed[joint] = read_real(spec, value[joint], field.min, field.max,
                                "[" + std::string(robot::kActuatedJointNames[joint]) + "]");
    }
    target = parsed;
  }
  void operator()(const ChoiceField& field) const {
    if (value.is_string()) {
      const std::string text = value.get<std::string>();
      for (std::size_t index = 0; index < field.choices.size(); ++index) {
        if (field.choices[index] == text) {
          field.set(config, int(index));
          return;
        }
      }
    }
    throw InputError("setting '" + std::string(spec.key) + "': expected one of " +
                     choices_text(field.choices, "\"", ", ") + ", got " + describe_json(value));
  }
  void operator()(const IntegerListField& field) const {
    if (!value.is_array() || value.empty() || int(value.size()) > field.max_count) {
      throw InputError("setting '" + std::string(spec.key) + "': expected an array of 1 to " +
                       std::to_string(field.max_count) + " integers, got " + describe_json(value));
    }
    std::vector<int> parsed;
    for (const nlohmann::json& item : value) {
      if (!item.is_number_integer() || item.get<long long>() < field.min ||
          item.get<long long>() > field.max) {
        throw InputError("setting '" + std::string(spec.key) +
                         "': every entry must be an integer in [" + std::to_string(field.min) +
                         ", " + std::to_string(field.max) + "], got " + describe_json(value));
      }
      parsed.push_back(item.get<int>());
    }
    field.access(config) = std::move(parsed);
  }
  void operator()(const TextField& field) const {
    if (!value.is_string() || value.get<std::string>().empty()) {
      throw InputError("setting '" + std::string(spec.key) + "': expected " +
                       choices_text(field.keywords, "\"", ", ") + " or a file path, got " +
                       describe_json(value));
    }
    field.access(config) = value.get<std::string>();
  }
};

// Reads through the fields' accessors, which take a mutable config: hence the private copy.
struct ToJsonVisitor {
  mutable RunConfig config;
  nlohmann::json operator()(const RealField& field) const { return field.access(config); }
  nlohmann::json operator()(const IntegerField& field) const { return field.access(config); }
  nlohmann::json operator()(const JointRealField& field) const { return field.access(config); }
  nlohmann::json operator()(const ChoiceField& field) const {
    return std::string(field.choices[std::size_t(field.get(config))]);
  }
  nlohmann::json operator()(const IntegerListField& field) const { return field.access(config); }
  nlohmann::json operator()(const TextField& field) const { return field.access(config); }
};

struct InfoVisitor {
  SettingInfo& info;
  void operator()(const RealField& field) const {
    info.type = SettingType::real;
    info.default_text = format_number(field.default_value);
    info.range_text = "[" + format_number(field.min) + ", " + format_number(field.max) + "]";
  }
  void operator()(const IntegerField& field) const {
    info.type = SettingType::integer;
    info.default_text = std::to_string(field.default_value);
    info.range_text = "[" + std::to_string(field.min) + ", " + std::to_string(field.max) + "]";
  }
  void operator()(const JointRealField& field) const {
    info.type = SettingType::per_joint_real;
    const bool uniform = std::all_of(field.default_value.begin(), field.default_value.end(),
                                     [&](double v) { return v == field.default_value[0]; });
    info.default_text = uniform ? format_number(field.default_value[0])
                                : nlohmann::json(field.default_value).dump();
    info.range_text =
        "[" + format_number(field.min) + ", " + format_number(field.max) + "] per joint";
  }
  void operator()(const ChoiceField& field) const {
    info.type = SettingType::choice;
    info.default_text = std::string(field.choices[std::size_t(field.default_index)]);
    info.range_text = choices_text(field.choices, "", " | ");
  }
  void operator()(const IntegerListField& field) const {
    info.type = SettingType::integer_list;
    info.default_text =
        nlohmann::json(std::vector<int>(field.default_value.begin(),
                                        field.default_value.begin() + field.default_count))
            .dump();
    info.range_text = "1 to " + std::to_string(field.max_count) + " integers in [" +
                      std::to_string(field.min) + ", " + std::to_string(field.max) + "]";
  }
  void operator()(const TextField& field) const {
    info.type = SettingType::text;
    info.default_text = std::string(field.default_value);
    info.range_text = choices_text(field.keywords, "", " | ") + " | FILE";
  }
};

void flatten_into(RunConfig& config, const nlohmann::json& object, const std::string& prefix,
                  std::string_view where) {
  for (const auto& [name, value] : object.items()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (value.is_object()) {
      flatten_into(config, value, key, where);
    } else {
      try {
        apply_setting(config, key, value);
      } catch (const InputError& error) {
        throw InputError(std::string(where) + ": " + error.what());
      }
    }
  }
}

}  // namespace

std::span<const SettingInfo> setting_infos() {
  static const std::vector<SettingInfo> infos = [] {
    std::vector<SettingInfo> result;
    for (const SettingSpec& spec : kSettings) {
      SettingInfo info{spec.key, SettingType::real, spec.unit, spec.description, "", ""};
      std::visit(InfoVisitor{info}, spec.field);
      result.push_back(std::move(info));
    }
    return result;
  }();
  return infos;
}

RunConfig default_run_config() {
  RunConfig config{};
  for (const SettingSpec& spec : kSettings) {
    std::visit(
        [&config](const auto& field) {
          using Field = std::decay_t<decltype(field)>;
          if constexpr (std::is_same_v<Field, ChoiceField>) {
            field.set(config, field.default_index);
          } else if constexpr (std::is_same_v<Field, IntegerListField>) {
            field.access(config).assign(field.default_value.begin(),
                                        field.default_value.begin() + field.default_count);
          } else if constexpr (std::is_same_v<Field, TextField>) {
            field.access(config) = std::string(field.default_value);
          } else {
            field.access(config) = field.default_value;
          }
        },
        spec.field);
  }
  return config;
}

void apply_setting(RunConfig& config, std::string_view key, const nlohmann::json& value) {
  const SettingSpec& spec = find_setting(key);
  std::visit(ApplyVisitor{config, spec, value}, spec.field);
}

void apply_setting_text(RunConfig& config, std::string_view key, std::string_view text) {
  const SettingSpec& spec = find_setting(key);
  // Numbers and arrays are JSON already; anything else is taken as a choice name. Text
  // settings take the text as it is (a file may be called "2").
  nlohmann::json value = std::holds_alternative<TextField>(spec.field)
                             ? nlohmann::json(nlohmann::json::value_t::discarded)
                             : nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = std::string(text);
  std::visit(ApplyVisitor{config, spec, value}, spec.field);
}

void apply_config_json(RunConfig& config, const nlohmann::json& object, std::string_view where) {
  if (!object.is_object()) {
    throw InputError(std::string(where) + ": expected an object of settings, got " +
                     describe_json(object));
  }
  flatten_into(config, object, "", where);
}

void validate_run_config(const RunConfig& config) {
  const EpisodeConfig& episode = config.episode;
  const double ratio = episode.control_period_s / episode.physics_step_s;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio) {
    throw InputError("episode.control_period_s = " + format_number(episode.control_period_s) +
                     " s is not a whole number of physics steps of " +
                     format_number(episode.physics_step_s) + " s");
  }
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    if (episode.initial_angle_min_rad[joint] > episode.initial_angle_max_rad[joint]) {
      throw InputError("episode.initial_angle_min_rad[" +
                       std::string(robot::kActuatedJointNames[joint]) +
                       "] = " + format_number(episode.initial_angle_min_rad[joint]) +
                       " exceeds episode.initial_angle_max_rad = " +
                       format_number(episode.initial_angle_max_rad[joint]));
    }
  }
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    if (config.actuator.rated_torque_nm[joint] > config.actuator.peak_torque_nm[joint]) {
      throw InputError("actuator.rated_torque_nm[" +
                       std::string(robot::kActuatedJointNames[joint]) +
                       "] exceeds actuator.peak_torque_nm");
    }
  }
}

nlohmann::json run_config_to_json(const RunConfig& config) {
  nlohmann::json result = nlohmann::json::object();
  const ToJsonVisitor visitor{config};
  for (const SettingSpec& spec : kSettings) {
    const std::string key(spec.key);
    const std::size_t dot = key.find('.');
    result[key.substr(0, dot)][key.substr(dot + 1)] = std::visit(visitor, spec.field);
  }
  return result;
}

}  // namespace ep
