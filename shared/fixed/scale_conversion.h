// Between real numbers and the fixed-point representation: for the exporter, which chooses
// scales, and for the edges of the firmware (sensor values in, torque commands out). The
// controller's own path (shared/fixed/fixed_controller.h) never needs these.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "shared/fixed/fixed_point.h"

namespace ep::fixed {

// The real value of a scale: significand * 2^exponent.
inline double scale_value(const TensorScale& scale) {
  return std::ldexp(double(scale.significand), scale.exponent);
}

namespace detail {

// value = significand * 2^exponent with significand in [2^14, 2^15), rounded to nearest.
inline bool normalize_15_bits(double value, std::int32_t& significand, std::int32_t& exponent) {
  if (!(value > 0.0) || !std::isfinite(value)) return false;
  int binary_exponent = 0;
  const double fraction = std::frexp(value, &binary_exponent);  // value = fraction * 2^e
  auto rounded = std::int32_t(std::lround(fraction * 32768.0));  // [2^14, 2^15]
  if (rounded == 32768) {
    rounded = 16384;
    ++binary_exponent;
  }
  significand = rounded;
  exponent = binary_exponent - 15;
  return true;
}

}  // namespace detail

// The representable scale nearest to `value` (> 0), or none outside the format's range.
inline std::optional<TensorScale> tensor_scale_from_real(double value) {
  TensorScale scale{};
  if (!detail::normalize_15_bits(value, scale.significand, scale.exponent) ||
      !valid_scale(scale)) {
    return std::nullopt;
  }
  return scale;
}

// The requantizer whose multiplier * 2^-shift is nearest to `multiplier` (> 0), or none when
// it needs a shift outside [1, 62] (a ratio of scales of 2^14 or more, or below 2^-48).
inline std::optional<Requantizer> requantizer_from_real(double multiplier) {
  std::int32_t significand = 0;
  std::int32_t exponent = 0;
  if (!detail::normalize_15_bits(multiplier, significand, exponent)) return std::nullopt;
  const Requantizer requantizer{significand, -exponent};
  if (!valid_requantizer(requantizer)) return std::nullopt;
  return requantizer;
}

// A real number of quantization steps to int16: rounded to nearest (halves away from zero) and
// saturated; NaN gives the lower bound, never a random value. `Real` is double on the host and
// float on the robot; every int16 quantization goes through here.
template <typename Real>
inline std::int16_t round_to_int16(Real steps) {
  // Saturate first: lround of a value beyond long's range is undefined.
  if (!(steps > Real(std::numeric_limits<std::int16_t>::min()))) {
    return std::numeric_limits<std::int16_t>::min();
  }
  if (steps >= Real(std::numeric_limits<std::int16_t>::max())) {
    return std::numeric_limits<std::int16_t>::max();
  }
  return std::int16_t(std::lround(steps));
}

// round(value / scale), saturated to int16.
inline std::int16_t quantize_int16(double value, const TensorScale& scale) {
  return round_to_int16(value / scale_value(scale));
}

inline double dequantize(std::int64_t value, const TensorScale& scale) {
  return double(value) * scale_value(scale);
}

}  // namespace ep::fixed
