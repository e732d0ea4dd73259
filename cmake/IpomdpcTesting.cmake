# ipomdpc_add_test(NAME SOURCES... LIBS... [LABELS ...] [TIMEOUT seconds]): one GoogleTest
# executable whose every test case is its own CTest entry, named NAME.Suite.Case
# (gtest_discover_tests, listing the cases when CTest runs), so `ctest -R NAME` runs the file's
# cases and `ctest -R Suite.Case` one of them.
function(ipomdpc_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main ipomdpc_warnings)
  target_compile_definitions(${name} PRIVATE
    IPOMDPC_BENCHMARKS_DIR="${IPOMDPC_SHARED_DIR}/benchmarks"
    IPOMDPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(properties TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES ${properties})
endfunction()
