// The fixed-point tanh (shared/fixed/tanh_table.h): every one of the 65536 inputs within the
// stated error bound, the literal table equal to std::tanh's samples, odd and monotone.
#include "shared/fixed/tanh_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ep::fixed {
namespace {

TEST(TanhTable, SamplesAreRoundedTanhOnAOneThirtySecondGrid) {
  for (std::size_t index = 0; index < kTanhTable.size(); ++index) {
    const double sample = std::round(32768.0 * std::tanh(double(index) / kTanhSamplesPerUnit));
    EXPECT_EQ(kTanhTable[index], std::int16_t(std::min(sample, 32767.0))) << "sample " << index;
  }
}

TEST(TanhQ15, IsWithinItsErrorBoundForEveryInput) {
  double worst = 0.0;
  for (int input = -32768; input <= 32767; ++input) {
    const double exact = std::tanh(double(input) / 4096.0);
    const double value = double(tanh_q15(std::int16_t(input))) / 32768.0;
    worst = std::max(worst, std::fabs(value - exact));
  }
  EXPECT_LE(worst, 1.5e-4);
  std::printf("fixed-point tanh: largest error %.3g over all 65536 inputs\n", worst);
}

TEST(TanhQ15, IsOddAndNonDecreasing) {
  for (int input = -32767; input <= 32767; ++input) {
    ASSERT_EQ(tanh_q15(std::int16_t(input)), -tanh_q15(std::int16_t(-input)));
    if (input > -32767) {
      ASSERT_GE(tanh_q15(std::int16_t(input)), tanh_q15(std::int16_t(input - 1)));
    }
  }
  EXPECT_EQ(tanh_q15(-32768), -32767);
  EXPECT_EQ(tanh_q15(0), 0);
}

}  // namespace
}  // namespace ep::fixed
