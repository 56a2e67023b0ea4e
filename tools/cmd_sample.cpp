// ishape sample MESH -n N -o OUT: points on a mesh surface (uniform by area, optionally
// non-uniform and noisy). Large test and benchmark inputs come from here.
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#include "ishape/io/read_mesh.h"
#include "ishape/io/write_mesh.h"
#include "ishape/synth/surface_sample.h"
#include "ishape/synth/vertex_variants.h"

namespace ishape::cli {

namespace {
struct SampleOptions {
  std::string mesh, output;
  std::size_t count = 100000;
  double nonuniform = 1, noise = 0, keep = 1;
  bool vertices = false;
  std::uint64_t seed = 1;
  CommonOptions common;
};

int run_sample(const SampleOptions& o) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".xyz" && ext != ".ply")
    throw UsageError(o.output + ": unknown output extension '" + ext + "' (points: .xyz .ply)");
  StageTimer timer(show_progress(o.common));
  timer.start("read");
  const MeshData m = with_file(o.mesh, [&] { return read_mesh_file(o.mesh, true); });
  timer.start("sample");
  std::vector<Point3> out;
  if (o.vertices) {  // the mesh's own vertices: a random share, then noise
    if (m.vertices.size() < 4) throw InputError(o.mesh + ": fewer than 4 vertices");
    out = synth::vertex_variant(m.vertices, o.keep, o.noise, o.seed);
  } else {
    out = with_file(o.mesh, [&] { return synth::sample_surface(m, o.count, o.nonuniform, o.noise, o.seed); });
  }
  timer.start("write");
  write_points(o.output, out);
  timer.stop();
  if (!o.common.quiet)
    std::fprintf(stderr, "ishape: %s: %zu points %s (non-uniform %.3g, noise %.3g) -> %s\n",
                 o.mesh.c_str(), out.size(), o.vertices ? "from its vertices" : "sampled",
                 o.vertices ? 1.0 : o.nonuniform, o.noise, o.output.c_str());
  return kOk;
}
}  // namespace

Subcommand add_sample(CLI::App& app) {
  auto o = std::make_shared<SampleOptions>();
  CLI::App* sub = app.add_subcommand(
      "sample", "points on a mesh surface: uniform by area, optionally non-uniform and noisy");
  sub->add_option("mesh", o->mesh, "mesh: .ply .off .obj")->required();
  sub->add_option("-n,--points", o->count, "number of points")->check(CLI::Range(std::size_t(1), std::size_t(2000000000)));
  sub->add_option("-o,--output", o->output, "points: .xyz or .ply (binary)")->required();
  sub->add_option("--nonuniform", o->nonuniform,
                  "density varies smoothly across the model by up to this factor (1 = uniform)")
      ->check(CLI::Range(1.0, 1000.0));
  sub->add_option("--noise", o->noise, "Gaussian noise, sigma relative to the bounding-box diagonal")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--seed", o->seed, "random seed (same seed, same points)");
  sub->add_flag("--vertices", o->vertices,
                "take the mesh's vertices instead of sampling its surface (with --keep, --noise)");
  sub->add_option("--keep", o->keep, "with --vertices: keep this share of them, chosen at random")
      ->check(CLI::Range(0.0, 1.0));
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_sample(*o); }};
}

}  // namespace ishape::cli
