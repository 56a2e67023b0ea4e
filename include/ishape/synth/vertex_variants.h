// include/ishape/synth/vertex_variants.h
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::synth {

// A random share of the points (round(fraction · n) of them, at least 4), in their given order.
// Deterministic in `seed`. The quality bars' sparse inputs: 10% and 2% of a model's vertices.
std::vector<Point3> random_subset(std::span<const Point3> points, double fraction,
                                  std::uint64_t seed);

// Every point moved by a Gaussian of sigma `noise` times the points' bounding-box diagonal.
std::vector<Point3> add_noise(std::span<const Point3> points, double noise, std::uint64_t seed);

// The quality bars' inputs from a model's vertices, as `ishape sample --vertices` makes them: a
// random share `keep` (seed), then noise (seed + 1).
std::vector<Point3> vertex_variant(std::span<const Point3> vertices, double keep, double noise,
                                   std::uint64_t seed);

}  // namespace ishape::synth
