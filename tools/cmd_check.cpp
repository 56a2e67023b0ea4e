// ishape check IN [--tile-sizes 0,A,B] [--threads 1,2] [--shuffle K]: runs the pipeline in several configurations, each
// in a fresh process of its own, and compares the order-independent hashes of BC0 and of the
// result. People run it on their own data before they trust a configuration; any difference is a
// bug in ishape, reported with a non-zero exit.
#include <sys/wait.h>
#include <unistd.h>

#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "delaunay_run.h"
#include "ishape/core/canonical_hash.h"
#include "ishape/core/process_info.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/label/classify_bc0.h"
#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/reconstruct2d.h"
#include "ishape/recon3d/reconstruct3d.h"
#include "ishape/synth/curves2d.h"

namespace ishape::cli {

namespace {
struct CheckOptions {
  std::string input, bc0 = "local";
  std::vector<int> threads{1, 2};
  std::vector<double> tile_sizes{0};
  int shuffles = 1;
  std::string run_one;  // internal: "THREADS:ORDER:TILE_SIZE", one configuration in this process
  CommonOptions common;
};

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

// One configuration: `order` 0 keeps the points as read, k > 0 shuffles them (seed k) before
// they are put in canonical order; `tile_size` 0 is one tile. Prints one JSON line.
int run_one(const CheckOptions& o, int threads, int order, double tile_size) {
  const ThreadLimit limit(threads);
  StageTimer timer;
  const auto begin = std::chrono::steady_clock::now();
  PointSet points = load_points(o.input, timer, o.common);
  if (order > 0) {
    std::vector<Point3> p = points.points;
    synth::shuffle(p, std::uint64_t(order));
    points = canonicalize(std::move(p), points.dim);
  }
  const Bc0Kind kind = o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local;
  SimplexSetHash bc0, surface;
  std::size_t bc0_count = 0, surface_count = 0;
  const auto& P = points.points;
  if (points.dim == 3) {
    CommonOptions common;
    common.threads = threads;
    common.tile_size = tile_size;
    common.quiet = true;
    common.memory_limit = o.common.memory_limit;  // the tile store and its read-backs, as a user's run
    // Tiled: BC0 classified tile by tile as ishape bc0 does it, and stitched for the surface.
    const DelaunayRun run = delaunay_run(points, common, kind, o.input, timer, true, true);
    const FlatDt3& dt = run.dt;
    Reconstruct3dOptions options;
    options.bc0 = kind;
    if (run.bc0) options.given_bc0 = &*run.bc0;
    const Reconstruction3d r = reconstruct_3d(dt, options, timer);
    // BC0 with its classification (what ishape bc0 writes): each triangle with its deflated
    // flag, each vertex with its umbrellas.
    std::vector<std::array<VertexId, 3>> triples = run.bc0_triples;
    Bc0Classification classes;
    if (run.classes) {
      classes = *run.classes;
    } else {
      classes = classify_bc0(dt, r.bc0);
      for (TriangleId t : r.bc0) triples.push_back(dt.tri_v[t]);
    }
    for (std::size_t k = 0; k < triples.size(); ++k) {
      const auto& v = triples[k];
      bc0.add_labelled(std::array<Point3, 3>{P[v[0]], P[v[1]], P[v[2]]}, classes.triangle_deflated[k]);
    }
    for (VertexId v = 0; v < classes.umbrellas.size(); ++v)
      bc0.add_labelled(std::array<Point3, 1>{P[v]}, 1000 + classes.umbrellas[v]);
    for (const auto& f : r.faces) surface.add_oriented(std::array<Point3, 3>{P[f[0]], P[f[1]], P[f[2]]});
    bc0_count = r.bc0.size(), surface_count = r.faces.size();
  } else {
    if (tile_size > 0) throw UsageError(o.input + ": --tile-sizes tiles 3D input only (this is 2D)");
    const FlatDt2 dt = with_file(o.input, [&] { return delaunay_2d(xy_of(points)); });
    const Reconstruction2d r = reconstruct_2d(dt, kind, timer);
    for (const auto& e : vertex_pairs(dt, r.bc0)) bc0.add(std::array<Point3, 2>{P[e[0]], P[e[1]]});
    for (std::size_t i = 0; i < r.polygon.size(); ++i)
      surface.add_oriented(
          std::array<Point3, 2>{P[r.polygon[i]], P[r.polygon[(i + 1) % r.polygon.size()]]});
    bc0_count = r.bc0.size(), surface_count = r.polygon.size();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const nlohmann::json line{{"threads", threads},         {"order", order}, {"tile_size", tile_size},
                            {"bc0_hash", hex(bc0.value())}, {"bc0_simplices", bc0_count},
                            {"surface_hash", hex(surface.value())},
                            {"surface_simplices", surface_count},
                            {"seconds", seconds},         {"peak_bytes", peak_rss_bytes()},
                            {"memory_limit_bytes", o.common.memory_limit}};
  std::printf("%s\n", line.dump().c_str());
  return kOk;
}

// A configuration's process failed; it has printed its own one-line error.
struct ConfigurationFailed {
  int code;
};

// Runs this program again for one configuration and returns its JSON line (or throws).
nlohmann::json spawn(const CheckOptions& o, int threads, int order, double tile_size) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("check: cannot create a pipe");
  char tile[64];
  std::snprintf(tile, sizeof tile, "%.17g", tile_size);
  const std::string one = std::to_string(threads) + ":" + std::to_string(order) + ":" + tile;
  std::vector<std::string> args{"ishape", "check", o.input, "--bc0", o.bc0, "--run-one", one, "--quiet"};
  if (o.common.memory_limit > 0) args.insert(args.end(), {"--memory-limit", std::to_string(o.common.memory_limit)});
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("check: cannot start a process");
  if (pid == 0) {
    close(fd[0]);
    dup2(fd[1], STDOUT_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  close(fd[1]);
  const std::string text = read_until_closed(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) != 127) throw ConfigurationFailed{WEXITSTATUS(status)};
    const std::string how = WIFSIGNALED(status)
                                ? " was killed by signal " + std::to_string(WTERMSIG(status)) +
                                      (WTERMSIG(status) == SIGKILL ? " (by the system for lack of memory?)" : "")
                                : " did not run to its end";
    throw std::runtime_error("check: the configuration threads " + std::to_string(threads) + ", order " +
                             std::to_string(order) + ", tile size " + tile + how);
  }
  return nlohmann::json::parse(text);
}

int run_check(const CheckOptions& o) {
  if (!o.run_one.empty()) {
    const auto a = o.run_one.find(':'), b = o.run_one.find(':', a + 1);
    return run_one(o, std::stoi(o.run_one.substr(0, a)), std::stoi(o.run_one.substr(a + 1, b - a - 1)),
                   std::stod(o.run_one.substr(b + 1)));
  }
  // No TBB in this process: every configuration is a fresh process of its own (also for its peak
  // memory), started from here.
  std::vector<nlohmann::json> rows;
  for (double tile_size : o.tile_sizes)
    for (int threads : o.threads)
      for (int order = 0; order <= o.shuffles; ++order) {
        if (!o.common.quiet)
          std::fprintf(stderr, "ishape check: %s, threads %d, %s...\n",
                       tile_size > 0 ? ("tile size " + std::to_string(tile_size)).c_str() : "one tile", threads,
                       order == 0 ? "points as read" : ("shuffle " + std::to_string(order)).c_str());
        try {
          rows.push_back(spawn(o, threads, order, tile_size));
        } catch (const ConfigurationFailed& f) {
          return f.code;  // its one-line error is already on stderr
        }
      }
  bool same = true;
  for (const auto& r : rows)
    same = same && r["bc0_hash"] == rows[0]["bc0_hash"] && r["surface_hash"] == rows[0]["surface_hash"];
  std::printf("%-10s %-8s %-12s %-18s %-18s %10s %12s\n", "tile size", "threads", "order", "BC0 hash",
              "result hash", "seconds", "peak MB");
  for (const auto& r : rows) {
    const int order = r["order"];
    const double tile_size = r["tile_size"];
    char tile[32];
    std::snprintf(tile, sizeof tile, "%g", tile_size);
    std::printf("%-10s %-8d %-12s %-18s %-18s %10.3f %12.1f\n", tile_size > 0 ? tile : "one tile", int(r["threads"]),
                order == 0 ? "as read" : ("shuffle " + std::to_string(order)).c_str(),
                std::string(r["bc0_hash"]).c_str(), std::string(r["surface_hash"]).c_str(),
                double(r["seconds"]), double(r["peak_bytes"]) / 1e6);
  }
  std::printf("%s: %zu configurations, %s\n", o.input.c_str(), rows.size(),
              same ? "all agree" : "RESULTS DIFFER (a bug in ishape: please report it with this input)");
  if (!o.common.report_path.empty()) {
    nlohmann::json rep{{"command", "check"}, {"input", o.input}, {"bc0_definition", o.bc0},
                       {"configurations", rows}, {"agree", same}};
    write_report(o.common.report_path, rep);
  }
  return same ? kOk : kInternal;
}
}  // namespace

Subcommand add_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "runs the reconstruction in several configurations (tile sizes, thread counts, shuffled "
      "input), each in "
      "its own process, and compares the order-independent hashes of BC0 and of the result; exits "
      "with 4 if any differ");
  sub->add_option("input", o->input, "points: .xy .xyz .pts .txt .las .ply .off .obj")->required();
  sub->add_option("--threads", o->threads, "thread counts to run, e.g. 1,2 (default)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  sub->add_option("--tile-sizes", o->tile_sizes,
                  "3D: tile sizes to run (input units), e.g. 0,2.5,1 (0: one tile; default 0)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--shuffle", o->shuffles, "shuffled copies of the input per thread count (default 1)")
      ->check(CLI::Range(0, 100));
  sub->add_option("--bc0", o->bc0, "BC0 definition: local (default) or greedy")
      ->check(CLI::IsMember({"local", "greedy"}));
  sub->add_option("--run-one", o->run_one, "internal: run one configuration THREADS:ORDER:TILE_SIZE")
      ->group("");
  add_memory_limit_option(*sub, o->common.memory_limit,
                          "run every configuration under this limit, as bc0 and reconstruct do: the "
                          "two-pass read, and for tiled ones the tile store with its read-backs (e.g. 512M)");
  // Not the common --threads: here it is a list.
  sub->add_option("--report", o->common.report_path, "write every configuration's figures as JSON");
  sub->add_flag("--quiet,-q", o->common.quiet, "print nothing but the table and errors");
  return {sub, [o] { return run_check(*o); }};
}

}  // namespace ishape::cli
