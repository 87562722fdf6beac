#include "host/weights/signing.h"

#include <sodium.h>

#include <fstream>
#include <iterator>

#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "shared/weights/key_file.h"

namespace ep {
namespace {

static_assert(crypto_sign_PUBLICKEYBYTES == std::tuple_size_v<PublicKey>);
static_assert(crypto_sign_SECRETKEYBYTES == std::tuple_size_v<SecretKey>);
static_assert(crypto_sign_BYTES == weights::kSignatureSize);

void initialize_sodium() {
  if (sodium_init() < 0) throw InputError("libsodium could not be initialized");
}

weights::KeyFile read_key_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw InputError("cannot read key file '" + path.string() + "'");
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  weights::KeyFile key;
  if (!weights::parse_key_file(text, key)) {
    throw InputError("'" + path.string() + "' is not a key file: a first line '" +
                     std::string(weights::kPublicKeyKind) + "' or '" +
                     std::string(weights::kSecretKeyKind) + "', then the key in hex");
  }
  return key;
}

}  // namespace

KeyPairFiles generate_key_pair(const std::filesystem::path& folder) {
  initialize_sodium();
  if (!std::filesystem::is_directory(folder)) {
    throw InputError("key folder '" + folder.string() + "' does not exist");
  }
  const KeyPairFiles files{folder / "signing.key", folder / "signing.pub"};
  for (const auto& path : {files.secret_key, files.public_key}) {
    if (std::filesystem::exists(path)) {
      throw InputError("'" + path.string() + "' exists; refusing to overwrite a key");
    }
  }
  PublicKey public_key{};
  SecretKey secret_key{};
  crypto_sign_keypair(public_key.data(), secret_key.data());
  std::string secret_text = weights::key_file_text(weights::KeyKind::secret, secret_key);
  sodium_memzero(secret_key.data(), secret_key.size());
  write_file_atomically(files.secret_key, secret_text, 0600);
  sodium_memzero(secret_text.data(), secret_text.size());
  write_file_atomically(files.public_key,
                        weights::key_file_text(weights::KeyKind::public_key, public_key));
  return files;
}

SecretKey read_secret_key(const std::filesystem::path& path) {
  const weights::KeyFile key = read_key_file(path);
  if (key.kind != weights::KeyKind::secret) {
    throw InputError("'" + path.string() + "' is a public key; signing needs the secret key (" +
                     std::string(weights::kSecretKeyKind) + ")");
  }
  return key.bytes;
}

PublicKey read_public_key(const std::filesystem::path& path) {
  return read_key_file(path).public_key();
}

void sign_weights_file(std::span<std::uint8_t> file, const SecretKey& key) {
  initialize_sodium();
  if (file.size() < weights::kSignatureSize) throw InputError("nothing to sign");
  const std::size_t message_size = file.size() - weights::kSignatureSize;
  crypto_sign_detached(file.data() + message_size, nullptr, file.data(), message_size, key.data());
}

weights::SignatureVerifier signature_verifier(const PublicKey& key) {
  initialize_sodium();
  return {[](const void* context, std::span<const std::uint8_t> message,
             std::span<const std::uint8_t, weights::kSignatureSize> signature) {
            const auto* public_key = static_cast<const PublicKey*>(context);
            return crypto_sign_verify_detached(signature.data(), message.data(), message.size(),
                                               public_key->data()) == 0;
          },
          &key};
}

std::string key_fingerprint(const PublicKey& key) {
  std::string text = weights::key_file_text(weights::KeyKind::public_key, key);
  return text.substr(weights::kPublicKeyKind.size() + 1, 2 * key.size());
}

}  // namespace ep
