# Policy-stage benchmarks (issue 6): bench/policy/run.sh runs them; figures in its output.
if(TARGET ipomdpc_sema AND TARGET ipomdpc_parse_cassandra)
  add_executable(policy_bench policy_bench.cpp)
  target_link_libraries(policy_bench PRIVATE ipomdpc_pipeline ipomdpc_warnings)
endif()
if(TARGET ipomdpc_solve_controller AND TARGET ipomdpc_sema AND TARGET ipomdpc_parse_cassandra)
  add_executable(nlp_restarts nlp_restarts.cpp)
  target_link_libraries(nlp_restarts PRIVATE ipomdpc_pipeline ipomdpc_solve_controller ipomdpc_warnings)
endif()
