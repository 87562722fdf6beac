// What the Linux program reports for bad input or a missing device: the message names the
// problem, main() prints it and exits with status 2.
#pragma once

#include <stdexcept>

namespace ep::firmware {

struct FirmwareError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ep::firmware
