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
  bool fresh = false;  // inserted since the last open_cells()
  // Joined by an edge to a needed vertex (once true, may stay true after the edge is gone): only
  // an edge between two such vertices can have a needed apex (since_last).
  bool near_needed = false;
};
struct CellInfo {
  std::uint32_t stamp = 0;      // the last open_cells() pass that listed the cell (or looked at it)
  std::uint32_t examined = 0;   // the last incremental pass that examined it
  bool final = false;
  std::uint8_t need_edge = 0;   // the edge (0..5) whose apex made it needed last time: tried first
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
  VertexId least_needed = kNone;  // the smallest id of a needed vertex
  std::uint32_t pass = 0;
  bool walked = false;                   // open_cells() was called
  std::vector<Dt::Vertex_handle> fresh;  // inserted since
  std::vector<Dt::Cell_handle> open;     // what the last open_cells() listed
  Settles settles;                       // during open_cells()
  struct FarEdge {
    std::pair<VertexId, VertexId> edge;
    Dt::Cell_handle cell;
    int j, k;  // the edge's indices in cell
  };
  void list(Dt::Cell_handle c, std::vector<OpenCell>& open);
  void list_rings(std::vector<FarEdge>& far, std::vector<OpenCell>& open);
  std::vector<OpenCell> scan_all();
  std::vector<OpenCell> walk_all();
  std::vector<OpenCell> since_last();
};

// Lists c unless it is final or listed in this pass already.
void GrowingDt3::Impl::list(Dt::Cell_handle c, std::vector<OpenCell>& open) {
  if (c->info().final || c->info().stamp == pass) return;
  c->info().stamp = pass;
  const Dt::Vertex_handle inf = dt.infinite_vertex();
  OpenCell cell;
  cell.handle = &*c;
  cell.infinite = dt.is_infinite(c);
  for (int k = 0; k < 4; ++k) cell.key[k] = c->vertex(k) == inf ? kNone : c->vertex(k)->info().id;
  std::sort(cell.key.begin(), cell.key.end());
  // The points in an order of the vertex set alone, not of CGAL's cell (which depends on the
  // insertion history): the certification's arithmetic then gives the same answers however
  // the tile's points were batched.
  if (!cell.infinite) {
    const std::array<int, 4> at = ascending_even_order(
        {c->vertex(0)->info().id, c->vertex(1)->info().id, c->vertex(2)->info().id, c->vertex(3)->info().id});
    for (int k = 0; k < 4; ++k) cell.p[k] = to_point(c->vertex(at[k])->point());
  } else {
    const Dt::Cell_handle f = c->neighbor(c->index(inf));
    const int j = f->index(c);
    std::array<Dt::Vertex_handle, 3> v{f->vertex(kOutward[j][0]), f->vertex(kOutward[j][1]), f->vertex(kOutward[j][2])};
    const int first = int(std::min_element(v.begin(), v.end(), [](auto x, auto y) { return x->info().id < y->info().id; }) - v.begin());
    std::rotate(v.begin(), v.begin() + first, v.end());  // smallest id first, the same orientation
    for (int k = 0; k < 3; ++k) cell.p[k] = to_point(v[k]->point());
    cell.p[3] = cell.p[0];
  }
  if (settles && settles(cell)) c->info().final = true;
  else open.push_back(cell);
}

GrowingDt3::GrowingDt3() : impl_(std::make_unique<Impl>()) {}
GrowingDt3::~GrowingDt3() = default;

void GrowingDt3::insert(std::span<const Point3> points, std::span<const VertexId> ids, std::size_t needed) {
  if (points.size() != ids.size()) throw std::logic_error("GrowingDt3::insert: as many points as ids are needed");
  if (needed > ids.size()) throw std::logic_error("GrowingDt3::insert: more needed points than points");
  if (needed > 0 && impl_->walked) throw std::logic_error("GrowingDt3::insert: needed vertices after open_cells()");
  std::vector<std::pair<Kernel::Point_3, VertexInfo>> batch;
  batch.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    batch.emplace_back(Kernel::Point_3(points[i].x, points[i].y, points[i].z), VertexInfo{ids[i], i < needed, impl_->walked});
  impl_->dt.insert(batch.begin(), batch.end());  // spatially sorted by CGAL
  if (impl_->walked)
    for (auto v = impl_->dt.finite_vertices_begin(); v != impl_->dt.finite_vertices_end(); ++v)
      if (v->info().fresh) v->info().fresh = false, impl_->fresh.push_back(v);
  for (std::size_t i = 0; i < needed; ++i) impl_->least_needed = std::min(impl_->least_needed, ids[i]);
}

int GrowingDt3::dimension() const { return impl_->dt.dimension(); }

namespace {
void require_3d(int dimension) {
  if (dimension != 3) throw std::logic_error("GrowingDt3::open_cells: the triangulation is not 3-dimensional");
}
// Keys are distinct (a cell is its vertex set); sorting (key, index) pairs and gathering moves
// each 128-byte cell once instead of at every step of the sort.
void sort_by_key(std::vector<GrowingDt3::OpenCell>& open) {
  std::vector<std::pair<std::array<VertexId, 4>, std::uint32_t>> order(open.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = {open[i].key, i};
  std::sort(order.begin(), order.end());
  std::vector<GrowingDt3::OpenCell> sorted;
  sorted.reserve(open.size());
  for (const auto& [key, i] : order) sorted.push_back(open[i]);
  open.swap(sorted);
}
}  // namespace

std::vector<GrowingDt3::OpenCell> GrowingDt3::open_cells(const Settles& settles) {
  require_3d(impl_->dt.dimension());
  impl_->settles = settles;
  std::vector<OpenCell> open = impl_->walked ? impl_->since_last() : impl_->scan_all();
  impl_->settles = nullptr;
  impl_->walked = true;
  impl_->fresh.clear();
  sort_by_key(open);
  impl_->open.clear();
  for (const OpenCell& cell : open) impl_->open.push_back(impl_->dt.tds().cells().iterator_to(*static_cast<Dt::Cell*>(cell.handle)));
  return open;
}

std::vector<GrowingDt3::OpenCell> GrowingDt3::open_cells_by_walking() {
  require_3d(impl_->dt.dimension());
  std::vector<OpenCell> open = impl_->walk_all();
  sort_by_key(open);
  return open;
}

namespace {
// The far edges of cell c at its needed vertex a (index ia): the edges bd of its triangles abd
// whose ends are finite, not needed and both after a, so that a owns abd and the ring of bd is
// needed (a far edge with a needed end is left out: its ring lies in that end's star). f(b, d,
// j, k) for each, with b < d.
template <class F>
void far_edges_at(const Dt& dt, Dt::Cell_handle c, int ia, F&& f) {
  const Dt::Vertex_handle inf = dt.infinite_vertex();
  const VertexId id = c->vertex(ia)->info().id;
  for (int j = 0; j < 4; ++j)
    for (int k = j + 1; k < 4; ++k) {
      if (j == ia || k == ia || c->vertex(j) == inf || c->vertex(k) == inf) continue;
      if (c->vertex(j)->info().needed || c->vertex(k)->info().needed) continue;
      const VertexId b = c->vertex(j)->info().id, d = c->vertex(k)->info().id;
      if (b < id || d < id) continue;
      f(std::min(b, d), std::max(b, d), j, k);
    }
}
}  // namespace

// Circulates each far edge once (the list holds an edge once per triangle that names it).
void GrowingDt3::Impl::list_rings(std::vector<FarEdge>& far, std::vector<OpenCell>& open) {
  std::sort(far.begin(), far.end(), [](const FarEdge& x, const FarEdge& y) { return x.edge < y.edge; });
  for (std::size_t r = 0; r < far.size(); ++r) {
    if (r > 0 && far[r].edge == far[r - 1].edge) continue;
    auto ring = dt.incident_cells(far[r].cell, far[r].j, far[r].k), done = ring;
    do list(ring, open);
    while (++ring != done);
  }
}

// The first call: one pass over all cells in memory order instead of a walk of every needed
// star, which met each cell once per needed vertex. The same pass marks the vertices joined to a
// needed one for since_last, which asked CGAL for every needed vertex's neighbours (on a tile of
// 1.8·10^6 points: the first round 19.5 → 18.1 s, most of it listing the cells, which `settles`
// then cut to 3.8 s; the second 2.5 → 0.2 s).
std::vector<GrowingDt3::OpenCell> GrowingDt3::Impl::scan_all() {
  ++pass;
  const Dt::Vertex_handle inf = dt.infinite_vertex();
  std::vector<OpenCell> open;
  std::vector<FarEdge> far;
  for (auto it = dt.all_cells_begin(); it != dt.all_cells_end(); ++it) {
    const Dt::Cell_handle c = it;
    int needed = 0, at = 0;
    for (int m = 0; m < 4; ++m)
      if (c->vertex(m) != inf && c->vertex(m)->info().needed) ++needed, at = m;
    if (needed == 0) continue;
    // Joined to a needed vertex: every other vertex of the cell (a needed vertex alone in its
    // cell is not joined to itself; the flag is read only on vertices that are not needed).
    for (int m = 0; m < 4; ++m)
      if (c->vertex(m) != inf && (needed > 1 || m != at)) c->vertex(m)->info().near_needed = true;
    list(c, open);
    for (int m = 0; m < 4; ++m)
      if (c->vertex(m) != inf && c->vertex(m)->info().needed)
        far_edges_at(dt, c, m, [&](VertexId b, VertexId d, int j, int k) { far.push_back({{b, d}, c, j, k}); });
  }
  list_rings(far, open);
  return open;
}

// The reference scan_all and since_last are tested against: every needed vertex's star and the
// rings of the far edges of the triangles it owns.
std::vector<GrowingDt3::OpenCell> GrowingDt3::Impl::walk_all() {
  ++pass;
  std::vector<OpenCell> open;
  std::vector<Dt::Cell_handle> star;
  std::vector<FarEdge> far;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (!v->info().needed) continue;
    star.clear();
    dt.incident_cells(v, std::back_inserter(star));
    for (Dt::Cell_handle c : star) {
      list(c, open);
      far_edges_at(dt, c, c->index(v), [&](VertexId b, VertexId d, int j, int k) { far.push_back({{b, d}, c, j, k}); });
    }
  }
  list_rings(far, open);
  return open;
}

// After the first walk, the needed cells that are not final are those listed last time that are
// still alive (insertion destroys cells, never changes one) and not final, and the needed ones
// among the new cells, which are the stars of the vertices inserted since. A cell is needed when
// it has a needed vertex or an edge bd with a triangle abd whose smallest vertex a is needed. An
// old cell never becomes needed: an insertion around an old edge bd adds the new vertex (not
// needed) to the apexes of its ring and keeps only old apexes (those at the ends of the part it
// replaced). The listed cells are checked again, as a destroyed triangle may end their need.
std::vector<GrowingDt3::OpenCell> GrowingDt3::Impl::since_last() {
  const std::uint32_t examine = ++pass;
  const Dt::Vertex_handle inf = dt.infinite_vertex();
  std::vector<OpenCell> listed;
  auto finite = [&](Dt::Vertex_handle v) { return v != inf; };
  auto id = [&](Dt::Vertex_handle v) { return v->info().id; };
  // Whether some cell around edge (j, k) of c has another vertex that is needed and smaller than both.
  auto apex_needed = [&](Dt::Cell_handle c, int j, int k) {
    const Dt::Vertex_handle b = c->vertex(j), d = c->vertex(k);
    const VertexId lo = std::min(id(b), id(d));
    if (lo <= least_needed) return false;  // no needed vertex below it at all: no ring to walk
    auto ring = dt.incident_cells(c, j, k), done = ring;
    do {
      for (int m = 0; m < 4; ++m) {
        const Dt::Vertex_handle w = ring->vertex(m);
        if (w != b && w != d && finite(w) && w->info().needed && id(w) < lo) return true;
      }
    } while (++ring != done);
    return false;
  };
  static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  // New edges join an inserted vertex to its link, and inserted vertices are never needed, so
  // an old vertex becomes near a needed one only if it was already (scan_all marked those), and
  // each inserted vertex is marked from its own neighbours.
  // The inserted vertices' stars, walked once: their cells' vertices are the neighbours.
  std::vector<Dt::Cell_handle> stars;
  stars.reserve(32 * fresh.size());
  for (Dt::Vertex_handle v : fresh) {
    const std::size_t begin = stars.size();
    dt.incident_cells(v, std::back_inserter(stars));
    for (std::size_t k = begin; k < stars.size() && !v->info().near_needed; ++k)
      for (int m = 0; m < 4; ++m) {
        const Dt::Vertex_handle w = stars[k]->vertex(m);
        if (w != v && finite(w) && w->info().needed) v->info().near_needed = true;
      }
  }
  auto near = [&](Dt::Vertex_handle v) { return finite(v) && v->info().near_needed; };
  auto examine_cell = [&](Dt::Cell_handle c) {
    if (c->info().examined == examine) return;
    c->info().examined = examine;
    bool needed = false;
    for (int m = 0; m < 4 && !needed; ++m) needed = finite(c->vertex(m)) && c->vertex(m)->info().needed;
    // The edges, the one that made the cell needed last time first (most often it still does).
    for (int r = 0; r < 6 && !needed; ++r) {
      const int e = (c->info().need_edge + r) % 6, j = kEdge[e][0], k = kEdge[e][1];
      if (near(c->vertex(j)) && near(c->vertex(k)) && apex_needed(c, j, k)) needed = true, c->info().need_edge = std::uint8_t(e);
    }
    if (needed) list(c, listed);
  };
  for (Dt::Cell_handle c : open)
    if (dt.tds().cells().is_used(c) && !c->info().final) examine_cell(c);
  for (Dt::Cell_handle c : stars) examine_cell(c);
  return listed;
}

void GrowingDt3::mark_final(const OpenCell& cell) { static_cast<Dt::Cell*>(cell.handle)->info().final = true; }

FlatDt3 GrowingDt3::flatten(std::span<const VertexId> sorted_ids, std::vector<Point3> points) {
  Dt& dt = impl_->dt;
  if (sorted_ids.size() != dt.number_of_vertices() || points.size() != sorted_ids.size())
    throw std::logic_error("GrowingDt3::flatten: the ids are not those inserted");
  const VertexId inf = VertexId(sorted_ids.size());
  // Each vertex's local id once (its global id is not needed after this), not a search per cell
  // corner: there are about 26 corners per vertex.
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    v->info().id = VertexId(std::lower_bound(sorted_ids.begin(), sorted_ids.end(), v->info().id) - sorted_ids.begin());
  auto local = [&](Dt::Vertex_handle v) { return dt.is_infinite(v) ? inf : v->info().id; };
  // Cell ids in CGAL's order, kept in the cells' stamps (the structure goes right after).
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
  // CGAL's structure (about 700 bytes a point) goes before the flat arrays are built: alive
  // together they were most of a tile's peak.
  impl_ = std::make_unique<Impl>();
  return flat_dt3_from_cells(std::move(points), std::move(cells), std::move(neighbours));
}

}  // namespace ishape
