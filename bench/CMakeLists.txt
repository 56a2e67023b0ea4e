# The 2-opt TSP baseline is a library so the ground-truth tests compare against it too.
add_library(ishape_tsp_baseline tsp_2opt.cpp)
target_link_libraries(ishape_tsp_baseline PUBLIC ishape_core)
target_include_directories(ishape_tsp_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

if(ISHAPE_BUILD_BENCH)
  add_executable(ishape_bench_2d bench_2d.cpp)
  target_link_libraries(ishape_bench_2d PRIVATE ishape_recon2d ishape_synth CGAL::CGAL CGAL::TBB_support CLI11::CLI11)
  target_precompile_headers(ishape_bench_2d REUSE_FROM ishape_delaunay)
endif()

if(ISHAPE_BUILD_BENCH)
  add_executable(ishape_bench_quality_2d bench_quality_2d.cpp)
  target_link_libraries(ishape_bench_quality_2d PRIVATE ishape_recon2d ishape_synth ishape_tsp_baseline CLI11::CLI11)
endif()

if(ISHAPE_BUILD_BENCH)
  get_filename_component(ISHAPE_DEFAULT_BENCH_MESH "${PROJECT_SOURCE_DIR}/../shared/data/3d/elephant.off" ABSOLUTE)
  add_executable(ishape_bench_3d bench_3d.cpp)
  target_link_libraries(ishape_bench_3d PRIVATE ishape_label ishape_synth CGAL::CGAL CGAL::TBB_support CLI11::CLI11)
  target_compile_definitions(ishape_bench_3d PRIVATE ISHAPE_DEFAULT_BENCH_MESH="${ISHAPE_DEFAULT_BENCH_MESH}")
  target_precompile_headers(ishape_bench_3d REUSE_FROM ishape_delaunay)
endif()

if(ISHAPE_BUILD_BENCH)
  get_filename_component(ISHAPE_DEFAULT_BENCH_DATA "${PROJECT_SOURCE_DIR}/../shared/data/3d" ABSOLUTE)
  add_executable(ishape_bench_surface_3d bench_surface_3d.cpp)
  target_link_libraries(ishape_bench_surface_3d PRIVATE ishape_recon3d ishape_mesh ishape_synth CGAL::CGAL CGAL::TBB_support CLI11::CLI11)
  target_compile_definitions(ishape_bench_surface_3d PRIVATE
    ISHAPE_DEFAULT_BENCH_MESH="${ISHAPE_DEFAULT_BENCH_MESH}" ISHAPE_DEFAULT_BENCH_DATA="${ISHAPE_DEFAULT_BENCH_DATA}")
endif()
