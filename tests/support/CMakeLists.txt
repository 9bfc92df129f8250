# What tests and benchmarks share: where the authors' data is, one Table 1 reader, and CGAL's
# exact reference (compiled once here instead of in each program).
add_library(voussoir_support STATIC cgal_reference.cpp data_dirs.cpp table1_csv.cpp)
target_include_directories(voussoir_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(voussoir_support PRIVATE VOUSSOIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(voussoir_support PUBLIC voussoir CGAL::CGAL PRIVATE fmt::fmt)
