# Checks and lowering of .ipomdp models: ast::File -> Program (resolve) -> ir::Model (lower).
add_library(ipomdpc_sema STATIC resolve.cpp expr_compiler.cpp lower.cpp planner.cpp dbn_builder.cpp size_limit.cpp)
target_include_directories(ipomdpc_sema PUBLIC ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc_sema PUBLIC ipomdpc_parse_ipomdp ipomdpc_ir ipomdpc_diag PRIVATE ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(sema_test SOURCES lower_test.cpp planner_test.cpp LIBS ipomdpc_sema)
  # The DBN lowering records, and the factored kernels (ir/dbn_*.hpp) against the flat IR.
  ipomdpc_add_test(sema_dbn_test SOURCES dbn_test.cpp LIBS ipomdpc_sema)
endif()
if(IPOMDPC_BUILD_TESTS)
  # Against the Cassandra front end and writer (parse/cassandra, emit/pomdp_writer).
  ipomdpc_add_test(sema_interop_test SOURCES interop_test.cpp
    LIBS ipomdpc_sema ipomdpc_parse_cassandra ipomdpc_emit_pomdp)
endif()
