// Standard normal samples from ep::Random, by Marsaglia's polar method: fully specified here, so
// a seed gives the same samples with any standard library (std::normal_distribution's algorithm
// is implementation-defined). Uses only log and sqrt of libm.
#pragma once

#include <cmath>
#include <cstdint>

#include "host/common/random.h"

namespace ep {

class NormalRandom {
 public:
  explicit NormalRandom(std::uint64_t seed) : uniform_(seed) {}

  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform_.uniform() - 1.0;
      v = 2.0 * uniform_.uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }

  // The complete state, for checkpoints.
  struct State {
    std::uint64_t uniform_state;
    bool has_spare;
    double spare;
  };
  State state() const { return {uniform_.state(), has_spare_, spare_}; }
  void restore(const State& state) {
    uniform_ = Random::from_state(state.uniform_state);
    has_spare_ = state.has_spare;
    spare_ = state.spare;
  }

 private:
  Random uniform_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace ep
