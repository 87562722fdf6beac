// Integer arithmetic of the fixed-point controller: saturation and requantization.
//
// Every tensor t holds int16 values q with real value q * s_t (symmetric, no zero point). A
// product of two tensors accumulates in int64 at scale s_a * s_b and is brought to the scale of
// its output by a Requantizer: q_out = round(acc * multiplier * 2^-shift), where
// multiplier * 2^-shift approximates s_a * s_b / s_out to 15 significant bits (relative error
// at most 2^-15). No floating point and no undefined behaviour for any input: the accumulator
// is clamped to +-2^47 before the multiply so the product stays below 2^62.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

namespace ep::fixed {

// The real scale of a tensor, significand * 2^exponent, kept as integers so files and the
// firmware never need floating point to carry it. Normalized: significand in
// [kScaleSignificandMin, kScaleSignificandMax].
struct TensorScale {
  std::int32_t significand;
  std::int32_t exponent;
  bool operator==(const TensorScale&) const = default;
};

inline constexpr std::int32_t kScaleSignificandMin = 1 << 14;
inline constexpr std::int32_t kScaleSignificandMax = (1 << 15) - 1;
// Exponents of scales the format accepts: 2^-80 .. 2^40 covers any physical quantity here.
inline constexpr std::int32_t kScaleExponentMin = -80;
inline constexpr std::int32_t kScaleExponentMax = 40;

constexpr bool valid_scale(const TensorScale& scale) {
  return scale.significand >= kScaleSignificandMin && scale.significand <= kScaleSignificandMax &&
         scale.exponent >= kScaleExponentMin && scale.exponent <= kScaleExponentMax;
}

// acc (scale s_in) -> round(acc * multiplier * 2^-shift) (scale s_out).
struct Requantizer {
  std::int32_t multiplier;  // [kRequantizeMultiplierMin, kRequantizeMultiplierMax]
  std::int32_t shift;       // [kRequantizeShiftMin, kRequantizeShiftMax]
  bool operator==(const Requantizer&) const = default;
};

inline constexpr std::int32_t kRequantizeMultiplierMin = 1 << 14;
inline constexpr std::int32_t kRequantizeMultiplierMax = (1 << 15) - 1;
inline constexpr std::int32_t kRequantizeShiftMin = 1;
inline constexpr std::int32_t kRequantizeShiftMax = 62;
inline constexpr std::int64_t kAccumulatorLimit = (std::int64_t(1) << 47) - 1;

constexpr bool valid_requantizer(const Requantizer& requantizer) {
  return requantizer.multiplier >= kRequantizeMultiplierMin &&
         requantizer.multiplier <= kRequantizeMultiplierMax &&
         requantizer.shift >= kRequantizeShiftMin && requantizer.shift <= kRequantizeShiftMax;
}

constexpr std::int16_t saturate_int16(std::int64_t value) {
  return std::int16_t(std::clamp<std::int64_t>(value, std::numeric_limits<std::int16_t>::min(),
                                               std::numeric_limits<std::int16_t>::max()));
}

// round(acc * multiplier / 2^shift), halves rounded up. Needs a valid requantizer.
constexpr std::int64_t requantize(std::int64_t accumulator, const Requantizer& requantizer) {
  const std::int64_t clamped = std::clamp(accumulator, -kAccumulatorLimit, kAccumulatorLimit);
  const std::int64_t product = clamped * requantizer.multiplier;  // |product| < 2^62
  const std::int64_t half = std::int64_t(1) << (requantizer.shift - 1);
  // C++20 defines >> of a negative value as an arithmetic shift (floor division by 2^shift).
  return (product + half) >> requantizer.shift;
}

constexpr std::int16_t requantize_int16(std::int64_t accumulator, const Requantizer& requantizer) {
  return saturate_int16(requantize(accumulator, requantizer));
}

}  // namespace ep::fixed
