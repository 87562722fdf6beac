// The paper's Fig. 6: one leg with its muscles, mono-articular muscles in the left panel and
// bi-articular ones in the right, each drawn along its route in the model, orange with its
// color intensity by stiffness (darker = stiffer). Muscles a design cannot build (a negative
// moment arm or stiffness, possible under soft constraints) are drawn dashed grey.
#pragma once

#include <string>

#include "host/sim/leg_geometry.h"
#include "shared/body/body_network.h"

namespace ep::report {

std::string leg_drawing_svg(const LegGeometry& geometry, const body::BodyDesign<double>& design,
                            const std::string& title);

}  // namespace ep::report
