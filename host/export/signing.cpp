#include "host/export/signing.h"

#include <sodium.h>

#include <fstream>

#include "host/common/atomic_file.h"
#include "host/common/input_error.h"

namespace ep {
namespace {

constexpr const char* kSecretKind = "ep-ed25519-secret-key";
constexpr const char* kPublicKind = "ep-ed25519-public-key";

static_assert(crypto_sign_PUBLICKEYBYTES == std::tuple_size_v<PublicKey>);
static_assert(crypto_sign_SECRETKEYBYTES == std::tuple_size_v<SecretKey>);
static_assert(crypto_sign_BYTES == weights::kSignatureSize);

void initialize_sodium() {
  if (sodium_init() < 0) throw InputError("libsodium could not be initialized");
}

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string text(bytes.size() * 2 + 1, '\0');
  sodium_bin2hex(text.data(), text.size(), bytes.data(), bytes.size());
  text.pop_back();
  return text;
}

// The kind line and the hex key of a key file.
std::pair<std::string, std::string> read_key_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw InputError("cannot read key file '" + path.string() + "'");
  std::string kind;
  std::string key;
  std::getline(file, kind);
  std::getline(file, key);
  return {kind, key};
}

template <std::size_t Size>
std::array<std::uint8_t, Size> parse_hex_key(const std::string& text,
                                             const std::filesystem::path& path) {
  std::array<std::uint8_t, Size> key{};
  std::size_t length = 0;
  if (text.size() != 2 * Size ||
      sodium_hex2bin(key.data(), key.size(), text.data(), text.size(), nullptr, &length,
                     nullptr) != 0 ||
      length != Size) {
    throw InputError("key file '" + path.string() + "' does not hold a " + std::to_string(Size) +
                     "-byte key in hex on its second line");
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
  write_file_atomically(files.secret_key, std::string(kSecretKind) + "\n" + hex(secret_key) + "\n",
                        0600);
  sodium_memzero(secret_key.data(), secret_key.size());
  write_file_atomically(files.public_key, std::string(kPublicKind) + "\n" + hex(public_key) + "\n");
  return files;
}

SecretKey read_secret_key(const std::filesystem::path& path) {
  const auto [kind, text] = read_key_file(path);
  if (kind != kSecretKind) {
    throw InputError("'" + path.string() + "' is not a secret key file (first line '" +
                     std::string(kSecretKind) + "')");
  }
  return parse_hex_key<64>(text, path);
}

PublicKey read_public_key(const std::filesystem::path& path) {
  const auto [kind, text] = read_key_file(path);
  if (kind == kSecretKind) {
    const SecretKey secret = parse_hex_key<64>(text, path);
    PublicKey key{};
    crypto_sign_ed25519_sk_to_pk(key.data(), secret.data());
    return key;
  }
  if (kind != kPublicKind) {
    throw InputError("'" + path.string() + "' is not a key file (first line '" +
                     std::string(kPublicKind) + "' or '" + kSecretKind + "')");
  }
  return parse_hex_key<32>(text, path);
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

std::string key_fingerprint(const PublicKey& key) { return hex(key); }

}  // namespace ep
