// Boykov–Kolmogorov max-flow ("An experimental comparison of min-cut/max-flow algorithms for
// energy minimization in vision", PAMI 2004) on compressed rows. Two search trees, S from the
// source and T from the sink, grow through arcs with residual capacity; when they touch, the path
// is augmented, nodes whose tree arc saturated become orphans and look for a new parent in their
// tree (nearest to the terminal, by cached distances), or are freed. Ends when no active node is
// left: then no residual path joins the source to the sink.
#include "ishape/core/max_flow.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ishape {

namespace {
constexpr std::uint32_t kFree = std::numeric_limits<std::uint32_t>::max();  // in no tree
constexpr std::uint32_t kTerminal = kFree - 1;                              // child of S or T
constexpr std::uint32_t kOrphan = kFree - 2;                                // lost its parent
constexpr std::uint32_t kNotQueued = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kFar = std::numeric_limits<std::uint32_t>::max();
}  // namespace

MaxFlow::MaxFlow(std::uint32_t nodes)
    : nodes_(nodes), terminal_(nodes, 0), active_head_(kNotQueued), active_tail_(kNotQueued) {}

void MaxFlow::add_terminal(std::uint32_t v, Capacity from_source, Capacity to_sink) {
  if (v >= nodes_) throw std::out_of_range("MaxFlow: terminal at a node that does not exist");
  if (from_source < 0 || to_sink < 0) throw std::invalid_argument("MaxFlow: negative capacity");
  // What v already has nets in first; then min(source, sink) goes straight through v (a path of
  // two arcs, saturated now) and the rest stays as v's residual terminal capacity.
  if (terminal_[v] > 0) from_source += terminal_[v];
  else to_sink -= terminal_[v];
  flow_ += std::min(from_source, to_sink);
  terminal_[v] = from_source - to_sink;
}

void MaxFlow::add_edge(std::uint32_t u, std::uint32_t v, Capacity uv, Capacity vu) {
  if (arcs_ready_) throw std::logic_error("MaxFlow::add_edge after set_edges");
  if (u >= nodes_ || v >= nodes_) throw std::out_of_range("MaxFlow: edge to a node that does not exist");
  if (uv < 0 || vu < 0) throw std::invalid_argument("MaxFlow: negative capacity");
  if (uv > kMaxEdgeCapacity || vu > kMaxEdgeCapacity - uv) throw std::invalid_argument("MaxFlow: edge capacity above kMaxEdgeCapacity");
  if (u == v) return;  // a loop carries no flow
  edges_.push_back({u, v, uv, vu});
}

void MaxFlow::start_arcs() { first_.assign(std::size_t(nodes_) + 1, 0); }

void MaxFlow::size_arcs() {
  for (std::uint32_t v = 0; v < nodes_; ++v) first_[v + 1] += first_[v];
  const std::size_t arcs = first_[nodes_];
  head_.resize(arcs);
  sister_.resize(arcs);
  residual_.resize(arcs);
}

void MaxFlow::finish_arcs() {
  // Placing advanced each row's start to the next row's: shift them back.
  for (std::uint32_t v = nodes_; v > 0; --v) first_[v] = first_[v - 1];
  first_[0] = 0;
  arcs_ready_ = true;
}

void MaxFlow::build_arcs() {
  if (arcs_ready_) return;  // set_edges placed them
  start_arcs();
  for (const Edge& e : edges_) count_edge(e.u, e.v);
  size_arcs();
  for (const Edge& e : edges_) place_edge(e.u, e.v, e.uv, e.vu);
  finish_arcs();
  std::vector<Edge>().swap(edges_);
}

void MaxFlow::make_active(std::uint32_t v) {
  if (next_[v] != kNotQueued) return;
  if (active_tail_ == kNotQueued) active_head_ = v;
  else next_[active_tail_] = v;
  active_tail_ = v;
  next_[v] = v;  // the last element links to itself
}

std::uint32_t MaxFlow::next_active() {
  while (active_head_ != kNotQueued) {
    const std::uint32_t v = active_head_;
    if (next_[v] == v) active_head_ = active_tail_ = kNotQueued;
    else active_head_ = next_[v];
    next_[v] = kNotQueued;
    if (parent_[v] != kFree) return v;  // freed nodes may still sit in the queue
  }
  return kNotQueued;
}

void MaxFlow::make_orphan(std::uint32_t v) {
  parent_[v] = kOrphan;
  orphans_.push_back(v);
}

MaxFlow::Capacity MaxFlow::solve() {
  if (solved_) throw std::logic_error("MaxFlow::solve called twice");
  solved_ = true;
  build_arcs();
  parent_.assign(nodes_, kFree);
  up_.assign(nodes_, 0);
  next_.assign(nodes_, kNotQueued);
  stamp_.assign(nodes_, 0);
  dist_.assign(nodes_, 0);
  in_sink_tree_.assign(nodes_, 0);
  for (std::uint32_t v = 0; v < nodes_; ++v) {
    if (terminal_[v] == 0) continue;
    parent_[v] = kTerminal;
    in_sink_tree_[v] = terminal_[v] < 0;
    dist_[v] = 1;
    make_active(v);
  }
  grow_and_augment();
  return flow_;
}

void MaxFlow::grow_and_augment() {
  std::uint32_t i = kNotQueued;  // the node being grown from; kept while it finds paths
  for (;;) {
    if (i == kNotQueued || parent_[i] == kFree) {
      i = next_active();
      if (i == kNotQueued) return;
    }
    // Grow the tree of i by one layer through its arcs; stop at the first arc into the other tree.
    std::uint32_t bridge = kNotQueued;  // an arc from the S tree to the T tree
    const bool sink = in_sink_tree_[i];
    for (std::uint32_t a = first_[i]; a < first_[i + 1]; ++a) {
      // Residual capacity in the tree's direction: outward from S, inward to T.
      if ((sink ? residual_[sister_[a]] : residual_[a]) == 0) continue;
      const std::uint32_t j = head_[a];
      if (parent_[j] == kFree) {
        in_sink_tree_[j] = sink;
        parent_[j] = sister_[a];
        up_[j] = i;
        stamp_[j] = stamp_[i];
        dist_[j] = dist_[i] + 1;
        make_active(j);
      } else if (in_sink_tree_[j] != sink) {
        bridge = sink ? sister_[a] : a;
        break;
      } else if (stamp_[j] <= stamp_[i] && dist_[j] > dist_[i]) {
        // j is reached by a path no longer than the one it has: take the shorter (a heuristic
        // of the paper; any tree is correct).
        parent_[j] = sister_[a];
        up_[j] = i;
        stamp_[j] = stamp_[i];
        dist_[j] = dist_[i] + 1;
      }
    }
    if (++time_ == std::numeric_limits<std::uint32_t>::max()) {  // stamps wrap: forget them
      std::fill(stamp_.begin(), stamp_.end(), 0);
      time_ = 1;
    }
    if (bridge == kNotQueued) {
      i = kNotQueued;
      continue;
    }
    augment(bridge);
    // Adopt the orphans: FIFO over those the augmentation made and those adoption makes.
    while (orphan_read_ < orphans_.size()) adopt(orphans_[orphan_read_++]);
    orphans_.clear();
    orphan_read_ = 0;
  }
}

void MaxFlow::augment(std::uint32_t bridge) {
  const std::uint32_t s_end = tail(bridge), t_end = head_[bridge];
  // Bottleneck along the S tree from s_end up to the source, the bridge, and down the T tree to
  // the sink; the tree arcs are noted on the way, so the update does not walk the trees again.
  Capacity f = residual_[bridge];  // the residuals fit in 32 bits, the path's minimum too
  path_.clear();
  std::uint32_t s_root = s_end, t_root = t_end;
  for (std::uint32_t p; (p = parent_[s_root]) != kTerminal; s_root = up_[s_root]) {
    f = std::min<Capacity>(f, residual_[sister_[p]]);  // parent -> v
    path_.push_back(s_root), path_.push_back(p);
  }
  f = std::min(f, terminal_[s_root]);
  const std::size_t s_part = path_.size();
  for (std::uint32_t p; (p = parent_[t_root]) != kTerminal; t_root = up_[t_root]) {
    f = std::min<Capacity>(f, residual_[p]);  // v -> parent
    path_.push_back(t_root), path_.push_back(p);
  }
  f = std::min(f, -terminal_[t_root]);
  // Push f; a node whose tree arc (or terminal arc) saturates becomes an orphan.
  residual_[bridge] -= f;
  residual_[sister_[bridge]] += f;
  for (std::size_t k = 0; k < s_part; k += 2) {
    const std::uint32_t v = path_[k], p = path_[k + 1];
    residual_[p] += f;
    if ((residual_[sister_[p]] -= f) == 0) make_orphan(v);
  }
  if ((terminal_[s_root] -= f) == 0) make_orphan(s_root);
  for (std::size_t k = s_part; k < path_.size(); k += 2) {
    const std::uint32_t v = path_[k], p = path_[k + 1];
    residual_[sister_[p]] += f;
    if ((residual_[p] -= f) == 0) make_orphan(v);
  }
  if ((terminal_[t_root] += f) == 0) make_orphan(t_root);
  flow_ += f;
}

void MaxFlow::adopt(std::uint32_t i) {
  const bool sink = in_sink_tree_[i];
  // A new parent: a node j of the same tree with residual capacity j -> i (S) or i -> j (T) whose
  // own path reaches the terminal; of those, the nearest to it. Paths checked at this time are
  // stamped with their distance, so each node is walked once per time.
  std::uint32_t best = kNotQueued, best_dist = kFar;
  for (std::uint32_t a = first_[i]; a < first_[i + 1]; ++a) {
    if ((sink ? residual_[a] : residual_[sister_[a]]) == 0) continue;
    const std::uint32_t j = head_[a];
    if (parent_[j] == kFree || in_sink_tree_[j] != sink) continue;
    std::uint32_t d = 0;
    for (std::uint32_t v = j;;) {
      if (stamp_[v] == time_) {
        d += dist_[v];
        break;
      }
      const std::uint32_t p = parent_[v];
      ++d;
      if (p == kTerminal) {
        stamp_[v] = time_;
        dist_[v] = 1;
        break;
      }
      if (p == kOrphan) {
        d = kFar;
        break;
      }
      v = up_[v];
    }
    if (d == kFar) continue;
    if (d < best_dist) best = a, best_dist = d;
    for (std::uint32_t v = j; stamp_[v] != time_; v = up_[v]) stamp_[v] = time_, dist_[v] = d--;
  }
  if (best != kNotQueued) {
    parent_[i] = best;
    up_[i] = head_[best];
    stamp_[i] = time_;
    dist_[i] = best_dist + 1;
    return;
  }
  // None: i leaves its tree. Neighbours that could reach it become active (they may grow into it
  // again), and its children become orphans.
  for (std::uint32_t a = first_[i]; a < first_[i + 1]; ++a) {
    const std::uint32_t j = head_[a];
    const std::uint32_t p = parent_[j];
    if (p == kFree || in_sink_tree_[j] != sink) continue;
    if ((sink ? residual_[a] : residual_[sister_[a]]) > 0) make_active(j);
    if (p != kTerminal && p != kOrphan && up_[j] == i) make_orphan(j);
  }
  parent_[i] = kFree;
}

std::vector<std::uint8_t> MaxFlow::source_side() const {
  if (!solved_) throw std::logic_error("MaxFlow::source_side before solve");
  // Our own search, not the S tree: the nodes with residual capacity from the source, then every
  // node reachable from them through arcs with residual capacity.
  std::vector<std::uint8_t> reached(nodes_, 0);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t v = 0; v < nodes_; ++v)
    if (terminal_[v] > 0) reached[v] = 1, stack.push_back(v);
  while (!stack.empty()) {
    const std::uint32_t u = stack.back();
    stack.pop_back();
    for (std::uint32_t a = first_[u]; a < first_[u + 1]; ++a) {
      const std::uint32_t v = head_[a];
      if (!reached[v] && residual_[a] > 0) reached[v] = 1, stack.push_back(v);
    }
  }
  return reached;
}

}  // namespace ishape
