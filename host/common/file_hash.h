// SHA-256 of a file's bytes, in lower-case hex: the identity of a model or config file.
#pragma once

#include <filesystem>
#include <string>

#include "shared/util/sha256.h"

namespace ep {

// Throws InputError naming the file if it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& path);
util::Sha256Digest sha256_file_digest(const std::filesystem::path& path);

}  // namespace ep
