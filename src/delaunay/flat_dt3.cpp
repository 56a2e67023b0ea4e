// Converts CGAL's Delaunay_triangulation_3 (sequential or parallel) into FlatDt3 and frees it.
#include "ishape/delaunay/flat_dt3.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "ishape/core/errors.h"
#include "ishape/core/parallel.h"

namespace ishape {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<VertexId, Kernel>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellId, Kernel,
                                                     CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
template <class Concurrency>
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, Concurrency>;
using SequentialDt = CGAL::Delaunay_triangulation_3<Kernel, Tds<CGAL::Sequential_tag>>;
using ParallelDt = CGAL::Delaunay_triangulation_3<Kernel, Tds<CGAL::Parallel_tag>>;

double len2(const Point3& a, const Point3& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

template <class Dt>
void copy_cells(Dt& dt, std::span<const Point3> points, FlatDt3& out) {
  const VertexId n = VertexId(points.size());
  if (dt.dimension() < 3)
    throw InputError(std::string("all ") + std::to_string(n) + " points are " +
                     (dt.dimension() == 2 ? "coplanar" : "collinear"));
  if (dt.number_of_vertices() != n)
    throw std::logic_error("delaunay_3d: triangulation and point set differ");
  // The finite vertices carry their ids from the insertion (indexed_points).
  dt.infinite_vertex()->info() = n;
  CellId next = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) c->info() = next++;
  out.cell_v.resize(next);
  out.cell_n.resize(next);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    const CellId id = c->info();
    for (int i = 0; i < 4; ++i) {
      out.cell_v[id][i] = c->vertex(i)->info();
      out.cell_n[id][i] = c->neighbor(i)->info();
    }
  }
  dt.clear();
}

// Puts the cells in canonical order: by their sorted vertex tuple (the infinite vertex n sorts
// last). A counting sort by the smallest vertex, then each small bucket by the whole tuple. Cell
// ids then depend on the point set alone, not on CGAL's memory order or the thread count, so
// every later stage may break ties by id. Vertex ids are lexicographic ranks, so later passes also
// sweep the points in x and touch a narrow window of vertex ids at a time.
// Whether the cells are in that order already (a tile's cells read back from the store are):
// each cell ascending up to one swap of its last two vertices, the sorted tuples increasing.
// Sorting such cells changes nothing, so it is skipped; CGAL's order fails at once.
bool cells_canonical(const FlatDt3& out) {
  std::array<VertexId, 4> last{};
  for (CellId c = 0; c < out.num_cells(); ++c) {
    std::array<VertexId, 4> v = out.cell_v[c];
    if (v[0] >= v[1] || v[1] >= std::min(v[2], v[3]) || v[2] == v[3]) return false;
    if (v[2] > v[3]) std::swap(v[2], v[3]);
    if (c > 0 && !(last < v)) return false;
    last = v;
  }
  return true;
}

void sort_cells_canonically(FlatDt3& out) {
  if (cells_canonical(out)) return;
  const VertexId n = out.num_vertices();
  const CellId nc = out.num_cells();
  // Each cell's sorted tuple once; then a counting sort by the smallest vertex (never the
  // infinite one) and a sort of each small bucket by the tuple.
  std::vector<std::array<VertexId, 4>> key(nc);
  parallel_for_range(nc, [&](std::size_t c) {
    key[c] = out.cell_v[c];
    std::sort(key[c].begin(), key[c].end());
  });
  std::vector<CellId> start(std::size_t(n) + 1, 0), order(nc), rank(nc);
  for (CellId c = 0; c < nc; ++c) ++start[key[c][0] + 1];
  for (VertexId v = 0; v < n; ++v) start[v + 1] += start[v];
  {
    std::vector<CellId> fill(start.begin(), start.end() - 1);
    for (CellId c = 0; c < nc; ++c) order[fill[key[c][0]]++] = c;
  }
  parallel_for_range(n, [&](std::size_t v) {
    std::sort(order.begin() + start[v], order.begin() + start[v + 1],
              [&](CellId a, CellId b) { return key[a] < key[b]; });
  });
  std::vector<std::array<VertexId, 4>>().swap(key);
  parallel_for_range(nc, [&](std::size_t r) { rank[order[r]] = CellId(r); });
  std::vector<std::array<VertexId, 4>> cell_v(nc);
  std::vector<std::array<CellId, 4>> cell_n(nc);
  // Within a cell, the vertices ascending up to one swap of the last two (an even permutation of
  // CGAL's order, so the orientation is kept): a tile's triangulation stores a cell exactly as
  // the global one does.
  parallel_for_range(nc, [&](std::size_t r) {
    const CellId c = order[r];
    // The cells are gathered in an order unrelated to CGAL's memory order: fetching a few ahead
    // took the whole sort from 1.12-1.25 to 0.74-0.93 s on 10^6 points (one thread).
    if (r + 16 < nc) {
      __builtin_prefetch(&out.cell_v[order[r + 16]]);
      __builtin_prefetch(&out.cell_n[order[r + 16]]);
    }
    const std::array<int, 4> idx = ascending_even_order(out.cell_v[c]);
    for (int i = 0; i < 4; ++i) {
      cell_v[r][i] = out.cell_v[c][idx[i]];
      cell_n[r][i] = rank[out.cell_n[c][idx[i]]];
    }
  });
  out.cell_v.swap(cell_v);
  out.cell_n.swap(cell_n);
}

// Triangles, edges and stars from the cells.
void build_incidences(FlatDt3& out) {
  const VertexId n = out.num_vertices(), inf = n;
  const CellId nc = out.num_cells();
  const auto& P = out.points;

  // Triangles: each finite facet is numbered from the cell with the smaller id, the facets of a
  // cell in the order of their opposite vertex, so triangle ids are canonical too.
  auto numbers = [&](CellId c, int i) {
    if (out.cell_n[c][i] < c) return false;
    for (int k = 0; k < 4; ++k)
      if (k != i && out.cell_v[c][k] == inf) return false;
    return true;
  };
  std::vector<TriangleId> first(std::size_t(nc) + 1, 0);
  parallel_for_range(nc, [&](std::size_t c) {
    TriangleId k = 0;
    for (int i = 0; i < 4; ++i) k += numbers(CellId(c), i);
    first[c + 1] = k;
  });
  for (CellId c = 0; c < nc; ++c) first[c + 1] += first[c];
  const TriangleId nt = first[nc];
  out.cell_t.assign(nc, {kNone, kNone, kNone, kNone});
  out.tri_v.resize(nt);
  out.tri_c.resize(nt);
  out.tri_len2.resize(nt);
  parallel_for_range(nc, [&](std::size_t ci) {
    const CellId c = CellId(ci);
    // A cell writes its facets' ids into its later neighbours and reads its points, a cache miss
    // each: fetching those of the cell 16 ahead took this function from 2.8-3.4 to 2.6-2.7 s on
    // 10^6 points (one thread, three interleaved pairs).
    if (ci + 16 < nc) {
      const CellId ahead = CellId(ci + 16);
      for (int i = 0; i < 4; ++i) {
        const CellId d = out.cell_n[ahead][i];
        if (d > ahead) __builtin_prefetch(&out.cell_t[d], 1), __builtin_prefetch(&out.cell_n[d]);
        if (out.cell_v[ahead][i] != inf) __builtin_prefetch(&P[out.cell_v[ahead][i]]);
      }
    }
    TriangleId t = first[c];
    std::array<int, 4> facets{0, 1, 2, 3};
    std::sort(facets.begin(), facets.end(),
              [&](int a, int b) { return out.cell_v[c][a] < out.cell_v[c][b]; });
    for (int i : facets) {
      if (!numbers(c, i)) continue;
      std::array<VertexId, 3> v;
      int m = 0;
      for (int k = 0; k < 4; ++k)
        if (k != i) v[m++] = out.cell_v[c][k];
      std::sort(v.begin(), v.end());
      const CellId d = out.cell_n[c][i];
      out.tri_v[t] = v;
      out.tri_c[t] = {c, d};
      out.tri_len2[t] =
          std::max({len2(P[v[0]], P[v[1]]), len2(P[v[0]], P[v[2]]), len2(P[v[1]], P[v[2]])});
      out.cell_t[c][i] = t;
      for (int k = 0; k < 4; ++k)
        if (out.cell_n[d][k] == c) out.cell_t[d][k] = t;
      ++t;
    }
  });

  // Edges and the triangles around them from the (a, b, triangle) incidences, bucketed by a
  // (counting sort), each small bucket ordered by (b, triangle): runs of equal pairs are the
  // edges, in (a, b) order, with their triangles.
  // An incidence packed as (b - a) << 34 | t << 2 | slot, the slot saying which edge of t it is
  // (0 = v0v1, 1 = v0v2, 2 = v1v2): buckets sort as plain integers in (b, t) order, and the edge
  // pass never reads t's vertices again (a random access per incidence: 1.13 -> 0.80 s of the
  // 2.9-3.4 s this function takes on 10^6 points).
  if (n >= (VertexId(1) << 30))
    throw std::length_error("build_incidences: " + std::to_string(n) + " vertices; at most 2^30 are supported");
  std::vector<std::uint32_t> bucket(std::size_t(n) + 1, 0);
  for (const auto& v : out.tri_v) bucket[v[0] + 1] += 2, bucket[v[1] + 1] += 1;
  for (VertexId v = 0; v < n; ++v) bucket[v + 1] += bucket[v];
  std::vector<std::uint64_t> inc(bucket[n]);
  {
    std::vector<std::uint32_t> fill(bucket.begin(), bucket.end() - 1);
    for (TriangleId t = 0; t < nt; ++t) {
      const auto& v = out.tri_v[t];
      inc[fill[v[0]]++] = std::uint64_t(v[1] - v[0]) << 34 | std::uint64_t(t) << 2 | 0;
      inc[fill[v[0]]++] = std::uint64_t(v[2] - v[0]) << 34 | std::uint64_t(t) << 2 | 1;
      inc[fill[v[1]]++] = std::uint64_t(v[2] - v[1]) << 34 | std::uint64_t(t) << 2 | 2;
    }
  }
  auto offset_of = [](std::uint64_t x) { return VertexId(x >> 34); };  // b - a
  auto t_of = [](std::uint64_t x) { return TriangleId(x >> 2 & 0xffffffffu); };
  std::vector<EdgeId> edges_in(std::size_t(n) + 1, 0);  // distinct b per bucket
  parallel_for_range(n, [&](std::size_t a) {
    const auto first = inc.begin() + bucket[a], last = inc.begin() + bucket[a + 1];
    std::sort(first, last);
    EdgeId count = 0;
    for (auto it = first; it != last; ++it) count += it == first || offset_of(*it) != offset_of(*(it - 1));
    edges_in[a + 1] = count;
  });
  for (VertexId v = 0; v < n; ++v) edges_in[v + 1] += edges_in[v];
  const EdgeId ne = edges_in[n];
  out.edge_v.resize(ne);
  out.edge_tri_begin.resize(std::size_t(ne) + 1);
  out.edge_tris.resize(inc.size());
  out.tri_e.resize(nt);
  parallel_for_range(n, [&](std::size_t a) {
    EdgeId e = edges_in[a];
    for (std::uint32_t i = bucket[a]; i < bucket[a + 1]; ++i) {
      const VertexId offset = offset_of(inc[i]);
      const TriangleId t = t_of(inc[i]);
      const bool fresh = i == bucket[a] || offset != offset_of(inc[i - 1]);
      if (fresh && i > bucket[a]) ++e;
      if (fresh) out.edge_v[e] = {VertexId(a), VertexId(a) + offset}, out.edge_tri_begin[e] = i;
      out.tri_e[t][inc[i] & 3] = e;
      out.edge_tris[i] = t;
    }
  });
  out.edge_tri_begin[ne] = std::uint32_t(inc.size());

  // Cells around each finite vertex (CSR).
  out.vertex_cell_begin.assign(std::size_t(n) + 1, 0);
  for (const auto& cv : out.cell_v)
    for (VertexId v : cv)
      if (v != inf) ++out.vertex_cell_begin[v + 1];
  for (VertexId v = 0; v < n; ++v) out.vertex_cell_begin[v + 1] += out.vertex_cell_begin[v];
  out.vertex_cells.resize(out.vertex_cell_begin[n]);
  std::vector<std::uint32_t> fill(out.vertex_cell_begin.begin(), out.vertex_cell_begin.end() - 1);
  for (CellId c = 0; c < nc; ++c)
    for (VertexId v : out.cell_v[c])
      if (v != inf) out.vertex_cells[fill[v]++] = c;
}

// The points with their ids, which CGAL's range insertion stores in the vertices (it sorts them
// spatially first, as it does plain points): no search for each vertex's id afterwards.
std::vector<std::pair<Kernel::Point_3, VertexId>> indexed_points(std::span<const Point3> points) {
  std::vector<std::pair<Kernel::Point_3, VertexId>> p;
  p.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) p.emplace_back(Kernel::Point_3(points[i].x, points[i].y, points[i].z), VertexId(i));
  return p;
}

}  // namespace

// Neighbours from the cells' vertices alone: the four facets of every cell, bucketed by their
// smallest vertex, each bucket sorted; equal facets pair up, and each must appear exactly twice.
// A facet is its two larger vertices packed in one integer (the bucket gives the smallest), so
// the buckets sort as integer pairs (a quarter of a tile's read-back, session 23).

std::vector<std::array<CellId, 4>> cell_neighbours(std::span<const std::array<VertexId, 4>> cells, VertexId n) {
  const CellId nc = CellId(cells.size());
  struct Facet {
    std::uint64_t key;   // second << 32 | third vertex
    std::uint64_t slot;  // c * 4 + i
    bool operator<(const Facet& o) const { return key != o.key ? key < o.key : slot < o.slot; }
  };
  // A cell's vertices sorted, with their slots: the facet opposite the j-th smallest is the
  // other three in order, in the bucket of the smallest (the second smallest when j = 0).
  auto sorted_cell = [&](CellId c) {
    std::array<std::pair<VertexId, int>, 4> v;
    for (int k = 0; k < 4; ++k) v[k] = {cells[c][k], k};
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<std::uint32_t> start(std::size_t(n) + 2, 0);
  for (CellId c = 0; c < nc; ++c) {
    const auto v = sorted_cell(c);
    start[v[0].first + 1] += 3, ++start[v[1].first + 1];
  }
  for (VertexId v = 0; v <= n; ++v) start[v + 1] += start[v];
  std::vector<Facet> facets(start[n + 1]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (CellId c = 0; c < nc; ++c) {
      const auto v = sorted_cell(c);
      for (int j = 0; j < 4; ++j) {
        std::array<VertexId, 3> f;
        int m = 0;
        for (int k = 0; k < 4; ++k)
          if (k != j) f[m++] = v[k].first;
        facets[fill[f[0]]++] = {std::uint64_t(f[1]) << 32 | f[2], std::uint64_t(c) * 4 + std::uint64_t(v[j].second)};
      }
    }
  }
  std::vector<std::array<CellId, 4>> cell_n(nc, {kNone, kNone, kNone, kNone});
  std::vector<std::uint8_t> bad(std::size_t(n) + 1, 0);
  parallel_for_range(std::size_t(n) + 1, [&](std::size_t v) {
    const auto first = facets.begin() + start[v], last = facets.begin() + start[v + 1];
    std::sort(first, last);
    for (auto it = first; it != last; it += 2) {
      if (it + 1 == last || it[0].key != it[1].key || (it + 2 != last && it[2].key == it[0].key)) {
        bad[v] = 1;
        return;
      }
      const std::uint64_t a = it[0].slot, b = it[1].slot;
      cell_n[a / 4][a % 4] = CellId(b / 4);
      cell_n[b / 4][b % 4] = CellId(a / 4);
    }
  });
  for (VertexId v = 0; v <= n; ++v)
    if (bad[v])
      throw std::logic_error("flat_dt3_from_cells: a facet at vertex " + std::to_string(v) +
                             " is not shared by exactly two cells");
  return cell_n;
}

namespace {
void find_neighbours(FlatDt3& out) { out.cell_n = cell_neighbours(out.cell_v, out.num_vertices()); }
}  // namespace

FlatDt3 flat_dt3_from_cells(std::vector<Point3> points, std::vector<std::array<VertexId, 4>> cells) {
  FlatDt3 out;
  out.points = std::move(points);
  out.cell_v = std::move(cells);
  find_neighbours(out);
  sort_cells_canonically(out);
  build_incidences(out);
  return out;
}

FlatDt3 flat_dt3_from_cells(std::vector<Point3> points, std::vector<std::array<VertexId, 4>> cells,
                            std::vector<std::array<CellId, 4>> neighbours) {
  if (neighbours.size() != cells.size()) throw std::logic_error("flat_dt3_from_cells: one neighbour row per cell");
  FlatDt3 out;
  out.points = std::move(points);
  out.cell_v = std::move(cells);
  out.cell_n = std::move(neighbours);
  sort_cells_canonically(out);
  build_incidences(out);
  return out;
}

FlatDt3 delaunay_3d(std::span<const Point3> points, int threads) {
  if (points.size() < 4)
    throw InputError("only " + std::to_string(points.size()) + " point(s); at least 4 are needed in 3D");
  FlatDt3 out;
  out.points.assign(points.begin(), points.end());
  std::vector<std::pair<Kernel::Point_3, VertexId>> input = indexed_points(points);
  if (threads > 1) {
    CGAL::Bbox_3 box;
    for (const auto& p : input) box += p.first.bbox();
    ParallelDt::Lock_data_structure locks(box, 50);
    ParallelDt dt(input.begin(), input.end(), &locks);
    std::vector<std::pair<Kernel::Point_3, VertexId>>().swap(input);
    copy_cells(dt, points, out);
  } else {
    SequentialDt dt(input.begin(), input.end());
    std::vector<std::pair<Kernel::Point_3, VertexId>>().swap(input);
    copy_cells(dt, points, out);
  }
  sort_cells_canonically(out);
  build_incidences(out);
  return out;
}

}  // namespace ishape
