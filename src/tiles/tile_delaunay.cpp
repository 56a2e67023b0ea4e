// Certified local Delaunay of one tile: build, test the needed cells, fetch what may violate, repeat.
#include "ishape/tiles/tile_delaunay.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "exact_sphere.h"
#include "ishape/core/errors.h"

namespace ishape {

namespace {
struct OwnedCloud {  // nanoflann's dataset interface over the owned points
  std::span<const Point3> points;
  std::span<const VertexId> ids;
  std::size_t kdtree_get_point_count() const { return ids.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t k) const {
    const Point3& p = points[ids[i]];
    return k == 0 ? p.x : k == 1 ? p.y : p.z;
  }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};

using Vec = std::array<double, 3>;
using CellKey = std::array<VertexId, 4>;
struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (VertexId v : k) h = (h ^ v) * 0xbf58476d1ce4e5b9ull, h ^= h >> 31;
    return std::size_t(h);
  }
};
Vec sub(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double norm(const Vec& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Circumsphere of a tetrahedron in long double, with a margin that grows with the cell's
// conditioning (longest edge cubed over six times its volume): a conservative radius.
struct Ball {
  Vec center;
  double radius;
};
Ball circumball(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, double scale) {
  using L = long double;
  const L ax = L(p1.x) - p0.x, ay = L(p1.y) - p0.y, az = L(p1.z) - p0.z;
  const L bx = L(p2.x) - p0.x, by = L(p2.y) - p0.y, bz = L(p2.z) - p0.z;
  const L cx = L(p3.x) - p0.x, cy = L(p3.y) - p0.y, cz = L(p3.z) - p0.z;
  const L a2 = ax * ax + ay * ay + az * az, b2 = bx * bx + by * by + bz * bz, c2 = cx * cx + cy * cy + cz * cz;
  const L det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  const L ux = a2 * (by * cz - bz * cy) + b2 * (cy * az - cz * ay) + c2 * (ay * bz - az * by);
  const L uy = a2 * (bz * cx - bx * cz) + b2 * (cz * ax - cx * az) + c2 * (az * bx - ax * bz);
  const L uz = a2 * (bx * cy - by * cx) + b2 * (cx * ay - cy * ax) + c2 * (ax * by - ay * bx);
  const L d = 2 * det;
  const L ox = ux / d, oy = uy / d, oz = uz / d;
  const double r = double(std::sqrt(ox * ox + oy * oy + oz * oz));
  const double longest = double(std::sqrt(std::max({a2, b2, c2})));
  const double conditioning = longest * longest * longest / std::max(double(std::fabs(det)), 1e-300);
  if (!std::isfinite(r) || !std::isfinite(conditioning) || conditioning > 1e12)  // nearly flat
    return {{p0.x, p0.y, p0.z}, std::numeric_limits<double>::infinity()};
  const double margin = r * (1e-9 + 1e-16 * conditioning) + 1e-12 * scale;
  return {{double(p0.x + ox), double(p0.y + oy), double(p0.z + oz)}, r + 2 * margin};
}

// The part of a ball inside the global box lies in the halo box.
bool inside_halo(const Ball& b, const Box3& global, const Box3& halo) {
  for (int k = 0; k < 3; ++k) {
    const double lo = std::max(b.center[k] - b.radius, global.lo[k]);
    const double hi = std::min(b.center[k] + b.radius, global.hi[k]);
    if (lo < halo.lo[k] || hi > halo.hi[k]) return false;
  }
  return true;
}
}  // namespace

double estimate_halo(std::span<const Point3> points, std::span<const VertexId> owned, const Box3& tile) {
  constexpr std::size_t k = 9;  // the point itself and 8 neighbours
  if (owned.size() < k) return tile.diagonal();
  OwnedCloud cloud{points, owned};
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, OwnedCloud>, OwnedCloud, 3,
                                                   std::size_t>;
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const std::size_t samples = std::min<std::size_t>(256, owned.size());
  std::vector<double> spacing;
  for (std::size_t s = 0; s < samples; ++s) {
    const Point3& p = points[owned[s * owned.size() / samples]];
    const double q[3] = {p.x, p.y, p.z};
    std::size_t idx[k];
    double d2[k];
    const std::size_t found = tree.knnSearch(q, k, idx, d2);
    spacing.push_back(std::sqrt(d2[found - 1]));
  }
  std::sort(spacing.begin(), spacing.end());
  return 2 * spacing[spacing.size() * 9 / 10];
}

TileDelaunay certified_tile_delaunay(std::span<const Point3> points, const PointBuckets& buckets, const Box3& tile,
                                     std::span<const VertexId> owned, double initial_halo) {
  TileDelaunay out;
  const Box3& global = buckets.box();
  const double scale = global.diagonal();
  double h = initial_halo >= 0 ? initial_halo : estimate_halo(points, owned, tile);
  out.initial_halo = h;
  // 0 = not local, 1 = halo, 2 = owned; global ids.
  std::vector<std::uint8_t> mark(points.size(), 0);
  std::vector<VertexId> local(owned.begin(), owned.end());
  for (VertexId v : owned) mark[v] = 2;
  Box3 halo = tile.grown(h);
  auto add_halo_box = [&] {
    buckets.for_each_in(halo, [&](VertexId v) {
      if (!mark[v]) mark[v] = 1, local.push_back(v);
    });
  };
  add_halo_box();
  std::vector<VertexId> missing;
  constexpr int kPatientRounds = 16;
  std::unordered_set<CellKey, CellKeyHash> certified;  // global vertex ids, sorted; kNone: infinite
  for (;;) {
    ++out.rounds;
    if (out.rounds > 200) throw std::logic_error("certified_tile_delaunay: no certificate after 200 rounds");
    std::sort(local.begin(), local.end());
    std::vector<Point3> p(local.size());
    for (std::size_t i = 0; i < local.size(); ++i) p[i] = points[local[i]];
    try {
      out.dt = delaunay_3d(p);
    } catch (const InputError&) {
      if (local.size() == points.size()) throw;  // the whole set is degenerate
      h = std::max(2 * h, scale * 1e-3);  // too few or coplanar points here: a wider halo
      halo = tile.grown(h);
      add_halo_box();
      continue;
    }
    const FlatDt3& dt = out.dt;
    const VertexId inf = dt.infinite_vertex();
    const bool halo_covers_all = halo.contains(global);
    std::vector<std::uint8_t> checked(dt.num_cells(), 0);
    missing.clear();
    // Calls take(q) on the points nearest `center` within squared distance r2, nearest first,
    // until it returns true, widening the k-d tree search (16, 64, 256 points). True when that
    // settled it: take accepted a point, or every point within r2 was offered.
    std::vector<VertexId> near_ids;
    std::vector<double> near_d2;
    auto nearest_first = [&](const Vec& center, double r2, auto&& take) {
      for (std::size_t k = 16; k <= 256; k *= 4) {  // each widening offers all again (ties may reorder)
        near_ids.resize(k), near_d2.resize(k);
        const std::size_t found = buckets.nearest(center, k, near_ids.data(), near_d2.data());
        for (std::size_t i = 0; i < found && near_d2[i] <= r2; ++i)
          if (take(near_ids[i])) return true;
        if (found < k || near_d2[found - 1] > r2) return true;
      }
      return false;
    };
    auto note_missing = [&](VertexId v) {
      if (!mark[v]) mark[v] = 1, missing.push_back(v);
    };
    static constexpr int kOutward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    auto certify = [&](CellId c) {
      if (checked[c]) return;
      checked[c] = 1;
      if (halo_covers_all) return;
      const auto& v = dt.cell_v[c];
      // A certified cell is final (no point not held lies in or on its sphere or beyond its
      // plane, so no later fetch removes it): test each once, across rounds.
      CellKey key;
      for (int k = 0; k < 4; ++k) key[k] = v[k] == inf ? kNone : local[v[k]];
      std::sort(key.begin(), key.end());
      if (certified.count(key)) return;
      if (!dt.is_infinite(c)) {
        Ball b = circumball(dt.points[v[0]], dt.points[v[1]], dt.points[v[2]], dt.points[v[3]], scale);
        if (inside_halo(b, global, halo)) return (void)certified.insert(key);
        if (std::isinf(b.radius)) {  // nearly flat: the sphere from exact constructions
          const auto sure = detail::sure_circumball(dt.points[v[0]], dt.points[v[1]], dt.points[v[2]], dt.points[v[3]]);
          b = Ball{sure.center, sure.radius};
          if (inside_halo(b, global, halo)) return (void)certified.insert(key);
        }
        auto violates = [&](VertexId q) {
          return detail::in_or_on_sphere(dt.points[v[0]], dt.points[v[1]], dt.points[v[2]], dt.points[v[3]], points[q]);
        };
        bool fetched = false, settled = false;
        if (b.radius <= scale) {
          // The point nearest the centre that is not held and lies in or on the sphere (CGAL's
          // exact test) is fetched: the deepest violator, the likeliest global neighbour. The
          // k-d tree search widens while the nearest points are held or outside yet within the
          // conservative radius; when the k-th nearest is beyond it, the cell is certified.
          settled = nearest_first(b.center, b.radius * b.radius, [&](VertexId q) {
            if (mark[q] || !violates(q)) return false;
            note_missing(q), fetched = true;
            return true;
          });
        }
        if (!settled) {
          // Still open: scan for one point not held in or on the sphere. For a sphere larger than
          // the model (a nearly flat cell on a planar part, whose far centre makes distances
          // round away), first the points nearest the cell (its neighbours across the plane),
          // then the half-space beyond the tangent plane at a vertex, which contains the ball
          // (|x−c| ≤ r and |a−c| = r give (x−a)·(c−a) ≥ |x−a|²/2 ≥ 0); its direction comes from
          // the exact centre.
          VertexId found_one = kNone;
          auto take = [&](VertexId q) {
            if (mark[q] || !violates(q)) return false;
            found_one = q;
            return true;
          };
          if (b.radius <= scale) {
            buckets.for_each_near(b.center, b.radius, take);
          } else {
            const Point3& a = dt.points[v[0]];
            nearest_first({a.x, a.y, a.z}, std::numeric_limits<double>::infinity(), take);
            if (found_one == kNone) {
              const auto sure = detail::sure_circumball(dt.points[v[0]], dt.points[v[1]], dt.points[v[2]], dt.points[v[3]]);
              Vec u{sure.center[0] - a.x, sure.center[1] - a.y, sure.center[2] - a.z};
              const double len = norm(u);
              for (double& x : u) x /= len;
              buckets.for_each_beyond({a.x, a.y, a.z}, u, 1e-9 * scale, take);
            }
          }
          if (found_one != kNone) note_missing(found_one), fetched = true;
        }
        if (!fetched) certified.insert(key);
        return;
      }
      // A hull facet: seen from the finite cell behind it, oriented away from that cell.
      int i = 0;
      while (v[i] != inf) ++i;
      const CellId f = dt.cell_n[c][i];
      int j = 0;
      while (dt.cell_n[f][j] != c) ++j;
      const auto& fv = dt.cell_v[f];
      const Point3& a = dt.points[fv[kOutward[j][0]]];
      const Vec ab = sub(dt.points[fv[kOutward[j][1]]], a), ac = sub(dt.points[fv[kOutward[j][2]]], a);
      const Vec n{ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
      const double margin = 1e-12 * norm(ab) * norm(ac) * scale + 1e-300;
      // One point per facet: the one the global triangulation would join to it, i.e. whose
      // sphere through the facet has its centre least far along the outward normal (points on
      // the plane first); the new cell's own sphere is tested in the next round.
      const double n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
      const double ab2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2], ac2 = ac[0] * ac[0] + ac[1] * ac[1] + ac[2] * ac[2];
      const Vec nxab{n[1] * ab[2] - n[2] * ab[1], n[2] * ab[0] - n[0] * ab[2], n[0] * ab[1] - n[1] * ab[0]};
      const Vec acxn{ac[1] * n[2] - ac[2] * n[1], ac[2] * n[0] - ac[0] * n[2], ac[0] * n[1] - ac[1] * n[0]};
      const Vec o{(ac2 * nxab[0] + ab2 * acxn[0]) / (2 * n2), (ac2 * nxab[1] + ab2 * acxn[1]) / (2 * n2),
                  (ac2 * nxab[2] + ab2 * acxn[2]) / (2 * n2)};  // circumcentre of the facet, from a
      const double r2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
      VertexId best = kNone;
      double best_value = 0;
      buckets.for_each_beyond({a.x, a.y, a.z}, n, margin, [&](VertexId q) {
        if (mark[q]) return;
        const Vec d{points[q].x - a.x - o[0], points[q].y - a.y - o[1], points[q].z - a.z - o[2]};
        const double height = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
        const double value = height <= margin ? -std::numeric_limits<double>::infinity()
                                              : (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - r2) / height;
        if (best == kNone || value < best_value) best = q, best_value = value;
      });
      if (best != kNone) note_missing(best);
      else certified.insert(key);
    };
    out.owned.assign(local.size(), 0);
    for (VertexId q = 0; q < local.size(); ++q) out.owned[q] = mark[local[q]] == 2;
    for (VertexId q = 0; q < local.size(); ++q)
      if (out.owned[q])
        for (CellId c : dt.cells_around(q)) certify(c);
    for (TriangleId t = 0; t < dt.num_triangles(); ++t)
      if (out.owned[dt.tri_v[t][0]])
        for (TriangleId u : dt.triangles_around(dt.tri_e[t][2]))
          for (CellId c : dt.tri_c[u]) certify(c);
    if (missing.empty()) break;
    local.insert(local.end(), missing.begin(), missing.end());
    // Degenerate parts (many cospherical or coplanar points, as on a CAD model's faces) may
    // give up a point at a time; after kPatientRounds the halo box doubles each round too, so
    // the fast test certifies everything within log rounds.
    if (out.rounds >= kPatientRounds) {
      h *= 2;
      halo = tile.grown(h);
      add_halo_box();
    }
  }
  out.global = std::move(local);
  return out;
}

}  // namespace ishape
