# pipeline/: the stages in order, for every command and for tests and benchmarks: LoadModel
# (parse, sema, validation), Run (solve, certify, emit) with the dump hook after each stage, and
# ParetoFront (solve and certify per node budget).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/pipeline/version.hpp @ONLY)
add_library(ipomdpc_pipeline STATIC
  load.cpp
  pipeline.cpp
  pareto.cpp
)
target_include_directories(ipomdpc_pipeline PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc_pipeline
  PUBLIC ipomdpc_ir ipomdpc_core ipomdpc_solve ipomdpc_policy ipomdpc_emit
  PRIVATE ipomdpc_parse_cassandra ipomdpc_parse_pomdpx ipomdpc_sema ipomdpc_solve_point fmt::fmt ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(pipeline_test SOURCES pipeline_test.cpp LIBS ipomdpc_pipeline ipomdpc_test_support)
endif()
