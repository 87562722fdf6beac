// A trained body printed the way the paper's Eq. (21) shows it: the moment-arm matrix R
// (10 muscles x 3 joints, [m]) and K = diag(k_1..k_10), as aligned text and as LaTeX.
#pragma once

#include <string>

#include "shared/body/body_network.h"

namespace ep::report {

// Rows labelled with the muscle names; b (extension at zero posture, [m]) beside K.
std::string body_matrices_text(const body::BodyDesign<double>& design);

// An align environment with R and K as bmatrix blocks, three decimals for R and two for k.
std::string body_matrices_latex(const body::BodyDesign<double>& design);

}  // namespace ep::report
