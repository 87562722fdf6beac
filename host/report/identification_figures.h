// Figures and pages of an identification (ep identify, host/identify/identification.h): the
// joint angles of the check segments as logged, as the model predicts them and as the
// identified robot does, and identify.md.
#pragma once

#include <string>

#include "host/identify/identification.h"

namespace ep::report {

// Six panels, one per joint: logged (black), the model as designed, the identified robot.
std::string check_angles_svg(const identify::CheckPrediction& check);

// identify.md: what was identified and how well, in tables. `command` is the command line.
std::string identification_markdown(const identify::Identification& result,
                                    const std::string& command);

}  // namespace ep::report
