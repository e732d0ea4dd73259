# The `ipomdpc` executable: main.cpp plus one cmd_*.cpp per subcommand, over the pipeline
# library; load.cpp and solver_flags.cpp hold the flags and model loading the commands share.
add_executable(ipomdpc
  main.cpp
  load.cpp
  solver_flags.cpp
  validators.cpp
  summary.cpp
  cmd_check.cpp
  cmd_info.cpp
  cmd_export.cpp
  cmd_solve.cpp
  cmd_compile.cpp
  cmd_simulate.cpp
  cmd_pareto.cpp
  cmd_bounds.cpp
  cmd_sweep.cpp
)
target_include_directories(ipomdpc PRIVATE ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc PRIVATE
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ipomdpc_warnings
  ipomdpc_pipeline ipomdpc_sweep ipomdpc_emit_pomdp ipomdpc_emit_alpha ipomdpc_solve_point)
set_target_properties(ipomdpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(ipomdpc::ipomdpc ALIAS ipomdpc)

if(IPOMDPC_BUILD_TESTS)
  # The policy stage through the CLI (solve/compile/pareto on the shared benchmarks), and
  # `ipomdpc bounds` against hand-derived and pomdp-solve's values.
  foreach(t policy_cli bounds_cli)
    ipomdpc_add_test(driver_${t}_test SOURCES ${t}_test.cpp LIBS nlohmann_json::nlohmann_json ipomdpc_test_support)
    target_compile_definitions(driver_${t}_test PRIVATE IPOMDPC_BINARY="$<TARGET_FILE:ipomdpc>")
    add_dependencies(driver_${t}_test ipomdpc)
  endforeach()
endif()
