// Numbers as text for reports and console output: fixed decimals, the one spelling used by
// every table and figure label.
#pragma once

#include <string>

namespace ep {

// `value` with `decimals` digits after the point ("-0.00" is written "0.00"); width pads on
// the left to at least that many characters.
std::string fixed_text(double value, int decimals, int width = 0);

}  // namespace ep
