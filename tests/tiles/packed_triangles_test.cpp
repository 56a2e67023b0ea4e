#include "tiles/packed_triangles.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace ishape::tiles_internal {
namespace {

using Triple = PackedTriangles::Triple;

std::vector<Triple> some_triples(VertexId vertices, VertexId spread, std::uint64_t seed) {
  std::vector<Triple> t;
  for (int k = 0; k < 3000; ++k) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    const VertexId a = VertexId((seed >> 33) % (vertices - spread));
    const VertexId b = a + 1 + VertexId((seed >> 13) % (spread - 1));
    const VertexId c = b + 1 + VertexId((seed >> 7) % (a + spread - b));
    if (c <= a + spread) t.push_back({a, b, c});
  }
  t.push_back({vertices - 3, vertices - 2, vertices - 1});  // the last run
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

// Small offsets pack; offsets of more than 30 bits keep the triples: both find every triple at its
// index, none that is missing, and give the list back unchanged.
TEST(PackedTriangles, FindsEachTripleAtItsIndexAndUnpacksToTheSameList) {
  for (const auto& [vertices, spread] : {std::pair<VertexId, VertexId>{5000, 40}, {200000, 70000},
                                         {4000000000u, 2000000000u}}) {
    const std::vector<Triple> want = some_triples(vertices, spread, vertices);
    PackedTriangles packed(want, vertices);
    ASSERT_EQ(packed.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) ASSERT_EQ(packed.find(want[k]), k) << vertices;
    for (const Triple& t : want) {
      for (const Triple& other : {Triple{t[0], t[1], t[2] + 1}, Triple{t[0], t[1] + 1, t[2]}, Triple{t[0] + 1, t[1], t[2]}})
        if (!std::binary_search(want.begin(), want.end(), other) && other[2] < vertices) {
          EXPECT_EQ(packed.find(other), kNone) << vertices;
        }
    }
    EXPECT_EQ(packed.find({vertices - 1, vertices, vertices + 1}), kNone);
    EXPECT_EQ(packed.unpack(), want);
    EXPECT_EQ(packed.size(), 0u);
  }
}

}  // namespace
}  // namespace ishape::tiles_internal
