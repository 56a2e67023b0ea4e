// ishape sample MESH -n N -o OUT: points on a mesh surface (uniform by area, optionally
// non-uniform and noisy). Large test and benchmark inputs come from here.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cli_common.h"
#include "commands.h"
#include "ishape/io/read_mesh.h"
#include "ishape/io/write_mesh.h"
#include "ishape/synth/curves2d.h"

namespace ishape::cli {

namespace {
struct SampleOptions {
  std::string mesh, output;
  std::size_t count = 100000;
  double nonuniform = 1, noise = 0;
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
  if (m.triangles.empty()) throw InputError(o.mesh + ": mesh has no faces");
  timer.start("sample");
  std::vector<double> cumulative;
  double total = 0;
  Point3 lo = m.vertices[0], hi = m.vertices[0];
  for (const Point3& p : m.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double diag = std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                                (hi.z - lo.z) * (hi.z - lo.z));
  for (const auto& f : m.triangles) {
    const Point3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    total += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    cumulative.push_back(total);
  }
  if (total <= 0) throw InputError(o.mesh + ": mesh has zero area");
  // Density factor in [1/F, 1]: smooth waves across the model (two per bounding-box diagonal along
  // a fixed oblique direction), realised by rejection.
  const double kx = 0.57735026918962584, ky = 0.57735026918962584, kz = 0.57735026918962584;
  auto acceptance = [&](const Point3& p) {
    if (o.nonuniform <= 1) return 1.0;
    const double s = ((p.x - lo.x) * kx + (p.y - lo.y) * ky + (p.z - lo.z) * kz) / diag;
    return std::pow(o.nonuniform, 0.5 * (1 + std::sin(4 * std::numbers::pi * s)) - 1);
  };
  std::uint64_t state = o.seed;
  auto u01 = [&] { return synth::uniform01(state); };
  std::vector<Point3> out;
  out.reserve(o.count);
  while (out.size() < o.count) {
    const double u = u01() * total;
    const std::size_t k = std::min<std::size_t>(
        m.triangles.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const double r1 = std::sqrt(u01()), r2 = u01();
    const auto& f = m.triangles[k];
    const Point3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    Point3 p{wa * a.x + wb * b.x + wc * c.x, wa * a.y + wb * b.y + wc * c.y,
             wa * a.z + wb * b.z + wc * c.z};
    if (u01() >= acceptance(p)) continue;
    if (o.noise > 0) {  // Gaussian by Box-Muller, sigma relative to the diagonal
      const double sigma = o.noise * diag;
      for (double* x : {&p.x, &p.y, &p.z}) {
        const double g = std::sqrt(-2 * std::log(1 - u01())) * std::cos(2 * std::numbers::pi * u01());
        *x += sigma * g;
      }
    }
    out.push_back(p);
  }
  timer.start("write");
  write_points(o.output, out);
  timer.stop();
  if (!o.common.quiet)
    std::fprintf(stderr, "ishape: %s: %zu points sampled (non-uniform %.3g, noise %.3g) -> %s\n",
                 o.mesh.c_str(), out.size(), o.nonuniform, o.noise, o.output.c_str());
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
  add_common_options(*sub, o->common);
  return {sub, [o] { return run_sample(*o); }};
}

}  // namespace ishape::cli
