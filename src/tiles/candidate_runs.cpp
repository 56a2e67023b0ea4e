// Sorted runs of Kruskal candidates, one per tile, and their k-way merge.
#include "candidate_runs.h"

#include <algorithm>
#include <cstring>
#include <queue>

namespace ishape::tiles_internal {

namespace {
constexpr std::size_t kRecord = sizeof(double) + 3 * sizeof(VertexId);  // 20 bytes, unpadded

void encode(const Candidate& c, unsigned char* out) {
  std::memcpy(out, &c.first, sizeof(double));
  std::memcpy(out + sizeof(double), c.second.data(), 3 * sizeof(VertexId));
}
Candidate decode(const unsigned char* in) {
  Candidate c;
  std::memcpy(&c.first, in, sizeof(double));
  std::memcpy(c.second.data(), in + sizeof(double), 3 * sizeof(VertexId));
  return c;
}
}  // namespace

CandidateRuns::CandidateRuns(std::size_t tiles, const std::string& dir) {
  if (dir.empty()) memory_.resize(tiles);
  else file_.emplace(dir, "the tiles' Kruskal candidates"), ranges_.resize(tiles);
}

void CandidateRuns::add(std::size_t tile, std::vector<Candidate> run) {
  std::sort(run.begin(), run.end());
  total_ += run.size();
  if (!file_) {
    memory_[tile] = std::move(run);
    return;
  }
  const std::uint64_t first = next_.fetch_add(run.size());  // where it lands does not matter: ranges_
  std::vector<unsigned char> bytes(run.size() * kRecord);
  for (std::size_t k = 0; k < run.size(); ++k) encode(run[k], bytes.data() + k * kRecord);
  file_->write(bytes.data(), bytes.size(), first * kRecord);
  ranges_[tile] = {first, run.size()};
}

void CandidateRuns::merge(std::size_t buffer_bytes, const std::function<void(const Candidate&)>& f) const {
  const std::size_t runs = file_ ? ranges_.size() : memory_.size();
  // Each run's head; with a file, a buffer of its next candidates.
  struct Cursor {
    std::vector<Candidate> buffer;
    std::size_t at = 0;        // in buffer
    std::uint64_t next = 0;    // the next candidate to read from the file, within the run
  };
  std::vector<Cursor> cursor(runs);
  const std::size_t per_run = std::max<std::size_t>(4096, runs ? buffer_bytes / runs : 0) / kRecord;
  std::vector<unsigned char> bytes;
  // The run's current candidate, refilling its buffer from the file when it is used up; false at its end.
  auto head = [&](std::size_t r) -> const Candidate* {
    Cursor& c = cursor[r];
    if (!file_) return c.at < memory_[r].size() ? &memory_[r][c.at] : nullptr;
    if (c.at == c.buffer.size()) {
      const Range& range = ranges_[r];
      const std::size_t n = std::size_t(std::min<std::uint64_t>(per_run, range.count - c.next));
      if (n == 0) return nullptr;
      bytes.resize(n * kRecord);
      file_->read(bytes.data(), bytes.size(), (range.first + c.next) * kRecord);
      c.buffer.resize(n);
      for (std::size_t k = 0; k < n; ++k) c.buffer[k] = decode(bytes.data() + k * kRecord);
      c.next += n, c.at = 0;
    }
    return &c.buffer[c.at];
  };
  // The least head first; a tie (no two tiles list one triangle) would go to the lower run.
  using Entry = std::pair<Candidate, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heads;
  for (std::size_t r = 0; r < runs; ++r)
    if (const Candidate* c = head(r)) heads.push({*c, r});
  while (!heads.empty()) {
    const auto [c, r] = heads.top();
    heads.pop();
    f(c);
    ++cursor[r].at;
    if (const Candidate* next = head(r)) heads.push({*next, r});
  }
}

}  // namespace ishape::tiles_internal
