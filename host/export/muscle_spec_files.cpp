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

std::string percent_text(double fraction) { return fixed_text(100.0 * fraction, 0) + "%"; }

// Free length of a muscle's linear spring [m]: the natural length plus its free extension.
double free_length_m(const MuscleSpec& muscle, const LinearSpring& spring) {
  return muscle.natural_length_m + spring.free_extension_m;
}

// The analysis as host/experiment/muscle_tolerances.h writes it, with the stated tolerances'
// check in front: robots, success_rate, factor.
nlohmann::json tolerance_check_json(const ToleranceResult& result) {
  nlohmann::json check = tolerance_result_json(result);
  check["success_rate"] = result.checks.back().success_rate;
  check["factor"] = result.checks.back().factor;
  return check;
}

// What the sheet says of the tolerances' joint check, in one paragraph: the check on robots as
// modelled, then what the stated tolerances cost on robots drawn from the variations file.
std::string tolerance_statement(const ToleranceResult& result) {
  const ToleranceCheck& first = result.checks.front();
  const ToleranceCheck& last = result.checks.back();
  const std::string count = std::to_string(result.robots);
  const std::string robots = count + " robots as modelled with every muscle uniformly within its "
                             "tolerances, each from its own posture,";
  const std::string cost =
      " On " + count + " robots drawn from the variations file (everything else varies as it "
      "says), " + percent_text(result.drawn_exact_muscles.success_rate) +
      " walk with exact muscles and " + percent_text(result.drawn_stated_tolerances.success_rate) +
      " with every muscle within the stated tolerances.";
  std::string check;
  if (result.met && result.checks.size() == 1) {
    check = "**Tolerances checked jointly:** " + percent_text(last.success_rate) + " of " +
            robots + " walk past the success distance (required " +
            percent_text(result.required_success_rate) + ").";
  } else if (result.met) {
    check = "**Tolerances tightened:** at the single-muscle tolerances " +
            percent_text(first.success_rate) + " of " + robots + " walked (required " +
            percent_text(result.required_success_rate) + "); every tolerance is tightened to " +
            percent_text(last.factor) + " of its single-muscle value, where " +
            percent_text(last.success_rate) + " walk.";
  } else if (result.checks.size() == 2 && result.checks[1].factor == 0.0) {
    check = "**Tolerances not met:** " + percent_text(first.success_rate) + " of " + robots +
            " walk, and with exact muscles " + percent_text(result.checks[1].success_rate) +
            " (required " + percent_text(result.required_success_rate) +
            "): the design fails from these postures on the robot as modelled, so no muscle "
            "tolerance can meet the requirement. The tolerances below are the single-muscle ones.";
  } else {
    check = "**Tolerances not met:** tightened to " + percent_text(last.factor) +
            " of the single-muscle values, " + percent_text(last.success_rate) + " of " + robots +
            " walk (required " + percent_text(result.required_success_rate) + ").";
  }
  return check + cost;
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
    nlohmann::json& entry = muscles.back();
    nlohmann::json table = nlohmann::json::array();
    for (const ForcePoint& point : muscle.force_table) {
      table.push_back({{"extension_mm", point.extension_m * 1e3},
                       {"length_mm", (muscle.natural_length_m + point.extension_m) * 1e3},
                       {"force_n", point.force_n}});
    }
    entry["force_extension"] = table;
    entry["linear_fit"] =
        muscle.linear_fit
            ? nlohmann::json{{"rate_n_per_mm", muscle.linear_fit->rate_n_per_m * 1e-3},
                             {"preload_n", muscle.linear_fit->preload_n},
                             {"free_length_mm", free_length_m(muscle, *muscle.linear_fit) * 1e3}}
            : nlohmann::json(nullptr);
    entry["tolerance"] = muscle.tolerance
                             ? nlohmann::json{{"spring_rate_percent",
                                               muscle.tolerance->spring_rate_percent},
                                              {"natural_length_mm",
                                               muscle.tolerance->natural_length_mm},
                                              {"pulley_radius_mm",
                                               muscle.tolerance->pulley_radius_mm}}
                             : nlohmann::json(nullptr);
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
          {"tolerance_check", spec.tolerances ? tolerance_check_json(*spec.tolerances)
                                              : nlohmann::json(nullptr)},
          {"linear_fit_walk",
           spec.linear_fit_walk
               ? nlohmann::json{{"episode_count", spec.linear_fit_walk->episodes},
                                {"physics_step_s", spec.linear_fit_walk->physics_step_s},
                                {"success_rate", spec.linear_fit_walk->success_rate},
                                {"mean_distance_m", spec.linear_fit_walk->mean_distance_m},
                                {"min_distance_m", spec.linear_fit_walk->min_distance_m}}
               : nlohmann::json(nullptr)},
          {"muscles", muscles}};
}

std::string muscle_spec_csv(const ManufacturingSpec& spec) {
  std::string csv =
      "name,leg,type,joints,hip_radius_mm,hip_side,knee_radius_mm,knee_side,ankle_radius_mm,"
      "ankle_side,spring_coefficient_n_per_m2,natural_length_mm,pre_extension_mm,"
      "max_extension_mm,max_force_n,walking_max_extension_mm,walking_max_force_n,"
      "tolerance_spring_rate_percent,tolerance_natural_length_mm,tolerance_pulley_radius_mm,"
      "linear_rate_n_per_mm,linear_preload_n,linear_free_length_mm\n";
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
           mm(muscle.walking_max_extension_m, 3) + "," + fixed_text(muscle.walking_max_force_n, 2);
    csv += muscle.tolerance ? "," + fixed_text(muscle.tolerance->spring_rate_percent, 2) + "," +
                                  fixed_text(muscle.tolerance->natural_length_mm, 3) + "," +
                                  fixed_text(muscle.tolerance->pulley_radius_mm, 3)
                            : std::string(",,,");
    csv += muscle.linear_fit ? "," + fixed_text(muscle.linear_fit->rate_n_per_m * 1e-3, 4) + "," +
                                   fixed_text(muscle.linear_fit->preload_n, 3) + "," +
                                   mm(free_length_m(muscle, *muscle.linear_fit), 3)
                             : std::string(",,,");
    csv += "\n";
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
  if (spec.tolerances) {
    text += "\n## Tolerances\n\n" + tolerance_statement(*spec.tolerances) + "\n\n";
    text += "Each muscle's +- within which the design still walks past the success distance "
            "from each of " + std::to_string(spec.tolerances->postures) +
            " unseen postures with that muscle alone off by + and by - (on both legs alike), "
            "the rest as modelled; then checked jointly as above.\n\n"
            "| muscle | spring rate [+-%] | natural length [+-mm] | pulley radius [+-mm] |\n"
            "|---|---:|---:|---:|\n";
    for (int row = 0; row < body::kMusclesPerLeg; ++row) {
      const MuscleTolerance& tolerance = spec.tolerances->stated[std::size_t(row)];
      text += "| " + std::string(body::kMuscleNames[std::size_t(row)]) + " (both legs) | " +
              fixed_text(tolerance.spring_rate_percent, 2) + " | " +
              fixed_text(tolerance.natural_length_mm, 3) + " | " +
              fixed_text(tolerance.pulley_radius_mm, 3) + " |\n";
    }
  }
  text += "\n## Force against extension\n\n"
          "f = kappa' z1^2 at evenly spaced extensions z1 from 0 to the muscle's max extension; "
          "length = l_0 + z1.\n\n| muscle |";
  for (int point = 0; point < kForceTablePoints; ++point) {
    text += " point " + std::to_string(point) + " |";
  }
  text += "\n|---|";
  for (int point = 0; point < kForceTablePoints; ++point) text += "---:|";
  text += "\n";
  for (const MuscleSpec& muscle : spec.muscles) {
    text += "| " + muscle.name + " |";
    for (const ForcePoint& point : muscle.force_table) {
      text += " " + mm(point.extension_m) + " mm: " + fixed_text(point.force_n, 1) + " N |";
    }
    text += "\n";
  }
  const bool fitted = !spec.muscles.empty() && spec.muscles.front().linear_fit.has_value();
  if (fitted) {
    text += "\n## Linear springs to order\n\n"
            "The linear extension spring nearest each quadratic one, in least squares over the "
            "extensions met while walking: no force below its free length, then its initial "
            "tension (preload) plus its rate times the stretch.\n\n"
            "| muscle | rate [N/mm] | preload [N] | free length [mm] |\n|---|---:|---:|---:|\n";
    for (const MuscleSpec& muscle : spec.muscles) {
      text += "| " + muscle.name + " | " + fixed_text(muscle.linear_fit->rate_n_per_m * 1e-3, 4) +
              " | " + fixed_text(muscle.linear_fit->preload_n, 2) + " | " +
              mm(free_length_m(muscle, *muscle.linear_fit)) + " |\n";
    }
    if (spec.linear_fit_walk) {
      const LinearFitWalk& walk = *spec.linear_fit_walk;
      text += "\nWith these linear springs the design walks " +
              fixed_text(walk.mean_distance_m, 2) +
              " m on average, " + fixed_text(walk.min_distance_m, 2) + " m at least, past the "
              "success distance in " + percent_text(walk.success_rate) + " of " +
              std::to_string(walk.episodes) + " unseen postures at a " +
              fixed_text(walk.physics_step_s * 1e3, 2) + " ms step (`ep eval DESIGN "
              "--muscle-law linear-fit`).\n";
    }
  }
  text += "\nConventions: " + std::string(kConventions) + "\n";
  if (!source.drawing_file.empty()) {
    text += "\n![Left leg, mono-articular (left) and bi-articular (right) muscles, darker = "
            "stiffer](" + source.drawing_file + ")\n";
  }
  return text;
}

}  // namespace ep
