# The voussoir library: one folder per pipeline stage (see docs/architecture.md).
add_library(voussoir
  build/build.cpp
  build/merge_clusters.cpp
  build/merge_report.cpp
  cluster/kmeans1d.cpp
  cluster/polygon_clusters.cpp
  geometry/convex_polytope.cpp
  geometry/dmath.cpp
  geometry/exact_vector.cpp
  geometry/orientation.cpp
  geometry/polytope_clip.cpp
  geometry/polytope_hull.cpp
  geometry/polytope_kernel.cpp
  geometry/rational.cpp
  geometry/rigid.cpp
  io/atomic_file.cpp
  io/input_error.cpp
  io/obj.cpp
  mesh/base_mesh.cpp
  mesh/polygon.cpp
  mesh/topology.cpp
  metrics/error_summary.cpp
  metrics/incremental.cpp
  metrics/metrics.cpp
  metrics/report.cpp
  optimize/mesh_report.cpp
  optimize/optimize_mesh.cpp
  optimize/surface_projector.cpp
  pipeline/run.cpp
  remesh/tilings.cpp
  remesh/map_tiling.cpp
  remesh/parameterize.cpp
  remesh/surfaces.cpp
  shell/augmented_angles.cpp
  shell/seamless.cpp
  shell/structure.cpp
  shell/templates.cpp
  solver/constraints.cpp
  solver/local_global.cpp
)
add_library(voussoir::voussoir ALIAS voussoir)
target_include_directories(voussoir PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(voussoir
  PUBLIC fmt::fmt gmpxx gmp mpfr Eigen3::Eigen
  PRIVATE CGAL::CGAL Boost::headers TBB::tbb nlohmann_json::nlohmann_json ${SLEEF_LIBRARY})
target_include_directories(voussoir PRIVATE ${SLEEF_INCLUDE_DIR})
