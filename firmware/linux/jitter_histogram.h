// Tick-start lateness, binned by microsecond in fixed storage: the loop records into it with no
// allocation; p50, p99 and the maximum come out at the end (docs/design.md 8.3: count overruns
// and jitter).
#pragma once

#include <array>
#include <cstdint>

namespace ep::firmware {

class JitterHistogram {
 public:
  static constexpr std::int64_t kBinNs = 1000;
  static constexpr std::size_t kBins = 20000;  // 0 .. 20 ms; later goes to the last bin

  void record(std::int64_t late_ns) {
    const std::int64_t clamped = late_ns < 0 ? 0 : late_ns;
    const std::size_t bin = std::size_t(clamped / kBinNs);
    ++bins_[bin < kBins ? bin : kBins - 1];
    ++count_;
    if (clamped > max_ns_) max_ns_ = clamped;
  }
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // An upper bound of the given quantile (0..1) [ns]: the upper edge of the bin that holds it,
  // but never more than the largest lateness recorded, so that p50 <= p99 <= max always holds
  // in what is printed (a bin edge alone could exceed the maximum).
  std::int64_t quantile_ns(double quantile) const {
    if (count_ == 0) return 0;
    const auto target = std::uint64_t(quantile * double(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < kBins; ++bin) {
      seen += bins_[bin];
      if (seen >= target) {
        // The last bin also holds everything later: only the maximum bounds it.
        const std::int64_t upper_edge_ns = std::int64_t(bin + 1) * kBinNs;
        return bin + 1 < kBins && upper_edge_ns < max_ns_ ? upper_edge_ns : max_ns_;
      }
    }
    return max_ns_;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace ep::firmware
