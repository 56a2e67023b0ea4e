#include "ishape/recon3d/star_repair3d.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <tuple>

namespace ishape {

namespace {
// After kPatientVisits visits a vertex avoids undoing earlier flips; until kOpenSpaceVisits it also
// avoids filling open space to do so.
constexpr int kMaxVisits = 20, kPatientVisits = 4, kOpenSpaceVisits = 8;
// An outside group whose longest facet is more than this many times the smallest outside
// group's at the same vertex is open space (decisions-3d-surface.md, "Open space"): on dense
// samples such groups were 22 to 180 times the pocket beside them.
constexpr double kOpenSpaceRatio = 16;
// A carve whose group's longest facet is more than this many times the vertex's distance to its
// nearest neighbour reaches deep into the solid, far beyond the sampling at the vertex
// (decisions-3d-surface.md, "Deep carves in a cycle": 16 to 293 times on dense samples).
constexpr double kDeepCarveRatio = 16;
// A cycle is broken at a neighbour instead when the neighbour's way out is more than this many
// times shorter (longest facet) than the vertex's choice: a fill, or a carve (decisions-3d-surface.md,
// "Breaking a cycle where it costs less": with factor 1 for fills, ways out 1.0-2.6 times
// shorter on a sparse CAD model turned into worse surfaces).
constexpr double kCheaperWayOutOfAFill = 3, kCheaperWayOutOfACarve = 1.2;

// Groups of the cells around v, connected through triangles at v between cells of equal label;
// each group sorted.
std::vector<std::vector<CellId>> star_groups(const LabelState3d& s, VertexId v) {
  const FlatDt3& dt = *s.dt;
  const auto cells = dt.cells_around(v);  // ascending
  std::vector<int> group(cells.size(), -1);
  auto slot = [&](CellId c) {
    return int(std::lower_bound(cells.begin(), cells.end(), c) - cells.begin());
  };
  std::vector<std::vector<CellId>> groups;
  std::vector<int> stack;
  for (int k0 = 0; k0 < int(cells.size()); ++k0) {
    if (group[k0] >= 0) continue;
    const int g = int(groups.size());
    groups.emplace_back();
    group[k0] = g;
    stack.assign(1, k0);
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      const CellId c = cells[k];
      groups[g].push_back(c);
      for (int i = 0; i < 4; ++i) {
        if (dt.cell_v[c][i] == v) continue;  // the facet opposite v does not contain v
        const CellId d = dt.cell_n[c][i];
        if (s.outside[d] != s.outside[c]) continue;
        const int kd = slot(d);
        if (group[kd] < 0) group[kd] = g, stack.push_back(kd);
      }
    }
    std::sort(groups[g].begin(), groups[g].end());
  }
  return groups;
}
// Squared distance from v to the nearest vertex of its star.
double nearest_neighbour2(const FlatDt3& dt, VertexId v) {
  double nearest = std::numeric_limits<double>::infinity();
  const Point3& p = dt.points[v];
  for (CellId c : dt.cells_around(v))
    for (VertexId w : dt.cell_v[c]) {
      if (w == v || w == dt.infinite_vertex()) continue;
      const Point3& q = dt.points[w];
      const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
      nearest = std::min(nearest, dx * dx + dy * dy + dz * dz);
    }
  return nearest;
}
// λ² of the longest facet of the cells (finite cells only).
double longest_facet(const FlatDt3& dt, const std::vector<CellId>& cells) {
  double longest = 0;
  for (CellId c : cells)
    for (TriangleId t : dt.cell_t[c]) longest = std::max(longest, dt.tri_len2[t]);
  return longest;
}
}  // namespace

StarRepair3d& StarRepair3d::operator+=(const StarRepair3d& o) {
  group_flips += o.group_flips;
  cells_to_outside += o.cells_to_outside;
  cells_to_inside += o.cells_to_inside;
  vertices_deferred += o.vertices_deferred;
  vertices_given_up = o.vertices_given_up;  // what the last pass left
  given_up = o.given_up;
  changed.insert(changed.end(), o.changed.begin(), o.changed.end());
  return *this;
}

StarRepair3d repair_stars_3d(LabelState3d& s, bool keep_points, std::span<const VertexId> seeds,
                             bool all_vertices) {
  const FlatDt3& dt = *s.dt;
  const VertexId inf = dt.infinite_vertex();
  StarRepair3d r;
  std::vector<std::array<VertexId, 2>> scratch;
  std::set<VertexId> work;
  auto consider = [&](VertexId v) {
    if (v != inf && surface_fan_status(s, v, scratch) == FanStatus::non_manifold) work.insert(v);
  };
  if (all_vertices)
    for (VertexId v : non_manifold_vertices(s)) work.insert(v);
  for (VertexId v : seeds) consider(v);
  r.non_manifold_before = work.size();
  auto flip = [&](const std::vector<CellId>& g) {
    const std::uint8_t to = !s.outside[g[0]];
    for (CellId c : g) s.outside[c] = to;
  };
  auto buries_a_point = [&](const std::vector<CellId>& g) {
    flip(g);
    bool buried = false;
    for (CellId c : g)
      for (VertexId w : dt.cell_v[c])
        buried = buried || (w != inf && surface_fan_status(s, w, scratch) == FanStatus::none);
    flip(g);
    return buried;
  };
  std::map<VertexId, int> visits;  // sparse: a local repair touches few vertices
  std::set<CellId> flipped;
  struct Choice {
    std::vector<std::vector<CellId>> groups;  // at the vertex, as star_groups
    std::vector<double> size_of;              // λ² of each group's longest facet, -1: infinite
    int best = -1;                            // the group to change, -1: none
  };
  auto undoes = [&](const std::vector<CellId>& g) {
    return std::any_of(g.begin(), g.end(), [&](CellId c) { return flipped.count(c) != 0; });
  };
  // The group x would change, by the order above (`cycle`: with the cycle rule), never one with a
  // cell of `avoid`.
  auto choose = [&](VertexId x, bool cycle, const std::vector<CellId>* avoid) {
    Choice choice;
    choice.groups = star_groups(s, x);
    const auto& groups = choice.groups;
    if (groups.size() <= 2) return choice;
    // The outside groups of the smallest cells at x may bury a point: filling such a pocket
    // beats filling the large cells of open space beside it, which would bridge a concavity
    // (the buried point is exposed again after sculpturing). And between two outside groups,
    // the open space beside a pocket is filled last, whatever the counts of their cells (3
    // cells 0.41 long against a pocket of 4 cells 0.0066 long).
    auto& size_of = choice.size_of;  // λ² of the group's longest facet, -1: infinite
    size_of.assign(groups.size(), -1);
    double smallest = std::numeric_limits<double>::infinity(), smallest_outside = smallest;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (std::any_of(groups[g].begin(), groups[g].end(), [&](CellId c) { return dt.is_infinite(c); }))
        continue;
      size_of[g] = longest_facet(dt, groups[g]);
      smallest = std::min(smallest, size_of[g]);
      if (s.outside[groups[g][0]]) smallest_outside = std::min(smallest_outside, size_of[g]);
    }
    const auto seen = visits.find(x);
    const int visited = seen == visits.end() ? 0 : seen->second;
    using Rank = std::tuple<bool, bool, bool, bool, bool, std::size_t, CellId>;  // lower is preferred
    Rank best_rank{};
    for (int g = 0; g < int(groups.size()); ++g) {
      if (size_of[g] < 0) continue;
      if (avoid && std::any_of(groups[g].begin(), groups[g].end(), [&](CellId c) {
            return std::find(avoid->begin(), avoid->end(), c) != avoid->end();
          }))
        continue;
      // A vertex visited again and again is in a cycle with its neighbours: from then on,
      // avoid undoing an earlier flip of this run. For a few more visits, not by filling open
      // space, though: there every other group often undoes one, and the fill bridged a
      // concavity or made a handle, while the neighbours' next choices often end the cycle
      // (decisions-3d-surface.md, "Open space in a cycle").
      const bool undoing = cycle && undoes(groups[g]);
      const bool pocket = s.outside[groups[g][0]] && size_of[g] == smallest;
      const bool open_space =
          s.outside[groups[g][0]] && size_of[g] > kOpenSpaceRatio * kOpenSpaceRatio * smallest_outside;
      const bool wait = cycle && visited <= kOpenSpaceVisits && open_space;
      const Rank rank{wait, undoing, keep_points && !pocket && buries_a_point(groups[g]),
                      !s.outside[groups[g][0]], open_space, groups[g].size(), groups[g][0]};
      if (choice.best < 0 || rank < best_rank) choice.best = g, best_rank = rank;
    }
    return choice;
  };
  // Whether flipping g leaves some vertex other than v non-manifold, and each such vertex has a
  // choice (with the cycle rule, not g's cells) whose longest facet is more than `factor` times
  // shorter than sqrt(size) (size: λ²).
  auto others_have_a_smaller_way_out = [&](VertexId v, const std::vector<CellId>& g, double size,
                                           double factor) {
    flip(g);
    std::vector<VertexId> others;
    for (CellId c : g)
      for (VertexId w : dt.cell_v[c])
        if (w != v && w != inf) others.push_back(w);
    std::sort(others.begin(), others.end());
    others.erase(std::unique(others.begin(), others.end()), others.end());
    bool any = false, all_smaller = true;
    for (VertexId w : others) {
      if (surface_fan_status(s, w, scratch) != FanStatus::non_manifold) continue;
      any = true;
      const Choice way = choose(w, true, &g);
      all_smaller = all_smaller && way.best >= 0 && way.size_of[way.best] * (factor * factor) < size;
    }
    flip(g);
    return any && all_smaller;
  };
  // Vertices of a cycle whose next move is a deep carve wait here until the work is done; their
  // neighbours' moves often end the cycle (decisions-3d-surface.md, "Deep carves in a cycle").
  std::set<VertexId> deferred;
  while (!work.empty() || !deferred.empty()) {
    const bool late = work.empty();  // a deferred vertex's turn: the cycle rule decides alone
    std::set<VertexId>& from = late ? deferred : work;
    const VertexId v = *from.begin();
    from.erase(from.begin());
    if (++visits[v] > kMaxVisits) {
      ++r.vertices_given_up;
      r.given_up.push_back(v);
      continue;
    }
    std::vector<CellId> changed;
    for (;;) {
      const bool cycle = visits[v] > kPatientVisits;
      Choice choice = choose(v, cycle, nullptr);
      if (choice.best < 0) break;
      // A cycle is better broken where that costs less: when the choice without the cycle rule
      // undoes a flip, and every vertex that undoing leaves non-manifold has a way out shorter
      // than v's choice (by longest facet; much shorter, if v's choice is a fill), v undoes it,
      // and their own cycle rule takes that way (decisions-3d-surface.md, "Breaking a cycle where
      // it costs less").
      if (cycle) {
        Choice plain = choose(v, false, nullptr);
        const bool carve = !s.outside[choice.groups[choice.best][0]];
        if (plain.best >= 0 && plain.best != choice.best && undoes(plain.groups[plain.best]) &&
            others_have_a_smaller_way_out(v, plain.groups[plain.best], choice.size_of[choice.best],
                                          carve ? kCheaperWayOutOfACarve : kCheaperWayOutOfAFill))
          choice = std::move(plain);
      }
      const auto& groups = choice.groups;
      const auto& size_of = choice.size_of;
      const int best = choice.best;
      if (!late && visits[v] > kPatientVisits && !s.outside[groups[best][0]] &&
          size_of[best] > kDeepCarveRatio * kDeepCarveRatio * nearest_neighbour2(dt, v)) {
        r.vertices_deferred += deferred.insert(v).second;
        break;
      }
      flip(groups[best]);
      flipped.insert(groups[best].begin(), groups[best].end());
      ++r.group_flips;
      (s.outside[groups[best][0]] ? r.cells_to_outside : r.cells_to_inside) += groups[best].size();
      changed.insert(changed.end(), groups[best].begin(), groups[best].end());
    }
    for (CellId c : changed)
      for (VertexId w : dt.cell_v[c]) consider(w);
    r.changed.insert(r.changed.end(), changed.begin(), changed.end());
  }
  return r;
}

namespace {
// Both passes; the second visits the seeds and the vertices of the cells the first changed.
StarRepair3d two_passes(LabelState3d& s, std::span<const VertexId> seeds, bool all_vertices) {
  const FlatDt3& dt = *s.dt;
  StarRepair3d r = repair_stars_3d(s, true, seeds, all_vertices);
  // Only the vertices the first pass gave up on, and those of the cells it changed, can be
  // non-manifold now.
  std::vector<VertexId> again(r.given_up.begin(), r.given_up.end());
  if (!all_vertices) again.insert(again.end(), seeds.begin(), seeds.end());
  for (CellId c : r.changed)
    for (VertexId w : dt.cell_v[c]) again.push_back(w);
  std::sort(again.begin(), again.end());
  again.erase(std::unique(again.begin(), again.end()), again.end());
  r += repair_stars_3d(s, false, again, false);
  return r;
}
}  // namespace

StarRepair3d repair_stars_3d(LabelState3d& s) { return two_passes(s, {}, true); }

StarRepair3d repair_stars_3d_around(LabelState3d& s, std::span<const VertexId> seeds) {
  return two_passes(s, seeds, false);
}

}  // namespace ishape
