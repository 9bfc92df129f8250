# The voussoir library: one folder per pipeline stage (see docs/architecture.md).
add_library(voussoir
  analysis/analyze.cpp
  analysis/equilibrium.cpp
  analysis/linear_program.cpp
  analysis/requirement.cpp
  analysis/sequence.cpp
  analysis/supports.cpp
  build/build.cpp
  cluster/kmeans1d.cpp
  cluster/polygon_clusters.cpp
  export/fabrication.cpp
  export/gltf.cpp
  export/report.cpp
  export/shell_files.cpp
  geometry/convex_polytope.cpp
  geometry/dmath.cpp
  geometry/exact_solid.cpp
  geometry/exact_vector.cpp
  geometry/orientation.cpp
  geometry/polytope_clip.cpp
  geometry/polytope_hull.cpp
  geometry/polytope_kernel.cpp
  geometry/rational.cpp
  geometry/rigid.cpp
  geometry/solid_pieces.cpp
  io/atomic_file.cpp
  io/base_mesh_file.cpp
  io/blocks.cpp
  io/compas.cpp
  io/input_error.cpp
  io/json_file.cpp
  io/obj.cpp
  merge/merge_apply.cpp
  merge/merge_by_shape.cpp
  merge/merge_candidates.cpp
  merge/merge_clusters.cpp
  merge/merge_graph.cpp
  merge/merge_report.cpp
  merge/merge_state.cpp
  mesh/base_mesh.cpp
  mesh/polygon.cpp
  mesh/topology.cpp
  metrics/convex_parts.cpp
  metrics/error_summary.cpp
  metrics/incremental.cpp
  metrics/metrics.cpp
  metrics/report.cpp
  optimize/fidelity.cpp
  optimize/mesh_report.cpp
  optimize/optimize_mesh.cpp
  optimize/surface_projector.cpp
  pipeline/outputs.cpp
  pipeline/run.cpp
  remesh/archimedean_tiling.cpp
  remesh/holes.cpp
  remesh/map_tiling.cpp
  remesh/parameterize.cpp
  remesh/periodic_tiling.cpp
  remesh/remesh.cpp
  remesh/surfaces.cpp
  remesh/tiling_file.cpp
  remesh/tiling_source.cpp
  shell/assembly.cpp
  shell/augmented_angles.cpp
  shell/seamless.cpp
  shell/structure.cpp
  shell/templates.cpp
  solver/constraints.cpp
  solver/local_global.cpp
)
add_library(voussoir::voussoir ALIAS voussoir)
# CLP with its libm calls renamed (cmake/deterministic_clp.cmake), as its own static library.
# Debian's archives are not position-independent, so a shared object (the Python module) links
# Debian's shared CLP instead, and does not run the equilibrium analysis (python/module.cpp).
include(${PROJECT_SOURCE_DIR}/cmake/deterministic_clp.cmake)
voussoir_deterministic_clp(clp_objects)
add_library(voussoir_clp STATIC analysis/clp_math.cpp ${clp_objects})
set_source_files_properties(${clp_objects} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
# (clp_math.cpp calls dmath in libvoussoir: the two archives depend on each other.)
target_link_libraries(voussoir_clp PUBLIC voussoir INTERFACE lapack blas bz2 z)
# The report's JavaScript: three.js from web/node_modules (scripts/setup runs npm ci) and
# export/report_viewer.js, embedded as strings (cmake/embed_web_sources.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/embed_web_sources.cmake)
voussoir_embed_web_sources(${CMAKE_CURRENT_BINARY_DIR}/generated/web_sources.cpp
                           ${PROJECT_SOURCE_DIR}/web/node_modules/three
                           ${CMAKE_CURRENT_SOURCE_DIR}/export/report_viewer.js)
target_sources(voussoir PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/web_sources.cpp)
target_include_directories(voussoir PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib> $<INSTALL_INTERFACE:include>)
# Public headers use GMP (Rational) and Eigen (the solver). The other dependencies are
# private: header-only ones only at build time; the libraries by name, as a static library's
# users link them too.
target_link_libraries(voussoir
  PUBLIC gmpxx gmp Eigen3::Eigen
  PRIVATE fmt::fmt TBB::tbb mpfr sleef
          $<IF:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>,$<BUILD_INTERFACE:voussoir_clp>$<INSTALL_INTERFACE:voussoir::voussoir_clp>,Clp$<SEMICOLON>CoinUtils>
          $<BUILD_INTERFACE:CGAL::CGAL> $<BUILD_INTERFACE:Boost::headers>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_include_directories(voussoir PRIVATE ${SLEEF_INCLUDE_DIR} ${CLP_INCLUDE_DIR})
# certified.h's inline double-double arithmetic needs every operation rounded as written, in
# the library and wherever its headers are compiled.
target_compile_options(voussoir PUBLIC -ffp-contract=off)

# `cmake --install` puts the public headers (not detail/), the library and a CMake package
# (find_package(voussoir) -> voussoir::voussoir) under the prefix.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS voussoir voussoir_clp EXPORT voussoirTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/voussoir
        FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE)
install(EXPORT voussoirTargets NAMESPACE voussoir:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voussoir)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/voussoirConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/voussoirConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voussoir)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/voussoirConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voussoirConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/voussoirConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voussoir)
