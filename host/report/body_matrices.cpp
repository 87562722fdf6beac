#include "host/report/body_matrices.h"

#include <cstdio>

#include "host/common/number_text.h"

namespace ep::report {

std::string body_matrices_text(const body::BodyDesign<double>& design) {
  const body::MomentArmMatrix<double> r = body::moment_arm_matrix(design.moment_arm_m);
  std::string text =
      "R [m]                      hip    knee   ankle   |  k [sqrt(N)/m]     b [m]\n";
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    const std::size_t row = std::size_t(muscle);
    char label[32];
    std::snprintf(label, sizeof label, "%2d %-19s", muscle + 1,
                  std::string(body::kMuscleNames[row]).c_str());
    text += label;
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      text += (" " + fixed_text(r[row][std::size_t(joint)], 3, 7));
    }
    text += ("   | " + fixed_text(design.stiffness[row], 2, 10)) +
            ("   " + fixed_text(design.bias_m[row], 4, 8) + "\n");
  }
  return text;
}

std::string body_matrices_latex(const body::BodyDesign<double>& design) {
  const body::MomentArmMatrix<double> r = body::moment_arm_matrix(design.moment_arm_m);
  std::string text = "\\begin{align}\n  \\mathrm{R} = \\begin{bmatrix}\n";
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    const std::size_t row = std::size_t(muscle);
    text += "    " + fixed_text(r[row][0], 3) + " & " + fixed_text(r[row][1], 3) + " & " +
            fixed_text(r[row][2], 3) + " \\\\\n";
  }
  text += "  \\end{bmatrix},\n  \\mathrm{K} = \\mathrm{diag}\\left(\\begin{bmatrix}\n";
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    text += "    " + fixed_text(design.stiffness[std::size_t(muscle)], 2) + " \\\\\n";
  }
  return text + "  \\end{bmatrix}\\right)\n\\end{align}\n";
}

}  // namespace ep::report
