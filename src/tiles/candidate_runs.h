// The tiles' local Kruskal candidates as sorted runs, for a global Kruskal that merges them.
#pragma once
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ishape/core/scratch_file.h"
#include "ishape/core/types.h"

namespace ishape::tiles_internal {

// A candidate: (λ², global triple), ordered as the global Kruskal orders BC0's triangles.
using Candidate = std::pair<double, std::array<VertexId, 3>>;

// One run per tile, each sorted, kept in memory or, with a directory, in a scratch file there (20
// bytes a candidate). The merge of the runs gives every candidate in ascending order: the order of
// one sort of their union, since no two tiles list the same triangle (each lists those it owns).
// In a file, the global Kruskal holds a read buffer per tile instead of all the candidates (24
// bytes each, about 1.3 a point, the largest whole-input array of a tiled run before this).
class CandidateRuns {
 public:
  // `dir` empty: in memory. Throws OutputError when the file cannot be made.
  CandidateRuns(std::size_t tiles, const std::string& dir);

  // Tile `tile`'s candidates, sorted here; once per tile, from any thread. OutputError on a full disk.
  void add(std::size_t tile, std::vector<Candidate> run);
  std::size_t size() const { return total_.load(); }

  // Calls f for every candidate of every run in ascending order, reading each run from the file
  // through a buffer of about buffer_bytes / tiles (at least 4 KiB).
  void merge(std::size_t buffer_bytes, const std::function<void(const Candidate&)>& f) const;

 private:
  struct Range {
    std::uint64_t first = 0, count = 0;  // in candidates, in the file
  };
  std::optional<ScratchFile> file_;
  std::vector<std::vector<Candidate>> memory_;  // per tile, without a file
  std::vector<Range> ranges_;                    // per tile, with one
  std::atomic<std::uint64_t> next_{0}, total_{0};
};

}  // namespace ishape::tiles_internal
