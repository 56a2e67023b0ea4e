// include/ishape/core/radix_sort.h
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

namespace ishape {

// Sorts `v` by a non-negative double key (a squared length), then puts each run of equal keys in
// `tie_less` order: an LSD radix sort on the key's bits (non-negative doubles sort like their bit
// patterns), linear time. `key(x)` returns the double; `tie_less(a, b)` orders equal keys.
template <class T, class Key, class TieLess>
void sort_by_length_key(std::vector<T>& v, Key key, TieLess tie_less) {
  constexpr int kBits = 16;
  constexpr std::size_t kBuckets = std::size_t(1) << kBits;
  std::vector<T> tmp(v.size());
  std::vector<std::uint32_t> count(kBuckets);
  auto digit = [&](const T& x, int shift) {
    return std::size_t(std::bit_cast<std::uint64_t>(key(x) + 0.0) >> shift) & (kBuckets - 1);
  };
  for (int shift = 0; shift < 64; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (const T& x : v) ++count[digit(x, shift)];
    if (!v.empty() && count[digit(v[0], shift)] == v.size()) continue;  // one value: skip pass
    std::uint32_t sum = 0;
    for (auto& c : count) sum += std::exchange(c, sum);
    for (const T& x : v) tmp[count[digit(x, shift)]++] = x;
    v.swap(tmp);
  }
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i + 1;
    while (j < v.size() && key(v[j]) == key(v[i])) ++j;
    if (j - i > 1) std::sort(v.begin() + i, v.begin() + j, tie_less);
    i = j;
  }
}

}  // namespace ishape
