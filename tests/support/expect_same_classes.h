// tests/support/expect_same_classes.h — one comparison of two BC0 classifications for every
// test that checks one against another (the reference, the tiled one).
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "ishape/label/classify_bc0.h"

namespace ishape::test {

// The per-triangle and per-vertex labels and every count (not the per-cell and per-edge arrays,
// which the tiled classification does not deliver).
inline void expect_same_classes(const Bc0Classification& got, const Bc0Classification& want, const std::string& what) {
  EXPECT_EQ(got.triangle_deflated, want.triangle_deflated) << what;
  EXPECT_EQ(got.umbrellas, want.umbrellas) << what;
  EXPECT_EQ(got.outside_groups, want.outside_groups) << what;
  EXPECT_EQ(got.outside_cells, want.outside_cells) << what;
  EXPECT_EQ(got.deflated_triangles, want.deflated_triangles) << what;
  EXPECT_EQ(got.deflated_edges, want.deflated_edges) << what;
  EXPECT_EQ(got.deflated_vertices, want.deflated_vertices) << what;
  EXPECT_EQ(got.deflated_components, want.deflated_components) << what;
  EXPECT_EQ(got.closed_components, want.closed_components) << what;
}

}  // namespace ishape::test
