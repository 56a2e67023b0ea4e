#include "ishape/recon3d/connect_components3d.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "ishape/recon3d/geometry3d.h"

namespace ishape {

using geom::operator-;

std::vector<std::uint32_t> label_regions(const LabelState3d& s, std::uint8_t outside,
                                         std::uint32_t& count) {
  const FlatDt3& dt = *s.dt;
  std::vector<std::uint32_t> region(dt.num_cells(), kNone);
  std::vector<CellId> stack;
  count = 0;
  for (CellId c0 = 0; c0 < dt.num_cells(); ++c0) {
    if (s.outside[c0] != outside || region[c0] != kNone) continue;
    region[c0] = count;
    stack.assign(1, c0);
    while (!stack.empty()) {
      const CellId c = stack.back();
      stack.pop_back();
      for (CellId d : dt.cell_n[c])
        if (s.outside[d] == outside && region[d] == kNone) region[d] = count, stack.push_back(d);
    }
    ++count;
  }
  return region;
}

namespace {
double longest_edge(const FlatDt3& dt, CellId c) {
  const auto& v = dt.cell_v[c];
  double best = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) best = std::max(best, geom::norm(dt.points[v[i]] - dt.points[v[j]]));
  return best;
}

// The cheapest chain of finite cells of the other label from the cells touching `piece` to a cell
// touching another region; empty when there is none.
std::vector<CellId> cheapest_bridge(const LabelState3d& s, std::uint8_t outside,
                                    const std::vector<std::uint32_t>& region, std::uint32_t piece) {
  const FlatDt3& dt = *s.dt;
  auto usable = [&](CellId c) { return s.outside[c] != outside && !dt.is_infinite(c); };
  auto touches = [&](CellId c, bool other) {
    for (CellId d : dt.cell_n[c])
      if (region[d] != kNone && (region[d] == piece) != other) return true;
    return false;
  };
  std::vector<double> dist(dt.num_cells(), INFINITY);
  std::vector<CellId> from(dt.num_cells(), kNone);
  using Entry = std::pair<double, CellId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (usable(c) && touches(c, false)) dist[c] = longest_edge(dt, c), heap.push({dist[c], c});
  while (!heap.empty()) {
    const auto [d, c] = heap.top();
    heap.pop();
    if (d != dist[c]) continue;
    if (touches(c, true)) {
      std::vector<CellId> chain;
      for (CellId x = c; x != kNone; x = from[x]) chain.push_back(x);
      return chain;
    }
    for (CellId m : dt.cell_n[c]) {
      if (!usable(m)) continue;
      const double md = d + longest_edge(dt, m);
      if (md < dist[m] || (md == dist[m] && c < from[m])) dist[m] = md, from[m] = c, heap.push({md, m});
    }
  }
  return {};
}
}  // namespace

Connection3d connect_pieces_3d(LabelState3d& s, std::uint8_t outside,
                               const std::function<void(LabelState3d&)>& repair) {
  const FlatDt3& dt = *s.dt;
  const CellId nc = dt.num_cells();
  Connection3d r;
  std::uint32_t count = 0;
  std::vector<std::uint32_t> region = label_regions(s, outside, count);
  // Pieces to join: for the outside only the regions without an infinite cell.
  auto pieces_of = [&](const std::vector<std::uint32_t>& reg, std::uint32_t k) {
    std::vector<std::size_t> size(k, 0);
    std::vector<CellId> first(k, kNone);
    std::vector<std::uint8_t> main(k, 0);
    for (CellId c = 0; c < nc; ++c) {
      if (reg[c] == kNone) continue;
      ++size[reg[c]];
      if (first[reg[c]] == kNone) first[reg[c]] = c;
      if (outside && dt.is_infinite(c)) main[reg[c]] = 1;
    }
    return std::make_tuple(size, first, main);
  };
  auto piece_count = [&](const std::vector<std::uint32_t>& reg, std::uint32_t k) {
    const auto [size, first, main] = pieces_of(reg, k);
    std::size_t p = 0;
    for (std::uint32_t i = 0; i < k; ++i) p += !main[i];
    return outside ? p : (k > 1 ? k : 0);
  };
  r.pieces_before = r.pieces_after = piece_count(region, count);
  std::vector<CellId> given_up;  // smallest cells of pieces that could not be joined
  for (std::size_t round = 0; r.pieces_after > 0 && round < 4 * r.pieces_before + 8; ++round) {
    const auto [size, first, main] = pieces_of(region, count);
    std::uint32_t piece = kNone;
    for (std::uint32_t k = 0; k < count; ++k) {
      if (main[k] || std::find(given_up.begin(), given_up.end(), first[k]) != given_up.end()) continue;
      if (piece == kNone || size[k] < size[piece]) piece = k;
    }
    if (piece == kNone) break;
    const std::vector<CellId> chain = cheapest_bridge(s, outside, region, piece);
    if (chain.empty()) {
      given_up.push_back(first[piece]);
      continue;
    }
    const std::vector<std::uint8_t> before = s.outside;
    for (CellId c : chain) s.outside[c] = outside;
    repair(s);
    std::uint32_t now = 0;
    std::vector<std::uint32_t> next = label_regions(s, outside, now);
    const std::size_t left = piece_count(next, now);
    if (left >= r.pieces_after) {
      s.outside = before;
      given_up.push_back(first[piece]);
      ++r.refused;
      continue;
    }
    ++r.bridges;
    r.bridge_cells += chain.size();
    region.swap(next);
    count = now;
    r.pieces_after = left;
    given_up.clear();
  }
  return r;
}

}  // namespace ishape
