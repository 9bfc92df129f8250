# A program that uses the installed voussoir package, built as a project of its own:
#   cmake -S examples/evaluate -B build-example -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(voussoir_example_evaluate LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(voussoir 0.1 REQUIRED)
add_executable(evaluate_structure evaluate_structure.cpp)
target_link_libraries(evaluate_structure PRIVATE voussoir::voussoir)
