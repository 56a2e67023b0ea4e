// MaxFlow against a textbook Edmonds–Karp on a dense capacity matrix with explicit source and sink
// nodes (shares nothing with the solver): the flow value and the set reachable from the source
// in the residual graph must agree on every graph.
#include "ishape/core/max_flow.h"

#include <gtest/gtest.h>

#include <queue>
#include <limits>
#include <random>

namespace ishape {
namespace {

using Capacity = MaxFlow::Capacity;

struct Oracle {
  int n;  // nodes 0..n-1, source n, sink n + 1
  std::vector<std::vector<Capacity>> cap;
  explicit Oracle(int nodes) : n(nodes), cap(nodes + 2, std::vector<Capacity>(nodes + 2, 0)) {}

  Capacity solve() {
    const int s = n, t = n + 1, size = n + 2;
    Capacity flow = 0;
    for (;;) {
      std::vector<int> from(size, -1);
      from[s] = s;
      std::queue<int> q;
      q.push(s);
      while (!q.empty() && from[t] < 0) {
        const int u = q.front();
        q.pop();
        for (int v = 0; v < size; ++v)
          if (from[v] < 0 && cap[u][v] > 0) from[v] = u, q.push(v);
      }
      if (from[t] < 0) return flow;
      Capacity f = std::numeric_limits<Capacity>::max();
      for (int v = t; v != s; v = from[v]) f = std::min(f, cap[from[v]][v]);
      for (int v = t; v != s; v = from[v]) cap[from[v]][v] -= f, cap[v][from[v]] += f;
      flow += f;
    }
  }
  std::vector<std::uint8_t> source_side() const {
    const int s = n, size = n + 2;
    std::vector<std::uint8_t> seen(size, 0);
    std::vector<int> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int v = 0; v < size; ++v)
        if (!seen[v] && cap[u][v] > 0) seen[v] = 1, stack.push_back(v);
    }
    return {seen.begin(), seen.begin() + n};
  }
};

// Builds the same random graph in both; capacities drawn from [0, max_cap]. The edges go in by
// add_edge, or all at once by set_edges.
void random_case(std::mt19937_64& rng, int n, int edges, int terminals, Capacity max_cap,
                 MaxFlow& flow, Oracle& oracle, bool at_once = false) {
  std::uniform_int_distribution<int> node(0, n - 1);
  std::uniform_int_distribution<Capacity> cap(0, max_cap);
  // An edge's two capacities share 32 bits of range (MaxFlow::kMaxEdgeCapacity); terminals do not.
  std::uniform_int_distribution<Capacity> edge_cap(0, std::min(max_cap, MaxFlow::kMaxEdgeCapacity / 2));
  struct Edge {
    std::uint32_t u, v;
    Capacity uv, vu;
  };
  std::vector<Edge> list;
  for (int k = 0; k < edges; ++k) {
    const int u = node(rng), v = node(rng);
    const Capacity uv = edge_cap(rng), vu = rng() % 3 == 0 ? 0 : edge_cap(rng);
    if (at_once) list.push_back({std::uint32_t(u), std::uint32_t(v), uv, vu});
    else flow.add_edge(u, v, uv, vu);
    if (u != v) oracle.cap[u][v] += uv, oracle.cap[v][u] += vu;
  }
  if (at_once)
    flow.set_edges([&](auto add) {
      for (const Edge& e : list) add(e.u, e.v, e.uv, e.vu);
    });
  for (int k = 0; k < terminals; ++k) {
    const int v = node(rng);
    const Capacity s = rng() % 2 ? cap(rng) : 0, t = rng() % 2 ? cap(rng) : 0;
    flow.add_terminal(v, s, t);
    oracle.cap[n][v] += s, oracle.cap[v][n + 1] += t;
  }
}

// `trials` random graphs, their edges added one by one or set at once: flow value and source
// side as the oracle's.
void agree_on_random_graphs(std::uint64_t seed, int trials, bool at_once) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const int n = 2 + int(rng() % 60);
    const int edges = int(rng() % (4 * n + 1));
    const int terminals = 1 + int(rng() % (n / 2 + 1));
    const Capacity max_cap = trial % 3 == 0 ? 1 : trial % 3 == 1 ? 10 : Capacity(1) << 40;
    MaxFlow flow(n);
    Oracle oracle(n);
    random_case(rng, n, edges, terminals, max_cap, flow, oracle, at_once);
    const Capacity expected = oracle.solve();
    ASSERT_EQ(flow.solve(), expected) << "trial " << trial;
    ASSERT_EQ(flow.source_side(), oracle.source_side()) << "trial " << trial;
  }
}

TEST(MaxFlow, AgreesWithEdmondsKarpOnRandomGraphs) { agree_on_random_graphs(12345, 600, false); }

TEST(MaxFlow, EdgesSetAtOnceAgreeWithEdmondsKarp) { agree_on_random_graphs(54321, 300, true); }

TEST(MaxFlow, GridWithTermsOnBothSides) {
  // A 12x12 grid: the left column fed by the source, the right column drained, unit-capacity
  // links except a cheap vertical seam after column 7: the cut is the seam, the source side is
  // columns 0..7.
  const int w = 12, h = 12;
  MaxFlow flow(w * h);
  auto id = [&](int x, int y) { return std::uint32_t(y * w + x); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) flow.add_edge(id(x, y), id(x + 1, y), x == 7 ? 1 : 5, x == 7 ? 1 : 5);
      if (y + 1 < h) flow.add_edge(id(x, y), id(x, y + 1), 5, 5);
    }
  for (int y = 0; y < h; ++y) flow.add_terminal(id(0, y), 100, 0), flow.add_terminal(id(w - 1, y), 0, 100);
  EXPECT_EQ(flow.solve(), h);
  const auto side = flow.source_side();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(side[id(x, y)], x <= 7) << x << "," << y;
}

TEST(MaxFlow, TermsOnOneNodeNetOut) {
  MaxFlow flow(2);
  flow.add_terminal(0, 4, 0);
  flow.add_terminal(0, 3, 3);  // with the 4 before: 3 go straight through
  flow.add_terminal(1, 0, 1);
  flow.add_terminal(1, 0, 1);
  flow.add_edge(0, 1, 10, 0);
  EXPECT_EQ(flow.solve(), 5);
  EXPECT_EQ(flow.source_side(), (std::vector<std::uint8_t>{1, 1}));
}

TEST(MaxFlow, RejectsMisuse) {
  MaxFlow flow(2);
  EXPECT_THROW(flow.add_edge(0, 1, -1, 0), std::invalid_argument);
  EXPECT_THROW(flow.add_terminal(0, -1, 0), std::invalid_argument);
  EXPECT_THROW(flow.source_side(), std::logic_error);
  EXPECT_THROW(flow.add_edge(0, 2, 1, 1), std::out_of_range);
  EXPECT_THROW(flow.add_terminal(2, 1, 0), std::out_of_range);
  EXPECT_THROW(flow.add_edge(0, 1, MaxFlow::kMaxEdgeCapacity, 1), std::invalid_argument);
  EXPECT_THROW(flow.add_edge(0, 1, std::numeric_limits<Capacity>::max(), std::numeric_limits<Capacity>::max()),
               std::invalid_argument);
  flow.solve();
  EXPECT_THROW(flow.solve(), std::logic_error);
}

// Edges at the 32-bit limit and terminals far above it: residuals that fill the range without
// wrapping, in both directions.
TEST(MaxFlow, EdgesAtTheirCapacityLimitAndLargeTerminals) {
  const Capacity half = MaxFlow::kMaxEdgeCapacity / 2, big = Capacity(1) << 40;
  MaxFlow flow(4);
  flow.add_edge(0, 1, half, half);
  flow.add_edge(1, 2, MaxFlow::kMaxEdgeCapacity, 0);
  flow.add_edge(0, 2, half, half);
  flow.add_edge(2, 3, half + 1, half);
  flow.add_terminal(0, big, 0);
  flow.add_terminal(3, 0, big);
  flow.add_terminal(1, big, 0);
  // Into 2: from 0 directly (half) and through 1 (at most 2^32 - 1 from 0 and 1 together); out of
  // 2 only to 3 (half + 1): the cut is the one edge 2 -> 3.
  EXPECT_EQ(flow.solve(), half + 1);
  EXPECT_EQ(flow.source_side(), (std::vector<std::uint8_t>{1, 1, 1, 0}));
  MaxFlow wide(2);
  wide.add_edge(0, 1, MaxFlow::kMaxEdgeCapacity, 0);
  wide.add_terminal(0, big, 0);
  wide.add_terminal(1, 0, big);
  EXPECT_EQ(wide.solve(), MaxFlow::kMaxEdgeCapacity);
  EXPECT_EQ(wide.source_side(), (std::vector<std::uint8_t>{1, 0}));
}


TEST(MaxFlow, RejectsMixedOrRepeatedEdgeSetting) {
  MaxFlow once(3);
  once.set_edges([](auto add) { add(0u, 1u, Capacity(1), Capacity(1)); });
  EXPECT_THROW(once.add_edge(1, 2, 1, 1), std::logic_error);
  EXPECT_THROW(once.set_edges([](auto add) { add(1u, 2u, Capacity(1), Capacity(1)); }), std::logic_error);
  MaxFlow listed(3);
  listed.add_edge(0, 1, 1, 1);
  EXPECT_THROW(listed.set_edges([](auto add) { add(1u, 2u, Capacity(1), Capacity(1)); }), std::logic_error);
  MaxFlow outside(2);
  EXPECT_THROW(outside.set_edges([](auto add) { add(0u, 2u, Capacity(1), Capacity(1)); }), std::out_of_range);
  MaxFlow negative(2);
  EXPECT_THROW(negative.set_edges([](auto add) { add(0u, 1u, Capacity(-1), Capacity(1)); }), std::invalid_argument);
}

}  // namespace
}  // namespace ishape
