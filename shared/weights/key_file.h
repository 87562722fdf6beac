// Signing key files for weights (ep keygen writes them; the exporter, ep inspect and the
// firmware read them). Text: a first line naming the kind, then the key in lower-case hex.
//   ep-ed25519-secret-key   64 bytes: libsodium's secret key, the seed then the public key
//   ep-ed25519-public-key   32 bytes
// Parsing only; the cryptography is the platform's (libsodium on the host and Linux targets).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace ep::weights {

inline constexpr std::string_view kSecretKeyKind = "ep-ed25519-secret-key";
inline constexpr std::string_view kPublicKeyKind = "ep-ed25519-public-key";
inline constexpr std::size_t kPublicKeySize = 32;
inline constexpr std::size_t kSecretKeySize = 64;

enum class KeyKind { secret, public_key };

struct KeyFile {
  KeyKind kind = KeyKind::public_key;
  std::array<std::uint8_t, kSecretKeySize> bytes{};  // the first 32 for a public key

  // The public key: itself, or the second half of a libsodium secret key.
  std::array<std::uint8_t, kPublicKeySize> public_key() const {
    std::array<std::uint8_t, kPublicKeySize> key{};
    const std::size_t offset = kind == KeyKind::secret ? kSecretKeySize - kPublicKeySize : 0;
    for (std::size_t index = 0; index < key.size(); ++index) key[index] = bytes[offset + index];
    return key;
  }
};

namespace detail {

constexpr int hex_digit(char character) {
  if (character >= '0' && character <= '9') return character - '0';
  if (character >= 'a' && character <= 'f') return character - 'a' + 10;
  if (character >= 'A' && character <= 'F') return character - 'A' + 10;
  return -1;
}

}  // namespace detail

// Parses a key file's text. False when the first line is neither kind or the second line is
// not exactly that kind's key in hex.
inline bool parse_key_file(std::string_view text, KeyFile& key) {
  const std::size_t first_end = text.find('\n');
  if (first_end == std::string_view::npos) return false;
  const std::string_view kind = text.substr(0, first_end);
  std::string_view hex = text.substr(first_end + 1);
  const std::size_t second_end = hex.find('\n');
  if (second_end != std::string_view::npos) {
    if (hex.substr(second_end + 1).find_first_not_of("\r\n \t") != std::string_view::npos) {
      return false;
    }
    hex = hex.substr(0, second_end);
  }
  std::size_t size = 0;
  if (kind == kSecretKeyKind) {
    key.kind = KeyKind::secret;
    size = kSecretKeySize;
  } else if (kind == kPublicKeyKind) {
    key.kind = KeyKind::public_key;
    size = kPublicKeySize;
  } else {
    return false;
  }
  if (hex.size() != 2 * size) return false;
  key.bytes = {};
  for (std::size_t index = 0; index < size; ++index) {
    const int high = detail::hex_digit(hex[2 * index]);
    const int low = detail::hex_digit(hex[2 * index + 1]);
    if (high < 0 || low < 0) return false;
    key.bytes[index] = std::uint8_t(high * 16 + low);
  }
  return true;
}

inline std::string key_file_text(KeyKind kind, std::span<const std::uint8_t> key) {
  constexpr char kDigits[] = "0123456789abcdef";
  std::string text(kind == KeyKind::secret ? kSecretKeyKind : kPublicKeyKind);
  text += '\n';
  for (const std::uint8_t byte : key) {
    text += kDigits[byte >> 4];
    text += kDigits[byte & 0xF];
  }
  return text + '\n';
}

}  // namespace ep::weights
