// The one exception type for bad user input (a malformed config, model or design file, an
// unknown flag). The `ep` front end turns it into "ep: error: <message>" and exit code 2;
// everything else that throws is a bug and exits 1.
#pragma once

#include <stdexcept>
#include <string>

namespace ep {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ep
