// include/ishape/synth/curves2d.h
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::synth {

// Samplings of closed curves whose true polygon is known: the points come out in boundary order,
// so consecutive points (and the last with the first) are the true edges. Used by the tests, the
// benchmarks and the demo input.

// A closed curve given as a fine polyline; corner vertices are always sampled.
struct Curve {
  std::vector<Point2> polyline;  // closed: the last vertex joins the first
  std::vector<bool> corner;      // per polyline vertex
};

Curve circle(double radius);
Curve ellipse(double a, double b);
// A star with `tips` tips whose angle at each tip is `tip_angle_deg`; outer radius 1.
Curve star(int tips, double tip_angle_deg);
// A U-shaped outline: two arms of width `arm` with a slot of width `gap` between them.
Curve u_shape(double arm, double gap, double height);
// A smooth random blob r(θ) = 1 + Σ_k a_k cos(kθ + φ_k), k = 2..`harmonics`, from `seed`.
Curve blob(std::uint64_t seed, int harmonics, double amplitude);

// Spacing along the curve as a function of normalized arc length t in [0, 1).
using Spacing = std::function<double(double t)>;

// Points along the curve at the given spacing, corners included, each side between corners
// divided evenly in the measure ds / spacing(s). `offset` in [0, 1) shifts where a corner-free
// curve starts.
std::vector<Point2> sample(const Curve& curve, const Spacing& spacing, double offset = 0);

// Rotates by `angle` radians about the origin and translates.
std::vector<Point2> transformed(std::vector<Point2> points, double angle, Point2 shift);

// Length and bounding-box extent (max of width and height) of a curve.
double curve_length(const Curve& curve);
double curve_extent(const Curve& curve);

// The ground-truth families of the 2D tests and benchmarks.
// The first five are the test families; the "very_" ones push each difficulty further (sparser,
// more non-uniform, sharper, closer) to show where methods break (benchmarks only).
enum class Family {
  dense, sparse, non_uniform, sharp, close_parallel,
  very_sparse, very_non_uniform, very_sharp, very_close
};
const char* family_name(Family f);

struct GroundTruth {
  std::string name;
  std::vector<Point2> points;  // in true boundary order
};

// `count` instances of a family, varied in shape, rotation and sampling phase; deterministic in
// `seed`.
std::vector<GroundTruth> ground_truth_family(Family f, int count, std::uint64_t seed);

// A deterministic uniform double in [0, 1) (splitmix64), identical on every platform.
double uniform01(std::uint64_t& state);

// Fisher–Yates shuffle driven by uniform01 from `seed`: the same seed, the same order.
template <class T>
void shuffle(std::vector<T>& items, std::uint64_t seed) {
  for (std::size_t i = items.size(); i > 1; --i)
    std::swap(items[i - 1], items[std::size_t(uniform01(seed) * double(i))]);
}

}  // namespace ishape::synth
