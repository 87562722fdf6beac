// Loading the weights file on the robot: read it (bounded), check it with the shared reader and,
// when the robot holds a public key, require its Ed25519 signature (libsodium).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>

#include "shared/fixed/controller_weights.h"

namespace ep::firmware {

using PublicKey = std::array<std::uint8_t, 32>;

// Reads an `ep keygen` public key file (or the public half of a secret key file). Throws
// FirmwareError.
PublicKey read_public_key_file(const std::filesystem::path& path);

// Fills `weights` from `path`. Throws FirmwareError naming the file, the problem and the byte;
// `weights` then holds nothing usable.
void load_weights_file(const std::filesystem::path& path, const std::optional<PublicKey>& key,
                       fixed::ControllerWeights& weights);

}  // namespace ep::firmware
