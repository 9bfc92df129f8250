find_package(GTest REQUIRED)
include(GoogleTest)

# Default suite: every test here runs in CI and must stay well under 15 minutes in total.
add_executable(voussoir_tests
  build/merge_by_shape_test.cpp
  build/merge_clusters_test.cpp
  cluster/kmeans1d_test.cpp
  cluster/polygon_clusters_test.cpp
  export/export_test.cpp
  fuzz/regressions_test.cpp
  geometry/certified_test.cpp
  geometry/convex_polytope_test.cpp
  geometry/dmath_test.cpp
  geometry/exact_solid_test.cpp
  geometry/nef_agreement_test.cpp
  io/blocks_test.cpp
  io/obj_test.cpp
  mesh/base_mesh_test.cpp
  mesh/topology_test.cpp
  metrics/incremental_test.cpp
  metrics/metrics_test.cpp
  metrics/reproduction_test.cpp
  optimize/optimize_mesh_test.cpp
  optimize/surface_projector_test.cpp
  pipeline/run_test.cpp
  remesh/holes_test.cpp
  remesh/map_tiling_test.cpp
  remesh/parameterize_test.cpp
  remesh/surfaces_test.cpp
  remesh/tilings_test.cpp
  shell/assembly_test.cpp
  shell/augmented_angles_test.cpp
  shell/seamless_test.cpp
  shell/structure_test.cpp
  shell/templates_test.cpp
  solver/constraints_test.cpp
  solver/local_global_test.cpp
  tools/build_cli_test.cpp
  tools/cli_test.cpp
  tools/datasets_test.cpp
  tools/determinism_test.cpp
  tools/optimize_angles_cli_test.cpp
  tools/optimize_mesh_cli_test.cpp
  tools/run_cli_test.cpp
  tools/surface_cli_test.cpp
  tools/tiling_cli_test.cpp
)
target_include_directories(voussoir_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(voussoir_tests PRIVATE VOUSSOIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VOUSSOIR_CLI="$<TARGET_FILE:voussoir_cli>" VOUSSOIR_MAKE_DATASETS="$<TARGET_FILE:make_datasets>")
target_compile_definitions(voussoir_tests PRIVATE VOUSSOIR_LIBRARY="$<TARGET_FILE:voussoir>")
add_dependencies(voussoir_tests voussoir_cli make_datasets)
if(VOUSSOIR_BUILD_BENCHMARKS)
  # tools/determinism_test.cpp runs one Table 1 row and checks the program's imports.
  target_compile_definitions(voussoir_tests PRIVATE VOUSSOIR_TABLE1="$<TARGET_FILE:voussoir_table1>")
  add_dependencies(voussoir_tests voussoir_table1)
endif()
target_link_libraries(voussoir_tests PRIVATE voussoir voussoir_support GTest::gtest_main CGAL::CGAL mpfr)
gtest_discover_tests(voussoir_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS default)

# The folders of lib/voussoir include only downwards, in the order docs/architecture.md gives.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME IncludeOrder COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_order_test.py
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(IncludeOrder PROPERTIES LABELS default)

# The installed package: cmake --install, then examples/evaluate built as a separate project
# against it with find_package(voussoir), and run (scripts/check-install).
add_test(NAME InstalledPackage COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-install ${CMAKE_BINARY_DIR})
set_tests_properties(InstalledPackage PROPERTIES LABELS default TIMEOUT 300)

# Every C++ file follows .clang-format, and no line is over 100 characters (scripts/check-format).
add_test(NAME Formatting COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
set_tests_properties(Formatting PROPERTIES LABELS default)

# glTF written by `voussoir run --gltf`, checked by the Khronos glTF-Validator (npm, web/);
# skipped without node or the validator.
add_test(NAME GltfValidator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/gltf_validator_test.sh
                                    $<TARGET_FILE:voussoir_cli>)
set_tests_properties(GltfValidator PROPERTIES LABELS default SKIP_RETURN_CODE 77)

# report.html from `voussoir run`, opened from file:// in headless Chromium: no errors, and a
# screenshot whose 3-D view shows the template colours; skipped without chromium.
add_test(NAME ReportBrowser COMMAND ${Python3_EXECUTABLE}
                                    ${CMAKE_CURRENT_SOURCE_DIR}/web/report_browser_test.py
                                    $<TARGET_FILE:voussoir_cli>)
set_tests_properties(ReportBrowser PROPERTIES LABELS default SKIP_RETURN_CODE 77 TIMEOUT 400)
