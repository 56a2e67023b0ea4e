// ishape inspect MESH [--points P] [--gt GT]: a JSON report on any triangle mesh.
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#include "ishape/io/read_mesh.h"
#include "ishape/io/read_points.h"
#include "ishape/mesh/mesh_geometry.h"
#include "ishape/mesh/mesh_topology.h"

namespace ishape::cli {

namespace {
struct InspectOptions {
  std::string mesh, points, gt;
  std::size_t samples = 100000;
  CommonOptions common;
};

int run_inspect(const InspectOptions& o) {
  const ThreadLimit threads(o.common.threads);
  StageTimer timer(show_progress(o.common));
  timer.start("read");
  const MeshData mesh = with_file(o.mesh, [&] { return read_mesh_file(o.mesh, true); });
  timer.start("topology");
  const MeshTopology t = mesh_topology(mesh);
  nlohmann::json r;
  r["mesh"] = o.mesh;
  r["vertices"] = mesh.vertices.size();
  r["vertices_used"] = t.vertices_used;
  r["faces"] = t.faces;
  r["polygons_split"] = mesh.polygons_split;
  r["degenerate_faces"] = t.degenerate_faces;
  r["duplicate_faces"] = t.duplicate_faces;
  r["edges"] = t.edges;
  r["boundary_edges"] = t.boundary_edges;
  r["non_manifold_edges"] = t.non_manifold_edges;
  r["non_manifold_vertices"] = t.non_manifold_vertices;
  r["components"] = t.components;
  r["euler_characteristic"] = t.euler_characteristic;
  r["closed"] = t.closed;
  r["manifold"] = t.manifold;
  r["consistently_oriented"] = t.consistently_oriented;
  r["genus"] = t.genus ? nlohmann::json(*t.genus) : nlohmann::json(nullptr);
  timer.start("self-intersections");
  r["self_intersecting_pairs"] = self_intersecting_pairs(mesh);
  if (!o.points.empty()) {
    timer.start("points");
    const PointSet p = with_file(o.points, [&] { return read_points(o.points); });
    const auto missing = uninterpolated_points(mesh, p.points);
    r["points"] = p.points.size();
    r["uninterpolated_points"] = missing.size();
  }
  if (!o.gt.empty()) {
    timer.start("ground truth");
    const MeshData gt = with_file(o.gt, [&] { return read_mesh_file(o.gt, true); });
    const GroundTruthComparison c = compare_with_ground_truth(mesh, gt, o.samples);
    r["ground_truth"] = o.gt;
    r["hausdorff_relative"] = c.hausdorff_relative;
    r["mesh_to_truth_relative"] = c.to_truth_relative;
    r["mesh_to_truth_farthest_at"] = {c.to_truth_at.x, c.to_truth_at.y, c.to_truth_at.z};
    r["truth_to_mesh_relative"] = c.from_truth_relative;
    r["truth_to_mesh_farthest_at"] = {c.from_truth_at.x, c.from_truth_at.y, c.from_truth_at.z};
    r["ground_truth_recall"] = c.recall;
    r["ground_truth_precision"] = c.precision;
  }
  timer.stop();
  r["seconds"] = seconds_json(timer);
  if (!o.common.report_path.empty()) write_report(o.common.report_path, r);
  if (!o.common.quiet) std::printf("%s\n", r.dump(2).c_str());
  return kOk;
}
}  // namespace

Subcommand add_inspect(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* sub = app.add_subcommand(
      "inspect",
      "a JSON report on a triangle mesh (.ply .off .obj): closed? manifold? oriented? genus, "
      "components, self-intersections; with --points the points it misses; with --gt the "
      "distance to and overlap with a ground truth");
  sub->add_option("mesh", o->mesh, "mesh: .ply .off .obj")->required();
  sub->add_option("--points", o->points, "the input points: report those not used as vertices");
  sub->add_option("--gt", o->gt, "ground-truth mesh: Hausdorff distance, recall, precision");
  sub->add_option("--samples", o->samples, "surface samples per mesh for the Hausdorff distance")
      ->check(CLI::Range(std::size_t(0), std::size_t(100000000)));
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_inspect(*o); }};
}

}  // namespace ishape::cli
