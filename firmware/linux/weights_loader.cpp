#include "firmware/linux/weights_loader.h"

#include <fcntl.h>
#include <sodium.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "firmware/linux/firmware_error.h"
#include "shared/weights/key_file.h"
#include "shared/weights/weights_file.h"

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

namespace {

// The file's bytes, bounded: nothing larger than the largest weights file is read into memory
// (one byte more tells a larger file).
std::vector<std::uint8_t> read_bounded(const std::filesystem::path& path) {
  const int descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (descriptor < 0) {
    throw FirmwareError("cannot read weights file '" + path.string() + "': " + std::strerror(errno));
  }
  std::vector<std::uint8_t> bytes(weights::kMaxFileSize + 1);
  std::size_t size = 0;
  while (size < bytes.size()) {
    const ssize_t count = ::read(descriptor, bytes.data() + size, bytes.size() - size);
    if (count < 0 && errno == EINTR) continue;
    if (count <= 0) break;
    size += std::size_t(count);
  }
  ::close(descriptor);
  if (size > weights::kMaxFileSize) {
    throw FirmwareError("'" + path.string() + "' is larger than any weights file (" +
                        std::to_string(weights::kMaxFileSize) + " bytes at most)");
  }
  bytes.resize(size);
  return bytes;
}

}  // namespace

void load_weights_file(const std::filesystem::path& path, const std::optional<PublicKey>& key,
                       fixed::ControllerWeights& weights) {
  const std::vector<std::uint8_t> bytes = read_bounded(path);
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
    std::array<char, 160> problem{};
    weights::describe_read_result(result, problem);
    throw FirmwareError("weights file '" + path.string() + "' refused: " + problem.data());
  }
}

}  // namespace ep::firmware
