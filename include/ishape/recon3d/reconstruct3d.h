// include/ishape/recon3d/reconstruct3d.h
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ishape/core/bc0_kind.h"
#include "ishape/core/stage_timer.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/recon3d/conform3d.h"
#include "ishape/recon3d/connect_components3d.h"
#include "ishape/recon3d/fair3d.h"
#include "ishape/recon3d/hole_cover3d.h"
#include "ishape/recon3d/inflate3d.h"
#include "ishape/recon3d/sculpt3d.h"
#include "ishape/recon3d/star_repair3d.h"

namespace ishape {

// Stages of the 3D method in the order they run; `stop_after` ends the pipeline after one of them
// and returns the surface at that point.
enum class Stage3d {
  bc0, conforming, holes, segmentation, inflating, sculpturing, connecting, fairing
};
std::optional<Stage3d> stage_3d_from_name(const std::string& name);
const char* stage_3d_name(Stage3d stage);

enum class HoleCover { min_cut, thesis, none };
// Algorithm 12 before the cover: by default only with the thesis' cover, whose hole detection
// needs it; the minimum cut does better without it (docs/decisions-3d-surface.md).
enum class Conforming { with_thesis_cover, on, off };

// Algorithm 10: flips that at least halve the local Σ H_e (default), any flip that lowers it
// (the thesis' rule), or none (docs/decisions-3d-surface.md).
enum class Fairing { strong, thesis, off };

struct Reconstruct3dOptions {
  Bc0Kind bc0 = Bc0Kind::local;
  Conforming conforming = Conforming::with_thesis_cover;
  HoleCover holes = HoleCover::min_cut;
  Stage3d stop_after = Stage3d::fairing;
  Fairing fairing = Fairing::strong;
  bool connect = true;   // join inside pieces and outside cavities (ditto)
  // BC0 computed elsewhere (the tiles), sorted triangle ids of `dt`; used instead of computing it.
  const std::vector<TriangleId>* given_bc0 = nullptr;
};

struct Reconstruction3d {
  std::vector<TriangleId> bc0;                  // sorted
  Conforming3d conforming;                      // Algorithm 12 (all 0 when it did not run)
  bool conformed = false;                       // whether it ran
  HoleCover3d cover;                            // --holes cut
  ThesisHoleCover thesis_cover;                 // --holes thesis
  bool inflating_first = false;                 // the stage order kept (decisions-3d-surface.md)
  StarRepair3d repair;                          // before inflating (after, if inflating_first)
  Inflation3d inflation;
  Sculpture3d sculpture;
  StarRepair3d repair_after_sculpturing;
  Connection3d inside_pieces, cavities;
  std::size_t exposed = 0;                      // cells that changed to bring points to the surface
  std::size_t reseated = 0;                     // tent vertices moved to a smaller-area seat
  Fairing3d fairing;
  StarRepair3d final_repair;                    // only if something was left non-manifold
  std::vector<std::array<VertexId, 3>> faces;   // oriented outward, sorted
  std::vector<VertexId> off_surface;            // vertices on no face (uninterpolated), sorted
  std::size_t dominantly_interior = 0;          // of them, those with only inside cells around
  std::size_t non_manifold_vertices = 0;        // of the result (0 after the full pipeline)
  double mean_curvature = 0;                    // Σ H_e of the result
};

// The 3D boundary construction (thesis chapter 5, ALGORITHMS.md §3) on a Delaunay triangulation:
// BC0 -> conforming (optional) -> hull-hole cover -> flood from infinity -> star repair and
// inflating -> sculpturing and membranes -> joining pieces, exposing buried points -> fairing
// (optional).
// Stage timings go to `timer` under the names of stage_3d_name (plus "extract"); the Delaunay
// stage is the caller's.
Reconstruction3d reconstruct_3d(const FlatDt3& dt, const Reconstruct3dOptions& options,
                                StageTimer& timer);

}  // namespace ishape
