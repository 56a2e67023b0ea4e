// include/ishape/core/max_flow.h
#pragma once
#include <cstdint>
#include <vector>

namespace ishape {

// Maximum flow / minimum cut on a sparse graph with integer capacities: the Boykov–Kolmogorov
// augmenting-path method (search trees grown from both terminals and reused after each
// augmentation), on flat arrays. Terminal arcs are per-node capacities (what the source sends
// into a node and what it sends to the sink, netted against each other at once), so many terms
// on one node cost nothing extra. The answer read from it is `source_side`: the nodes reachable
// from the source in the residual graph, which is the same for every maximum flow, so the result
// does not depend on the order in which the solver finds paths.
class MaxFlow {
 public:
  using Capacity = std::int64_t;

  explicit MaxFlow(std::uint32_t nodes);

  // Capacity from the source into v and from v to the sink (adds to earlier calls).
  void add_terminal(std::uint32_t v, Capacity from_source, Capacity to_sink);
  // u -> v with capacity uv and v -> u with capacity vu.
  void add_edge(std::uint32_t u, std::uint32_t v, Capacity uv, Capacity vu);
  void reserve_edges(std::size_t edges) { edges_.reserve(edges); }

  // Runs once; returns the maximum flow value.
  Capacity solve();
  // After solve: 1 for the nodes reachable from the source in the residual graph.
  std::vector<std::uint8_t> source_side() const;

 private:
  struct Edge {
    std::uint32_t u, v;
    Capacity uv, vu;
  };
  void build_arcs();
  void grow_and_augment();
  void augment(std::uint32_t bridge);
  void adopt(std::uint32_t orphan);
  void make_active(std::uint32_t v);
  std::uint32_t next_active();
  void make_orphan(std::uint32_t v);
  std::uint32_t tail(std::uint32_t arc) const { return head_[sister_[arc]]; }

  std::uint32_t nodes_;
  std::vector<Edge> edges_;  // as added; turned into arcs by solve
  Capacity flow_ = 0;
  bool solved_ = false;

  // Arcs by tail (compressed rows): head, the reverse arc, residual capacity.
  std::vector<std::uint32_t> first_, head_, sister_;
  std::vector<Capacity> residual_;
  // Per node: residual terminal capacity (> 0 from the source, < 0 to the sink), the arc to its
  // parent in its search tree (or one of the marks below), the tree, the active queue link, and
  // the time stamp and distance to the terminal that speed up adoption.
  std::vector<Capacity> terminal_;
  std::vector<std::uint32_t> parent_, next_, stamp_, dist_;
  std::vector<std::uint8_t> in_sink_tree_;
  std::uint32_t active_head_, active_tail_;
  std::vector<std::uint32_t> orphans_, path_;
  std::size_t orphan_read_ = 0;
  std::uint32_t time_ = 0;
};

}  // namespace ishape
