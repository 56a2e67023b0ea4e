// Manifold hull by flooding from infinity (thesis §4.2, Algorithm 4) in label form.
#include "ishape/recon2d/label_state2d.h"

namespace ishape {

namespace {
// Triangles reachable from the infinite ones through edges `crossable(t, i)` allows.
template <class Crossable>
std::vector<std::uint8_t> flood_from_infinity(const FlatDt2& dt, Crossable crossable) {
  std::vector<std::uint8_t> reached(dt.num_triangles(), 0);
  std::vector<TriangleId> stack;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (dt.is_infinite(t)) {
      reached[t] = 1;
      stack.push_back(t);
    }
  while (!stack.empty()) {
    const TriangleId t = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const TriangleId u = dt.tri_n[t][i];
      if (!reached[u] && crossable(t, i)) {
        reached[u] = 1;
        stack.push_back(u);
      }
    }
  }
  return reached;
}
}  // namespace

LabelState2d::LabelState2d(const FlatDt2& dt, std::span<const EdgeId> walls)
    : dt_(dt),
      inside_(dt.num_triangles(), 1),
      wall_(dt.num_edges(), 0),
      hull_count_(dt.num_vertices(), 0) {
  for (EdgeId e : walls) wall_[e] = 1;
  const auto outside = flood_from_infinity(dt, [&](TriangleId t, int i) {
    const EdgeId e = dt.tri_e[t][i];
    return e == kNone || !wall_[e];
  });
  for (TriangleId t = 0; t < dt.num_triangles(); ++t) inside_[t] = !outside[t];
  for (EdgeId e = 0; e < dt.num_edges(); ++e) {
    const int s = hull_sides(e);
    hull_count_[dt.edge_v[e][0]] += s;
    hull_count_[dt.edge_v[e][1]] += s;
  }
}

void LabelState2d::add_edge_counts(TriangleId t, int sign) {
  for (int i = 0; i < 3; ++i) {
    const EdgeId e = dt_.tri_e[t][i];
    if (e == kNone) continue;
    const int s = sign * hull_sides(e);
    hull_count_[dt_.edge_v[e][0]] += s;
    hull_count_[dt_.edge_v[e][1]] += s;
  }
}

void LabelState2d::set_inside(TriangleId t, bool inside) {
  if (bool(inside_[t]) == inside) return;
  add_edge_counts(t, -1);
  inside_[t] = inside;
  add_edge_counts(t, +1);
}

std::size_t LabelState2d::fill_enclosed_outside() {
  const auto reached =
      flood_from_infinity(dt_, [&](TriangleId t, int i) { return !inside_[dt_.tri_n[t][i]]; });
  std::size_t filled = 0;
  for (TriangleId t = 0; t < dt_.num_triangles(); ++t)
    if (!inside_[t] && !reached[t]) {
      set_inside(t, true);
      ++filled;
    }
  return filled;
}

std::size_t LabelState2d::count_inside() const {
  std::size_t c = 0;
  for (auto v : inside_) c += v;
  return c;
}

}  // namespace ishape
