find_package(GTest REQUIRED)
include(GoogleTest)

# Test helpers that are independent of the code under test (the polygon checker uses CGAL
# predicates directly, never the reconstruction's labels).
add_library(ishape_test_support support/polygon_check.cpp support/dt3_check.cpp support/test_paths.cpp
  support/classify_bc0_reference.cpp)
target_link_libraries(ishape_test_support PUBLIC ishape_core CGAL::CGAL)
target_include_directories(ishape_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
get_filename_component(ISHAPE_DEFAULT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(ishape_test_support PRIVATE
  ISHAPE_DEFAULT_SHARED_DATA="${ISHAPE_DEFAULT_SHARED_DATA}"
  ISHAPE_BINARY="$<TARGET_FILE:ishape>")
target_precompile_headers(ishape_test_support PRIVATE ../src/delaunay/cgal_pch.h)

add_executable(ishape_tests
  core/canonical_points_test.cpp
  core/max_flow_test.cpp
  core/morton_test.cpp
  core/small_counts_test.cpp
  core/stage_timer_test.cpp
  io/read_points_test.cpp
  delaunay/flat_dt2_test.cpp
  delaunay/growing_dt3_test.cpp
  recon2d/bc0_2d_test.cpp
  recon2d/pipeline_2d_test.cpp
  bc/bc0_3d_test.cpp
  label/classify_bc0_test.cpp
  recon3d/recon3d_stages_test.cpp
  recon3d/conform3d_test.cpp
  mesh/mesh_check_test.cpp
  e2e/shared_data_2d_test.cpp
  e2e/ground_truth_2d_test.cpp
  e2e/cli_errors_test.cpp
  e2e/surface_3d_quality_test.cpp
  tiles/candidate_runs_test.cpp
  tiles/exact_sphere_test.cpp
  tiles/flight_budget_test.cpp
  tiles/memory_plan_test.cpp
  tiles/packed_triangles_test.cpp
  tiles/point_index_test.cpp
  tiles/tiled_bc0_test.cpp
  tiles/tile_store_test.cpp)
target_link_libraries(ishape_tests PRIVATE
  ishape_recon2d ishape_recon3d ishape_tiles ishape_label ishape_mesh ishape_io ishape_synth ishape_tsp_baseline ishape_test_support
  GTest::gtest_main)
target_include_directories(ishape_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # unit tests of internal headers
add_dependencies(ishape_tests ishape)
gtest_discover_tests(ishape_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
