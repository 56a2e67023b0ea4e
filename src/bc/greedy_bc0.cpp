// Algorithm 2 of the thesis (§3.2.3), as restated in ALGORITHMS.md §3.1.
#include "ishape/bc/greedy_bc0.h"

#include <algorithm>
#include <queue>

#include "ishape/core/union_find.h"

namespace ishape {

namespace {
// Min-queue of triangles by key (λ², vertex triple).
class TriangleQueue {
 public:
  explicit TriangleQueue(const FlatDt3& dt) : dt_(dt), heap_(Greater{&dt}) {}
  void push(TriangleId t) { heap_.push(t); }
  bool empty() const { return heap_.empty(); }
  TriangleId pop() {
    const TriangleId t = heap_.top();
    heap_.pop();
    return t;
  }

 private:
  struct Greater {
    const FlatDt3* dt;
    bool operator()(TriangleId a, TriangleId b) const { return dt->triangle_less(b, a); }
  };
  const FlatDt3& dt_;
  std::priority_queue<TriangleId, std::vector<TriangleId>, Greater> heap_;
};

// The shared loop: `accept_without_boundary(t)` is joins(t) or t ∈ S.
template <class Joins>
std::vector<TriangleId> run_algorithm_2(const FlatDt3& dt, TriangleQueue& queue, Joins joins) {
  std::vector<std::uint8_t> in(dt.num_triangles(), 0);
  std::vector<std::uint32_t> bc_count(dt.num_edges(), 0);  // BC triangles on each edge
  while (!queue.empty()) {
    const TriangleId t = queue.pop();
    if (in[t]) continue;
    bool boundary = false;
    for (EdgeId e : dt.tri_e[t]) boundary |= bc_count[e] == 1;
    if (!joins(t) && !boundary) continue;
    in[t] = 1;
    for (EdgeId e : dt.tri_e[t])
      if (++bc_count[e] == 1)
        for (TriangleId u : dt.triangles_around(e))
          if (!in[u]) queue.push(u);
  }
  std::vector<TriangleId> out;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (in[t]) out.push_back(t);
  return out;
}
}  // namespace

std::vector<TriangleId> greedy_bc0(const FlatDt3& dt, std::span<const TriangleId> spanning) {
  std::vector<std::uint8_t> in_s(dt.num_triangles(), 0);
  TriangleQueue queue(dt);
  for (TriangleId t : spanning) in_s[t] = 1, queue.push(t);
  return run_algorithm_2(dt, queue, [&](TriangleId t) { return in_s[t] != 0; });
}

std::vector<TriangleId> greedy_bc0_reference(const FlatDt3& dt) {
  UnionFind uf(dt.num_vertices());
  TriangleQueue queue(dt);
  for (TriangleId t = 0; t < dt.num_triangles(); ++t) queue.push(t);
  return run_algorithm_2(dt, queue, [&](TriangleId t) {
    const auto& v = dt.tri_v[t];
    // joins(t): its vertices are not all in one component; accepting t unites them.
    const bool a = uf.find(v[0]) != uf.find(v[1]), b = uf.find(v[0]) != uf.find(v[2]);
    if (a || b) {
      uf.unite(v[0], v[1]);
      uf.unite(v[0], v[2]);
      return true;
    }
    return false;
  });
}

}  // namespace ishape
