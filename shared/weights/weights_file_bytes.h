// Reading a weights file's bytes from disk, bounded: a file is at most kMaxFileSize bytes, so
// nothing larger is ever read into memory. For the host's tools and the Linux firmware (not the
// portable core, which gets its bytes from the board).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "shared/weights/weights_file.h"

namespace ep::weights {

// False with `error` naming the problem when the file cannot be read or is too large.
inline bool read_weights_file_bytes(const std::filesystem::path& path,
                                    std::vector<std::uint8_t>& bytes, std::string& error) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    error = "cannot read weights file '" + path.string() + "'";
    return false;
  }
  bytes.clear();
  bytes.reserve(kMaxFileSize + 1);
  // Read one byte past the largest size to tell a larger file.
  for (std::size_t count = 0; count <= kMaxFileSize; ++count) {
    const int byte = stream.get();
    if (byte == std::char_traits<char>::eof()) break;
    bytes.push_back(std::uint8_t(byte));
  }
  if (bytes.size() > kMaxFileSize) {
    error = "'" + path.string() + "' is larger than any weights file (" +
            std::to_string(kMaxFileSize) + " bytes at most)";
    return false;
  }
  return true;
}

}  // namespace ep::weights
