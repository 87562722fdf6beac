// Deterministic pseudo-random numbers whose values are fixed by this file alone.
//
// std::uniform_real_distribution and friends are implementation-defined, so a seed would give
// different initial angles with another standard library. SplitMix64 (Steele, Lea, Flood 2014)
// is fully specified, passes BigCrush, and one 64-bit state makes it cheap to seed per episode.
#pragma once

#include <cstdint>

namespace ep {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t value = state_;
    value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
    value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
    return value ^ (value >> 31);
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // The whole state, for checkpoints: from_state(state()) continues the same sequence.
  std::uint64_t state() const { return state_; }
  static Random from_state(std::uint64_t state) { return Random(state); }

 private:
  std::uint64_t state_;
};

}  // namespace ep
