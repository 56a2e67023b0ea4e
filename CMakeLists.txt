cmake_minimum_required(VERSION 3.22)
project(ishape VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's default -O3: the same speed here and faster CGAL compiles on 2 cores.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism (DESIGN.md contract 2): every machine computes the same keys and priorities, so no
# fused multiply-add contraction, no fast-math and no machine-specific tuning anywhere.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)

option(ISHAPE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ISHAPE_BUILD_BENCH "Build the benchmarks" ON)

find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
find_package(zstd REQUIRED)
include(CGAL_TBB_support)  # CGAL::TBB_support: parallel 3D Delaunay (needs TBB found first)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# --- core, io: no CGAL --------------------------------------------------------------------------
add_library(ishape_core
  src/core/atomic_file.cpp
  src/core/canonical_points.cpp
  src/core/huge_pages.cpp
  src/core/max_flow.cpp
  src/core/process_info.cpp
  src/core/scratch_file.cpp
  src/core/stage_timer.cpp)
target_include_directories(ishape_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ishape_core PUBLIC TBB::tbb)

add_library(ishape_io
  src/io/read_mesh.cpp
  src/io/read_points.cpp
  src/io/read_points_external.cpp
  src/io/write_polygon.cpp
  src/io/write_mesh.cpp)
target_link_libraries(ishape_io PUBLIC ishape_core)

# --- delaunay: the only module that includes CGAL's triangulations -------------------------------
add_library(ishape_delaunay
  src/delaunay/flat_dt2.cpp
  src/delaunay/flat_dt3.cpp
  src/delaunay/growing_dt3.cpp)
target_link_libraries(ishape_delaunay PUBLIC ishape_core PRIVATE CGAL::CGAL CGAL::TBB_support)
target_precompile_headers(ishape_delaunay PRIVATE src/delaunay/cgal_pch.h)

# --- bc, label: the 3D Minimum Boundary Complex and its classification, flat arrays only ---------
add_library(ishape_bc
  src/bc/spanning_triangles.cpp
  src/bc/local_bc0.cpp
  src/bc/greedy_bc0.cpp)
target_link_libraries(ishape_bc PUBLIC ishape_delaunay)
add_library(ishape_label src/label/classify_bc0.cpp src/label/bc0_3d.cpp)
target_link_libraries(ishape_label PUBLIC ishape_bc)

# --- mesh: checks of any triangle mesh, sharing nothing with the reconstruction ------------------
add_library(ishape_mesh src/mesh/mesh_topology.cpp src/mesh/mesh_geometry.cpp src/mesh/surface_quality.cpp)
target_link_libraries(ishape_mesh PUBLIC ishape_io PRIVATE ishape_synth CGAL::CGAL)
target_precompile_headers(ishape_mesh PRIVATE src/mesh/cgal_mesh_pch.h)

# --- recon2d: flat arrays only -------------------------------------------------------------------
add_library(ishape_recon2d
  src/recon2d/bc0_2d.cpp
  src/recon2d/label_state2d.cpp
  src/recon2d/inflate2d.cpp
  src/recon2d/sculpt2d.cpp
  src/recon2d/extract_polygon.cpp
  src/recon2d/reconstruct2d.cpp)
target_link_libraries(ishape_recon2d PUBLIC ishape_delaunay)

# --- recon3d: the surface stages on flat arrays -------------------------------------------------
add_library(ishape_recon3d
  src/recon3d/label_state3d.cpp
  src/recon3d/edge_walk.cpp
  src/recon3d/orient_deflated_walls.cpp
  src/recon3d/cover_holes_min_cut.cpp
  src/recon3d/cover_holes_thesis.cpp
  src/recon3d/star_repair3d.cpp
  src/recon3d/conform3d.cpp
  src/recon3d/inflate3d.cpp
  src/recon3d/sculpt3d.cpp
  src/recon3d/connect_components3d.cpp
  src/recon3d/expose_vertices3d.cpp
  src/recon3d/fair3d.cpp
  src/recon3d/extract_surface.cpp
  src/recon3d/reconstruct3d.cpp)
target_link_libraries(ishape_recon3d PUBLIC ishape_bc)

# --- tiles: certified tile triangulations and the exact tiled BC0 (nanoflann for the halo estimate)
add_library(ishape_tiles
  src/tiles/point_index.cpp
  src/tiles/tile_delaunay.cpp
  src/tiles/tiled_bc0.cpp
  src/tiles/tile_closure.cpp
  src/tiles/candidate_runs.cpp
  src/tiles/tiled_classify.cpp
  src/tiles/tile_store.cpp
  src/tiles/exact_sphere.cpp
  src/tiles/flight_budget.cpp
  src/tiles/memory_plan.cpp)
target_link_libraries(ishape_tiles PUBLIC ishape_bc ishape_label TBB::tbb PRIVATE CGAL::CGAL zstd::libzstd_shared)

# --- the command line ----------------------------------------------------------------------------
add_executable(ishape
  tools/ishape_main.cpp
  tools/cmd_reconstruct.cpp
  tools/cmd_bc0.cpp
  tools/delaunay_run.cpp
  tools/cmd_inspect.cpp
  tools/cmd_sample.cpp
  tools/cmd_check.cpp
  tools/cli_common.cpp)
target_link_libraries(ishape PRIVATE ishape_recon2d ishape_recon3d ishape_tiles ishape_label ishape_mesh ishape_synth ishape_io CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ishape_gen_curve tools/gen_curve.cpp)
target_link_libraries(ishape_gen_curve PRIVATE ishape_synth ishape_io)

# --- synthetic curves with known polygons (tests, benchmarks, the default input) -----------------
add_library(ishape_synth src/synth/curves2d.cpp src/synth/surface_sample.cpp src/synth/vertex_variants.cpp)
target_link_libraries(ishape_synth PUBLIC ishape_io)

# bench/ always defines the 2-opt baseline library (the tests compare with it); its benchmark
# programs are built only with ISHAPE_BUILD_BENCH.
add_subdirectory(bench)
if(ISHAPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
