#include "ishape/tiles/memory_plan.h"

#include <algorithm>

#include "ishape/tiles/tiled_bc0.h"

namespace ishape {

TileMemoryPlan plan_tile_memory(std::size_t points, std::uint64_t memory_limit, int threads, bool points_on_disk) {
  TileMemoryPlan p;
  const double limit = double(memory_limit), n = double(points);
  p.one_tile_bytes = kOneTileBytesPerPoint * n;
  p.one_tile = p.one_tile_bytes <= limit;
  p.global_bytes = (points_on_disk ? kGlobalBytesPerPointOnDisk : kGlobalBytesPerPoint) * n;
  // Larger tiles hold fewer halo points per point and read fewer triangulations back: at 2·10^6
  // points under 2 GiB, 48 tiles instead of the quarter's 137 took 158 s instead of 238.
  p.flight_bytes = std::max<std::uint64_t>(memory_limit / 4,
                                           std::uint64_t(std::max(0.0, 0.75 * (limit - p.global_bytes))));
  p.keep_bytes = std::uint64_t(std::max(0.0, limit - double(p.flight_bytes) - p.global_bytes));
  const double per_tile = double(p.flight_bytes) / (kTileBytesPerOwnedPoint * std::max(threads, 1));
  p.max_tile_points = std::size_t(std::max(per_tile, 16000.0));
  // The pages of the points' index (point_index.h): a tile's searches gather pages from much of
  // the model, but a gathering is cheap, so an eighth is plenty (docs/tiles.md, session 21).
  p.index_cache_bytes = std::size_t(memory_limit / 8);
  p.may_exceed = p.global_bytes + double(p.flight_bytes) > limit;
  return p;
}

}  // namespace ishape
