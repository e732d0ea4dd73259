# solve/: every solver consumes an ir::Model and returns a core::SolveResult (value function + stats).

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
add_library(ipomdpc_solve STATIC solver.cpp options.cpp)
target_link_libraries(ipomdpc_solve PUBLIC ipomdpc_core ${IPOMDPC_SOLVER_FAMILIES} PRIVATE ipomdpc_warnings)
