// include/ishape/core/small_counts.h
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <mutex>
#include <vector>

namespace ishape {

// Small counts per element (a vertex's umbrellas or outside groups) held in a byte each, the rare
// values of 255 and more in a side list: at 2·10^7 vertices, two such arrays of 4-byte values were
// 160 MB. Threads may set different elements at once; each element is set at most once.
class SmallCounts {
 public:
  explicit SmallCounts(std::size_t n) : small_(n, 0) {}
  void set(std::uint32_t i, std::uint32_t x) {
    if (x < kWide) {
      small_[i] = std::uint8_t(x);
      return;
    }
    small_[i] = kWide;
    const std::lock_guard<std::mutex> lock(mutex_);
    wide_.push_back({i, x});
  }
  bool above_one(std::uint32_t i) const { return small_[i] > 1; }
  // The counts as 4-byte values; this is empty after.
  std::vector<std::uint32_t> widen() {
    std::sort(wide_.begin(), wide_.end());
    std::vector<std::uint32_t> out(small_.size());
    auto next = wide_.begin();  // the wide values, in element order
    for (std::size_t i = 0; i < small_.size(); ++i) out[i] = small_[i] < kWide ? small_[i] : (*next++)[1];
    std::vector<std::uint8_t>().swap(small_);
    std::vector<std::array<std::uint32_t, 2>>().swap(wide_);
    return out;
  }

 private:
  static constexpr std::uint8_t kWide = 255;
  std::vector<std::uint8_t> small_;
  std::vector<std::array<std::uint32_t, 2>> wide_;  // (element, count)
  std::mutex mutex_;
};

}  // namespace ishape
