// include/ishape/core/max_flow.h
#pragma once
#include <cstdint>
#include <stdexcept>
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
  // u -> v with capacity uv and v -> u with capacity vu; uv + vu at most kMaxEdgeCapacity (an
  // edge's two residuals are stored in 32 bits each: the arcs are the largest arrays).
  static constexpr Capacity kMaxEdgeCapacity = 0xffffffffLL;
  void add_edge(std::uint32_t u, std::uint32_t v, Capacity uv, Capacity vu);
  // Every edge at once, instead of add_edge: `each(add)` must call add(u, v, uv, vu) once per
  // edge, in the same order each time it is called. It is called twice (to count each node's
  // arcs, then to place them), so the edges are never held in a list: on 10^6 points that list
  // was 250 MB of fresh memory beside the arcs. The solver sees the same arcs in the same order
  // as after the same add_edge calls.
  template <class EachEdge>
  void set_edges(EachEdge each) {
    if (!edges_.empty() || arcs_ready_) throw std::logic_error("MaxFlow::set_edges after add_edge or set_edges");
    start_arcs();
    each([this](std::uint32_t u, std::uint32_t v, Capacity, Capacity) { count_edge(u, v); });
    size_arcs();
    each([this](std::uint32_t u, std::uint32_t v, Capacity uv, Capacity vu) { place_edge(u, v, uv, vu); });
    finish_arcs();
  }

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
  // Compressed rows in three steps: count each edge's two arcs, size the rows, place the arcs
  // (each edge's two arcs know each other's slot); finish_arcs turns the rows' fill marks back
  // into their starts.
  void start_arcs();
  void count_edge(std::uint32_t u, std::uint32_t v) {
    if (u >= nodes_ || v >= nodes_) throw std::out_of_range("MaxFlow: edge to a node that does not exist");
    if (u != v) ++first_[u + 1], ++first_[v + 1];
  }
  void size_arcs();
  void place_edge(std::uint32_t u, std::uint32_t v, Capacity uv, Capacity vu) {
    if (uv < 0 || vu < 0) throw std::invalid_argument("MaxFlow: negative capacity");
    if (uv > kMaxEdgeCapacity || vu > kMaxEdgeCapacity - uv) throw std::invalid_argument("MaxFlow: edge capacity above kMaxEdgeCapacity");
    if (u == v) return;  // a loop carries no flow
    const std::uint32_t a = first_[u]++, b = first_[v]++;
    head_[a] = v, head_[b] = u;
    sister_[a] = b, sister_[b] = a;
    residual_[a] = Residual(uv), residual_[b] = Residual(vu);
  }
  void finish_arcs();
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
  bool arcs_ready_ = false, solved_ = false;

  // Arcs by tail (compressed rows): head, the reverse arc, residual capacity.
  std::vector<std::uint32_t> first_, head_, sister_;
  // An arc's residual plus its reverse's is the edge's uv + vu, so 32 bits hold each.
  using Residual = std::uint32_t;
  std::vector<Residual> residual_;
  // Per node: residual terminal capacity (> 0 from the source, < 0 to the sink), the arc to its
  // parent in its search tree (or one of the marks below), the tree, the active queue link, and
  // the time stamp and distance to the terminal that speed up adoption.
  std::vector<Capacity> terminal_;
  std::vector<std::uint32_t> parent_, next_, stamp_, dist_;
  // The parent node (the head of parent_, when that is an arc), so that walking a tree reads one
  // per-node array a step (on 10^6 points the holes stage 5.9-6.1 -> 5.2 s). The arc back as well
  // (parent_'s sister) gained nothing measurable.
  std::vector<std::uint32_t> up_;
  std::vector<std::uint8_t> in_sink_tree_;
  std::uint32_t active_head_, active_tail_;
  std::vector<std::uint32_t> orphans_, path_;
  std::size_t orphan_read_ = 0;
  std::uint32_t time_ = 0;
};

}  // namespace ishape
