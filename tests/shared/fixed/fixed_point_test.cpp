// Requantization, saturation and scale conversion (shared/fixed/fixed_point.h,
// scale_conversion.h): exact within half a step, and defined for every input.
#include "shared/fixed/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "shared/fixed/scale_conversion.h"

namespace ep::fixed {
namespace {

TEST(Requantize, IsWithinHalfAStepOfTheExactProductOnRandomCases) {
  std::mt19937_64 random(20261212);
  std::uniform_int_distribution<std::int64_t> accumulator(-(std::int64_t(1) << 40),
                                                          std::int64_t(1) << 40);
  std::uniform_int_distribution<std::int32_t> multiplier(kRequantizeMultiplierMin,
                                                         kRequantizeMultiplierMax);
  std::uniform_int_distribution<std::int32_t> shift(kRequantizeShiftMin, kRequantizeShiftMax);
  for (int trial = 0; trial < 200000; ++trial) {
    const Requantizer requantizer{multiplier(random), shift(random)};
    const std::int64_t value = accumulator(random);
    const long double exact = (long double)value * requantizer.multiplier /
                              std::ldexp((long double)1, requantizer.shift);
    const std::int64_t result = requantize(value, requantizer);
    ASSERT_LE(std::fabs((long double)result - exact), 0.5L)
        << value << " * " << requantizer.multiplier << " >> " << requantizer.shift;
  }
}

TEST(Requantize, RoundsHalvesUpward) {
  const Requantizer half{1 << 14, 15};  // multiplies by exactly 1/2
  EXPECT_EQ(requantize(3, half), 2);    // 1.5 -> 2
  EXPECT_EQ(requantize(-3, half), -1);  // -1.5 -> -1
  EXPECT_EQ(requantize(4, half), 2);
}

TEST(Requantize, ClampsExtremeAccumulatorsInsteadOfOverflowing) {
  const Requantizer largest{kRequantizeMultiplierMax, kRequantizeShiftMin};
  const std::int64_t top = requantize(std::numeric_limits<std::int64_t>::max(), largest);
  const std::int64_t bottom = requantize(std::numeric_limits<std::int64_t>::min(), largest);
  EXPECT_EQ(top, (kAccumulatorLimit * kRequantizeMultiplierMax + 1) >> 1);
  EXPECT_EQ(bottom, (-kAccumulatorLimit * kRequantizeMultiplierMax + 1) >> 1);
  EXPECT_EQ(requantize_int16(std::numeric_limits<std::int64_t>::max(), largest), 32767);
  EXPECT_EQ(requantize_int16(std::numeric_limits<std::int64_t>::min(), largest), -32768);
}

TEST(SaturateInt16, ClampsToTheInt16Range) {
  EXPECT_EQ(saturate_int16(40000), 32767);
  EXPECT_EQ(saturate_int16(-40000), -32768);
  EXPECT_EQ(saturate_int16(-123), -123);
}

TEST(ScaleConversion, RepresentsRandomScalesToFifteenBits) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> exponent(-20.0, 10.0);
  for (int trial = 0; trial < 10000; ++trial) {
    const double value = std::pow(2.0, exponent(random));
    const auto scale = tensor_scale_from_real(value);
    ASSERT_TRUE(scale.has_value());
    EXPECT_TRUE(valid_scale(*scale));
    EXPECT_LE(std::fabs(scale_value(*scale) / value - 1.0), std::ldexp(1.0, -15));
    const auto requantizer = requantizer_from_real(value * 1e-3);
    ASSERT_TRUE(requantizer.has_value());
    const double represented =
        std::ldexp(double(requantizer->multiplier), -requantizer->shift);
    EXPECT_LE(std::fabs(represented / (value * 1e-3) - 1.0), std::ldexp(1.0, -15));
  }
}

TEST(ScaleConversion, RefusesWhatTheFormatCannotHold) {
  EXPECT_FALSE(tensor_scale_from_real(0.0).has_value());
  EXPECT_FALSE(tensor_scale_from_real(-1.0).has_value());
  EXPECT_FALSE(tensor_scale_from_real(std::nan("")).has_value());
  EXPECT_FALSE(tensor_scale_from_real(1e30).has_value());
  EXPECT_FALSE(requantizer_from_real(1e5).has_value());   // needs a left shift
  EXPECT_FALSE(requantizer_from_real(1e-20).has_value());  // below 2^-48
  EXPECT_TRUE(requantizer_from_real(1.0).has_value());
}

TEST(ScaleConversion, QuantizesWithRoundingAndSaturation) {
  const TensorScale millis = *tensor_scale_from_real(1.0 / 1024.0);
  EXPECT_EQ(quantize_int16(0.5, millis), 512);
  EXPECT_EQ(quantize_int16(-0.5, millis), -512);
  EXPECT_EQ(quantize_int16(100.0, millis), 32767);
  EXPECT_EQ(quantize_int16(-100.0, millis), -32768);
  EXPECT_DOUBLE_EQ(dequantize(512, millis), 0.5);
}

// The host (double) and the robot (float) round and saturate the same way.
template <typename Real>
void check_round_to_int16() {
  EXPECT_EQ(round_to_int16(Real(2.5)), 3);
  EXPECT_EQ(round_to_int16(Real(-2.5)), -3);
  EXPECT_EQ(round_to_int16(Real(-2.49)), -2);
  EXPECT_EQ(round_to_int16(Real(32766.6)), 32767);
  EXPECT_EQ(round_to_int16(Real(32767.5)), 32767);
  EXPECT_EQ(round_to_int16(Real(-32768.4)), -32768);
  EXPECT_EQ(round_to_int16(Real(-1e30)), -32768);
  EXPECT_EQ(round_to_int16(Real(1e30)), 32767);
  EXPECT_EQ(round_to_int16(std::numeric_limits<Real>::infinity()), 32767);
  EXPECT_EQ(round_to_int16(std::numeric_limits<Real>::quiet_NaN()), -32768);
}

TEST(ScaleConversion, RoundsHalvesAwayFromZeroAndSaturatesNaNLow) {
  check_round_to_int16<double>();
  check_round_to_int16<float>();
}

}  // namespace
}  // namespace ep::fixed
