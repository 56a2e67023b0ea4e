// ishape_gen_curve: point samplings of closed curves with a known true polygon, for demos,
// benchmarks and experiments. Writes the points in a shuffled order (the reconstruction must not
// rely on input order) unless --ordered is given.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ishape/core/atomic_file.h"
#include "ishape/core/errors.h"
#include "ishape/io/write_polygon.h"
#include "ishape/synth/curves2d.h"

int main(int argc, char** argv) {
  using namespace ishape;
  CLI::App app{"ishape_gen_curve: sample a closed curve (points in shuffled order)"};
  std::string shape = "blob", output;
  std::size_t n = 1000;
  double variation = 1, tip = 40;
  std::uint64_t seed = 1;
  bool ordered = false;
  app.add_option("--shape", shape, "blob, circle, ellipse, star, u")
      ->check(CLI::IsMember({"blob", "circle", "ellipse", "star", "u"}));
  app.add_option("-n,--points", n, "approximate number of points")->check(CLI::Range(3, 100000000));
  app.add_option("--variation", variation,
                 "spacing varies smoothly along the curve by this factor (1 = uniform)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--tip-angle", tip, "star: angle at the tips in degrees")->check(CLI::Range(5.0, 170.0));
  app.add_option("--seed", seed, "shape and shuffle seed");
  app.add_flag("--ordered", ordered, "write the points in boundary order (the true polygon)");
  app.add_option("-o,--output", output, "output .xy file")->required();
  CLI11_PARSE(app, argc, argv);

  synth::Curve curve = shape == "circle"    ? synth::circle(1)
                       : shape == "ellipse" ? synth::ellipse(1, 0.2)
                       : shape == "star"    ? synth::star(8, tip)
                       : shape == "u"       ? synth::u_shape(0.3, 0.3, 1.5)
                                            : synth::blob(seed, 7, 0.6);
  // Spacing h0 * variation^((1 + sin)/2); h0 chosen so the count comes out near n.
  const double len = synth::curve_length(curve);
  const double mean_factor = [&] {
    double s = 0;
    for (int i = 0; i < 1000; ++i)
      s += 1 / std::pow(variation, 0.5 * (1 + std::sin(2 * std::numbers::pi * (i + 0.5) / 1000)));
    return s / 1000;
  }();
  const double h0 = len * mean_factor / double(n);
  std::vector<Point2> pts = synth::sample(curve, [&](double t) {
    return h0 * std::pow(variation, 0.5 * (1 + std::sin(2 * std::numbers::pi * t)));
  });
  if (!ordered) {
    synth::shuffle(pts, seed);
  }
  try {
    AtomicFile f(output);
    std::string buf;
    for (const Point2& p : pts) {
      buf += format_double(p.x) + ' ' + format_double(p.y) + '\n';
      if (buf.size() > (1u << 20)) f.write(buf), buf.clear();
    }
    f.write(buf);
    f.commit();
  } catch (const OutputError& e) {
    std::fprintf(stderr, "ishape_gen_curve: error: %s\n", e.what());
    return 3;
  }
  return 0;
}
