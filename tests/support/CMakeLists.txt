# tests/support: what the tests share: tiger.95 built by hand, one model loader (as `ipomdpc`
# loads models), one way to run a program (cli.hpp) and the sanitizer slowdown.
if(NOT TARGET ipomdpc_pipeline)
  return()
endif()
add_library(ipomdpc_test_support STATIC models.cpp cli.cpp)
target_include_directories(ipomdpc_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(ipomdpc_test_support PUBLIC ipomdpc_ir ipomdpc_core GTest::gtest PRIVATE ipomdpc_pipeline ipomdpc_warnings)
target_compile_definitions(ipomdpc_test_support PRIVATE
  IPOMDPC_BENCHMARKS_DIR="${IPOMDPC_SHARED_DIR}/benchmarks"
  IPOMDPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
