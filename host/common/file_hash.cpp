#include "host/common/file_hash.h"

#include <fstream>

#include "host/common/input_error.h"
#include "shared/util/sha256.h"

namespace ep {

util::Sha256Digest sha256_file_digest(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError("cannot read '" + path.string() + "' to hash it");
  util::Sha256 hash;
  char buffer[65536];
  while (stream) {
    stream.read(buffer, sizeof buffer);
    hash.update(buffer, std::size_t(stream.gcount()));
  }
  return hash.finish();
}

std::string sha256_file_hex(const std::filesystem::path& path) {
  const auto hex = util::to_hex(sha256_file_digest(path));
  return std::string(hex.begin(), hex.end());
}

}  // namespace ep
