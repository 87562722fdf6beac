// The weights file (shared/weights/weights_file.h): what is written reads back the same, and
// every kind of bad file is refused with its own error, never read past its end.
#include "shared/weights/weights_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "tests/support/random_weights.h"

namespace ep::weights {
namespace {

using fixed::ControllerWeights;

ReadResult read(const std::vector<std::uint8_t>& bytes, const SignatureVerifier* verifier,
                ControllerWeights& weights) {
  return read_weights(bytes, verifier, weights);
}

// Recomputes the CRC of an unsigned file after a test edited its fields.
void expect_same(const ControllerWeights& a, const ControllerWeights& b) {
  EXPECT_EQ(test::encode(a), test::encode(b));
}

TEST(WeightsFile, ReadsBackWhatWasWrittenForEveryModeAndShape) {
  std::mt19937_64 random(1);
  for (const test::WeightsKind mode : test::kWeightsKinds) {
    for (std::initializer_list<int> hidden : {std::initializer_list<int>{1}, {32}, {16, 16},
                                              {64, 64, 64}}) {
      const ControllerWeights written = test::random_weights(random, mode, hidden);
      const std::vector<std::uint8_t> bytes = test::encode(written);
      ASSERT_FALSE(bytes.empty());
      ASSERT_LE(bytes.size(), kMaxFileSize);
      ControllerWeights read_back;
      const ReadResult result = read(bytes, nullptr, read_back);
      ASSERT_TRUE(result.ok()) << read_error_message(result.error) << " at " << result.offset;
      EXPECT_FALSE(result.signature_present);
      expect_same(written, read_back);
      EXPECT_EQ(read_back.layers[0].weights, written.layers[0].weights);
      EXPECT_EQ(read_back.actuators[3].direction, written.actuators[3].direction);
      EXPECT_EQ(read_back.actuators[4].no_load_speed_rad_s, written.actuators[4].no_load_speed_rad_s);
    }
  }
}

TEST(WeightsFile, RefusesEveryTruncationOfAValidFile) {
  std::mt19937_64 random(2);
  const std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  ControllerWeights weights;
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(length));
    const ReadResult result = read(cut, nullptr, weights);
    ASSERT_EQ(result.error, length < kHeaderSize ? ReadError::too_short : ReadError::truncated)
        << "length " << length;
  }
}

TEST(WeightsFile, DetectsEverySingleByteCorruption) {
  std::mt19937_64 random(3);
  const std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kEmulated, {2}));
  ControllerWeights weights;
  for (std::size_t position = 0; position < bytes.size(); ++position) {
    std::vector<std::uint8_t> corrupted = bytes;
    corrupted[position] ^= std::uint8_t(1u << (position % 8));
    ASSERT_FALSE(read(corrupted, nullptr, weights).ok()) << "byte " << position;
  }
}

TEST(WeightsFile, NamesTheProblemOfABadHeader) {
  std::mt19937_64 random(4);
  const std::vector<std::uint8_t> good =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  ControllerWeights weights;
  auto error_after = [&](auto edit) {
    std::vector<std::uint8_t> bytes = good;
    edit(bytes);
    return read(bytes, nullptr, weights).error;
  };
  EXPECT_EQ(error_after([](auto& b) { b[1] = 'X'; }), ReadError::bad_magic);
  EXPECT_EQ(error_after([](auto& b) { b[8] = 3; test::reseal(b); }), ReadError::unsupported_version);
  EXPECT_EQ(error_after([](auto& b) { b[10] = 0x04; test::reseal(b); }), ReadError::unknown_flags);
  EXPECT_EQ(error_after([](auto& b) { b.push_back(0); }), ReadError::trailing_bytes);
  EXPECT_EQ(error_after([](auto& b) { b[200] ^= 0xFF; }), ReadError::bad_crc);
  EXPECT_EQ(error_after([](auto& b) { b[16] = 7; test::reseal(b); }), ReadError::bad_mode);
  EXPECT_EQ(error_after([](auto& b) { b[17] = 5; test::reseal(b); }), ReadError::bad_shape);
  EXPECT_EQ(error_after([](auto& b) { b[18] = 11; test::reseal(b); }), ReadError::bad_shape);
  EXPECT_EQ(error_after([](auto& b) { b[19] = 4; test::reseal(b); }), ReadError::bad_shape);
  EXPECT_EQ(error_after([](auto& b) { b[20] = 1; b[21] = 0; b[22] = 0; b[23] = 0; test::reseal(b); }),
            ReadError::bad_control_period);
  EXPECT_EQ(error_after([](auto& b) { b[88] = 0; b[89] = 0; test::reseal(b); }), ReadError::bad_scale);
  EXPECT_EQ(error_after([](auto& b) { b[104 + kActuatorSize] = b[104]; test::reseal(b); }),
            ReadError::bad_actuator);  // duplicate CAN id
  EXPECT_EQ(error_after([](auto& b) { b[105] = 0; test::reseal(b); }), ReadError::bad_actuator);
  // The no-load speed (f32 at byte 8 of an actuator): zero, negative or NaN is refused.
  EXPECT_EQ(error_after([](auto& b) { std::fill_n(b.begin() + 112, 4, 0); test::reseal(b); }),
            ReadError::bad_actuator);
  EXPECT_EQ(error_after([](auto& b) { b[115] |= 0x80; test::reseal(b); }), ReadError::bad_actuator);
  EXPECT_EQ(error_after([](auto& b) { std::fill_n(b.begin() + 112, 4, 0xFF); test::reseal(b); }),
            ReadError::bad_actuator);
}

TEST(WeightsFile, AFlippedBitInTheVersionIsCorruptionNotAnotherFormat) {
  std::mt19937_64 random(6);
  std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  for (const std::size_t position : {std::size_t(8), std::size_t(9)}) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> flipped = bytes;
      flipped[position] ^= std::uint8_t(1u << bit);
      ControllerWeights weights;
      const ReadResult result = read(flipped, nullptr, weights);
      EXPECT_EQ(result.error, ReadError::bad_crc) << "byte " << position << " bit " << bit;
      std::array<char, 160> text{};
      describe_read_result(result, text);
      EXPECT_NE(std::string(text.data()).find("corrupted"), std::string::npos) << text.data();
    }
  }
}

TEST(WeightsFile, AFormatOneFileIsRefusedWithItsVersionNamed) {
  std::mt19937_64 random(4);
  std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  bytes[8] = 1;
  test::reseal(bytes);
  ControllerWeights weights;
  const ReadResult result = read(bytes, nullptr, weights);
  EXPECT_EQ(result.error, ReadError::unsupported_version);
  EXPECT_EQ(result.version, 1u);
  std::array<char, 160> text{};
  describe_read_result(result, text);
  EXPECT_NE(std::string(text.data()).find("format version 1"), std::string::npos) << text.data();
  EXPECT_NE(std::string(text.data()).find("version 2"), std::string::npos) << text.data();
}

TEST(WeightsFile, NamesTheProblemOfABadLayer) {
  std::mt19937_64 random(5);
  const std::vector<std::uint8_t> good =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  ControllerWeights weights;
  auto error_after = [&](std::size_t offset, std::uint8_t value) {
    std::vector<std::uint8_t> bytes = good;
    bytes[offset] = value;
    test::reseal(bytes);
    return read(bytes, nullptr, weights).error;
  };
  const std::size_t layer = kHeaderSize;
  EXPECT_EQ(error_after(layer, 13), ReadError::bad_shape);      // inputs != input count
  EXPECT_EQ(error_after(layer + 2, 2), ReadError::bad_shape);   // width changes the chain
  EXPECT_EQ(error_after(layer + 4, 9), ReadError::bad_activation);
  EXPECT_EQ(error_after(layer + 5, 1), ReadError::bad_layout);  // reserved byte
  EXPECT_EQ(error_after(layer + 10, 0x7F), ReadError::bad_scale);
  EXPECT_EQ(error_after(layer + 28, 0), ReadError::bad_requantizer);  // shift 0
}

TEST(WeightsFile, RefusesAnUnsignedFileWhenAKeyIsRequired) {
  std::mt19937_64 random(6);
  const std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {1}));
  const SignatureVerifier accept_all{[](const void*, auto, auto) { return true; }, nullptr};
  ControllerWeights weights;
  EXPECT_EQ(read(bytes, &accept_all, weights).error, ReadError::unsigned_file);
  EXPECT_TRUE(read(bytes, nullptr, weights).ok());
}

TEST(WeightsFile, ChecksTheSignatureOverHeaderToCrc) {
  std::mt19937_64 random(7);
  std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {1}), true);
  ASSERT_FALSE(bytes.empty());
  // A stand-in signature scheme: the signature is the message's CRC repeated; the real one
  // (Ed25519 through libsodium) is tested with the exporter.
  auto fake_sign = [](std::span<const std::uint8_t> message, std::span<std::uint8_t> signature) {
    const std::uint32_t crc = util::crc32(message);
    for (std::size_t byte = 0; byte < signature.size(); ++byte) {
      signature[byte] = std::uint8_t(crc >> (8 * (byte % 4)));
    }
  };
  const std::size_t signed_size = bytes.size() - kSignatureSize;
  fake_sign(std::span(bytes).first(signed_size), std::span(bytes).subspan(signed_size));
  const SignatureVerifier verifier{
      [](const void*, std::span<const std::uint8_t> message,
         std::span<const std::uint8_t, kSignatureSize> signature) {
        const std::uint32_t crc = util::crc32(message);
        for (std::size_t byte = 0; byte < signature.size(); ++byte) {
          if (signature[byte] != std::uint8_t(crc >> (8 * (byte % 4)))) return false;
        }
        return true;
      },
      nullptr};
  ControllerWeights weights;
  ReadResult result = read(bytes, &verifier, weights);
  ASSERT_TRUE(result.ok()) << read_error_message(result.error);
  EXPECT_TRUE(result.signature_present);
  EXPECT_TRUE(result.signature_verified);
  result = read(bytes, nullptr, weights);
  EXPECT_TRUE(result.ok());
  EXPECT_TRUE(result.signature_present);
  EXPECT_FALSE(result.signature_verified);
  bytes.back() ^= 1;  // the signature itself is outside the CRC
  EXPECT_EQ(read(bytes, &verifier, weights).error, ReadError::bad_signature);
  EXPECT_TRUE(read(bytes, nullptr, weights).ok());
}

TEST(WeightsFile, FailedReadsLeaveNoUsableController) {
  std::mt19937_64 random(8);
  std::vector<std::uint8_t> bytes =
      test::encode(test::random_weights(random, test::kPhysical, {4}));
  bytes[kHeaderSize + 4] = 9;
  test::reseal(bytes);
  ControllerWeights weights = test::random_weights(random, test::kDirect, {2});
  EXPECT_FALSE(read(bytes, nullptr, weights).ok());
  EXPECT_EQ(weights.layer_count, 0);
}

}  // namespace
}  // namespace ep::weights
