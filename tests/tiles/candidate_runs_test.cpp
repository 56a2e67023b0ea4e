// The global Kruskal's k-way merge of the tiles' sorted candidate runs must give every candidate
// in the order of one sort of their union, from memory and from the scratch file alike, whatever
// the buffer size (refills in the middle of a run) and with empty runs.
#include "tiles/candidate_runs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "test_paths.h"

namespace ishape::tiles_internal {
namespace {

// Runs of distinct triples (one owner per triangle), some keys equal across runs (the triples
// then decide), some runs empty.
std::vector<std::vector<Candidate>> some_runs(std::size_t runs, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<Candidate>> out(runs);
  VertexId next = 0;
  for (std::size_t r = 0; r < runs; ++r) {
    const std::size_t n = r % 4 == 1 ? 0 : std::size_t(rng() % 3000);
    for (std::size_t k = 0; k < n; ++k) {
      const double len2 = double(rng() % 50) / 8;  // many ties of λ²
      out[r].push_back({len2, {next, next + 1 + VertexId(rng() % 5), next + 7}});
      next += 1 + VertexId(rng() % 3);
    }
    std::shuffle(out[r].begin(), out[r].end(), rng);  // add() sorts
  }
  return out;
}

std::vector<Candidate> merged(const CandidateRuns& runs, std::size_t buffer_bytes) {
  std::vector<Candidate> out;
  runs.merge(buffer_bytes, [&](const Candidate& c) { out.push_back(c); });
  return out;
}

TEST(CandidateRuns, TheMergeIsTheSortedUnionInMemoryAndOnDisk) {
  const auto input = some_runs(13, 7);
  std::vector<Candidate> all;
  for (const auto& r : input) all.insert(all.end(), r.begin(), r.end());
  std::sort(all.begin(), all.end());
  const std::string dir = test::temp_dir("candidate_runs");
  for (const std::string& where : {std::string(), dir}) {
    CandidateRuns runs(input.size(), where);
    for (std::size_t r = input.size(); r-- > 0;) runs.add(r, input[r]);  // any order
    EXPECT_EQ(runs.size(), all.size());
    EXPECT_EQ(merged(runs, 1), all) << (where.empty() ? "in memory" : "on disk") << ", 4 KiB buffers";
    EXPECT_EQ(merged(runs, std::size_t(64) << 20), all) << (where.empty() ? "in memory" : "on disk");
  }
  // The scratch file is unlinked at once: nothing is left in the directory.
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(CandidateRuns, NoRunsAndEmptyRunsMergeToNothing) {
  CandidateRuns none(0, test::temp_dir("candidate_runs_none"));
  EXPECT_TRUE(merged(none, 1 << 20).empty());
  CandidateRuns empty(3, std::string());
  for (std::size_t r = 0; r < 3; ++r) empty.add(r, {});
  EXPECT_TRUE(merged(empty, 1 << 20).empty());
}

}  // namespace
}  // namespace ishape::tiles_internal
