# The 2-opt TSP baseline is a library so the ground-truth tests compare against it too.
add_library(ishape_tsp_baseline tsp_2opt.cpp)
target_link_libraries(ishape_tsp_baseline PUBLIC ishape_core)
target_include_directories(ishape_tsp_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
