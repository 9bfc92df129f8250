add_executable(voussoir_cli voussoir.cpp analysis_options.cpp analyze_command.cpp build_command.cpp evaluate_command.cpp
  export_command.cpp compas_export.cpp structure_input.cpp
  optimize_angles_command.cpp optimize_mesh_command.cpp run_command.cpp surface_command.cpp
  tiling_command.cpp studio_command.cpp studio/studio_server.cpp)
set_target_properties(voussoir_cli PROPERTIES OUTPUT_NAME voussoir)
# `voussoir --version` prints the version of project() in the top CMakeLists.txt, its one source.
target_compile_definitions(voussoir_cli PRIVATE VOUSSOIR_VERSION="${PROJECT_VERSION}")
target_link_libraries(voussoir_cli PRIVATE voussoir CLI11::CLI11 fmt::fmt TBB::tbb nlohmann_json::nlohmann_json)
# `voussoir studio`: Debian's cpp-httplib (a header and a shared library, found by pkg-config)
# and its page, embedded at configure time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # the runs' zip downloads
target_link_libraries(voussoir_cli PRIVATE PkgConfig::HTTPLIB PkgConfig::LIBZIP)
target_include_directories(voussoir_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
include(${PROJECT_SOURCE_DIR}/cmake/embed_studio_page.cmake)
voussoir_embed_studio_page(${CMAKE_CURRENT_BINARY_DIR}/studio/studio_page.cpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/studio/studio.html
                           ${CMAKE_CURRENT_SOURCE_DIR}/studio/studio.js)
target_sources(voussoir_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/studio/studio_page.cpp)

# Generator of the small inputs in datasets/ (scripts/make-datasets); not installed.
add_executable(make_datasets make_datasets.cpp)
target_link_libraries(make_datasets PRIVATE voussoir fmt::fmt)
