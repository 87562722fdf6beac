#include "host/export/muscle_spec_files.h"

#include <cmath>

#include "host/common/number_text.h"

namespace ep {
namespace {

constexpr const char* kConventions =
    "Extension z1 = R' theta + b' (positive: stretched). Side 'extensor' where R'_ij > 0 (the "
    "route lengthens as the joint extends; the paper's convention), 'flexor' where R'_ij < 0. "
    "Spring force f = kappa' * max(0, z1)^2 with kappa' = k'^2. Natural length l_0 = l(0) - b', "
    "l(0) the model's route length at the zero posture. Max extension and force are the worst case "
    "over the model's joint ranges and the walks (MuJoCo's joint limits are soft, so a walk can "
    "pass a range slightly); the walking ones are over the postures of the calibration walks "
    "alone (simulated episodes of the design).";

std::string joint_name(int joint) { return std::string(robot::kLegJointNames[std::size_t(joint)]); }

std::string joints_text(const MuscleSpec& muscle, const char* separator) {
  std::string text;
  for (const PulleySpec& pulley : muscle.pulleys) {
    text += (text.empty() ? "" : separator) + joint_name(pulley.joint);
  }
  return text;
}

std::string mm(double metres, int decimals = 2) { return fixed_text(metres * 1e3, decimals); }

std::string limit_text(double value, double factor, const char* unit) {
  return std::isfinite(value) ? fixed_text(value * factor, 2) + " " + unit : "none stated";
}

}  // namespace

nlohmann::json muscle_spec_json(const ManufacturingSpec& spec, const SpecSource& source) {
  nlohmann::json limits = {{"max_pulley_radius_mm", spec.limits.max_pulley_radius_m * 1e3},
                           {"min_pulley_radius_mm", spec.limits.min_pulley_radius_m * 1e3}};
  limits["max_force_n"] =
      std::isfinite(spec.limits.max_force_n) ? nlohmann::json(spec.limits.max_force_n) : nullptr;
  limits["max_extension_mm"] = std::isfinite(spec.limits.max_extension_m)
                                   ? nlohmann::json(spec.limits.max_extension_m * 1e3)
                                   : nullptr;
  nlohmann::json muscles = nlohmann::json::array();
  for (const MuscleSpec& muscle : spec.muscles) {
    nlohmann::json pulleys = nlohmann::json::array();
    for (const PulleySpec& pulley : muscle.pulleys) {
      pulleys.push_back({{"joint", joint_name(pulley.joint)},
                         {"radius_mm", pulley.radius_m * 1e3},
                         {"side", pulley.extensor ? "extensor" : "flexor"}});
    }
    muscles.push_back({{"name", muscle.name},
                       {"leg", std::string(robot::kLegSuffixes[std::size_t(muscle.leg)]).substr(1)},
                       {"row", muscle.row},
                       {"type", muscle.biarticular ? "bi-articular" : "mono-articular"},
                       {"pulleys", pulleys},
                       {"stiffness_sqrt_n_per_m", muscle.stiffness},
                       {"spring_coefficient_n_per_m2", muscle.spring_coefficient_n_per_m2},
                       {"route_length_mm", muscle.route_length_m * 1e3},
                       {"natural_length_mm", muscle.natural_length_m * 1e3},
                       {"pre_extension_mm", muscle.pre_extension_m * 1e3},
                       {"max_extension_mm", muscle.max_extension_m * 1e3},
                       {"max_force_n", muscle.max_force_n},
                       {"walking_max_extension_mm", muscle.walking_max_extension_m * 1e3},
                       {"walking_max_force_n", muscle.walking_max_force_n}});
  }
  return {{"format", "ep-muscle-spec"},
          {"version", 1},
          {"design", source.design_path},
          {"design_name", source.design_name},
          {"scale_a", spec.scale},
          {"limits", limits},
          {"buildable", spec.problems.empty()},
          {"problems", spec.problems},
          {"conventions", kConventions},
          {"muscles", muscles}};
}

std::string muscle_spec_csv(const ManufacturingSpec& spec) {
  std::string csv =
      "name,leg,type,joints,hip_radius_mm,hip_side,knee_radius_mm,knee_side,ankle_radius_mm,"
      "ankle_side,spring_coefficient_n_per_m2,natural_length_mm,pre_extension_mm,"
      "max_extension_mm,max_force_n,walking_max_extension_mm,walking_max_force_n\n";
  for (const MuscleSpec& muscle : spec.muscles) {
    csv += muscle.name + "," + std::string(robot::kLegSuffixes[std::size_t(muscle.leg)]).substr(1) +
           "," + (muscle.biarticular ? "bi-articular" : "mono-articular") + "," +
           joints_text(muscle, "+");
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      const PulleySpec* pulley = nullptr;
      for (const PulleySpec& candidate : muscle.pulleys) {
        if (candidate.joint == joint) pulley = &candidate;
      }
      csv += pulley ? "," + mm(pulley->radius_m, 3) + "," +
                          (pulley->extensor ? "extensor" : "flexor")
                    : std::string(",,");
    }
    csv += "," + fixed_text(muscle.spring_coefficient_n_per_m2, 1) + "," +
           mm(muscle.natural_length_m, 3) + "," + mm(muscle.pre_extension_m, 3) + "," +
           mm(muscle.max_extension_m, 3) + "," + fixed_text(muscle.max_force_n, 2) + "," +
           mm(muscle.walking_max_extension_m, 3) + "," + fixed_text(muscle.walking_max_force_n, 2) +
           "\n";
  }
  return csv;
}

std::string muscle_spec_markdown(const ManufacturingSpec& spec, const SpecSource& source) {
  std::string text = "# Muscle and pulley specification\n\n";
  text += "Design: `" + source.design_path + "`" +
          (source.design_name.empty() ? "" : " (" + source.design_name + ")") + "\n\n";
  text += "Pulley scale a = " + fixed_text(spec.scale, 4) +
          " (equivalence transform R' = aR, K' = a^-3/2 K, b' = ab, f_a' = f_a/a), so the "
          "largest pulley radius is " + mm(spec.limits.max_pulley_radius_m) + " mm.\n\n";
  text += "Limits: pulley radius " + mm(spec.limits.min_pulley_radius_m) + " to " +
          mm(spec.limits.max_pulley_radius_m) + " mm; spring force " +
          limit_text(spec.limits.max_force_n, 1.0, "N") + "; spring extension " +
          limit_text(spec.limits.max_extension_m, 1e3, "mm") + ".\n\n";
  if (spec.problems.empty()) {
    text += "**Buildable** within these limits.\n\n";
  } else {
    text += "**Not buildable:**\n\n";
    for (const std::string& problem : spec.problems) text += "- " + problem + "\n";
    text += "\n";
  }
  text +=
      "| muscle | type | pulleys: joint radius [mm] side | kappa' [N/m^2] | l_0 [mm] | "
      "pre-extension [mm] | max extension [mm] | max force [N] | walking: max extension [mm] | "
      "walking: max force [N] |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const MuscleSpec& muscle : spec.muscles) {
    std::string pulleys;
    for (const PulleySpec& pulley : muscle.pulleys) {
      pulleys += (pulleys.empty() ? "" : "; ") + joint_name(pulley.joint) + " " +
                 mm(pulley.radius_m) + " " + (pulley.extensor ? "extensor" : "flexor");
    }
    text += "| " + muscle.name + " | " + (muscle.biarticular ? "bi" : "mono") + " | " + pulleys +
            " | " + fixed_text(muscle.spring_coefficient_n_per_m2, 0) + " | " +
            mm(muscle.natural_length_m) + " | " + mm(muscle.pre_extension_m) + " | " +
            mm(muscle.max_extension_m) + " | " + fixed_text(muscle.max_force_n, 1) + " | " +
            mm(muscle.walking_max_extension_m) + " | " + fixed_text(muscle.walking_max_force_n, 1) +
            " |\n";
  }
  text += "\nConventions: " + std::string(kConventions) + "\n";
  if (!source.drawing_file.empty()) {
    text += "\n![Left leg, mono-articular (left) and bi-articular (right) muscles, darker = "
            "stiffer](" + source.drawing_file + ")\n";
  }
  return text;
}

}  // namespace ep
