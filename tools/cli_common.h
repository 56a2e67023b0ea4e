// Shared pieces of the ishape subcommands: options every command takes, loading the input with
// errors that name the file, reports, exit codes.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <tbb/global_control.h>
#include <string>

#include "ishape/core/canonical_points.h"
#include "ishape/core/errors.h"
#include "ishape/core/file_extension.h"
#include "ishape/core/process_info.h"
#include "ishape/core/stage_timer.h"
#include "ishape/io/read_points.h"

namespace ishape::cli {

// Exit codes (documented in README.md).
enum Exit : int { kOk = 0, kBadInput = 1, kUsage = 2, kOutputFailed = 3, kInternal = 4, kOutOfMemory = 5 };

struct CommonOptions {
  std::string report_path;
  bool quiet = false;
  bool progress = false;  // stage lines on stderr; on by default when stderr is a terminal
  int threads = 0;        // 0: all cores
  double tile_size = -1;  // 3D: side of the tiles' cubes, in input units; 0: one tile (in core); < 0: not given
  // The tile store (tiled runs): files in work_dir (default: a temporary directory), removed at
  // the end unless keep_work_dir; resume reuses a previous run's intact files.
  std::string work_dir;
  bool keep_work_dir = false;
  bool resume = false;
  std::uint64_t memory_limit = 0;  // bytes; 0: no limit
};

// "2G", "512M", "64K" or bytes (binary units: 1G = 2^30 bytes); throws UsageError otherwise.
std::uint64_t parse_byte_size(const std::string& text);

// Limits TBB to `threads` workers while alive (results never depend on it: contract 2).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
    if (threads > 0)
      control_.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  }

 private:
  std::optional<tbb::global_control> control_;
};

// The thread count the options ask for (--threads, or all cores).
int worker_threads(const CommonOptions& opts);

// Whether stage lines go to stderr.
bool show_progress(const CommonOptions& opts);

void add_common_options(CLI::App& app, CommonOptions& opts);
// --memory-limit SIZE (parse_byte_size) into `bytes`.
void add_memory_limit_option(CLI::App& app, std::uint64_t& bytes, const std::string& help);

// Runs f; an InputError it throws is rethrown with `path: ` in front, so every message about the
// input names the file.
template <class F>
auto with_file(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

// Reads and canonicalizes `path`; the timer gets stage "read". With --memory-limit, in two
// streaming passes through slab files in the work directory (read_points_external): the same set.
PointSet load_points(const std::string& path, StageTimer& timer, const CommonOptions& common);
// The same set left on disk (read_points_to_file, in the work directory), for a run that passes
// over it instead of holding it (a tiled bc0); none without --memory-limit or when `path` cannot
// be read twice (then load_points reads it into memory).
std::optional<PointFile> load_point_file(const std::string& path, StageTimer& timer, const CommonOptions& common);

// Under --memory-limit, one warning line when the run's peak resident memory (VmHWM) went above
// the limit: the limit plans the tiles and the store, but the whole-input arrays (the points'
// owners and index, BC0 and its classes for bc0; the points and the whole triangulation for
// reconstruct) are not bounded.
void warn_if_over_memory_limit(const CommonOptions& common);

// Seconds per stage and their total, as a JSON object.
nlohmann::json seconds_json(const StageTimer& timer);

// The report's common part: command, files, input counts and per-stage seconds.
nlohmann::json base_report(const std::string& command, const std::string& input,
                           const std::string& output, const PointSet& points,
                           const StageTimer& timer);
nlohmann::json base_report(const std::string& command, const std::string& input,
                           const std::string& output, const PointCounts& points,
                           const StageTimer& timer);
void write_report(const std::string& path, const nlohmann::json& report);

// Points named in a report: id, input line index and coordinates (z in 3D) of each.
nlohmann::json point_list_json(const PointSet& points, const std::vector<VertexId>& ids);

// Thrown for a problem in the command's arguments that CLI11 cannot see (e.g. an output extension).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ishape::cli
