find_package(GTest REQUIRED)
include(GoogleTest)

# Default suite: every test here runs in CI and must stay well under 15 minutes in total.
add_executable(voussoir_tests
  analysis/equilibrium_test.cpp
  merge/merge_by_shape_test.cpp
  merge/merge_clusters_test.cpp
  cluster/kmeans1d_test.cpp
  cluster/polygon_clusters_test.cpp
  export/export_test.cpp
  fuzz/regressions_test.cpp
  geometry/certified_test.cpp
  geometry/convex_polytope_test.cpp
  geometry/dmath_test.cpp
  geometry/exact_solid_test.cpp
  geometry/nef_agreement_test.cpp
  geometry/solid_pieces_test.cpp
  io/blocks_test.cpp
  io/compas_test.cpp
  io/obj_test.cpp
  mesh/base_mesh_test.cpp
  mesh/topology_test.cpp
  metrics/incremental_test.cpp
  metrics/metrics_test.cpp
  metrics/reproduction_test.cpp
  optimize/fidelity_test.cpp
  optimize/optimize_mesh_test.cpp
  optimize/surface_projector_test.cpp
  pipeline/run_test.cpp
  remesh/holes_test.cpp
  remesh/map_tiling_test.cpp
  remesh/parameterize_test.cpp
  remesh/remesh_test.cpp
  remesh/surfaces_test.cpp
  remesh/tiling_source_test.cpp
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
target_compile_definitions(voussoir_tests PRIVATE VOUSSOIR_LIBRARY="$<TARGET_FILE:voussoir>"
  VOUSSOIR_CLP_LIBRARY="$<TARGET_FILE:voussoir_clp>")
add_dependencies(voussoir_tests voussoir_cli make_datasets)
if(VOUSSOIR_BUILD_BENCHMARKS)
  # tools/determinism_test.cpp runs one Table 1 row and checks the program's imports.
  target_compile_definitions(voussoir_tests PRIVATE VOUSSOIR_TABLE1="$<TARGET_FILE:voussoir_table1>")
  add_dependencies(voussoir_tests voussoir_table1)
endif()
target_link_libraries(voussoir_tests PRIVATE voussoir voussoir_support GTest::gtest_main CGAL::CGAL mpfr)
# Label sanitize: the subset that .ci/run runs under ASan and UBSan (scripts/test --sanitize
# --subset; docs/hardening.md): every gtest but these whole runs of the CLI's pipeline, which
# take minutes each when instrumented and whose code the other tests reach through the library
# (and BadInputs through the CLI). scripts/test --sanitize runs them too.
set(sanitize_skipped "RunCli.*:Determinism.*")
gtest_discover_tests(voussoir_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${sanitize_skipped}"
                     TEST_LIST voussoir_sanitize_tests PROPERTIES LABELS default)
gtest_discover_tests(voussoir_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${sanitize_skipped}"
                     PROPERTIES LABELS default)
# PROPERTIES cannot carry a list of labels, so ctest adds the second one after discovery.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_SOURCE_DIR}/sanitize_labels.cmake)

# The folders of lib/voussoir include only downwards, in the order docs/architecture.md gives.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME IncludeOrder COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_order_test.py
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(IncludeOrder PROPERTIES LABELS default)

# The umbrella header voussoir.h includes every public header (and the installed package's
# test compiles it).
add_test(NAME UmbrellaHeader COMMAND ${Python3_EXECUTABLE}
                                     ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_header_test.py
                                     ${PROJECT_SOURCE_DIR})
set_tests_properties(UmbrellaHeader PROPERTIES LABELS default)

# The catalogue of bad input (tests/bad_inputs/cases.txt): each case must exit with status 2
# and a one-line message that names the file and line, or the option, and what to do.
add_test(NAME BadInputs COMMAND ${Python3_EXECUTABLE}
                                ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_bad_inputs.py
                                $<TARGET_FILE:voussoir_cli>)
set_tests_properties(BadInputs PROPERTIES LABELS "default;sanitize" TIMEOUT 300)

# docs/cli.md is the commands' --help as they are (scripts/cli-docs writes it).
add_test(NAME CliDocs COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/cli-docs
                              --check --voussoir $<TARGET_FILE:voussoir_cli>)
set_tests_properties(CliDocs PROPERTIES LABELS default)

# The API reference from the public headers' /// comments (scripts/docs, Doxygen): fails on any
# warning; skipped without doxygen.
add_test(NAME ApiDocs COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs --out ${CMAKE_BINARY_DIR}/docs/api)
set_tests_properties(ApiDocs PROPERTIES LABELS default SKIP_RETURN_CODE 77)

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

# `voussoir studio` over HTTP: preview, uploads, bad requests and traversal attempts, a run with
# its progress stream, cancelling, a failing run (tests/web/studio_api_test.py).
add_test(NAME StudioApi COMMAND ${Python3_EXECUTABLE}
                                ${CMAKE_CURRENT_SOURCE_DIR}/web/studio_api_test.py
                                $<TARGET_FILE:voussoir_cli>)
set_tests_properties(StudioApi PROPERTIES LABELS default TIMEOUT 600)
# The studio in headless Chromium (puppeteer-core): the preview, a scale change, a run of the
# demo and its report, no console errors; skipped without node, puppeteer-core or chromium.
add_test(NAME StudioBrowser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/studio_browser_test.sh
                                    $<TARGET_FILE:voussoir_cli>)
set_tests_properties(StudioBrowser PROPERTIES LABELS default SKIP_RETURN_CODE 77 TIMEOUT 600)

# `voussoir run` killed with SIGKILL at 24 random moments (half of them while it writes) leaves
# its output directory as the previous complete result or the new one, never a mix; a run
# after a kill completes (tests/tools/crash_safe_test.py).
add_test(NAME CrashSafeOutputs COMMAND ${Python3_EXECUTABLE}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/tools/crash_safe_test.py
                                       $<TARGET_FILE:voussoir_cli>
                                       ${PROJECT_SOURCE_DIR}/scripts/compare-outputs)
set_tests_properties(CrashSafeOutputs PROPERTIES LABELS default TIMEOUT 300)

# scripts/get-data from the local copy of the authors' data ($VOUSSOIR_DATA_DIR, else
# data/upstream) into temporary directories: the copy verifies, a second run is a no-op, a copy
# with one byte changed, a missing file, a fake archive, a missing source and a directory the
# script did not write are refused, a tar.gz installs (tests/scripts/get_data_test.sh; skipped
# without the data).
add_test(NAME GetData COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/get_data_test.sh
                              ${PROJECT_SOURCE_DIR})
set_tests_properties(GetData PROPERTIES LABELS default SKIP_RETURN_CODE 77 TIMEOUT 120)

# `voussoir --version` is the version of project() in the top CMakeLists.txt.
add_test(NAME Version COMMAND voussoir_cli --version)
set_tests_properties(Version PROPERTIES LABELS default
                     PASS_REGULAR_EXPRESSION "^voussoir ${PROJECT_VERSION}[\r\n]*$")

# The Nef agreement families (tests/geometry/nef_agreement_test.cpp) at 43 times their default
# pair counts, 101 050 pairs in all, and the 10 019 non-convex pairs of
# tests/geometry/solid_pieces_test.cpp, one test per family so that ctest -j runs them side by
# side (label long; scripts/nef-agreement runs the same).
foreach(family GenericHulls HalfspacePolytopes TouchingFaces SharedEdges SharedVertices Nested
               NonConvexPairs
               IntegerGrid)
  add_test(NAME NefAgreementLong.${family}
           COMMAND voussoir_tests --gtest_filter=NefAgreement.${family})
  set_tests_properties(NefAgreementLong.${family} PROPERTIES LABELS long TIMEOUT 7200
                       ENVIRONMENT VOUSSOIR_NEF_PAIRS_SCALE=43)
endforeach()

# The outer loop on two domes that used to stop on an attempt that could not be built
# (tests/tools/outer_loop_long_test.py; several minutes, label long).
add_test(NAME OuterLoopSkipsUnbuildableAttempts
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/outer_loop_long_test.py
                 $<TARGET_FILE:voussoir_cli>)
set_tests_properties(OuterLoopSkipsUnbuildableAttempts PROPERTIES LABELS long TIMEOUT 3600)

# The design studies (workflows/, scripts/study; tests/workflows/study_test.py): study files with
# mistakes refused with their messages (StudyYaml); workflows/small.yaml run end to end: its
# aggregate, a rerun that runs nothing, a study killed and resumed, a failing run recorded and
# --rerun-failed (StudyEndToEnd, under a minute); every shipped study dry-run locally and with
# the slurm and generic profiles (StudyDryRuns); small.yaml through the generic profile and the
# Slurm executor with fake schedulers that record each job's request (StudyScheduler). Skipped
# without snakemake (StudyDryRuns also without the authors' data).
foreach(test StudyYaml:yaml StudyEndToEnd:end-to-end StudyDryRuns:dry-runs
             StudyScheduler:scheduler)
  string(REPLACE ":" ";" test "${test}")
  list(GET test 0 name)
  list(GET test 1 part)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE}
                                ${CMAKE_CURRENT_SOURCE_DIR}/workflows/study_test.py
                                $<TARGET_FILE:voussoir_cli> ${part})
  set_tests_properties(${name} PROPERTIES LABELS default SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
# workflows/table1.yaml against voussoir_table1 row for row on the --quick rows (21 to 24, ours
# and theirs-mesh; tests/workflows/table1_agreement.py; about 20 s; skipped without the data).
if(VOUSSOIR_BUILD_BENCHMARKS)
  add_test(NAME Table1Study COMMAND ${Python3_EXECUTABLE}
                                    ${CMAKE_CURRENT_SOURCE_DIR}/workflows/table1_agreement.py
                                    $<TARGET_FILE:voussoir_cli> $<TARGET_FILE:voussoir_table1>)
  set_tests_properties(Table1Study PROPERTIES LABELS default SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
