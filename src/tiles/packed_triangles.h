// Sorted vertex triples (BC0 while the tiles classify it) packed for lookups by triple: the list is
// cut into the runs of 16 consecutive smallest vertices (an offset per run), and each triple keeps
// the low 4 bits of its smallest vertex and its two other vertices as offsets from it, in the
// fewest bits that hold the largest offset. Point ids are in lexicographic order, so a triangle's
// offsets are small: 17 bits at 2·10^7 elephant samples, 5 bytes a triangle instead of 12 (300 MB
// less). Offsets of more than 30 bits keep the triples as they are.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::tiles_internal {

class PackedTriangles {
  static_assert(std::endian::native == std::endian::little, "a triple is the low bytes of its word");

 public:
  using Triple = std::array<VertexId, 3>;

  // `sorted`: ascending, each triple ascending, every vertex below `vertices`.
  PackedTriangles(std::vector<Triple> sorted, std::size_t vertices) : count_(sorted.size()) {
    VertexId spread = 0;
    for (const Triple& t : sorted) spread = std::max(spread, t[2] - t[0]);
    while (width_ < 32 && (std::uint64_t(1) << width_) <= spread) ++width_;
    if (width_ > kMaxWidth) {
      triples_ = std::move(sorted);
      return;
    }
    begin_.assign((vertices >> kShift) + 2, 0);
    for (const Triple& t : sorted) ++begin_[(t[0] >> kShift) + 1];
    for (std::size_t b = 0; b + 1 < begin_.size(); ++b) begin_[b + 1] += begin_[b];
    stride_ = (kShift + 2 * width_ + 7) / 8;
    bytes_.assign(count_ * stride_ + sizeof(std::uint64_t), 0);  // a whole word readable at the last
    for (std::size_t k = 0; k < count_; ++k) {
      const Triple& t = sorted[k];
      const std::uint64_t word = (std::uint64_t(t[0] & kLow) << (2 * width_)) |
                                 (std::uint64_t(t[1] - t[0]) << width_) | std::uint64_t(t[2] - t[0]);
      std::memcpy(bytes_.data() + k * stride_, &word, stride_);  // little-endian: the low bytes
    }
  }

  std::size_t size() const { return count_; }

  // The index of `g` in the sorted list, or kNone.
  std::uint32_t find(const Triple& g) const {
    if (bytes_.empty()) {
      const auto it = std::lower_bound(triples_.begin(), triples_.end(), g);
      return it != triples_.end() && *it == g ? std::uint32_t(it - triples_.begin()) : kNone;
    }
    const std::size_t run = g[0] >> kShift;
    if (run + 1 >= begin_.size()) return kNone;
    std::size_t lo = begin_[run], hi = begin_[run + 1];  // the first not below g in [lo, hi)
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (at(run, mid) < g) lo = mid + 1;
      else hi = mid;
    }
    return lo < begin_[run + 1] && at(run, lo) == g ? std::uint32_t(lo) : kNone;
  }

  // The triples again, in their order; this is empty after.
  std::vector<Triple> unpack() {
    std::vector<Triple> out;
    if (bytes_.empty()) out = std::move(triples_);
    else {
      out.resize(count_);
      for (std::size_t run = 0; run + 1 < begin_.size(); ++run)
        for (std::size_t k = begin_[run]; k < begin_[run + 1]; ++k) out[k] = at(run, k);
    }
    *this = PackedTriangles({}, 0);
    return out;
  }

 private:
  static constexpr int kShift = 4, kMaxWidth = 30;  // 4 + 2·30 bits fit a word
  static constexpr VertexId kLow = (1u << kShift) - 1;

  // Packed triple k, in run `run`.
  Triple at(std::size_t run, std::size_t k) const {
    std::uint64_t word;
    std::memcpy(&word, bytes_.data() + k * stride_, sizeof word);
    const std::uint64_t mask = (std::uint64_t(1) << width_) - 1;
    const VertexId a = VertexId(run << kShift) | VertexId((word >> (2 * width_)) & kLow);
    return {a, a + VertexId((word >> width_) & mask), a + VertexId(word & mask)};
  }

  std::size_t count_ = 0;
  int width_ = 0, stride_ = 0;
  std::vector<std::uint32_t> begin_;  // packed: per run of 16 smallest vertices, its first triple
  std::vector<std::uint8_t> bytes_;   // packed triples, stride_ bytes each
  std::vector<Triple> triples_;       // instead, when the offsets need more than 30 bits
};

}  // namespace ishape::tiles_internal
