#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <thread>

#include "ishape/core/atomic_file.h"
#include "ishape/io/read_points.h"

namespace ishape::cli {

void add_common_options(CLI::App& app, CommonOptions& opts) {
  app.add_option("--report", opts.report_path, "write counts and per-stage seconds as JSON");
  app.add_flag("--quiet,-q", opts.quiet, "print nothing but errors");
  app.add_flag("--progress", opts.progress,
               "announce each stage on stderr (default when stderr is a terminal)");
  app.add_option("--threads", opts.threads, "worker threads (default: all cores; same result)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--tile-size", opts.tile_size,
                 "3D: split the points into cubes of this side (input units), triangulate each "
                 "with a certified halo and stitch BC0 exactly (same result); 0: one tile; default: one "
                 "tile, or with --memory-limit the largest side whose tiles fit in it")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--work-dir", opts.work_dir,
                 "tiled runs: keep the tile files here (zstd, checked on reading) instead of a "
                 "temporary directory; an interrupted run leaves them for --resume");
  app.add_flag("--keep-work-dir", opts.keep_work_dir, "tiled runs: do not remove the tile files at the end");
  app.add_flag("--resume", opts.resume,
               "tiled runs: reuse the intact tile files of the same run in --work-dir (damaged ones "
               "are recomputed)");
  add_memory_limit_option(app, opts.memory_limit,
                          "read the input in two passes through sorted slabs on disk (never the raw input "
                          "in memory); tiled runs: keep at most half of this in tile triangulations, the "
                          "rest in the store (e.g. 2G, 512M)");
}

void add_memory_limit_option(CLI::App& app, std::uint64_t& bytes, const std::string& help) {
  app.add_option_function<std::string>(
         "--memory-limit", [&bytes](const std::string& s) {
           try {
             bytes = parse_byte_size(s);
           } catch (const UsageError& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         help)
      ->type_name("SIZE");
}

std::uint64_t parse_byte_size(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = text.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KB" || unit == "KiB") scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MiB") scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GB" || unit == "GiB") scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "TB" || unit == "TiB") scale = 1024.0 * 1024 * 1024 * 1024;
  if (used == 0 || scale == 0 || !(value > 0) || value * scale > 1e18)
    throw UsageError("--memory-limit " + text + ": expected a positive size such as 2G, 512M or 1000000");
  return std::uint64_t(value * scale);
}

int worker_threads(const CommonOptions& opts) {
  return opts.threads > 0 ? opts.threads : std::max(1, int(std::thread::hardware_concurrency()));
}

bool show_progress(const CommonOptions& opts) {
  return !opts.quiet && (opts.progress || isatty(STDERR_FILENO));
}

namespace {
// The two-pass read under --memory-limit (io/read_points.h), with its progress lines; read(options)
// reads. The raw input is never held: x slabs in the work directory, each about a sixteenth of
// the limit while it is sorted.
template <class Read>
auto read_twice(const std::string& path, const CommonOptions& common, Read&& read) {
  ExternalReadOptions options;
  options.dir = common.work_dir;
  options.slab_points = std::max<std::uint64_t>(1 << 16, common.memory_limit / 16 / sizeof(InputPoint));
  options.buffer_bytes = std::min<std::uint64_t>(64 << 20, common.memory_limit / 16);
  const auto begin = std::chrono::steady_clock::now();
  auto last = begin;
  if (show_progress(common))
    options.progress = [&](int pass, std::uint64_t done) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(1)) return;
      last = now;
      const double s = std::chrono::duration<double>(now - begin).count();
      std::fprintf(stderr, "ishape: reading, pass %d of 2: %llu points, %.0f MB in use, %.0f s\n", pass,
                   static_cast<unsigned long long>(done), double(current_rss_bytes()) / 1e6, s);
    };
  return with_file(path, [&] { return read(options); });
}

// The two-pass read needs a file it can read twice (not a pipe).
bool can_read_twice(const std::string& path, const CommonOptions& common) {
  std::error_code ec;
  return common.memory_limit > 0 && std::filesystem::is_regular_file(path, ec);
}
}  // namespace

PointSet load_points(const std::string& path, StageTimer& timer, const CommonOptions& common) {
  timer.start("read");
  const bool twice = can_read_twice(path, common);
  std::error_code ec;
  if (common.memory_limit > 0 && !twice && !common.quiet && std::filesystem::exists(path, ec))
    std::fprintf(stderr, "ishape: %s is not a regular file: read in one pass, in memory (--memory-limit "
                 "reads a file twice)\n", path.c_str());
  PointSet set = twice ? read_twice(path, common, [&](const ExternalReadOptions& o) { return read_points_external(path, o); })
                       : with_file(path, [&] { return read_points(path); });
  timer.stop();
  return set;
}

std::optional<PointFile> load_point_file(const std::string& path, StageTimer& timer, const CommonOptions& common) {
  if (!can_read_twice(path, common)) return std::nullopt;
  timer.start("read");
  PointFile file = read_twice(path, common, [&](const ExternalReadOptions& o) { return read_points_to_file(path, o); });
  timer.stop();
  return file;
}

void warn_if_over_memory_limit(const CommonOptions& common) {
  const double peak = double(peak_rss_bytes()), limit = double(common.memory_limit);
  if (common.memory_limit == 0 || common.quiet || peak <= limit) return;
  std::fprintf(stderr,
               "ishape: warning: peak memory %.0f MB went above --memory-limit %.0f MB (the whole-input "
               "arrays are not bounded by it; docs/tiles.md)\n",
               peak / 1048576.0, limit / 1048576.0);
}

nlohmann::json base_report(const std::string& command, const std::string& input,
                           const std::string& output, const PointSet& points,
                           const StageTimer& timer) {
  return base_report(command, input, output, counts_of(points), timer);
}

nlohmann::json base_report(const std::string& command, const std::string& input,
                           const std::string& output, const PointCounts& points,
                           const StageTimer& timer) {
  nlohmann::json r;
  r["command"] = command;
  r["input"] = input;
  r["output"] = output;
  r["dimension"] = points.dim;
  r["input_points"] = points.input_count;
  r["duplicates_merged"] = points.duplicates_merged;
  r["points"] = points.points;
  r["seconds"] = seconds_json(timer);
  r["peak_bytes"] = peak_rss_bytes();
  return r;
}

nlohmann::json seconds_json(const StageTimer& timer) {
  nlohmann::json seconds = nlohmann::json::object();
  for (const auto& [stage, s] : timer.seconds())  // a stage that ran twice: its total
    seconds[stage] = seconds.value(stage, 0.0) + s;
  seconds["total"] = timer.total();
  return seconds;
}

void write_report(const std::string& path, const nlohmann::json& report) {
  AtomicFile f(path);
  f.write(report.dump(2) + "\n");
  f.commit();
}

nlohmann::json point_list_json(const PointSet& points, const std::vector<VertexId>& ids) {
  nlohmann::json list = nlohmann::json::array();
  for (VertexId v : ids) {
    nlohmann::json p{{"id", v},
                     {"input_index", points.first_input_index[v]},
                     {"x", points.points[v].x},
                     {"y", points.points[v].y}};
    if (points.dim == 3) p["z"] = points.points[v].z;
    list.push_back(p);
  }
  return list;
}

}  // namespace ishape::cli
