// ishape bc0 IN -o OUT: the Minimum Boundary Complex only (fast visualization).
#include "cli_common.h"
#include "commands.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/io/write_polygon.h"
#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/reconstruct2d.h"

namespace ishape::cli {

namespace {
struct Bc0Options {
  std::string input, output, bc0 = "local";
  CommonOptions common;
};

int run_bc0(const Bc0Options& o) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".obj" && ext != ".svg")
    throw UsageError(o.output + ": unknown output extension '" + ext + "' (2D BC0: .obj .svg)");
  const ThreadLimit threads(o.common.threads);
  StageTimer timer(show_progress(o.common));
  const PointSet points = load_points(o.input, timer);
  if (points.dim != 2)
    throw InputError(o.input + ": 3D point set; this version computes 2D BC0 only");
  timer.start("delaunay");
  const FlatDt2 dt = with_file(o.input, [&] { return delaunay_2d(xy_of(points)); });
  timer.start("bc0");
  const std::vector<EdgeId> bc0 =
      bc0_2d(dt, o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local);
  timer.start("write");
  std::vector<std::array<VertexId, 2>> edges = vertex_pairs(dt, bc0);
  if (ext == ".obj") {
    write_edges_obj(o.output, points, edges);
  } else {
    SvgLayers layers;
    layers.edges = std::move(edges);
    layers.title = "ishape bc0 " + o.input;
    write_svg(o.output, points, layers);
  }
  timer.stop();
  if (!o.common.report_path.empty()) {
    nlohmann::json rep = base_report("bc0", o.input, o.output, points, timer);
    rep["bc0_definition"] = o.bc0;
    rep["delaunay_triangles"] = dt.num_triangles();
    rep["delaunay_edges"] = dt.num_edges();
    rep["bc0_edges"] = bc0.size();
    write_report(o.common.report_path, rep);
  }
  if (!o.common.quiet)
    std::fprintf(stderr, "ishape: %s: %zu points -> BC0 of %zu edges, %.3f s -> %s\n",
                 o.input.c_str(), points.points.size(), bc0.size(), timer.total(),
                 o.output.c_str());
  return kOk;
}
}  // namespace

Subcommand add_bc0(CLI::App& app) {
  auto o = std::make_shared<Bc0Options>();
  CLI::App* sub = app.add_subcommand(
      "bc0", "the Minimum Boundary Complex only (2D): .obj (vertices + 'l' edges) or .svg");
  sub->add_option("input", o->input, "points: .xy .xyz .pts .txt .ply .off")->required();
  sub->add_option("-o,--output", o->output, "result file (.obj .svg)")->required();
  sub->add_option("--bc0", o->bc0, "BC0 definition: local (default) or greedy (Algorithm 1)")
      ->check(CLI::IsMember({"local", "greedy"}));
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_bc0(*o); }};
}

}  // namespace ishape::cli
