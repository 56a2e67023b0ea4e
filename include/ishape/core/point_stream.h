// include/ishape/core/point_stream.h
#pragma once
#include <algorithm>
#include <cstddef>
#include <functional>
#include <span>

#include "ishape/core/types.h"

namespace ishape {

// A canonical point set seen as passes over it: its points in id order, block by block, as often
// as asked, for the steps of a tiled run that must not hold them all (a set on disk is read
// again for each pass). `resident` is the whole set when it is in memory anyway (then passes are
// free and a step may index it directly), else empty.
struct PointStream {
  using Block = std::function<void(VertexId first, std::span<const Point3> points)>;
  std::size_t count = 0;
  std::function<void(const Block&)> for_each_block;  // every point once, ids ascending
  std::span<const Point3> resident;
};

// The stream of points held in memory: blocks of the span itself, no copy.
inline PointStream stream_of(std::span<const Point3> points) {
  PointStream s;
  s.count = points.size();
  s.resident = points;
  s.for_each_block = [points](const PointStream::Block& f) {
    constexpr std::size_t kBlock = 1 << 16;
    for (std::size_t at = 0; at < points.size(); at += kBlock)
      f(VertexId(at), points.subspan(at, std::min(kBlock, points.size() - at)));
  };
  return s;
}

}  // namespace ishape
