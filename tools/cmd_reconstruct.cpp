// ishape reconstruct IN -o OUT: the closed boundary through the points.
#include "cli_common.h"
#include "commands.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/io/write_polygon.h"
#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/reconstruct2d.h"

namespace ishape::cli {

namespace {
struct ReconstructOptions {
  std::string input, output, bc0 = "local";
  bool show_bc0 = false;
  CommonOptions common;
};

int run_reconstruct(const ReconstructOptions& o) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".obj" && ext != ".xy" && ext != ".svg")
    throw UsageError(o.output + ": unknown output extension '" + ext +
                     "' (2D results: .obj .xy .svg)");
  const ThreadLimit threads(o.common.threads);
  StageTimer timer(show_progress(o.common));
  const PointSet points = load_points(o.input, timer);
  if (points.dim != 2)
    throw InputError(o.input + ": 3D point set; this version reconstructs 2D point sets only");
  timer.start("delaunay");
  const FlatDt2 dt = with_file(o.input, [&] { return delaunay_2d(xy_of(points)); });
  const Reconstruction2d r =
      reconstruct_2d(dt, o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local, timer);

  timer.start("write");
  if (ext == ".obj") {
    write_polygon_obj(o.output, points, r.polygon);
  } else if (ext == ".xy") {
    write_polygon_xy(o.output, points, r.polygon);
  } else {
    SvgLayers layers;
    layers.polygon = r.polygon;
    layers.highlighted = r.dominantly_interior;
    if (o.show_bc0) layers.edges = vertex_pairs(dt, r.bc0);
    layers.title = "ishape reconstruct " + o.input;
    write_svg(o.output, points, layers);
  }
  timer.stop();

  if (!o.common.report_path.empty()) {
    nlohmann::json rep = base_report("reconstruct", o.input, o.output, points, timer);
    rep["bc0_definition"] = o.bc0;
    rep["delaunay_triangles"] = dt.num_triangles();
    rep["delaunay_edges"] = dt.num_edges();
    rep["bc0_edges"] = r.bc0.size();
    rep["non_manifold_vertices_before_inflating"] = r.non_manifold_before_inflating;
    rep["inflated_triangles"] = r.inflated;
    rep["pockets_filled_triangles"] = r.pockets_filled;
    rep["sculpted_triangles"] = r.sculpted;
    rep["boundary_vertices"] = r.polygon.size();
    rep["perimeter"] = r.perimeter;
    nlohmann::json interior = nlohmann::json::array();
    for (VertexId v : r.dominantly_interior)
      interior.push_back({{"id", v},
                          {"input_index", points.first_input_index[v]},
                          {"x", points.points[v].x},
                          {"y", points.points[v].y}});
    rep["dominantly_interior_count"] = r.dominantly_interior.size();
    rep["dominantly_interior"] = interior;
    write_report(o.common.report_path, rep);
  }
  if (!o.common.quiet)
    std::fprintf(stderr,
                 "ishape: %s: %zu points (%zu duplicates merged) -> polygon of %zu vertices, "
                 "%zu dominantly interior, %.3f s -> %s\n",
                 o.input.c_str(), points.points.size(), points.duplicates_merged, r.polygon.size(),
                 r.dominantly_interior.size(), timer.total(), o.output.c_str());
  return kOk;
}
}  // namespace

Subcommand add_reconstruct(CLI::App& app) {
  auto o = std::make_shared<ReconstructOptions>();
  CLI::App* sub = app.add_subcommand(
      "reconstruct",
      "the intrinsic shape: one closed polygon through the points (2D). Output by extension: "
      ".obj (vertices + one closed 'l' polyline), .xy (points in boundary order), .svg (drawing)");
  sub->add_option("input", o->input, "points: .xy .xyz .pts .txt .ply .off")->required();
  sub->add_option("-o,--output", o->output, "result file (.obj .xy .svg)")->required();
  sub->add_option("--bc0", o->bc0, "BC0 definition: local (default) or greedy (Algorithm 1)")
      ->check(CLI::IsMember({"local", "greedy"}));
  sub->add_flag("--show-bc0", o->show_bc0, "SVG output: draw the Minimum Boundary Complex too");
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_reconstruct(*o); }};
}

}  // namespace ishape::cli
