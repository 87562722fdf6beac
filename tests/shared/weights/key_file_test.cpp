// Key files (shared/weights/key_file.h): what key_file_text writes parses back; anything that is
// not exactly a key of the named kind is refused; a secret key yields its public half.
#include "shared/weights/key_file.h"

#include <gtest/gtest.h>

namespace ep::weights {
namespace {

TEST(KeyFile, RoundTripsBothKinds) {
  std::array<std::uint8_t, kSecretKeySize> secret{};
  for (std::size_t index = 0; index < secret.size(); ++index) secret[index] = std::uint8_t(index * 7);
  KeyFile key;
  ASSERT_TRUE(parse_key_file(key_file_text(KeyKind::secret, secret), key));
  EXPECT_EQ(key.kind, KeyKind::secret);
  EXPECT_EQ(key.bytes, secret);
  const auto public_half = key.public_key();
  EXPECT_EQ(public_half[0], secret[32]);
  EXPECT_EQ(public_half[31], secret[63]);
  ASSERT_TRUE(parse_key_file(key_file_text(KeyKind::public_key, public_half), key));
  EXPECT_EQ(key.kind, KeyKind::public_key);
  EXPECT_EQ(key.public_key(), public_half);
}

TEST(KeyFile, RefusesAnythingElse) {
  const std::string good = key_file_text(KeyKind::public_key, std::array<std::uint8_t, 32>{});
  KeyFile key;
  EXPECT_TRUE(parse_key_file(good, key));
  EXPECT_FALSE(parse_key_file("", key));
  EXPECT_FALSE(parse_key_file("ep-ed25519-public-key", key));
  EXPECT_FALSE(parse_key_file("ssh-ed25519 AAAA\n" + good.substr(22), key));
  EXPECT_FALSE(parse_key_file(good.substr(0, good.size() - 3) + "\n", key));  // one digit short
  std::string bad_digit = good;
  bad_digit[30] = 'g';
  EXPECT_FALSE(parse_key_file(bad_digit, key));
  EXPECT_FALSE(parse_key_file(good + "trailing\n", key));
  // A secret key's kind with a public key's length.
  EXPECT_FALSE(parse_key_file("ep-ed25519-secret-key\n" + good.substr(22), key));
}

}  // namespace
}  // namespace ep::weights
