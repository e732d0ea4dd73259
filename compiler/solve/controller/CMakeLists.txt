# Controller solvers: bounded policy iteration (CLP's headers in lp.cpp only) and the fixed-size
# controller NLP (Ipopt's headers in nlp_problem.cpp only, run in a child process by
# child_process.cpp). The NLP's belief-grounded starts use the point solvers' QMDP bound.
add_library(ipomdpc_solve_controller STATIC
  lp.cpp
  controller_common.cpp
  bpi.cpp
  bnb.cpp
  child_process.cpp
  nlp_problem.cpp
  nlp_controller.cpp
  controller_solvers.cpp
)
target_link_libraries(ipomdpc_solve_controller
  PUBLIC ipomdpc_core
  PRIVATE ipomdpc_solve_point PkgConfig::CLP PkgConfig::IPOPT ipomdpc_warnings)

if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(solve_controller_test
    SOURCES controller_solvers_test.cpp bnb_test.cpp
    LIBS ipomdpc_solve ipomdpc_solve_controller ipomdpc_policy ipomdpc_test_support)
endif()
