// GrowingDt3::open_cells() looks only at what changed since its last call; its answer must be
// the full walk's (every needed star and far-edge ring, walked again) after every round, with
// cells marked final in between as a tile's certification does.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "ishape/delaunay/growing_dt3.h"

namespace ishape {
namespace {

std::vector<std::array<VertexId, 4>> keys(const std::vector<GrowingDt3::OpenCell>& cells) {
  std::vector<std::array<VertexId, 4>> k;
  for (const auto& c : cells) k.push_back(c.key);
  return k;
}

// `together`: the needed points and the first batch go in with one call, as a tile's first round.
// `settle`: open_cells settles a third of the cells by their key alone, as a tile settles those
// whose sphere lies in its halo box: they must be final at once and never listed.
void expect_incremental_equals_walk(std::vector<Point3> points, std::size_t needed, std::size_t batch, unsigned seed,
                                    bool together = false, bool settle = false) {
  std::mt19937_64 rng(seed);
  std::vector<VertexId> order(points.size());
  for (VertexId i = 0; i < order.size(); ++i) order[i] = i;
  // Needed points: those of one corner (as a tile's owned points); the rest arrive in batches.
  std::sort(order.begin(), order.end(), [&](VertexId a, VertexId b) {
    return points[a].x + points[a].y < points[b].x + points[b].y || (points[a].x + points[a].y == points[b].x + points[b].y && a < b);
  });
  auto at_ids = [&](std::span<const VertexId> ids) {
    std::vector<Point3> p;
    for (VertexId v : ids) p.push_back(points[v]);
    return p;
  };
  GrowingDt3 dt;
  const std::size_t first = together ? std::min(order.size(), needed + batch) : needed;
  dt.insert(at_ids(std::span(order).first(first)), std::span(order).first(first), needed);
  std::size_t at = first;
  std::uniform_int_distribution<int> coin(0, 2);
  int rounds = 0;
  while (at < order.size()) {
    const std::size_t n = std::min(batch, order.size() - at);
    dt.insert(at_ids(std::span(order).subspan(at, n)), std::span(order).subspan(at, n), 0);
    at += n;
    if (dt.dimension() < 3) continue;
    auto by_key = [](const GrowingDt3::OpenCell& c) { return (c.key[0] + 3 * c.key[1] + c.key[3]) % 3 == 0; };
    const auto open = settle ? dt.open_cells(by_key) : dt.open_cells();
    ASSERT_EQ(keys(open), keys(dt.open_cells_by_walking())) << "round " << rounds;
    if (settle)
      for (const auto& c : open) ASSERT_FALSE(by_key(c)) << "round " << rounds << ": a settled cell was listed";
    for (const auto& c : open)
      if (coin(rng) == 0) dt.mark_final(c);  // as certified cells are
    ++rounds;
  }
  EXPECT_GT(rounds, 3);
}

TEST(GrowingDt3, OpenCellsSinceTheLastCallEqualTheFullWalk) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point3> cube, sphere;
  for (int i = 0; i < 3000; ++i) cube.push_back({u(rng), u(rng), u(rng)});
  for (int i = 0; i < 3000; ++i) {  // a surface sample: cells that span the solid
    Point3 q{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    const double r = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    sphere.push_back({q.x / r, q.y / r, q.z / r});
  }
  expect_incremental_equals_walk(cube, 400, 150, 1);
  expect_incremental_equals_walk(sphere, 400, 60, 2);
  expect_incremental_equals_walk(sphere, 50, 500, 3);
  expect_incremental_equals_walk(cube, 400, 150, 5, /*together=*/true);
  expect_incremental_equals_walk(sphere, 400, 60, 6, /*together=*/true);
  expect_incremental_equals_walk(cube, 400, 150, 7, /*together=*/true, /*settle=*/true);
  expect_incremental_equals_walk(sphere, 400, 60, 8, /*together=*/false, /*settle=*/true);
  // A grid: cospherical everywhere.
  std::vector<Point3> grid;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 9; ++k) grid.push_back({double(i), double(j), double(k)});
  expect_incremental_equals_walk(grid, 100, 40, 4);
}

}  // namespace
}  // namespace ishape
