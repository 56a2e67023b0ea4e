#include "ishape/recon2d/bc0_2d.h"

#include <gtest/gtest.h>

#include <set>

#include "ishape/core/union_find.h"
#include "ishape/synth/curves2d.h"
#include "recon2d_test_util.h"

namespace ishape {

namespace {
std::set<std::array<VertexId, 2>> edge_set(const FlatDt2& dt, const std::vector<EdgeId>& ids) {
  std::set<std::array<VertexId, 2>> s;
  for (EdgeId e : ids) s.insert(dt.edge_v[e]);
  return s;
}

std::vector<Point2> random_points(std::uint64_t seed, int n) {
  std::vector<Point2> p;
  for (int i = 0; i < n; ++i) p.push_back({synth::uniform01(seed), synth::uniform01(seed)});
  return p;
}
}  // namespace

TEST(Bc0_2d, GreedyAlgorithm1EqualsEmstPlusTwoShortestEdges) {
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    auto run = test::run_2d(random_points(seed, 2000));
    EXPECT_EQ(bc0_greedy_2d(run.dt), bc0_local_2d(run.dt)) << "seed " << seed;
  }
  // Also on a lattice, where every length ties and only the key's vertex order decides.
  std::vector<Point2> lattice;
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 15; ++y) lattice.push_back({double(x), double(y)});
  auto run = test::run_2d(lattice);
  EXPECT_EQ(bc0_greedy_2d(run.dt), bc0_local_2d(run.dt));
}

TEST(Bc0_2d, EveryVertexHasDegreeTwoAndTheComplexIsConnected) {
  auto run = test::run_2d(random_points(9, 3000));
  const auto bc = bc0_local_2d(run.dt);
  std::vector<int> degree(run.dt.num_vertices(), 0);
  UnionFind uf(run.dt.num_vertices());
  for (EdgeId e : bc) {
    ++degree[run.dt.edge_v[e][0]], ++degree[run.dt.edge_v[e][1]];
    uf.unite(run.dt.edge_v[e][0], run.dt.edge_v[e][1]);
  }
  for (int d : degree) EXPECT_GE(d, 2);
  EXPECT_EQ(uf.components(), 1u);
}

TEST(Bc0_2d, EmstHasNMinusOneEdges) {
  auto run = test::run_2d(random_points(11, 500));
  EXPECT_EQ(emst_2d(run.dt).size(), 499u);
}

TEST(Bc0_2d, TiesAreBrokenByLexicographicVertexOrder) {
  // A square with its center: every corner's second edge is a tie between two equal sides, and
  // the smaller vertex pair wins. Ids: (0,0)=0 (0,2)=1 (1,1)=2 (2,0)=3 (2,2)=4.
  auto run = test::run_2d({{2, 2}, {0, 0}, {1, 1}, {2, 0}, {0, 2}});
  const auto bc = edge_set(run.dt, bc0_local_2d(run.dt));
  const std::set<std::array<VertexId, 2>> expected = {{0, 1}, {0, 2}, {0, 3}, {1, 2},
                                                      {1, 4}, {2, 3}, {2, 4}};
  EXPECT_EQ(bc, expected);
}

TEST(Bc0_2d, ConvexPolygonBc0IsItsBoundary) {
  // Points on a circle at irregular angles: the two nearest neighbours of each are its
  // neighbours along the circle, so BC0 is already the simple polygon.
  std::vector<Point2> p;
  const double angles[] = {0.0, 0.7, 1.3, 2.2, 2.9, 3.6, 4.4, 5.1, 5.7};
  for (double a : angles) p.push_back({std::cos(a), std::sin(a)});
  auto run = test::run_2d(p);
  const auto bc = bc0_local_2d(run.dt);
  EXPECT_EQ(bc.size(), p.size());
  for (EdgeId e : bc) {
    // every BC0 edge is a hull edge: one of its triangles is infinite
    EXPECT_TRUE(run.dt.is_infinite(run.dt.edge_t[e][0]) || run.dt.is_infinite(run.dt.edge_t[e][1]));
  }
}

}  // namespace ishape
