add_executable(voussoir_cli voussoir.cpp analysis_options.cpp analyze_command.cpp build_command.cpp evaluate_command.cpp
  export_command.cpp compas_export.cpp structure_input.cpp
  optimize_angles_command.cpp optimize_mesh_command.cpp run_command.cpp surface_command.cpp
  tiling_command.cpp)
set_target_properties(voussoir_cli PROPERTIES OUTPUT_NAME voussoir)
# `voussoir --version` prints the version of project() in the top CMakeLists.txt, its one source.
target_compile_definitions(voussoir_cli PRIVATE VOUSSOIR_VERSION="${PROJECT_VERSION}")
target_link_libraries(voussoir_cli PRIVATE voussoir CLI11::CLI11 fmt::fmt TBB::tbb nlohmann_json::nlohmann_json)

# Generator of the small inputs in datasets/ (scripts/make-datasets); not installed.
add_executable(make_datasets make_datasets.cpp)
target_link_libraries(make_datasets PRIVATE voussoir fmt::fmt)
