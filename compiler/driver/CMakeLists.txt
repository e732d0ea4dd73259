configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/driver/version.hpp @ONLY)

# The `ipomdpc` executable: main.cpp plus one cmd_*.cpp per subcommand.
add_executable(ipomdpc
  main.cpp
  load.cpp
  summary.cpp
  cmd_check.cpp
  cmd_info.cpp
  cmd_export.cpp
  cmd_solve.cpp
  cmd_compile.cpp
  cmd_simulate.cpp
  cmd_pareto.cpp
  cmd_bounds.cpp
  compile.cpp
)
target_include_directories(ipomdpc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc PRIVATE
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ipomdpc_warnings
  ipomdpc_parse_cassandra ipomdpc_emit_pomdp
  ipomdpc_emit ipomdpc_policy ipomdpc_solve)
target_link_libraries(ipomdpc PRIVATE ipomdpc_sema)  # the .ipomdp front end
target_link_libraries(ipomdpc PRIVATE ipomdpc_parse_pomdpx)  # the POMDPX front end
target_link_libraries(ipomdpc PRIVATE ipomdpc_emit_alpha)  # solve: .alpha/.pg/JSON writers
set_target_properties(ipomdpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(ipomdpc::ipomdpc ALIAS ipomdpc)

# The policy stage through the CLI (solve/compile/pareto on the shared benchmarks).
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(driver_policy_cli_test SOURCES policy_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(driver_policy_cli_test PRIVATE IPOMDPC_BINARY="$<TARGET_FILE:ipomdpc>")
  add_dependencies(driver_policy_cli_test ipomdpc)
endif()

# `ipomdpc bounds` through the CLI, against hand-derived and pomdp-solve's values.
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(driver_bounds_cli_test SOURCES bounds_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(driver_bounds_cli_test PRIVATE IPOMDPC_BINARY="$<TARGET_FILE:ipomdpc>")
  add_dependencies(driver_bounds_cli_test ipomdpc)
endif()
