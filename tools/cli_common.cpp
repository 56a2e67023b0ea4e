#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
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
                 "with a certified halo and stitch BC0 exactly (same result); 0 (default): one tile")
      ->check(CLI::NonNegativeNumber);
}

int worker_threads(const CommonOptions& opts) {
  return opts.threads > 0 ? opts.threads : std::max(1, int(std::thread::hardware_concurrency()));
}

bool show_progress(const CommonOptions& opts) {
  return !opts.quiet && (opts.progress || isatty(STDERR_FILENO));
}

PointSet load_points(const std::string& path, StageTimer& timer) {
  timer.start("read");
  PointSet set = with_file(path, [&] { return read_points(path); });
  timer.stop();
  return set;
}

nlohmann::json base_report(const std::string& command, const std::string& input,
                           const std::string& output, const PointSet& points,
                           const StageTimer& timer) {
  nlohmann::json r;
  r["command"] = command;
  r["input"] = input;
  r["output"] = output;
  r["dimension"] = points.dim;
  r["input_points"] = points.input_count;
  r["duplicates_merged"] = points.duplicates_merged;
  r["points"] = points.points.size();
  r["seconds"] = seconds_json(timer);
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
