// tanh for the fixed-point controller: a table of 257 samples on [0, 8] with linear
// interpolation, odd symmetry for negative inputs. No floating point.
//
// Input Q3.12 (x = q / 4096, so |x| < 8; tanh(8) = 1 - 2.3e-7, saturated), output Q0.15
// (y = q / 32768, at most 32767). Samples T[i] = round(32768 tanh(i / 32)), capped at 32767.
// Error bound, checked exhaustively over all 65536 inputs by the tests: |y - tanh(x)| <= 1.5e-4
// (measured 1.15e-4): interpolation error h^2/8 max|tanh''| = 9.4e-5 for h = 1/32, plus the
// rounding of the samples and of the result.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ep::fixed {

inline constexpr int kTanhInputFractionBits = 12;   // Q3.12
inline constexpr int kTanhOutputFractionBits = 15;  // Q0.15
inline constexpr int kTanhSamplesPerUnit = 32;
// Inputs per table interval: 2^12 / 32 = 128 = 2^7.
inline constexpr int kTanhSampleShift = kTanhInputFractionBits - 5;
static_assert((1 << 5) == kTanhSamplesPerUnit);

// round(32768 tanh(i / 32)) for i = 0..256, capped at 32767; generated once, checked by
// tests/shared/fixed/tanh_table_test.cpp against std::tanh.
inline constexpr std::array<std::int16_t, 257> kTanhTable = {
    0, 1024, 2045, 3063, 4075, 5079, 6073, 7056, 8025, 8980, 9919, 10840,
    11743, 12625, 13486, 14326, 15143, 15936, 16706, 17452, 18173, 18870, 19542, 20189,
    20813, 21411, 21986, 22538, 23066, 23571, 24054, 24516, 24956, 25376, 25776, 26157,
    26519, 26864, 27191, 27502, 27797, 28076, 28341, 28592, 28830, 29055, 29268, 29470,
    29660, 29840, 30010, 30170, 30322, 30465, 30600, 30727, 30847, 30960, 31067, 31167,
    31262, 31351, 31435, 31515, 31589, 31659, 31726, 31788, 31846, 31901, 31953, 32002,
    32048, 32091, 32132, 32170, 32206, 32240, 32271, 32301, 32329, 32356, 32381, 32404,
    32426, 32447, 32466, 32484, 32501, 32517, 32532, 32547, 32560, 32573, 32584, 32596,
    32606, 32616, 32625, 32634, 32642, 32649, 32657, 32663, 32670, 32676, 32681, 32686,
    32691, 32696, 32700, 32704, 32708, 32712, 32715, 32718, 32721, 32724, 32727, 32729,
    32732, 32734, 32736, 32738, 32740, 32741, 32743, 32745, 32746, 32747, 32749, 32750,
    32751, 32752, 32753, 32754, 32755, 32755, 32756, 32757, 32758, 32758, 32759, 32759,
    32760, 32760, 32761, 32761, 32762, 32762, 32762, 32763, 32763, 32763, 32764, 32764,
    32764, 32764, 32765, 32765, 32765, 32765, 32765, 32766, 32766, 32766, 32766, 32766,
    32766, 32766, 32766, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767, 32767,
    32767, 32767, 32767, 32767, 32767,
};

// tanh(x) in Q0.15 for x in Q3.12.
constexpr std::int16_t tanh_q15(std::int16_t x_q12) {
  const bool negative = x_q12 < 0;
  // |-32768| does not fit in int16 and is past the last interval; 32767 is the same tanh.
  const std::int32_t magnitude = negative ? (x_q12 == -32768 ? 32767 : -std::int32_t(x_q12))
                                          : std::int32_t(x_q12);
  const std::int32_t index = magnitude >> kTanhSampleShift;
  const std::int32_t fraction = magnitude & ((1 << kTanhSampleShift) - 1);
  const std::int32_t low = kTanhTable[std::size_t(index)];
  const std::int32_t high = kTanhTable[std::size_t(index) + 1];
  const std::int32_t value =
      low + (((high - low) * fraction + (1 << (kTanhSampleShift - 1))) >> kTanhSampleShift);
  return std::int16_t(negative ? -value : value);
}

}  // namespace ep::fixed
