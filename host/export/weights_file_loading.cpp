#include "host/export/weights_file_loading.h"

#include <string>
#include <vector>

#include "host/common/input_error.h"
#include "shared/weights/weights_file_bytes.h"

namespace ep {

LoadedWeights load_weights_file(const std::filesystem::path& path,
                                const std::optional<PublicKey>& key) {
  std::vector<std::uint8_t> bytes;
  std::string error;
  if (!weights::read_weights_file_bytes(path, bytes, error)) throw InputError(error);
  weights::SignatureVerifier verifier;
  if (key) verifier = signature_verifier(*key);
  LoadedWeights loaded;
  loaded.size_bytes = bytes.size();
  loaded.result = weights::read_weights(bytes, key ? &verifier : nullptr, loaded.weights);
  if (!loaded.result.ok()) {
    throw InputError("'" + path.string() + "' does not verify: " +
                     weights::read_error_message(loaded.result.error) + " (byte " +
                     std::to_string(loaded.result.offset) + ")");
  }
  return loaded;
}

}  // namespace ep
