#include "ishape/recon3d/connect_components3d.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "ishape/recon3d/geometry3d.h"
#include "ishape/recon3d/star_repair3d.h"

namespace ishape {

using geom::operator-;

std::vector<std::uint32_t> label_regions(const FlatDt3& dt, std::span<const std::uint8_t> labels,
                                         std::uint8_t outside, std::uint32_t& count) {
  return cell_components(
      dt, [&](CellId c) { return labels[c] == outside; }, [](TriangleId) { return true; }, &count,
      [&](CellId c) { __builtin_prefetch(&labels[c]); });
}

namespace {
double longest_edge(const FlatDt3& dt, CellId c) {
  const auto& v = dt.cell_v[c];
  double best = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) best = std::max(best, geom::norm(dt.points[v[i]] - dt.points[v[j]]));
  return best;
}

class Joiner {
 public:
  Joiner(LabelState3d& s, std::uint8_t label) : s_(s), dt_(*s.dt), label_(label) {
    std::uint32_t count = 0;
    region_ = label_regions(*s.dt, s.outside, label, count);
    parent_.resize(count);
    main_.assign(count, 0);
    for (std::uint32_t k = 0; k < count; ++k) parent_[k] = k;
    if (label)
      for (CellId c = 0; c < dt_.num_cells(); ++c)
        if (dt_.is_infinite(c) && region_[c] != kNone) main_[region_[c]] = 1;
  }

  Connection3d run() {
    Connection3d r;
    std::vector<std::uint32_t> order;
    for (std::uint32_t k = 0; k < parent_.size(); ++k)
      if (!main_[k]) order.push_back(k);
    // Inside: n regions need n - 1 bridges; outside: every cavity needs one.
    std::size_t needed = label_ ? order.size() : (parent_.size() > 1 ? parent_.size() - 1 : 0);
    r.pieces_before = label_ ? order.size() : (parent_.size() > 1 ? parent_.size() : 0);
    // One piece and no cavity, as on most dense inputs: nothing to join, and the regions' members
    // and the search's arrays (13 bytes a cell) are not needed.
    if (needed == 0) {
      r.pieces_after = r.pieces_before;
      return r;
    }
    members_.resize(parent_.size());
    for (CellId c = 0; c < dt_.num_cells(); ++c)
      if (region_[c] != kNone) members_[region_[c]].push_back(c);
    dist_.assign(dt_.num_cells(), INFINITY);
    from_.assign(dt_.num_cells(), kNone);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return members_[a].size() != members_[b].size() ? members_[a].size() < members_[b].size()
                                                       : members_[a][0] < members_[b][0];
    });
    for (std::uint32_t piece : order) {
      if (needed == 0) break;
      if (find(piece) != piece) continue;  // already part of a bigger region
      if (join(piece, r)) --needed;
    }
    // A refused bridge is undone, so without a bridge the regions are as they were.
    std::uint32_t count = std::uint32_t(parent_.size());
    std::vector<std::uint32_t> region;
    if (r.bridges > 0) region = label_regions(dt_, s_.outside, label_, count);
    const std::vector<std::uint32_t>& now = r.bridges > 0 ? region : region_;
    if (label_) {
      std::vector<std::uint8_t> main(count, 0);
      for (CellId c = 0; c < dt_.num_cells(); ++c)
        if (now[c] != kNone && dt_.is_infinite(c)) main[now[c]] = 1;
      for (auto m : main) r.pieces_after += !m;
      return r;
    }
    r.pieces_after = count > 1 ? count : 0;
    return r;
  }

 private:
  std::uint32_t find(std::uint32_t k) {
    while (parent_[k] != k) k = parent_[k] = parent_[parent_[k]];
    return k;
  }
  std::uint32_t region_of(CellId c) {
    return s_.outside[c] == label_ && region_[c] != kNone ? find(region_[c]) : kNone;
  }

  // The cheapest chain of finite cells of the other label from `piece` to another region.
  std::vector<CellId> bridge(std::uint32_t piece, const std::vector<CellId>& banned) {
    auto usable = [&](CellId c) {
      return s_.outside[c] != label_ && !dt_.is_infinite(c) &&
             std::find(banned.begin(), banned.end(), c) == banned.end();
    };
    auto touches_other = [&](CellId c) {
      for (CellId d : dt_.cell_n[c]) {
        const std::uint32_t k = region_of(d);
        if (k != kNone && k != piece) return true;
      }
      return false;
    };
    using Entry = std::pair<double, CellId>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    std::vector<CellId> touched;
    auto relax = [&](CellId c, double d, CellId via) {
      if (d < dist_[c] || (d == dist_[c] && via < from_[c])) {
        if (dist_[c] == INFINITY) touched.push_back(c);
        dist_[c] = d, from_[c] = via, heap.push({d, c});
      }
    };
    for (CellId m : members_[piece]) {
      if (region_of(m) != piece) continue;
      for (CellId c : dt_.cell_n[m])
        if (usable(c)) relax(c, longest_edge(dt_, c), kNone);
    }
    std::vector<CellId> chain;
    while (!heap.empty()) {
      const auto [d, c] = heap.top();
      heap.pop();
      if (d != dist_[c]) continue;
      if (touches_other(c)) {
        for (CellId x = c; x != kNone; x = from_[x]) chain.push_back(x);
        break;
      }
      for (CellId m : dt_.cell_n[c])
        if (usable(m)) relax(m, d + longest_edge(dt_, m), c);
    }
    for (CellId c : touched) dist_[c] = INFINITY, from_[c] = kNone;
    return chain;
  }

  // The region other than `piece` reached from the piece through cells of the label, or kNone.
  std::uint32_t reached_region(std::uint32_t piece) {
    std::vector<CellId> stack, seen;
    for (CellId m : members_[piece])
      if (s_.outside[m] == label_) stack.push_back(m), seen.push_back(m);
    std::sort(seen.begin(), seen.end());
    std::uint32_t found = kNone;
    auto visited = [&](CellId c) { return std::binary_search(seen.begin(), seen.end(), c); };
    std::vector<CellId> extra;  // cells reached beyond the piece's members
    while (!stack.empty() && found == kNone) {
      const CellId c = stack.back();
      stack.pop_back();
      for (CellId d : dt_.cell_n[c]) {
        if (s_.outside[d] != label_) continue;
        const std::uint32_t k = region_of(d);
        if (k != kNone && k != piece) {
          found = k;
          break;
        }
        if (visited(d) || std::find(extra.begin(), extra.end(), d) != extra.end()) continue;
        extra.push_back(d);
        stack.push_back(d);
      }
    }
    return found;
  }

  // Tries the cheapest bridge, then (when the repair does not keep it) the cheapest avoiding the
  // cells where the failed ones arrived, up to kAttempts bridges.
  bool join(std::uint32_t piece, Connection3d& r) {
    static constexpr int kAttempts = 3;
    std::vector<CellId> banned;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const std::vector<CellId> chain = bridge(piece, banned);
      if (chain.empty()) return false;
      if (try_chain(piece, chain, r)) return true;
      banned.push_back(chain.front());  // the cell touching the other region
    }
    return false;
  }

  bool try_chain(std::uint32_t piece, const std::vector<CellId>& chain, Connection3d& r) {
    std::vector<std::pair<CellId, std::uint8_t>> log;  // (cell, label before), to undo
    std::vector<VertexId> around;
    for (CellId c : chain) {
      log.push_back({c, s_.outside[c]});
      s_.outside[c] = label_;
      for (VertexId v : dt_.cell_v[c]) around.push_back(v);
    }
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    const StarRepair3d fix = repair_stars_3d_around(s_, around);
    // The repair logs the cells it flipped: one flipped an odd number of times has changed.
    std::vector<CellId> flipped(fix.changed);
    std::sort(flipped.begin(), flipped.end());
    const std::uint32_t target = reached_region(piece);
    if (target == kNone) {
      for (std::size_t i = 0; i < flipped.size();) {  // revert the repair: cells flipped odd times
        std::size_t j = i;
        while (j < flipped.size() && flipped[j] == flipped[i]) ++j;
        if ((j - i) % 2 == 1) s_.outside[flipped[i]] = !s_.outside[flipped[i]];
        i = j;
      }
      for (auto it = log.rbegin(); it != log.rend(); ++it) s_.outside[it->first] = it->second;
      ++r.refused;
      return false;
    }
    parent_[piece] = target;
    for (CellId c : chain) members_[target].push_back(c), region_[c] = target;
    for (CellId c : flipped)
      if (s_.outside[c] == label_ && region_[c] == kNone) members_[target].push_back(c), region_[c] = target;
    members_[target].insert(members_[target].end(), members_[piece].begin(), members_[piece].end());
    std::vector<CellId>().swap(members_[piece]);
    ++r.bridges;
    r.bridge_cells += chain.size();
    return true;
  }

  LabelState3d& s_;
  const FlatDt3& dt_;
  std::uint8_t label_;
  std::vector<std::uint32_t> region_, parent_;
  std::vector<std::vector<CellId>> members_;
  std::vector<std::uint8_t> main_;
  std::vector<double> dist_;
  std::vector<CellId> from_;
};
}  // namespace

std::size_t keep_largest_inside_piece(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  std::uint32_t count = 0;
  const auto region = label_regions(dt, s.outside, 0, count);
  if (count < 2) return 0;
  std::vector<std::size_t> size(count, 0);
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (region[c] != kNone) ++size[region[c]];
  std::uint32_t largest = 0;  // regions are numbered by their first cell: ties keep the earlier
  for (std::uint32_t k = 1; k < count; ++k)
    if (size[k] > size[largest]) largest = k;
  std::size_t moved = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (region[c] != kNone && region[c] != largest) s.outside[c] = 1, ++moved;
  return moved;
}

Connection3d connect_pieces_3d(LabelState3d& s, std::uint8_t outside) {
  Connection3d total = Joiner(s, outside).run();
  // A pass can end with more than one region although it made as many bridges as it needed (the
  // repairs around later bridges can cut an earlier piece off again): more passes while they
  // make bridges. camel (libcgal-demo): 20 pieces, 19 bridges, 2 left; a second pass joins them.
  for (int pass = 1; pass < 4 && total.pieces_after > 0 && total.bridges > 0; ++pass) {
    const Connection3d more = Joiner(s, outside).run();
    total.bridges += more.bridges, total.bridge_cells += more.bridge_cells, total.refused += more.refused;
    total.pieces_after = more.pieces_after;
    if (more.bridges == 0) break;
  }
  return total;
}

}  // namespace ishape
