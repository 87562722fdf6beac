#include "host/weights/weights_file_reader.h"

#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "host/common/file_paths.h"
#include "host/common/input_error.h"

namespace ep {
namespace {

// The file's bytes, at most one more than the largest weights file (which tells a larger file):
// nothing larger is ever read into memory.
std::vector<std::uint8_t> read_bounded(const std::filesystem::path& path) {
  require_input_file("weights file", path);
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError("cannot read weights file '" + path.string() + "'");
  std::vector<std::uint8_t> bytes(weights::kMaxFileSize + 1);
  stream.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  bytes.resize(std::size_t(stream.gcount()));
  if (bytes.size() > weights::kMaxFileSize) {
    throw InputError("'" + path.string() + "' is larger than any weights file (" +
                     std::to_string(weights::kMaxFileSize) + " bytes at most)");
  }
  return bytes;
}

}  // namespace

WeightsFileContents read_weights_file(const std::filesystem::path& path,
                                      const std::optional<PublicKey>& key) {
  const std::vector<std::uint8_t> bytes = read_bounded(path);
  weights::SignatureVerifier verifier;
  if (key) verifier = signature_verifier(*key);
  WeightsFileContents loaded;
  loaded.size_bytes = bytes.size();
  loaded.result = weights::read_weights(bytes, key ? &verifier : nullptr, loaded.weights);
  if (!loaded.result.ok()) {
    std::array<char, 160> problem{};
    weights::describe_read_result(loaded.result, problem);
    throw InputError("'" + path.string() + "' does not verify: " + problem.data());
  }
  return loaded;
}

}  // namespace ep
