#include "firmware/linux/weights_loader.h"

#include <sodium.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "firmware/linux/firmware_error.h"
#include "shared/weights/key_file.h"
#include "shared/weights/weights_file.h"
#include "shared/weights/weights_file_bytes.h"

namespace ep::firmware {

PublicKey read_public_key_file(const std::filesystem::path& path) {
  std::ifstream stream(path);
  if (!stream) throw FirmwareError("cannot read key file '" + path.string() + "'");
  const std::string text{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  weights::KeyFile key;
  if (!weights::parse_key_file(text, key)) {
    throw FirmwareError("'" + path.string() + "' is not a key file (from ep keygen)");
  }
  return key.public_key();
}

void load_weights_file(const std::filesystem::path& path, const std::optional<PublicKey>& key,
                       fixed::ControllerWeights& weights) {
  std::vector<std::uint8_t> bytes;
  std::string error;
  if (!weights::read_weights_file_bytes(path, bytes, error)) throw FirmwareError(error);
  if (key && sodium_init() < 0) throw FirmwareError("libsodium could not be initialized");
  const weights::SignatureVerifier verifier{
      [](const void* context, std::span<const std::uint8_t> message,
         std::span<const std::uint8_t, weights::kSignatureSize> signature) {
        const auto* public_key = static_cast<const PublicKey*>(context);
        return crypto_sign_verify_detached(signature.data(), message.data(), message.size(),
                                           public_key->data()) == 0;
      },
      key ? &*key : nullptr};
  const weights::ReadResult result =
      weights::read_weights(bytes, key ? &verifier : nullptr, weights);
  if (!result.ok()) {
    throw FirmwareError("weights file '" + path.string() + "' refused: " +
                        weights::read_error_message(result.error) + " (byte " +
                        std::to_string(result.offset) + ")");
  }
}

}  // namespace ep::firmware
