// A lazy priority queue of triangle candidates for inflating and sculpturing: smallest Δ first,
// ties broken by the triangle's sorted vertex triple (the lexicographic point order, contract 1).
// A triangle is re-pushed whenever its neighbourhood changes; stale entries are recognised by a
// per-triangle stamp and skipped.
#pragma once
#include <algorithm>
#include <array>
#include <queue>
#include <vector>

#include "ishape/delaunay/flat_dt2.h"

namespace ishape::detail {

class CandidateQueue {
 public:
  explicit CandidateQueue(const FlatDt2& dt) : dt_(dt), stamp_(dt.num_triangles(), 0) {}

  // Invalidates any queued entry of t; queues it again with `delta` when `candidate`.
  void update(TriangleId t, bool candidate, double delta) {
    ++stamp_[t];
    if (!candidate) return;
    auto v = dt_.tri_v[t];
    std::sort(v.begin(), v.end());
    heap_.push({delta, v, t, stamp_[t]});
  }

  // Pops the best live entry; false when none is left.
  bool pop(TriangleId& t) {
    while (!heap_.empty()) {
      const Entry e = heap_.top();
      heap_.pop();
      if (e.stamp != stamp_[e.t]) continue;
      ++stamp_[e.t];
      t = e.t;
      return true;
    }
    return false;
  }

 private:
  struct Entry {
    double delta;
    std::array<VertexId, 3> sorted_v;
    TriangleId t;
    std::uint32_t stamp;
    // std::priority_queue keeps the largest on top: "greater" means "worse".
    bool operator<(const Entry& o) const {
      if (delta != o.delta) return delta > o.delta;
      return sorted_v > o.sorted_v;
    }
  };
  const FlatDt2& dt_;
  std::vector<std::uint32_t> stamp_;
  std::priority_queue<Entry> heap_;
};

}  // namespace ishape::detail
