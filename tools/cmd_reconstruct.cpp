// ishape reconstruct IN -o OUT: the closed boundary through the points.

#include "cli_common.h"
#include "commands.h"
#include "delaunay_run.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_mesh.h"
#include "ishape/io/write_mesh.h"
#include "ishape/io/write_polygon.h"
#include "ishape/mesh/mesh_topology.h"
#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/reconstruct2d.h"
#include "ishape/recon3d/reconstruct3d.h"

namespace ishape::cli {

namespace {
struct ReconstructOptions {
  std::string input, output, bc0 = "local", holes = "cut", conforming = "auto", stop_after = "fairing";
  std::string fairing = "strong";
  bool keep_pieces = false;
  bool show_bc0 = false;
  CommonOptions common;
};

int run_reconstruct_3d(const ReconstructOptions& o, const PointSet& points, StageTimer& timer) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".ply" && ext != ".off" && ext != ".obj")
    throw UsageError(o.output + ": unknown output extension '" + ext +
                     "' (3D results: .ply .off .obj)");
  Reconstruct3dOptions options;
  options.bc0 = o.bc0 == "greedy" ? Bc0Kind::greedy : Bc0Kind::local;
  const DelaunayRun run = delaunay_run(points, o.common, options.bc0, o.input, timer);
  const FlatDt3& dt = run.dt;
  if (run.bc0) options.given_bc0 = &*run.bc0;
  options.holes = o.holes == "none"     ? HoleCover::none
                  : o.holes == "thesis" ? HoleCover::thesis
                                        : HoleCover::min_cut;
  options.conforming = o.conforming == "on"    ? Conforming::on
                       : o.conforming == "off" ? Conforming::off
                                               : Conforming::with_thesis_cover;
  options.stop_after = *stage_3d_from_name(o.stop_after);
  options.connect = !o.keep_pieces;
  options.fairing = o.fairing == "off"      ? Fairing::off
                    : o.fairing == "thesis" ? Fairing::thesis
                                            : Fairing::strong;
  const Reconstruction3d r = reconstruct_3d(dt, options, timer);

  timer.start("write");
  MeshOutput mesh;
  mesh.faces = r.faces;
  write_mesh(o.output, points, mesh);
  timer.stop();

  // Topology of the result by the independent mesh checker (never the labels' own bookkeeping).
  MeshData as_mesh;
  as_mesh.vertices = points.points;
  as_mesh.triangles = r.faces;
  const MeshTopology topo = mesh_topology(as_mesh);
  if (!o.common.report_path.empty()) {
    nlohmann::json rep = base_report("reconstruct", o.input, o.output, points, timer);
    rep["bc0_definition"] = o.bc0;
    rep["hole_cover"] = o.holes;
    rep["stop_after"] = o.stop_after;
    rep["delaunay_cells"] = dt.num_cells();
    if (!run.tiling.is_null()) rep["tiling"] = run.tiling;
    rep["delaunay_triangles"] = dt.num_triangles();
    rep["bc0_triangles"] = r.bc0.size();
    rep["conforming"] = {{"ran", r.conformed},
                         {"non_conforming_found", r.conforming.found()},
                         {"isolated_deflated_vertices", r.conforming.isolated_vertices},
                         {"pinched_edges", r.conforming.pinched_edges},
                         {"vertices_without_one_umbrella", r.conforming.no_umbrella_vertices},
                         {"entities_repaired", r.conforming.repaired},
                         {"entities_left", r.conforming.left},
                         {"passes", r.conforming.passes},
                         {"cells_filled_by_neighbourhood_hull", r.conforming.hull_cells},
                         {"cells_filled_by_smallest_sum", r.conforming.addable_cells},
                         {"cells_filled_whole_star", r.conforming.star_cells}};
    nlohmann::json rounds = nlohmann::json::array();
    for (const HoleCoverRound& h : r.cover.rounds)
      rounds.push_back({{"oriented", h.oriented},
                        {"deflated_walls", h.deflated},
                        {"seeded", h.seeded},
                        {"sides_by_orientation", h.sides_by_orientation},
                        {"caps", h.caps},
                        {"cells_cut_off", h.cells_cut_off},
                        {"cover_triangles", h.cover},
                        {"cut_weight", h.flow}});
    rep["hole_cover_rounds"] = rounds;
    rep["hole_cover_triangles"] = r.cover.added.size();
    rep["holes_covered"] = r.cover.holes;
    if (options.holes == HoleCover::thesis)
      rep["thesis_hole_cover"] = {{"rounds", r.thesis_cover.rounds},
                                  {"boundaries", r.thesis_cover.boundaries},
                                  {"potential_holes", r.thesis_cover.potential},
                                  {"separating_by_strip_test", r.thesis_cover.closed_by_strip_test},
                                  {"holes_found", r.thesis_cover.holes},
                                  {"holes_covered", r.thesis_cover.covered},
                                  {"holes_twisted", r.thesis_cover.twisted},
                                  {"triangles", r.thesis_cover.added.size()}};
    rep["stage_order"] = r.inflating_first ? "inflating, then star repair" : "star repair, then inflating";
    rep["star_repair"] = {{"non_manifold_vertices", r.repair.non_manifold_before},
                          {"group_flips", r.repair.group_flips},
                          {"cells_to_outside", r.repair.cells_to_outside},
                          {"cells_to_inside", r.repair.cells_to_inside},
                          {"vertices_deferred", r.repair.vertices_deferred},
                          {"vertices_given_up", r.repair.vertices_given_up}};
    rep["non_manifold_vertices_before_inflating"] = r.inflation.non_manifold_before;
    rep["inflating_moves"] = r.inflation.moves;
    rep["non_manifold_vertices_after_inflating"] = r.inflation.non_manifold_after;
    rep["interior_components"] = r.sculpture.interior_components;
    rep["bubbles"] = r.sculpture.bubbles;
    rep["bubble_cells"] = r.sculpture.bubble_cells;
    rep["sculpted_to_outside"] = r.sculpture.moved_outside;
    rep["sculpted_to_inside"] = r.sculpture.moved_inside;
    rep["membranes_removed"] = r.sculpture.membranes_outside;
    rep["membranes_kept"] = r.sculpture.membranes_inside;
    rep["membranes_without_legal_choice"] = r.sculpture.membranes_no_legal_choice;
    rep["repair_after_sculpturing_flips"] = r.repair_after_sculpturing.group_flips;
    auto joined = [](const Connection3d& c) {
      return nlohmann::json{{"pieces_before", c.pieces_before}, {"pieces_after", c.pieces_after},
                            {"bridges", c.bridges}, {"bridge_cells", c.bridge_cells},
                            {"refused", c.refused}};
    };
    rep["inside_pieces"] = joined(r.inside_pieces);
    rep["inside_pieces"]["dropped"] = r.inside_pieces.dropped;  // no bridge joined them
    rep["inside_pieces"]["dropped_cells"] = r.inside_pieces.dropped_cells;
    rep["cavities"] = joined(r.cavities);
    rep["cavities"]["filled"] = r.cavities.filled;  // no bridge joined them
    rep["cavities"]["filled_cells"] = r.cavities.filled_cells;
    rep["cells_moved_to_expose_points"] = r.exposed;
    rep["tent_vertices_reseated"] = r.reseated;
    rep["fairing"] = o.fairing;
    if (o.fairing != "off")
      rep["fairing_flips"] = r.fairing.flips, rep["mean_curvature_before_fairing"] = r.fairing.mean_curvature_before,
      rep["mean_curvature_after_fairing"] = r.fairing.mean_curvature_after;
    rep["final_repair_flips"] = r.final_repair.group_flips;
    rep["faces"] = r.faces.size();
    rep["non_manifold_vertices"] = r.non_manifold_vertices;
    rep["uninterpolated_count"] = r.off_surface.size();
    rep["dominantly_interior_count"] = r.dominantly_interior;
    rep["uninterpolated"] = point_list_json(points, r.off_surface);
    rep["mean_curvature_sum"] = r.mean_curvature;
    rep["closed"] = topo.closed;
    rep["manifold"] = topo.manifold;
    rep["components"] = topo.components;
    rep["genus"] = topo.genus ? nlohmann::json(*topo.genus) : nlohmann::json(nullptr);
    write_report(o.common.report_path, rep);
  }
  if (!o.common.quiet)
    std::fprintf(stderr,
                 "ishape: %s: %zu points -> %zu faces, %zu component(s), genus %s, %s, %zu "
                 "uninterpolated, %.3f s -> %s\n",
                 o.input.c_str(), points.points.size(), r.faces.size(), topo.components,
                 topo.genus ? std::to_string(*topo.genus).c_str() : "-",
                 topo.closed && topo.manifold ? "closed manifold" : "NOT a closed manifold",
                 r.off_surface.size(), timer.total(), o.output.c_str());
  warn_if_over_memory_limit(o.common);
  return kOk;
}

int run_reconstruct(const ReconstructOptions& o) {
  const ThreadLimit threads(o.common.threads);
  StageTimer timer(show_progress(o.common));
  const PointSet points = load_points(o.input, timer, o.common);
  if (points.dim == 2 && o.common.tile_size > 0)
    throw UsageError(o.input + ": --tile-size tiles 3D input only (this is 2D)");
  if (points.dim == 3) return run_reconstruct_3d(o, points, timer);
  const std::string ext = lower_extension(o.output);
  if (ext != ".obj" && ext != ".xy" && ext != ".svg")
    throw UsageError(o.output + ": unknown output extension '" + ext +
                     "' (2D results: .obj .xy .svg)");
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
    rep["dominantly_interior_count"] = r.dominantly_interior.size();
    rep["dominantly_interior"] = point_list_json(points, r.dominantly_interior);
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
      "the intrinsic shape: a closed boundary through the points. 2D: one polygon, .obj "
      "(vertices + one closed 'l' polyline), .xy (points in boundary order), .svg (drawing). "
      "3D: a closed, oriented triangle mesh, .ply (binary), .off, .obj");
  sub->add_option("input", o->input, "points: .xy .xyz .pts .txt .las .ply .off .obj")->required();
  sub->add_option("-o,--output", o->output, "result file (2D: .obj .xy .svg; 3D: .ply .off .obj)")
      ->required();
  sub->add_option("--bc0", o->bc0, "BC0 definition: local (default) or greedy (Algorithm 1/2)")
      ->check(CLI::IsMember({"local", "greedy"}));
  sub->add_flag("--show-bc0", o->show_bc0, "2D SVG output: draw the Minimum Boundary Complex too");
  sub->add_option("--conforming", o->conforming,
                  "3D: repair non-conforming entities of BC0 before the hull-hole cover "
                  "(Algorithm 12): auto (default: with --holes thesis only), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_option("--holes", o->holes,
                  "3D hull-hole cover: cut (default, minimum cut), thesis (the thesis' OCB "
                  "detection and disk cover, for comparison) or none")
      ->check(CLI::IsMember({"cut", "thesis", "none"}));
  sub->add_option("--stop-after", o->stop_after,
                  "3D: write the surface after this stage: bc0, conforming, holes, segmentation, "
                  "inflating, sculpturing, connecting, fairing (default: all stages)")
      ->check(CLI::IsMember({"bc0", "conforming", "holes", "segmentation", "inflating", "sculpturing",
                             "connecting", "fairing"}));
  sub->add_option("--fairing", o->fairing,
                  "3D: mesh fairing by edge flips inside Delaunay tetrahedra (Algorithm 10): strong "
                  "(default: a flip must at least halve the mean curvature of its six edges), thesis "
                  "(any flip that lowers it: smoother, but fewer of the sampled surface's own "
                  "triangles) or off")
      ->check(CLI::IsMember({"strong", "thesis", "off"}));
  sub->add_flag("--keep-pieces", o->keep_pieces,
                "3D: do not join separate pieces of the surface into one (for scenes of several "
                "objects)");
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_reconstruct(*o); }};
}

}  // namespace ishape::cli
