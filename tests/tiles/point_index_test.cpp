// The point index the tiles fetch from, against brute force: the points in a box, nearest points with and without a
// skipped box, the nearest points a filter accepts within a radius, and the branch-and-bound search (a hull facet's best
// neighbour beyond its plane; every point beyond a plane; stopping early); a tree independent of the number of threads
// that built it; the tiles' forest of trees with pages (gathered or read from a file), which answers as the one tree
// does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "ishape/tiles/point_index.h"

namespace ishape {
namespace {

using Vec = std::array<double, 3>;

std::vector<Point3> cloud(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point3> p;
  // A sphere's surface and some points inside, plus exact duplicates of coordinates along one
  // axis (ties in the splits).
  for (std::size_t i = 0; i < n; ++i) {
    Point3 q{u(rng), u(rng), u(rng)};
    if (i % 3 == 0) {
      const double r = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z) + 1e-12;
      q = {q.x / r, q.y / r, q.z / r};
    }
    if (i % 7 == 0) q.x = 0.25;
    p.push_back(q);
  }
  return p;
}

double d2(const Point3& p, const Vec& c) {
  return (p.x - c[0]) * (p.x - c[0]) + (p.y - c[1]) * (p.y - c[1]) + (p.z - c[2]) * (p.z - c[2]);
}

// The k nearest by brute force, (distance², id) order, among the points `keep` accepts.
template <class Keep>
std::vector<VertexId> brute_nearest(const std::vector<Point3>& p, const Vec& c, std::size_t k, Keep keep) {
  std::vector<std::pair<double, VertexId>> all;
  for (VertexId i = 0; i < p.size(); ++i)
    if (keep(p[i])) all.push_back({d2(p[i], c), i});
  std::sort(all.begin(), all.end());
  std::vector<VertexId> ids;
  for (std::size_t i = 0; i < std::min(k, all.size()); ++i) ids.push_back(all[i].second);
  return ids;
}

TEST(PointIndex, ForEachInVisitsExactlyThePointsOfAClosedBoxOnce) {
  const std::vector<Point3> p = cloud(3000, 11);
  const PointIndex index(p);
  const std::vector<Box3> boxes = {
      {{-0.3, -0.2, -0.5}, {0.4, 0.1, 0.5}},
      {{0.25, -1, -1}, {0.25, 1, 1}},  // a flat box on the plane x = 0.25 that many points share
      {{2, 2, 2}, {3, 3, 3}},          // outside
      {{-1, -1, -1}, {1, 1, 1}},       // everything
  };
  std::vector<std::size_t> sizes;
  for (const Box3& b : boxes) {
    std::vector<VertexId> got, want;
    index.for_each_in(b, [&](VertexId v) { got.push_back(v); });
    for (VertexId v = 0; v < p.size(); ++v)
      if (b.contains(p[v])) want.push_back(v);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
    sizes.push_back(want.size());
  }
  EXPECT_GT(sizes[1], 400u);  // the flat box holds the points with x = 0.25 (every 7th)
  EXPECT_EQ(sizes[2], 0u);
  EXPECT_EQ(sizes[3], p.size());
}

TEST(PointIndex, NearestWithAndWithoutASkippedBoxMatchesBruteForce) {
  const std::vector<Point3> p = cloud(5000, 7);
  const PointIndex index(p);
  const Box3 skip{{-0.3, -0.2, -0.4}, {0.25, 0.5, 0.1}};  // closed; x = 0.25 lies on its face
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int q = 0; q < 200; ++q) {
    const Vec c{u(rng), u(rng), u(rng)};
    for (std::size_t k : {1, 16, 256}) {
      std::vector<VertexId> ids(k);
      std::vector<double> dist(k);
      ids.resize(index.nearest(c, k, ids.data(), dist.data()));
      EXPECT_EQ(ids, brute_nearest(p, c, k, [](const Point3&) { return true; }));
      ids.resize(k);
      ids.resize(index.nearest(c, k, ids.data(), dist.data(), &skip));
      EXPECT_EQ(ids, brute_nearest(p, c, k, [&](const Point3& x) { return !skip.contains(x); }));
      for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(dist[i], d2(p[ids[i]], c));
    }
  }
}

TEST(PointIndex, NearestAcceptedMatchesBruteForceWithinTheRadius) {
  const std::vector<Point3> p = cloud(3000, 3);
  const PointIndex index(p);
  const Box3 skip{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int q = 0; q < 300; ++q) {
    const Vec c{u(rng), u(rng), u(rng)};
    const double r2 = std::pow(std::abs(u(rng)) / 2, 2);
    for (bool skipping : {false, true})
      for (std::size_t k : {1, 3, 16}) {
        const Box3* s = skipping ? &skip : nullptr;
        std::size_t asked = 0;
        auto odd = [&](VertexId v) { return ++asked, v % 2 == 1; };
        std::vector<VertexId> ids(k);
        std::vector<double> dist(k);
        ids.resize(index.nearest_accepted(c, r2, k, ids.data(), dist.data(), odd, s));
        const std::vector<VertexId> expected = brute_nearest(p, c, k, [&](const Point3& x) {
          const VertexId v = VertexId(&x - p.data());
          return v % 2 == 1 && d2(x, c) <= r2 && !(s && s->contains(x));
        });
        EXPECT_EQ(ids, expected) << "query " << q;
        for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(dist[i], d2(p[ids[i]], c));
        std::size_t within = 0;
        for (const Point3& x : p) within += d2(x, c) <= r2 && !(s && s->contains(x));
        EXPECT_LE(asked, within);  // asked only of points within the radius
      }
  }
}

double plane_value(const Point3& p, const Vec& a, const Vec& n) {
  return n[0] * (p.x - a[0]) + n[1] * (p.y - a[1]) + n[2] * (p.z - a[2]);
}

// A lower bound over a box of value(q) = (|q − c|² − r²) / height(q) for the points beyond the
// plane through a with normal n (height > 0): the point a hull facet's global neighbour would
// be. The least numerator over the largest height when that numerator is positive, over the
// least height when the box lies beyond the plane, −∞ otherwise; +∞ behind the plane.
auto beyond_plane_bound(const Vec& a, const Vec& n, const Vec& c, double r2) {
  return [=](const Box3& box) {
    const double inf = std::numeric_limits<double>::infinity();
    const double hi = PointIndex::max_plane_value(box, a, n), lo = PointIndex::min_plane_value(box, a, n);
    if (hi <= 0) return inf;
    const double numerator = PointIndex::box_distance2(box, c) - r2;
    if (numerator > 0) return numerator / hi;
    return lo > 0 ? numerator / lo : -inf;
  };
}

TEST(PointIndex, SearchFindsTheLeastValueBeyondAPlane) {
  // The least value(q) of beyond_plane_bound over the points beyond a plane.
  const std::vector<Point3> p = cloud(4000, 13);
  const PointIndex index(p);
  const Box3 skip{{-0.4, -0.4, -0.4}, {0.3, 0.3, 0.3}};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (int q = 0; q < 300; ++q) {
    const Vec a{u(rng), u(rng), u(rng)}, n{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const double r2 = std::pow(u(rng), 2);
    for (bool skipping : {false, true}) {
      const Box3* s = skipping ? &skip : nullptr;
      VertexId expected = kNone;
      double expected_value = inf;
      for (VertexId v = 0; v < p.size(); ++v) {
        const double h = plane_value(p[v], a, n);
        if (h <= 0 || (s && s->contains(p[v]))) continue;
        const double value = (d2(p[v], c) - r2) / h;
        if (value < expected_value) expected = v, expected_value = value;
      }
      VertexId best = kNone;
      double best_value = inf;
      std::size_t visited = 0;
      index.search(
          beyond_plane_bound(a, n, c, r2),
          [&] { return best_value; },
          [&](VertexId v, const Point3& x) {
            ++visited;
            EXPECT_EQ(x, p[v]);
            EXPECT_FALSE(s && s->contains(x));
            const double h = plane_value(x, a, n);
            if (h <= 0) return false;
            const double value = (d2(x, c) - r2) / h;
            if (value < best_value || (value == best_value && v < best)) best = v, best_value = value;
            return false;
          },
          s);
      EXPECT_EQ(best, expected) << "query " << q;
      if (expected != kNone) {
        EXPECT_EQ(best_value, expected_value);
      }
      EXPECT_LT(visited, p.size());  // the bounds prune
    }
  }
}

TEST(PointIndex, SearchWithoutALimitVisitsEveryPointNotLeftOutAndStopsWhenAsked) {
  const std::vector<Point3> p = cloud(3000, 19);
  const PointIndex index(p);
  const Box3 skip{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}};
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (int q = 0; q < 100; ++q) {
    const Vec a{u(rng), u(rng), u(rng)}, n{u(rng), u(rng), u(rng)};
    std::vector<VertexId> beyond, expected;
    auto bound = [&](const Box3& box) { return PointIndex::max_plane_value(box, a, n) < 0 ? inf : -inf; };
    index.search(bound, [&] { return inf; }, [&](VertexId v, const Point3& x) {
      if (plane_value(x, a, n) >= 0) beyond.push_back(v);
      return false;
    }, &skip);
    for (VertexId v = 0; v < p.size(); ++v)
      if (plane_value(p[v], a, n) >= 0 && !skip.contains(p[v])) expected.push_back(v);
    std::sort(beyond.begin(), beyond.end());
    EXPECT_EQ(beyond, expected);
    std::size_t calls = 0;
    index.search(bound, [&] { return inf; }, [&](VertexId, const Point3&) { return ++calls == 5; }, &skip);
    if (expected.size() >= 5) {
      EXPECT_EQ(calls, 5u);
    }
  }
}

TEST(PointIndex, SearchEntersABoxWhoseBoundOrLimitIsNaN) {
  // A degenerate query's arithmetic gives NaN: that must never leave points out unseen.
  const std::vector<Point3> p = cloud(500, 29);
  const PointIndex index(p);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double limit : {inf, nan}) {
    std::size_t visited = 0;
    index.search([&](const Box3&) { return nan; }, [&] { return limit; }, [&](VertexId, const Point3&) {
      ++visited;
      return false;
    });
    EXPECT_EQ(visited, p.size());
  }
}

TEST(PointIndex, NearestAcceptedFindsPointsJustInsideBallsTangentToASampledSurface) {
  // The tree bounds a node by its box and by the slab across its points' least spread; balls
  // nearly tangent to a sampled sphere (inside and outside it, far from the origin) are where
  // the slab prunes, and where a wrong bound would lose the points just inside.
  std::mt19937_64 rng(43);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec o{1e6, -2e6, 3e5};
  std::vector<Point3> p;
  for (int i = 0; i < 50000; ++i) {
    const Vec d{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    p.push_back({o[0] + d[0] / l, o[1] + d[1] / l, o[2] + d[2] / l});
  }
  const PointIndex index(p);
  for (int q = 0; q < 400; ++q) {
    Vec d{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double r = 0.05 + 0.5 * u(rng);
    const bool inside = q % 2 == 0;
    // Centre at distance 1 ∓ r from the sphere's centre, moved by up to 2·10^-4 so that the
    // ball pokes through the surface a little (or stays just short of it).
    const double at = (inside ? 1 - r : 1 + r) + (u(rng) - 0.5) * 4e-4;
    const Vec c{o[0] + d[0] / l * at, o[1] + d[1] / l * at, o[2] + d[2] / l * at};
    for (std::size_t k : {1, 8}) {
      std::vector<VertexId> ids(k);
      std::vector<double> dist(k);
      ids.resize(index.nearest_accepted(c, r * r, k, ids.data(), dist.data(), [](VertexId) { return true; }));
      EXPECT_EQ(ids, brute_nearest(p, c, k, [&](const Point3& x) { return d2(x, c) <= r * r; })) << "query " << q;
    }
  }
}

TEST(PointIndex, NearestAcceptedFindsPointsJustInsideBallsTangentToATiltedPlane) {
  // Small nodes are also bounded by a plate (their slab and their extents along two directions
  // across it): balls that touch a sampled plane, tilted against the axes and far from the
  // origin, from centres beside the nodes they nearly reach, so that only the plate's lateral
  // extents leave those nodes out. A wrong extent loses the points just inside.
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec o{-3e5, 7e5, 2e6};
  const Vec e1{0.6, 0.8, 0}, e2{-0.48, 0.36, 0.8}, nrm{0.64, -0.48, 0.6};  // orthonormal
  std::vector<Point3> p;
  for (int i = 0; i < 40000; ++i) {
    const double a = 4 * u(rng) - 2, b = u(rng) - 0.5, h = (u(rng) - 0.5) * 1e-3;  // elongated, thin
    p.push_back({o[0] + a * e1[0] + b * e2[0] + h * nrm[0], o[1] + a * e1[1] + b * e2[1] + h * nrm[1],
                 o[2] + a * e1[2] + b * e2[2] + h * nrm[2]});
  }
  const PointIndex index(p);
  std::size_t nonempty = 0;
  for (int q = 0; q < 400; ++q) {
    const double a = 3 * u(rng) - 1.5, b = 0.8 * u(rng) - 0.4, r = 0.02 + 0.3 * u(rng);
    const double at = r + (u(rng) - 0.5) * 2e-3;  // just short of the plane or a little through it
    const double side = q % 2 == 0 ? 1 : -1;
    const Vec c{o[0] + a * e1[0] + b * e2[0] + side * at * nrm[0], o[1] + a * e1[1] + b * e2[1] + side * at * nrm[1],
                o[2] + a * e1[2] + b * e2[2] + side * at * nrm[2]};
    for (std::size_t k : {1, 8}) {
      std::vector<VertexId> ids(k);
      std::vector<double> dist(k);
      ids.resize(index.nearest_accepted(c, r * r, k, ids.data(), dist.data(), [](VertexId) { return true; }));
      EXPECT_EQ(ids, brute_nearest(p, c, k, [&](const Point3& x) { return d2(x, c) <= r * r; })) << "query " << q;
      nonempty += !ids.empty();
    }
  }
  EXPECT_GT(nonempty, 100u);  // the balls do reach the points, often
}

TEST(PointIndex, TheTreeDoesNotDependOnTheThreadsThatBuiltIt) {
  // Large enough for the parallel build: the same answers, in the same order, from one thread.
  const std::vector<Point3> p = cloud(200000, 31);
  const PointIndex index(p);
  std::vector<std::vector<VertexId>> visits(2);
  const Box3 b{{-0.3, -0.2, -0.5}, {0.4, 0.1, 0.5}};
  index.for_each_in(b, [&](VertexId v) { visits[0].push_back(v); });
  tbb::task_arena one(1);
  one.execute([&] {
    const PointIndex serial(p);
    serial.for_each_in(b, [&](VertexId v) { visits[1].push_back(v); });
  });
  EXPECT_GT(visits[0].size(), 1000u);
  EXPECT_EQ(visits[0], visits[1]);  // the tree's order
}


// The tiles' index: a k-d tree per group (here the octants of a grid, as tiles), whose pages of
// points are gathered when a query reaches them and dropped past the cache. Whatever the cache
// (never dropped; one byte, so that every gathering drops the others; a few pages), and with
// two threads asking at once, every answer is the one tree's: nearest with and without a
// skipped box, nearest accepted within a radius, the points of a box, the least value beyond a
// plane.
TEST(PointIndex, AForestOfTilesAnswersAsOneTreeWhateverItsCacheAndThreads) {
  const std::vector<Point3> p = cloud(30000, 37);
  const PointIndex one(p);
  std::vector<std::vector<VertexId>> octant(27);
  auto cell = [](double x) { return x < -0.3 ? 0 : x < 0.4 ? 1 : 2; };
  for (VertexId v = 0; v < p.size(); ++v) octant[cell(p[v].x) * 9 + cell(p[v].y) * 3 + cell(p[v].z)].push_back(v);
  std::vector<std::span<const VertexId>> groups;
  for (const auto& o : octant)
    if (!o.empty()) groups.push_back(o);
  const Box3 skip{{-0.3, -0.2, -0.4}, {0.25, 0.5, 0.1}};
  const double inf = std::numeric_limits<double>::infinity();
  struct Answer {
    std::vector<VertexId> nearest, skipped, accepted, in_box;
    VertexId best = kNone;
    bool operator==(const Answer&) const = default;
  };
  auto ask = [&](const PointIndex& index, int q) {
    std::mt19937_64 rng(1000 + q);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    const Vec c{u(rng), u(rng), u(rng)}, a{u(rng), u(rng), u(rng)}, n{u(rng), u(rng), u(rng)};
    const double r2 = std::pow(u(rng) / 2, 2);
    Answer w;
    std::vector<VertexId> ids(64);
    std::vector<double> dist(64);
    w.nearest.assign(ids.begin(), ids.begin() + index.nearest(c, 64, ids.data(), dist.data()));
    w.skipped.assign(ids.begin(), ids.begin() + index.nearest(c, 16, ids.data(), dist.data(), &skip));
    w.accepted.assign(ids.begin(), ids.begin() + index.nearest_accepted(c, r2, 8, ids.data(), dist.data(),
                                                                        [](VertexId v) { return v % 3 != 0; }, &skip));
    const Box3 b{{c[0] - 0.2, c[1] - 0.1, c[2] - 0.3}, {c[0] + 0.2, c[1] + 0.1, c[2] + 0.3}};
    index.for_each_in(b, [&](VertexId v) { w.in_box.push_back(v); });
    std::sort(w.in_box.begin(), w.in_box.end());
    double best_value = inf;
    index.search(
        beyond_plane_bound(a, n, c, r2),
        [&] { return best_value; },
        [&](VertexId v, const Point3& x) {
          EXPECT_EQ(x, p[v]);
          const double h = plane_value(x, a, n);
          if (h <= 0) return false;
          const double value = (d2(x, c) - r2) / h;
          if (value < best_value || (value == best_value && v < w.best)) w.best = v, best_value = value;
          return false;
        });
    return w;
  };
  constexpr int kQueries = 300;
  std::vector<Answer> expected(kQueries);
  for (int q = 0; q < kQueries; ++q) expected[q] = ask(one, q);
  // Its pages gathered from the points, or read from its page file (built from each group's
  // points alone): the same answers, and each group's points back in id order.
  const PointIndex::GroupReader read_group = [&](std::size_t g, std::span<Point3> out) {
    ASSERT_EQ(out.size(), groups[g].size());
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = p[groups[g][k]];
  };
  for (const bool on_disk : {false, true})
  for (std::size_t cache : {std::size_t(0), std::size_t(1), std::size_t(200000)}) {
    std::optional<PointIndex> built;
    if (on_disk)
      built.emplace(groups, read_group, cache, ::testing::TempDir());
    else
      built.emplace(p, groups, cache);
    const PointIndex& forest = *built;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<Point3> back(groups[g].size());
      forest.group_points(g, back);
      for (std::size_t k = 0; k < back.size(); ++k) ASSERT_EQ(back[k], p[groups[g][k]]) << "group " << g;
    }
    EXPECT_EQ(forest.box().lo, one.box().lo);
    EXPECT_EQ(forest.box().hi, one.box().hi);
    std::vector<Answer> got(kQueries);
    tbb::task_arena two(2);
    two.execute([&] { tbb::parallel_for(0, kQueries, [&](int q) { got[q] = ask(forest, q); }); });
    for (int q = 0; q < kQueries; ++q) EXPECT_TRUE(got[q] == expected[q]) << "on disk " << on_disk << ", cache " << cache << ", query " << q;
    const PointIndex::CacheStats stats = forest.cache_stats();
    // 30 000 points in pages of at most 2 048: at least 15 pages; with the one-byte cache each
    // page is gathered again and again, and at most the pages the two threads are in stay.
    EXPECT_GE(stats.pages_gathered, 15u);
    // Held besides the pages: nodes and ids, far less than one tree's 41-46 bytes a point.
    EXPECT_GT(stats.resident_bytes, 4 * p.size());
    EXPECT_LT(stats.resident_bytes, 20 * p.size());
    if (cache == 0) {
      EXPECT_LE(stats.points_gathered, p.size());
    } else if (cache == 1) {
      EXPECT_GT(stats.points_gathered, 10 * p.size());
    } else {
      EXPECT_LE(stats.peak_bytes, cache + 2 * 2048 * 32);  // a page more per thread, gathered at once
      EXPECT_GT(stats.points_gathered, p.size());
    }
  }
  EXPECT_EQ(one.cache_stats().pages_gathered, 0u);
}

}  // namespace
}  // namespace ishape
