# policy/: policy graphs (finite-state controllers): extraction from value functions,
# minimization, exact evaluation, policy files, Monte Carlo simulation.
add_library(ipomdpc_policy STATIC
  belief_update.cpp
  certify.cpp
  evaluate.cpp
  extract.cpp
  graph_json.cpp
  minimize.cpp
  visits.cpp
  policy_file.cpp
  pomdp_solve_files.cpp
  sarsop_policy.cpp
  simulate.cpp
)
target_link_libraries(ipomdpc_policy
  PUBLIC ipomdpc_ir ipomdpc_solve_core
  PRIVATE ipomdpc_xml Threads::Threads ipomdpc_suitesparse nlohmann_json::nlohmann_json ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(policy_test
    SOURCES certify_test.cpp evaluate_test.cpp minimize_test.cpp extract_test.cpp graph_json_test.cpp simulate_test.cpp
            sarsop_policy_test.cpp
    LIBS ipomdpc_policy)
endif()
if(IPOMDPC_BUILD_TESTS AND TARGET ipomdpc_parse_cassandra AND TARGET ipomdpc_solve_controller AND TARGET ipomdpc_solve_point)
  ipomdpc_add_test(policy_shared_models_test
    SOURCES shared_models_test.cpp
    LIBS ipomdpc_policy ipomdpc_parse_cassandra ipomdpc_solve ipomdpc_solve_controller ipomdpc_solve_point)
endif()
