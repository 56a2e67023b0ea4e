// include/ishape/core/canonical_hash.h
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <span>

#include "ishape/core/types.h"

namespace ishape {

// An order-independent hash of a set of simplices by their vertex coordinates (DESIGN.md contract
// 2): the sum modulo 2^64 of a strong hash of each simplex's sorted vertex coordinates. Equal sets
// give equal hashes whatever the ids, the input order, the tiling or the thread count.
class SimplexSetHash {
 public:
  template <std::size_t K>
  void add(std::array<Point3, K> vertices) {
    std::sort(vertices.begin(), vertices.end(),
              [](const Point3& a, const Point3& b) { return lex_less(a, b); });
    std::uint64_t h = 0x243f6a8885a308d3ull ^ K;
    for (const Point3& p : vertices)
      for (double c : {p.x, p.y, p.z}) h = mix(h ^ std::bit_cast<std::uint64_t>(c + 0.0));
    sum_ += h;
    ++count_;
  }
  // An oriented simplex (a face with its winding, a directed edge): the vertices in their cyclic
  // order from the lexicographically smallest, so a reversed face hashes differently.
  template <std::size_t K>
  void add_oriented(std::array<Point3, K> vertices) {
    std::rotate(vertices.begin(),
                std::min_element(vertices.begin(), vertices.end(),
                                 [](const Point3& a, const Point3& b) { return lex_less(a, b); }),
                vertices.end());
    std::uint64_t h = 0x13198a2e03707344ull ^ K;
    for (const Point3& p : vertices)
      for (double c : {p.x, p.y, p.z}) h = mix(h ^ std::bit_cast<std::uint64_t>(c + 0.0));
    sum_ += h;
    ++count_;
  }
  // A simplex with a label (a class such as BC0's deflated flag or a vertex's umbrellas): the
  // same set with other labels hashes differently.
  template <std::size_t K>
  void add_labelled(std::array<Point3, K> vertices, std::uint64_t label) {
    std::sort(vertices.begin(), vertices.end(),
              [](const Point3& a, const Point3& b) { return lex_less(a, b); });
    std::uint64_t h = mix(0xa4093822299f31d0ull ^ K ^ (label << 8));
    for (const Point3& p : vertices)
      for (double c : {p.x, p.y, p.z}) h = mix(h ^ std::bit_cast<std::uint64_t>(c + 0.0));
    sum_ += h;
    ++count_;
  }
  std::uint64_t value() const { return sum_; }
  std::uint64_t count() const { return count_; }

 private:
  static std::uint64_t mix(std::uint64_t z) {  // splitmix64 finalizer
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t sum_ = 0, count_ = 0;
};

}  // namespace ishape
