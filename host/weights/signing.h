// Ed25519 signing of weights files (libsodium): key pairs for `ep keygen`, signing for
// `ep export --key`, and the verifier the weights reader takes (shared/weights/weights_file.h).
//
// Key files are text: a first line naming the kind, then the key in hex.
//   ep-ed25519-secret-key   64 bytes (libsodium's secret key: seed, then public key); mode 0600
//   ep-ed25519-public-key   32 bytes
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "shared/weights/weights_file.h"

namespace ep {

using PublicKey = std::array<std::uint8_t, 32>;
using SecretKey = std::array<std::uint8_t, 64>;

struct KeyPairFiles {
  std::filesystem::path secret_key;  // DIR/signing.key
  std::filesystem::path public_key;  // DIR/signing.pub
};

// Creates a new key pair in `folder` (which must exist). Refuses to overwrite existing key
// files: a lost secret key cannot be recovered. Throws InputError naming the problem.
KeyPairFiles generate_key_pair(const std::filesystem::path& folder);

SecretKey read_secret_key(const std::filesystem::path& path);
// Reads a public key file, or the public half of a secret key file.
PublicKey read_public_key(const std::filesystem::path& path);

// Fills the last kSignatureSize bytes of a file written with the signed flag: the signature of
// every byte before them.
void sign_weights_file(std::span<std::uint8_t> file, const SecretKey& key);

// A verifier for the reader that accepts signatures made with `key`'s secret half. `key` must
// outlive it.
weights::SignatureVerifier signature_verifier(const PublicKey& key);

// Lower-case hex of a key, e.g. to print which key a file was checked with.
std::string key_fingerprint(const PublicKey& key);

}  // namespace ep
