// include/ishape/recon3d/connect_components3d.h
#pragma once
#include <cstddef>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

struct Connection3d {
  std::size_t pieces_before = 0, pieces_after = 0;
  std::size_t bridges = 0;       // bridges kept
  std::size_t bridge_cells = 0;  // cells that changed side for them
  std::size_t refused = 0;       // bridges undone because the repair did not keep them
  // Set by the reconstruction: cavities no bridge joined, and their cells, moved inside; pieces
  // no bridge joined, and their cells, moved outside.
  std::size_t filled = 0, filled_cells = 0;
  std::size_t dropped = 0, dropped_cells = 0;
};

// Face-connected regions of the cells whose label (in `labels`) is `outside`: per cell its region (kNone for
// the other label), numbered in the order of their smallest cell.
std::vector<std::uint32_t> label_regions(const FlatDt3& dt, std::span<const std::uint8_t> labels,
                                         std::uint8_t outside, std::uint32_t& count);

// Joins the pieces of one label into one region (docs/decisions-3d-surface.md). Inside
// (`outside` = 0): every face-connected inside region is a piece. Outside (`outside` = 1): the
// cavities, outside regions without an infinite cell. Pieces are taken smallest first (fewest
// cells, then smallest cell id); each is bridged to another region of its label by the cheapest
// chain of finite cells of the other label (Dijkstra across facets from the piece, each cell
// costing its longest edge, ties by cell id); the chain changes side and the star repair around
// it restores manifold vertices. A bridge the repair does not keep is undone and its piece left
// (the reconstruction may then fill such cavities or drop such pieces: reconstruct3d.cpp).
// Passes repeat (at most 4) while pieces are left and the last pass made a bridge; the counts are
// summed over the passes (pieces_before is the first pass's, pieces_after the last's). Work is
// local to each piece and its bridge.
Connection3d connect_pieces_3d(LabelState3d& s, std::uint8_t outside);

// Every face-connected inside region but the largest (most cells; ties: the one with the smaller
// first cell) moves outside. Returns how many cells moved. For the pieces no bridge joined.
std::size_t keep_largest_inside_piece(LabelState3d& s);

}  // namespace ishape
