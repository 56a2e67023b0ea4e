// A CGAL Delaunay_triangulation_3 kept alive across the tiles' halo rounds.
#include "ishape/delaunay/growing_dt3.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace ishape {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  VertexId id = kNone;
  bool needed = false;
};
struct CellInfo {
  std::uint32_t stamp = 0;  // the last open_cells() pass that visited the cell
  bool final = false;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_3<VertexInfo, Kernel>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, Kernel, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Dt = CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vb, Cb>>;

// The facet opposite vertex j of a positively oriented cell, ordered so its normal points away
// from vertex j.
constexpr int kOutward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

Point3 to_point(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct GrowingDt3::Impl {
  Dt dt;
  std::vector<std::pair<Dt::Vertex_handle, bool>> needed;  // (vertex, settled: all its needed cells final)
  std::uint32_t pass = 0;
};

GrowingDt3::GrowingDt3() : impl_(std::make_unique<Impl>()) {}
GrowingDt3::~GrowingDt3() = default;

void GrowingDt3::insert(std::span<const Point3> points, std::span<const VertexId> ids, bool needed) {
  std::vector<std::pair<Kernel::Point_3, VertexInfo>> batch;
  batch.reserve(ids.size());
  for (VertexId v : ids) batch.emplace_back(Kernel::Point_3(points[v].x, points[v].y, points[v].z), VertexInfo{v, needed});
  impl_->dt.insert(batch.begin(), batch.end());  // spatially sorted by CGAL
  if (!needed) return;
  impl_->needed.clear();
  for (auto v = impl_->dt.finite_vertices_begin(); v != impl_->dt.finite_vertices_end(); ++v)
    if (v->info().needed) impl_->needed.emplace_back(v, false);
}

int GrowingDt3::dimension() const { return impl_->dt.dimension(); }

std::vector<GrowingDt3::OpenCell> GrowingDt3::open_cells() {
  Dt& dt = impl_->dt;
  if (dt.dimension() != 3) throw std::logic_error("GrowingDt3::open_cells: the triangulation is not 3-dimensional");
  const std::uint32_t pass = ++impl_->pass;
  const Dt::Vertex_handle inf = dt.infinite_vertex();
  std::vector<OpenCell> open;
  std::vector<Dt::Cell_handle> star;
  std::vector<std::pair<VertexId, VertexId>> far_edges;
  std::vector<std::pair<Dt::Cell_handle, std::pair<int, int>>> far_edge_at;
  std::vector<std::size_t> order;
  auto visit = [&](Dt::Cell_handle c, bool& all_final) {
    if (c->info().final) return;
    all_final = false;
    if (c->info().stamp == pass) return;
    c->info().stamp = pass;
    OpenCell cell;
    cell.handle = &*c;
    cell.infinite = dt.is_infinite(c);
    for (int k = 0; k < 4; ++k) cell.key[k] = c->vertex(k) == inf ? kNone : c->vertex(k)->info().id;
    std::sort(cell.key.begin(), cell.key.end());
    if (!cell.infinite) {
      for (int k = 0; k < 4; ++k) cell.p[k] = to_point(c->vertex(k)->point());
    } else {
      const Dt::Cell_handle f = c->neighbor(c->index(inf));
      const int j = f->index(c);
      for (int k = 0; k < 3; ++k) cell.p[k] = to_point(f->vertex(kOutward[j][k])->point());
      cell.p[3] = cell.p[0];
    }
    open.push_back(cell);
  };
  for (auto& [a, settled] : impl_->needed) {
    if (settled) continue;
    bool all_final = true;
    star.clear();
    dt.incident_cells(a, std::back_inserter(star));
    const VertexId id = a->info().id;
    far_edges.clear();
    far_edge_at.clear();
    for (Dt::Cell_handle c : star) {
      visit(c, all_final);
      // The triangles of this cell at a whose other vertices come after a: a owns them.
      const int ia = c->index(a);
      for (int j = 0; j < 4; ++j)
        for (int k = j + 1; k < 4; ++k) {
          if (j == ia || k == ia || c->vertex(j) == inf || c->vertex(k) == inf) continue;
          const VertexId b = c->vertex(j)->info().id, d = c->vertex(k)->info().id;
          if (b < id || d < id) continue;
          far_edges.emplace_back(std::min(b, d), std::max(b, d));
          far_edge_at.push_back({c, {j, k}});
        }
    }
    // Each triangle shows up in both its cells: circulate each far edge once.
    order.resize(far_edges.size());
    for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return far_edges[x] < far_edges[y]; });
    for (std::size_t r = 0; r < order.size(); ++r) {
      if (r > 0 && far_edges[order[r]] == far_edges[order[r - 1]]) continue;
      const auto& [c, jk] = far_edge_at[order[r]];
      auto ring = dt.incident_cells(c, jk.first, jk.second), done = ring;
      do visit(ring, all_final);
      while (++ring != done);
    }
    settled = all_final;
  }
  std::sort(open.begin(), open.end(), [](const OpenCell& x, const OpenCell& y) { return x.key < y.key; });
  return open;
}

void GrowingDt3::mark_final(const OpenCell& cell) { static_cast<Dt::Cell*>(cell.handle)->info().final = true; }

FlatDt3 GrowingDt3::flatten(std::span<const VertexId> sorted_ids, std::vector<Point3> points) {
  Dt& dt = impl_->dt;
  if (sorted_ids.size() != dt.number_of_vertices() || points.size() != sorted_ids.size())
    throw std::logic_error("GrowingDt3::flatten: the ids are not those inserted");
  const VertexId inf = VertexId(sorted_ids.size());
  auto local = [&](Dt::Vertex_handle v) {
    if (dt.is_infinite(v)) return inf;
    return VertexId(std::lower_bound(sorted_ids.begin(), sorted_ids.end(), v->info().id) - sorted_ids.begin());
  };
  // Cell ids in CGAL's order, kept in the cells' stamps for the moment (reset below, and pass
  // numbers start at 1, so a later open_cells() is not misled).
  std::vector<std::array<VertexId, 4>> cells;
  std::vector<std::array<CellId, 4>> neighbours;
  cells.reserve(dt.number_of_cells());
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().stamp = std::uint32_t(cells.size());
    cells.push_back({local(c->vertex(0)), local(c->vertex(1)), local(c->vertex(2)), local(c->vertex(3))});
  }
  neighbours.reserve(cells.size());
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    neighbours.push_back({c->neighbor(0)->info().stamp, c->neighbor(1)->info().stamp, c->neighbor(2)->info().stamp,
                          c->neighbor(3)->info().stamp});
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) c->info().stamp = 0;
  return flat_dt3_from_cells(std::move(points), std::move(cells), std::move(neighbours));
}

}  // namespace ishape
