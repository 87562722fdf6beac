// SHA-256 (shared/util/sha256.h) against the FIPS 180-4 / NIST example vectors.
#include "shared/util/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace ep::util {
namespace {

std::string hex_of(std::string_view text) {
  Sha256 hash;
  hash.update(text);
  const auto hex = to_hex(hash.finish());
  return std::string(hex.begin(), hex.end());
}

TEST(Sha256, MatchesTheNistExampleVectors) {
  EXPECT_EQ(hex_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, MillionAsInPiecesOfAnySize) {
  Sha256 hash;
  const std::string chunk(997, 'a');  // a prime, so chunks straddle block boundaries
  std::size_t remaining = 1000000;
  while (remaining > 0) {
    const std::size_t take = std::min(remaining, chunk.size());
    hash.update(chunk.data(), take);
    remaining -= take;
  }
  const auto hex = to_hex(hash.finish());
  EXPECT_EQ(std::string(hex.begin(), hex.end()),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace
}  // namespace ep::util
