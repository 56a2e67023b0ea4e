// Certified local Delaunay of one tile: build, test the needed cells, fetch what may violate, repeat.
#include "ishape/tiles/tile_delaunay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "exact_sphere.h"
#include "ishape/core/errors.h"
#include "ishape/delaunay/growing_dt3.h"

namespace ishape {

namespace {
using Vec = std::array<double, 3>;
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

// The part of a ball inside the global box lies in the halo box (never for a ball that is not
// finite: every comparison with NaN fails).
bool inside_halo(const Ball& b, const Box3& global, const Box3& halo) {
  for (int k = 0; k < 3; ++k) {
    const double lo = b.center[k] - b.radius, hi = b.center[k] + b.radius;
    if (!((lo >= halo.lo[k] || halo.lo[k] <= global.lo[k]) && (hi <= halo.hi[k] || halo.hi[k] >= global.hi[k])))
      return false;
  }
  return true;
}
}  // namespace

namespace {
// A byte per input point for one tile's certification, all 0 on arrival. Each thread keeps one
// array for the tiles it runs (a fresh one per tile would cost O(points × tiles) over a run), and
// the caller resets what it set; a call that does not (it threw) drops the array. A nested call
// on the same thread (TBB may run another tile's task while one waits) gets its own.
class PointMarks {
 public:
  explicit PointMarks(std::size_t n) {
    if (busy_) {
      own_.assign(n, 0);
      return;
    }
    busy_ = borrowed_ = true;
    if (shared_.size() != n) shared_.assign(n, 0);
  }
  ~PointMarks() {
    if (!borrowed_) return;
    busy_ = false;
    if (!clean_) std::vector<std::uint8_t>().swap(shared_);
  }
  PointMarks(const PointMarks&) = delete;
  PointMarks& operator=(const PointMarks&) = delete;
  std::vector<std::uint8_t>& get() { return borrowed_ ? shared_ : own_; }
  void set_clean() { clean_ = true; }

 private:
  static thread_local std::vector<std::uint8_t> shared_;
  static thread_local bool busy_;
  std::vector<std::uint8_t> own_;
  bool borrowed_ = false, clean_ = false;
};
thread_local std::vector<std::uint8_t> PointMarks::shared_;
thread_local bool PointMarks::busy_ = false;
}  // namespace

double estimate_halo(const PointIndex& index, std::span<const Point3> owned) {
  constexpr std::size_t k = 9;  // the point itself and 8 neighbours
  if (owned.size() < k) {
    double widest = 0;
    for (const Point3& p : owned) {
      VertexId idx[k];
      double d2[k];
      const std::size_t found = index.nearest({p.x, p.y, p.z}, k, idx, d2);
      widest = std::max(widest, std::sqrt(d2[found - 1]));
    }
    return 2 * widest;
  }
  std::vector<VertexId> ids(owned.size());
  for (VertexId i = 0; i < ids.size(); ++i) ids[i] = i;
  const PointSubsetTree tree(owned, std::move(ids));
  const std::size_t samples = std::min<std::size_t>(256, owned.size());
  std::vector<double> spacing;
  for (std::size_t s = 0; s < samples; ++s) {
    const Point3& p = owned[s * owned.size() / samples];
    VertexId idx[k];
    double d2[k];
    const std::size_t found = tree.nearest({p.x, p.y, p.z}, k, idx, d2);
    spacing.push_back(std::sqrt(d2[found - 1]));
  }
  std::sort(spacing.begin(), spacing.end());
  return 2 * spacing[spacing.size() * 9 / 10];
}

TileDelaunay certified_tile_delaunay(std::span<const Point3> points, const PointIndex& buckets, const Box3& tile,
                                     std::span<const VertexId> owned, double initial_halo,
                                     const HaloRounds& fallback,
                                     const std::function<void(std::size_t held)>& before_round) {
  std::vector<Point3> owned_points(owned.size());
  for (std::size_t i = 0; i < owned.size(); ++i) owned_points[i] = points[owned[i]];
  return certified_tile_delaunay(points.size(), buckets, tile, owned, owned_points, initial_halo, fallback, before_round);
}

TileDelaunay certified_tile_delaunay(std::size_t point_count, const PointIndex& buckets, const Box3& tile,
                                     std::span<const VertexId> owned, std::span<const Point3> owned_points,
                                     double initial_halo, const HaloRounds& fallback,
                                     const std::function<void(std::size_t held)>& before_round) {
  if (owned_points.size() != owned.size())
    throw std::logic_error("certified_tile_delaunay: as many owned points as owned ids are needed");
  TileDelaunay out;
  const Box3& global = buckets.box();
  const double scale = global.diagonal();
  double h = initial_halo >= 0 ? initial_halo : estimate_halo(buckets, owned_points);
  out.initial_halo = h;
  // Degenerate parts (many cospherical or coplanar points, as on a CAD model's faces) may give
  // up a point at a time, hence the fallbacks of HaloRounds. The halo box doubles last, because
  // from round 48 (sessions 8-13) it took in 365 534 points for a tile of 1 751 on a planar part
  // of a 2·10^7-point sample, whose nearly flat cells' spheres hold half the plane; doubling the
  // fetch instead took 6 588 (docs/tiles.md, session 14). The box's doubling ends any tile
  // within log rounds.
  std::size_t per_cell = 1;
  constexpr std::size_t kPendingTested = 64;
  // Per global id. A pending point was fetched this round and is inserted at the next: a cell
  // whose sphere holds one is not final, but needs no other point, since that insertion
  // destroys it (or, for a point on the sphere, it is tested again).
  enum : std::uint8_t { kNotHeld, kHalo, kOwned, kPending };
  PointMarks marks(point_count);
  std::vector<std::uint8_t>& mark = marks.get();
  // The tile holds the coordinates of what it holds, from the index's answers, not the whole
  // input: every point held, with its point; the tail from `inserted` on is not in dt yet.
  std::vector<VertexId> missing, local(owned.begin(), owned.end());
  std::vector<Point3> missing_points, local_points(owned_points.begin(), owned_points.end());
  auto held = [&](VertexId q) { return mark[q] == kHalo || mark[q] == kOwned; };
  for (VertexId v : owned) mark[v] = kOwned;
  Box3 halo;
  bool halo_grew = false;  // since the last listing of the open cells
  auto widen_halo = [&](double width) {  // every point in the halo box is held
    h = width, halo_grew = true;
    halo = tile.grown(h);
    buckets.for_each_in(halo, [&](VertexId v, const Point3& x) {
      if (mark[v] == kNotHeld) mark[v] = kHalo, local.push_back(v), local_points.push_back(x);
    });
  };
  widen_halo(h);
  GrowingDt3 dt;
  std::size_t inserted = 0;  // the owned points (needed) go in with the first halo, one batch

  std::vector<VertexId> near_ids;
  std::vector<double> near_d2;
  std::vector<Point3> near_points;
  struct OnPlane {  // a hull facet's candidate on its plane
    double d2;
    VertexId id;
    Point3 p;
  };
  std::vector<OnPlane> on_plane;
  auto note_missing = [&](VertexId v, const Point3& x) {
    if (mark[v] == kNotHeld) mark[v] = kPending, missing.push_back(v), missing_points.push_back(x);
  };
  // A finite cell whose sphere's part in the global box lies in the halo box, where every point
  // is held, is final without a search (and, given to open_cells, is never listed). certify
  // starts with the same test, so it needs no caller to have made it.
  auto settles_in_halo = [&](const GrowingDt3::OpenCell& cell) {
    if (cell.infinite) return false;
    const auto& p = cell.p;
    const Ball b = circumball(p[0], p[1], p[2], p[3], scale);
    if (inside_halo(b, global, halo)) return true;
    if (b.radius <= scale) return false;
    const auto sure = detail::sure_circumball(p[0], p[1], p[2], p[3]);
    return inside_halo(Ball{sure.center, sure.radius}, global, halo);
  };
  // Whether a needed cell is final: no point not held may lie in or on its sphere (finite) or
  // beyond its plane (a hull facet). If one may, fetches such points (none when a pending one
  // violates it) and returns false.
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto certify = [&](const GrowingDt3::OpenCell& cell) {
    const auto& p = cell.p;
    if (!cell.infinite) {
      Ball b = circumball(p[0], p[1], p[2], p[3], scale);
      if (inside_halo(b, global, halo)) return true;
      double center_error = 0;  // of b.center, per coordinate, once it is the exact sphere's
      if (!(b.radius <= scale)) {  // nearly flat or huge: the sphere from exact constructions
        const auto sure = detail::sure_circumball(p[0], p[1], p[2], p[3]);
        b = Ball{sure.center, sure.radius};
        center_error = sure.center_error;
        if (inside_halo(b, global, halo)) return true;
      }
      auto violates = [&](const Point3& x) { return detail::in_or_on_sphere(p[0], p[1], p[2], p[3], x); };
      // A point fetched this round in or on the sphere: its insertion destroys the cell (or tests
      // it again), so no search is needed. Only the latest kPendingTested are tried: the cells
      // before this one in the round are mostly its neighbours, which share its violators.
      // (Session 14: on a tile of a 2·10^7-point sample whose nearly flat cells all had
      // violators, 22.9 s → 7.3 s.)
      for (std::size_t i = missing.size() > kPendingTested ? missing.size() - kPendingTested : 0; i < missing.size(); ++i) {
        const Point3& x = missing_points[i];
        if (b.radius <= scale) {  // the exact test only for points that may be inside
          const double dx = x.x - b.center[0], dy = x.y - b.center[1], dz = x.z - b.center[2];
          if (dx * dx + dy * dy + dz * dz > b.radius * b.radius * (1 + 1e-9)) continue;
        }
        if (violates(x)) return false;
      }
      // Violators nearest first: one is fetched (per_cell after the patient rounds), none when
      // a pending one comes first.
      bool violated = false;
      std::size_t fetched = 0;
      auto take = [&](VertexId q, const Point3& x) {  // q is not held and violates; true: enough
        violated = true;
        if (mark[q] == kPending) return true;
        note_missing(q, x);
        return ++fetched >= per_cell;
      };
      if (b.radius <= scale) {
        // The points not held that lie in or on the sphere (CGAL's exact test) nearest its
        // centre: the deepest violators, the likeliest global neighbours. Most of these balls
        // hold none, and proving that visits only the part of the k-d tree the ball meets
        // outside the halo box.
        near_ids.resize(per_cell), near_d2.resize(per_cell), near_points.resize(per_cell);
        const std::size_t found = buckets.nearest_accepted(
            b.center, b.radius * b.radius, per_cell, near_ids.data(), near_d2.data(),
            [&](VertexId q, const Point3& x) { return !held(q) && violates(x); }, &halo, near_points.data());
        for (std::size_t i = 0; i < found && !take(near_ids[i], near_points[i]); ++i) {
        }
        return !violated;
      }
      // A sphere larger than the model (a nearly flat cell on a planar part, radii of 10^10 and
      // more, where |x − c|² and r² cancel to nothing in doubles). A point x is placed by
      // f(x) = |x − a|² − 2 (x − a)·w, w = c − a for a vertex a (exactly |x − c|² − r², a being on
      // the sphere), which has no such cancellation: its rounding error, bounded by `tolerance`
      // from the magnitudes of its terms and the centre's error, stays far below f except for
      // points near the sphere, and only those get CGAL's exact test (slow on such cells: its
      // filters fail). A box is left out when a lower bound of f over it exceeds its tolerance.
      // Searched nearest to a first (the cell's neighbours). Without this, every point of a
      // planar part had the exact test against each flat cell on it: 198 s for one tile of
      // 2.8·10^4 points of a 2·10^7-point sample (docs/tiles.md). A sphere beyond the range
      // where these products are finite bounds nothing: every point not held is tested.
      const Point3& a = p[0];
      const Vec av{a.x, a.y, a.z};
      const Vec w{b.center[0] - a.x, b.center[1] - a.y, b.center[2] - a.z};
      const bool bounded = b.radius < 1e150 && std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]);
      const Vec aw{std::fabs(w[0]), std::fabs(w[1]), std::fabs(w[2])};
      // Per coordinate, the error of w: the centre's, and the rounding of c − a.
      const double w_error = center_error + 1e-15 * std::max({std::fabs(b.center[0]), std::fabs(b.center[1]),
                                                              std::fabs(b.center[2]), std::fabs(a.x), std::fabs(a.y),
                                                              std::fabs(a.z)});
      // From Σ|d_k||w_k|, Σ|d_k| and |d|² for d = x − a: ten times the products' rounding bound.
      auto tolerance = [&](double dw, double d1, double d2) { return 2e-14 * dw + 4 * w_error * d1 + 1e-14 * d2; };
      const double a1 = std::fabs(a.x) + std::fabs(a.y) + std::fabs(a.z);
      buckets.search(
          [&](const Box3& box, const Vec& sn, double slo, double shi) {
            const double near = PointIndex::box_distance2(box, av);
            if (!bounded) return near;
            double dw = 0, d1 = 0, d2 = 0, dk[3];  // dk: the farthest |x_k − a_k| in the box
            for (int k = 0; k < 3; ++k) {
              dk[k] = std::max(std::fabs(box.lo[k] - av[k]), std::fabs(box.hi[k] - av[k]));
              dw += dk[k] * aw[k], d1 += dk[k], d2 += dk[k] * dk[k];
            }
            // The largest (x − a)·w over the box, or over its slab where that is less: with
            // w = (w·n) n + w', (w·n) n·(x − a) is bounded by the slab and (x − a)·w' by the
            // box. On a planar part the sphere's centre lies nearly along the plane's normal, so
            // the slab bounds nearly all of it: without it, each flat cell whose sphere was
            // empty tested every point of the plane beyond the halo (docs/tiles.md, session 14).
            double reach = PointIndex::max_plane_value(box, av, w), slack = 0;
            if (slo > -inf && shi < inf) {
              const double wn = w[0] * sn[0] + w[1] * sn[1] + w[2] * sn[2];
              const double na = sn[0] * a.x + sn[1] * a.y + sn[2] * a.z;
              const Vec wp{w[0] - wn * sn[0], w[1] - wn * sn[1], w[2] - wn * sn[2]};
              const double slab_reach = (wn >= 0 ? wn * (shi - na) : wn * (slo - na)) + PointIndex::max_plane_value(box, av, wp);
              // Ten times the rounding of n·a, of w' and of the products.
              double e = 1e-14 * std::fabs(wn) * (a1 + std::max(std::fabs(slo), std::fabs(shi)));
              for (int k = 0; k < 3; ++k) e += 1e-14 * dk[k] * (aw[k] + std::fabs(wn * sn[k]));
              if (slab_reach + e < reach) reach = slab_reach, slack = e;
            }
            const double lower = near - 2 * (reach + slack);
            return lower > tolerance(dw, d1, d2) ? inf : near;
          },
          [&] { return inf; },
          [&](VertexId q, const Point3& x) {
            if (held(q)) return false;
            if (bounded) {
              const Vec d = sub(x, a);
              const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
              const double f = d2 - 2 * (d[0] * w[0] + d[1] * w[1] + d[2] * w[2]);
              const double e = tolerance(std::fabs(d[0]) * aw[0] + std::fabs(d[1]) * aw[1] + std::fabs(d[2]) * aw[2],
                                         std::fabs(d[0]) + std::fabs(d[1]) + std::fabs(d[2]), d2);
              if (f > e) return false;         // outside
              if (f < -e) return take(q, x);   // inside
            }
            return violates(x) && take(q, x);
          },
          &halo);
      return !violated;
    }
    // A hull facet, its normal pointing out of the hull.
    const Point3& a = p[0];
    const Vec ab = sub(p[1], a), ac = sub(p[2], a);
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
    Point3 best_point{};
    double best_value = inf;
    on_plane.clear();
    // The best of all points not held, by branch and bound over the k-d tree outside the halo
    // box (all held): over a box, the value (|q − centre|² − r²)/height is at least its least
    // numerator over its largest height when that numerator is positive (no point of the box in
    // the facet's circumball), at least its numerator over its least height when the box lies
    // beyond the plane, and may be −∞ otherwise; a box behind the plane holds no violator. A
    // point within the rounding band of the plane is placed by exact predicates, as CGAL tests
    // an infinite cell: strictly beyond, in the plane and inside or on the facet's circle (a
    // violator of value −∞: points in the plane first), or no violator. The bound leaves the
    // band's points out, so one is found only in a box the search enters: the search still finds
    // a violator whenever there is one, which is what certification needs, if not always the
    // best. None: the facet is final.
    const Vec av{a.x, a.y, a.z}, centre{a.x + o[0], a.y + o[1], a.z + o[2]};
    buckets.search(
        [&](const Box3& box) {
          const double hi = PointIndex::max_plane_value(box, av, n);
          if (hi < -margin) return inf;
          const double numerator = PointIndex::box_distance2(box, centre) - r2;
          if (numerator > 0)
            return std::min(numerator / std::max(hi, std::numeric_limits<double>::min()),
                            std::numeric_limits<double>::max());
          const double lo = PointIndex::min_plane_value(box, av, n);
          return lo > margin ? numerator / lo : -inf;
        },
        [&] { return best == kNone ? inf : best_value; },
        [&](VertexId q, const Point3& x) {
          const double height = n[0] * (x.x - a.x) + n[1] * (x.y - a.y) + n[2] * (x.z - a.z);
          if (held(q) || height < -margin) return false;
          const Vec d{x.x - centre[0], x.y - centre[1], x.z - centre[2]};
          const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          double value = (d2 - r2) / std::max(height, std::numeric_limits<double>::min());
          if (height <= margin) {
            const int side = detail::hull_facet_side(p[0], p[1], p[2], x);
            if (side < 0) return false;
            if (side == 0) value = -inf, on_plane.push_back({d2, q, x});
          }
          if (best == kNone || value < best_value || (value == best_value && q < best))
            best = q, best_point = x, best_value = value;
          return false;
        },
        &halo);
    if (best == kNone) return true;
    if (best_value == -inf && !on_plane.empty()) {
      // Points on the plane (a planar face of the hull, like the soles of a scanned statue's
      // feet): the 16 nearest the centre at once, or the face is walked a point per round. (A
      // value that overflowed to −∞ off the plane is fetched below: a violator is never dropped.)
      std::sort(on_plane.begin(), on_plane.end(), [](const OnPlane& a, const OnPlane& b) {
        return a.d2 < b.d2 || (a.d2 == b.d2 && a.id < b.id);  // by distance, then id
      });
      for (std::size_t i = 0; i < std::min<std::size_t>(on_plane.size(), 16); ++i)
        note_missing(on_plane[i].id, on_plane[i].p);
      return false;
    }
    note_missing(best, best_point);  // unless it is pending already
    return false;
  };

  for (;;) {
    ++out.rounds;
    if (out.rounds > 200) throw std::logic_error("certified_tile_delaunay: no certificate after 200 rounds");
    if (before_round) before_round(local.size());
    dt.insert(std::span(local_points).subspan(inserted), std::span(local).subspan(inserted),
              inserted == 0 ? owned.size() : 0);
    inserted = local.size();
    if (dt.dimension() < 3) {
      if (local.size() == point_count) {  // the whole set is degenerate: delaunay_3d says how
        std::vector<Point3> p = local_points;
        std::sort(p.begin(), p.end(), [](const Point3& x, const Point3& y) { return lex_less(x, y); });
        delaunay_3d(p);
        throw std::logic_error("certified_tile_delaunay: a degenerate point set was triangulated");
      }
      widen_halo(std::max(2 * h, scale * 1e-3));  // too few or coplanar points here: a wider halo
      continue;
    }
    missing.clear(), missing_points.clear();
    // Settling at the listing pays only when the halo box grew since the last one. Otherwise the
    // cells listed before failed the test already, and a cell made by inserting a fetched point
    // has that point, which lies outside the halo box, on its sphere (on a tile of 69 492 owned
    // points of 2·10^6 at 48 tiles, the later listings settled none of their 468 155 cells).
    if (!halo.contains(global))
      for (const GrowingDt3::OpenCell& cell : dt.open_cells(halo_grew ? settles_in_halo : GrowingDt3::Settles()))
        if (certify(cell)) dt.mark_final(cell);  // final: no later fetch can remove it
    halo_grew = false;
    if (missing.empty()) break;
    local.insert(local.end(), missing.begin(), missing.end());
    local_points.insert(local_points.end(), missing_points.begin(), missing_points.end());
    for (VertexId v : missing) mark[v] = kHalo;
    if (out.rounds >= fallback.patient) per_cell = std::max<std::size_t>(per_cell, 16);
    if (out.rounds >= fallback.impatient) per_cell = std::min<std::size_t>(2 * per_cell, point_count);
    if (out.rounds >= fallback.last) widen_halo(2 * h);
  }
  // Held points in id order: their ranks sorted by id, then both lists in that order.
  std::vector<std::uint32_t> order(local.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return local[a] < local[b]; });
  std::vector<VertexId> ids(local.size());
  std::vector<Point3> p(local.size());
  out.owned.assign(local.size(), 0);
  for (std::size_t i = 0; i < order.size(); ++i)
    ids[i] = local[order[i]], p[i] = local_points[order[i]], out.owned[i] = mark[ids[i]] == kOwned;
  for (VertexId v : local) mark[v] = kNotHeld;  // every mark set is in `local` now
  marks.set_clean();
  std::vector<VertexId>().swap(local);
  std::vector<Point3>().swap(local_points);
  out.dt = dt.flatten(ids, std::move(p));
  out.global = std::move(ids);
  return out;
}

}  // namespace ishape
