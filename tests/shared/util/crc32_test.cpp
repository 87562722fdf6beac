// CRC-32 (shared/util/crc32.h) against the standard check value and zlib's results.
#include "shared/util/crc32.h"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace ep::util {
namespace {

std::uint32_t crc_of(std::string_view text) {
  return crc32(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc_of(""), 0u);
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(Crc32, ContinuesARunningCrcAcrossPieces) {
  const std::string_view text = "The quick brown fox jumps over the lazy dog";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  const std::uint32_t first = crc32(std::span(bytes, 10));
  EXPECT_EQ(crc32(std::span(bytes + 10, text.size() - 10), first), crc_of(text));
}

}  // namespace
}  // namespace ep::util
