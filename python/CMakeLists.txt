# The `voussoir` Python module (pybind11 from Debian's pybind11-dev): the compiled part is
# voussoir._core; the package (python/voussoir/__init__.py) is copied beside it, so that
# PYTHONPATH=<build>/python makes `import voussoir` work.
set(VOUSSOIR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/voussoir)
pybind11_add_module(voussoir_python module.cpp)
target_link_libraries(voussoir_python PRIVATE voussoir fmt::fmt)
set_target_properties(voussoir_python PROPERTIES OUTPUT_NAME _core
                                                 LIBRARY_OUTPUT_DIRECTORY ${VOUSSOIR_PYTHON_DIR})
configure_file(voussoir/__init__.py ${VOUSSOIR_PYTHON_DIR}/__init__.py COPYONLY)

if(VOUSSOIR_BUILD_TESTS)
  find_program(VOUSSOIR_PYTEST pytest-3 pytest)
  if(VOUSSOIR_PYTEST)
    add_test(NAME PythonModule
             COMMAND ${VOUSSOIR_PYTEST} -q ${CMAKE_CURRENT_SOURCE_DIR}/tests
                     ${PROJECT_SOURCE_DIR}/examples/python)
    set_tests_properties(PythonModule PROPERTIES LABELS default
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  else()
    message(STATUS "pytest not found: the Python module's tests are not registered")
  endif()
  # `pip install .` from the checkout: a whole second build, so in the long suite.
  add_test(NAME PipInstall COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-pip
                                   ${CMAKE_BINARY_DIR}/pip-target)
  set_tests_properties(PipInstall PROPERTIES LABELS long)
endif()
# The static library goes into a shared module.
set_target_properties(voussoir PROPERTIES POSITION_INDEPENDENT_CODE ON)
