// include/ishape/synth/surface_sample.h
#pragma once
#include <cstdint>
#include <vector>

#include "ishape/io/read_mesh.h"

namespace ishape::synth {

// `count` points on the surface of `mesh`, uniform by area; with `nonuniform` F > 1 the density
// varies smoothly across the model by up to a factor F (waves along an oblique direction, by
// rejection); with `noise` S > 0 each point moves by a Gaussian of sigma S times the bounding-box
// diagonal. Deterministic in `seed`. Throws InputError for a mesh without area.
std::vector<Point3> sample_surface(const MeshData& mesh, std::size_t count, double nonuniform,
                                   double noise, std::uint64_t seed);

}  // namespace ishape::synth
