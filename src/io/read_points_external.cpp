// read_points without holding the raw input: two streaming passes and x slabs on disk
// (io/read_points.h). Slab files are this process's own temporaries: raw records, no checksum,
// their sizes checked when read back.
#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "ishape/core/errors.h"
#include "ishape/core/scratch_file.h"
#include "ishape/io/read_mesh.h"
#include "ishape/io/read_points.h"

namespace ishape {

namespace {
std::string default_scratch_dir() {
  const char* tmp = std::getenv("TMPDIR");
  return tmp && *tmp ? tmp : "/tmp";
}

// A new directory, removed with everything in it when this goes.
class SlabDir {
 public:
  explicit SlabDir(const std::string& parent) {
    const std::string base = parent.empty() ? default_scratch_dir() : parent;
    std::error_code ec;
    std::filesystem::create_directories(base, ec);
    std::string pattern = base + "/ishape-points-XXXXXX";
    if (!::mkdtemp(pattern.data()))
      throw OutputError(pattern + ": cannot create a directory for the point slabs: " + std::strerror(errno));
    path_ = pattern;
  }
  ~SlabDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(std::size_t slab) const { return path_ + "/slab_" + std::to_string(slab) + ".raw"; }

 private:
  std::string path_;
};

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

void append_records(const std::string& path, const InputPoint* recs, std::size_t count) {
  File f(std::fopen(path.c_str(), "ab"), &std::fclose);
  if (!f) throw OutputError(path + ": cannot open a point slab: " + std::strerror(errno));
  if (std::fwrite(recs, sizeof(InputPoint), count, f.get()) != count ||
      std::fclose(f.release()) != 0)
    throw OutputError(path + ": cannot write a point slab (disk full?)");
}

std::vector<InputPoint> read_records(const std::string& path, std::uint64_t count) {
  std::vector<InputPoint> recs(count);
  File f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw OutputError(path + ": cannot reopen a point slab: " + std::strerror(errno));
  if (std::fread(recs.data(), sizeof(InputPoint), count, f.get()) != count || std::fgetc(f.get()) != EOF)
    throw OutputError(path + ": a point slab does not hold what was written to it");
  return recs;
}
}  // namespace

namespace {
// The two passes and the slabs; each slab's records are handed to slab(records, input count) in
// x order, for append_canonical (the slabs in order are the canonical order).
struct ReadCounts {
  int dim = 0;
  std::uint64_t input_count = 0;
};
template <class Slab>
ReadCounts read_in_slabs(const std::string& path, const ExternalReadOptions& options, ExternalReadStats* stats,
                         Slab&& slab) {
  // Pass 1: count, dimension and every stride-th x (the stride doubles as the sample fills up,
  // so the sample is the same for the same file whatever its size).
  constexpr std::size_t kSample = 1 << 16;
  std::vector<double> sample;
  std::uint64_t stride = 1, seen = 0;
  bool first = true, z_varies = false;
  double z0 = 0;
  const PointStreamInfo info = stream_point_file(path, [&](std::span<const Point3> block) {
    for (const Point3& p : block) {
      if (first) z0 = p.z, first = false;
      z_varies = z_varies || p.z != z0;
      if (seen++ % stride == 0) {
        sample.push_back(fold_negative_zero(p).x);
        if (sample.size() == 2 * kSample) {  // keep every other one
          for (std::size_t k = 0; k < kSample; ++k) sample[k] = sample[2 * k];
          sample.resize(kSample);
          stride *= 2;
        }
      }
    }
    if (options.progress) options.progress(1, seen);
  });
  // Slab bounds: x quantiles of the sample; slab s holds bound[s-1] <= x < bound[s].
  std::sort(sample.begin(), sample.end());
  const std::uint64_t slabs_wanted =
      std::max<std::uint64_t>(1, (info.count + options.slab_points - 1) / std::max<std::uint64_t>(1, options.slab_points));
  std::vector<double> bound;
  for (std::uint64_t s = 1; s < slabs_wanted; ++s) {
    const double x = sample[std::size_t(s * sample.size() / slabs_wanted)];
    if (bound.empty() || x > bound.back()) bound.push_back(x);
  }
  const std::size_t slabs = bound.size() + 1;

  // Pass 2: records buffered with their slab; when the buffer is full, grouped by slab (a
  // counting sort, input order kept within a slab) and appended to the slab files.
  const SlabDir dir(options.dir);
  std::vector<std::uint64_t> written(slabs, 0);
  const std::size_t buffer_limit =
      std::max<std::size_t>(1, options.buffer_bytes / (2 * sizeof(InputPoint) + sizeof(std::uint32_t)));
  std::vector<InputPoint> buffer, grouped;
  std::vector<std::uint32_t> slab_of;
  buffer.reserve(buffer_limit);
  slab_of.reserve(buffer_limit);
  std::vector<std::size_t> start(slabs + 1);
  auto flush = [&] {
    std::fill(start.begin(), start.end(), 0);
    for (std::uint32_t s : slab_of) ++start[s + 1];
    for (std::size_t s = 0; s < slabs; ++s) start[s + 1] += start[s];
    grouped.resize(buffer.size());
    std::vector<std::size_t> at(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < buffer.size(); ++k) grouped[at[slab_of[k]]++] = buffer[k];
    for (std::size_t s = 0; s < slabs; ++s)
      if (start[s + 1] > start[s]) {
        append_records(dir.file(s), grouped.data() + start[s], start[s + 1] - start[s]);
        written[s] += start[s + 1] - start[s];
      }
    buffer.clear();
    slab_of.clear();
  };
  std::uint64_t index = 0;
  const PointStreamInfo again = stream_point_file(path, [&](std::span<const Point3> block) {
    for (const Point3& raw : block) {
      const Point3 p = fold_negative_zero(raw);
      slab_of.push_back(std::uint32_t(std::upper_bound(bound.begin(), bound.end(), p.x) - bound.begin()));
      buffer.push_back({p, index++});
      if (buffer.size() == buffer_limit) flush();
    }
    if (options.progress) options.progress(2, index);
  });
  if (again.count != info.count || again.has_z != info.has_z)
    throw InputError("the file changed while it was read (" + std::to_string(info.count) + " points, then " +
                     std::to_string(again.count) + ")");
  flush();
  std::vector<InputPoint>().swap(buffer);
  std::vector<InputPoint>().swap(grouped);
  std::vector<std::uint32_t>().swap(slab_of);

  // Each slab sorted and handed on, in x order.
  ExternalReadStats st;
  for (std::size_t s = 0; s < slabs; ++s) {
    if (written[s] == 0) continue;
    ++st.slabs;
    st.largest_slab = std::max(st.largest_slab, written[s]);
    std::vector<InputPoint> recs = read_records(dir.file(s), written[s]);
    std::filesystem::remove(dir.file(s));
    slab(recs, info.count);
  }
  if (stats) *stats = st;
  return {info.has_z && z_varies ? 3 : 2, info.count};
}

void require_three(std::size_t points) {
  if (points < 3) throw InputError("only " + std::to_string(points) + " distinct point(s); at least 3 are needed");
}
}  // namespace

PointSet read_points_external(const std::string& path, const ExternalReadOptions& options,
                              ExternalReadStats* stats) {
  PointSet set;
  const ReadCounts c = read_in_slabs(path, options, stats, [&](std::vector<InputPoint>& recs, std::uint64_t input_count) {
    if (set.points.capacity() == 0) set.points.reserve(input_count), set.first_input_index.reserve(input_count);
    append_canonical(recs, set);
  });
  set.dim = c.dim;
  set.input_count = c.input_count;
  set.duplicates_merged = set.input_count - set.points.size();
  require_three(set.points.size());
  return set;
}

PointFile read_points_to_file(const std::string& path, const ExternalReadOptions& options, ExternalReadStats* stats) {
  PointFile f;
  auto file = std::make_shared<ScratchFile>(options.dir.empty() ? default_scratch_dir() : options.dir,
                                            "the canonical points");
  std::uint64_t count = 0;
  const ReadCounts c = read_in_slabs(path, options, stats, [&](std::vector<InputPoint>& recs, std::uint64_t) {
    PointSet part;
    append_canonical(recs, part);
    file->write(part.points.data(), part.points.size() * sizeof(Point3), count * sizeof(Point3));
    count += part.points.size();
  });
  require_three(count);
  f.dim = c.dim;
  f.input_count = c.input_count;
  f.count = count;
  f.duplicates_merged = c.input_count - count;
  f.file = std::move(file);
  return f;
}

PointStream PointFile::stream() const {
  PointStream s;
  s.count = count;
  s.for_each_block = [file = file, count = count](const PointStream::Block& f) {
    constexpr std::size_t kBlock = 1 << 16;
    std::vector<Point3> block;
    for (std::uint64_t at = 0; at < count; at += kBlock) {
      block.resize(std::size_t(std::min<std::uint64_t>(kBlock, count - at)));
      file->read(block.data(), block.size() * sizeof(Point3), at * sizeof(Point3));
      f(VertexId(at), block);
    }
  };
  return s;
}

std::vector<Point3> PointFile::load() const {
  std::vector<Point3> points(count);
  if (count > 0) file->read(points.data(), count * sizeof(Point3), 0);
  return points;
}

}  // namespace ishape
