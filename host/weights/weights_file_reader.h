// Reading a weights file on the host as the firmware does: the bounded read and the shared
// reader's checks, with the file and the failing byte named. Used by `ep inspect` and the HIL
// harness.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>

#include "host/weights/signing.h"
#include "shared/fixed/controller_weights.h"
#include "shared/weights/weights_file.h"

namespace ep {

struct WeightsFileContents {
  fixed::ControllerWeights weights;
  weights::ReadResult result;  // signature present / verified
  std::size_t size_bytes = 0;
};

// With `key`, the file must be signed by it. Throws InputError naming the file and the problem.
WeightsFileContents read_weights_file(const std::filesystem::path& path,
                                      const std::optional<PublicKey>& key = std::nullopt);

}  // namespace ep
