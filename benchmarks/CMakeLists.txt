# Google Benchmark programs (not part of the test suite; run them with scripts/bench).
find_package(benchmark REQUIRED)

# Exact intersection + volume per contact on the authors' Igloo shell: CGAL Nef_polyhedron_3,
# CGAL halfspace_intersection_3 and voussoir; whole evaluation of the Cylinder shell.
# (The CGAL Nef code makes this translation unit slow to compile: 1-2 minutes.)
add_executable(voussoir_polytope_bench polytope_bench.cpp)
target_compile_definitions(voussoir_polytope_bench PRIVATE
  VOUSSOIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # Release builds define NDEBUG; keep CGAL's own (expensive) checks off explicitly too.
  CGAL_NDEBUG)
target_link_libraries(voussoir_polytope_bench PRIVATE
  voussoir benchmark::benchmark CGAL::CGAL TBB::tbb mpfr)

# Base-mesh optimisation (§5.1) to convergence on the authors' remeshed inputs of growing size.
add_executable(voussoir_optimize_mesh_bench optimize_mesh_bench.cpp)
target_compile_definitions(voussoir_optimize_mesh_bench PRIVATE VOUSSOIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(voussoir_optimize_mesh_bench PRIVATE voussoir benchmark::benchmark)

# Cluster merge (§5.2, Table 1's "Optim. Angle") on the authors' optimized base meshes from
# ../shared/data/upstream-run, against the times their code took there and Table 1's minutes.
add_executable(voussoir_merge_bench merge_bench.cpp)
target_compile_definitions(voussoir_merge_bench PRIVATE VOUSSOIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(voussoir_merge_bench PRIVATE
  voussoir benchmark::benchmark nlohmann_json::nlohmann_json TBB::tbb)
