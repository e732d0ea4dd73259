# policy/: policy graphs (finite-state controllers): extraction from value functions,
# minimization, certification (the stage in one call), policy files, Monte Carlo simulation,
# the --dump=policy text. Exact evaluation is in core/.
add_library(ipomdpc_policy STATIC
  certify.cpp
  dump.cpp
  extract.cpp
  graph_json.cpp
  minimize.cpp
  policy_file.cpp
  pomdp_solve_files.cpp
  sarsop_policy.cpp
  simulate.cpp
)
target_link_libraries(ipomdpc_policy
  PUBLIC ipomdpc_ir ipomdpc_core nlohmann_json::nlohmann_json
  PRIVATE ipomdpc_xml Threads::Threads ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(policy_test
    SOURCES certify_test.cpp minimize_test.cpp extract_test.cpp graph_json_test.cpp simulate_test.cpp
            sarsop_policy_test.cpp
    LIBS ipomdpc_policy ipomdpc_test_support)
endif()
if(IPOMDPC_BUILD_TESTS AND TARGET ipomdpc_parse_cassandra AND TARGET ipomdpc_solve_controller AND TARGET ipomdpc_solve_point)
  ipomdpc_add_test(policy_shared_models_test
    SOURCES shared_models_test.cpp
    LIBS ipomdpc_policy ipomdpc_solve ipomdpc_solve_controller ipomdpc_solve_point ipomdpc_test_support)
endif()
