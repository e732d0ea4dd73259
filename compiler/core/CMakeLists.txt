# core/: the types and kernels shared by the solvers and the policy stage, below both: value
# functions, policy graphs, stochastic controllers, exact evaluation (with the discounted
# iterative solver and a graph's visits from b0), the belief update, the worker pool, stop
# control, progress lines, the random generator and row sampling.
add_library(ipomdpc_core STATIC
  belief_update.cpp
  discounted_solve.cpp
  evaluate.cpp
  progress.cpp
  stop.cpp
  value_function.cpp
  visits.cpp
  worker_pool.cpp
)
target_link_libraries(ipomdpc_core PUBLIC ipomdpc_ir Threads::Threads PRIVATE ipomdpc_suitesparse ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(core_test SOURCES evaluate_test.cpp worker_pool_test.cpp LIBS ipomdpc_core ipomdpc_policy ipomdpc_test_support)
endif()
