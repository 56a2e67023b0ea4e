// ishape bc0 IN -o OUT: the Minimum Boundary Complex only (fast visualization).
#include "cli_common.h"
#include "commands.h"
#include "delaunay_run.h"
#include <algorithm>

#include "ishape/delaunay/flat_dt2.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/write_mesh.h"
#include "ishape/label/bc0_3d.h"
#include "ishape/io/write_polygon.h"
#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/reconstruct2d.h"

namespace ishape::cli {

namespace {
struct Bc0Options {
  std::string input, output, bc0 = "local";
  CommonOptions common;
};

int run_bc0_2d(const Bc0Options& o, const PointSet& points, StageTimer& timer) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".obj" && ext != ".svg")
    throw UsageError(o.output + ": unknown output extension '" + ext + "' (2D BC0: .obj .svg)");
  timer.start("delaunay");
  const FlatDt2 dt = with_file(o.input, [&] { return delaunay_2d(xy_of(points)); });
  timer.start("bc0");
  const std::vector<EdgeId> bc0 = bc0_2d(dt, o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local);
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

int run_bc0_3d(const Bc0Options& o, const PointCounts& counts, const PointStream& points, StageTimer& timer) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".ply" && ext != ".off" && ext != ".obj")
    throw UsageError(o.output + ": unknown output extension '" + ext + "' (3D BC0: .ply .off .obj)");
  const Bc0Kind kind = o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local;
  // Tiled: classified tile by tile, never stitched (delaunay_run).
  DelaunayRun run = delaunay_run(points, o.common, kind, o.input, timer, false);
  const FlatDt3& dt = run.dt;
  Bc0Result3d r;
  std::size_t spanning = 0;
  // Faces as vertex triples, in ascending order, each with its deflated flag.
  MeshOutput mesh;
  if (run.classes) {  // from the tiles: already in triple order
    mesh.faces = std::move(run.bc0_triples);
    r.classes = std::move(*run.classes);
    mesh.face_values = std::move(r.classes.triangle_deflated);  // only its counts are reported
    spanning = run.spanning;
  } else {
    r = bc0_3d(dt, kind, timer);
    spanning = r.spanning.size();
    run.cells = dt.num_cells(), run.triangles = dt.num_triangles(), run.edges = dt.num_edges();
    std::vector<std::size_t> order(r.triangles.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return dt.tri_v[r.triangles[a]] < dt.tri_v[r.triangles[b]];
    });
    for (std::size_t k : order)
      mesh.faces.push_back(dt.tri_v[r.triangles[k]]), mesh.face_values.push_back(r.classes.triangle_deflated[k]);
  }
  const std::size_t bc0_count = mesh.faces.size();

  timer.start("write");
  mesh.face_property = "deflated";
  mesh.vertex_property = "umbrellas";
  mesh.vertex_values = std::move(r.classes.umbrellas);
  write_mesh(o.output, points, mesh);
  timer.stop();

  if (!o.common.report_path.empty()) {
    nlohmann::json rep = base_report("bc0", o.input, o.output, counts, timer);
    rep["bc0_definition"] = o.bc0;
    rep["delaunay_cells"] = run.cells;
    rep["delaunay_triangles"] = run.triangles;
    rep["delaunay_edges"] = run.edges;
    rep["spanning_triangles"] = spanning;
    if (!run.tiling.is_null()) rep["tiling"] = run.tiling;
    rep["bc0_triangles"] = bc0_count;
    rep["outside_cells"] = r.classes.outside_cells;
    rep["deflated_triangles"] = r.classes.deflated_triangles;
    rep["deflated_edges"] = r.classes.deflated_edges;
    rep["deflated_vertices"] = r.classes.deflated_vertices;
    rep["deflated_components"] = r.classes.deflated_components;
    rep["closed_components"] = r.classes.closed_components;
    write_report(o.common.report_path, rep);
  }
  if (!o.common.quiet)
    std::fprintf(stderr,
                 "ishape: %s: %zu points -> BC0 of %zu triangles (%zu deflated vertices, %zu OC, "
                 "%zu CC), %.3f s -> %s\n",
                 o.input.c_str(), counts.points, bc0_count,
                 r.classes.deflated_vertices, r.classes.deflated_components,
                 r.classes.closed_components, timer.total(), o.output.c_str());
  warn_if_over_memory_limit(o.common);
  return kOk;
}

int run_bc0(const Bc0Options& o) {
  const ThreadLimit threads(o.common.threads);
  StageTimer timer(show_progress(o.common));
  auto only_3d_tiles = [&](int dim) {
    if (dim == 2 && o.common.tile_size > 0) throw UsageError(o.input + ": --tile-size tiles 3D input only (this is 2D)");
  };
  // Under --memory-limit the points stay on disk, and a tiled run only passes over them
  // (docs/tiles.md); a 2D set is read back into memory.
  if (const std::optional<PointFile> file = load_point_file(o.input, timer, o.common)) {
    only_3d_tiles(file->dim);
    if (file->dim == 3) return run_bc0_3d(o, file->counts(), file->stream(), timer);
    PointSet points;
    points.dim = 2;
    points.points = file->load();
    points.input_count = file->input_count, points.duplicates_merged = file->duplicates_merged;
    return run_bc0_2d(o, points, timer);
  }
  PointSet points = load_points(o.input, timer, o.common);
  // Nothing here reports input positions (reconstruct's point lists do): 8 bytes a point freed.
  std::vector<std::uint64_t>().swap(points.first_input_index);
  only_3d_tiles(points.dim);
  return points.dim == 2 ? run_bc0_2d(o, points, timer)
                         : run_bc0_3d(o, counts_of(points), stream_of(points.points), timer);
}
}  // namespace

Subcommand add_bc0(CLI::App& app) {
  auto o = std::make_shared<Bc0Options>();
  CLI::App* sub = app.add_subcommand(
      "bc0",
      "the Minimum Boundary Complex only. 2D: .obj (vertices + 'l' edges) or .svg; 3D: .ply "
      "(binary, per-face 'deflated', per-vertex 'umbrellas'), .off, .obj");
  sub->add_option("input", o->input, "points: .xy .xyz .pts .txt .las .ply .off .obj")->required();
  sub->add_option("-o,--output", o->output, "result file (2D: .obj .svg; 3D: .ply .off .obj)")->required();
  sub->add_option("--bc0", o->bc0, "BC0 definition: local (default) or greedy (Algorithm 1)")
      ->check(CLI::IsMember({"local", "greedy"}));
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_bc0(*o); }};
}

}  // namespace ishape::cli
