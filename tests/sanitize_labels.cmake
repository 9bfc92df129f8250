# Read by ctest after the discovered tests (tests/CMakeLists.txt): the sanitizer subset, whose
# names gtest_discover_tests listed in voussoir_sanitize_tests, gets the label sanitize too.
if(voussoir_sanitize_tests)
  set_tests_properties(${voussoir_sanitize_tests} PROPERTIES LABELS "default;sanitize")
endif()
