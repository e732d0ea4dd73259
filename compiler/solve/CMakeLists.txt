# solve/: every solver consumes an ir::Model and returns a SolveResult (value function + stats).
add_library(ipomdpc_solve_core STATIC value_function.cpp stop.cpp progress.cpp worker_pool.cpp discounted_solve.cpp)
target_link_libraries(ipomdpc_solve_core PUBLIC ipomdpc_ir Threads::Threads PRIVATE ipomdpc_warnings)

# Each solver family builds a library in its own folder (ipomdpc_solve_exact, _point,
# _controller) and provides Register*Solvers() in <family>/<family>_solvers.hpp.
set(IPOMDPC_SOLVER_FAMILIES "")
foreach(family exact point controller)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
    list(APPEND IPOMDPC_SOLVER_FAMILIES ipomdpc_solve_${family})
  endif()
endforeach()

# The registry: --solver names -> solvers of every family present.
add_library(ipomdpc_solve STATIC solver.cpp)
target_link_libraries(ipomdpc_solve PUBLIC ipomdpc_solve_core ${IPOMDPC_SOLVER_FAMILIES} PRIVATE ipomdpc_warnings)
