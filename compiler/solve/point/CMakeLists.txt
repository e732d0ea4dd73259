# Point-based solvers with bounds: PBVI, Perseus, HSVI2, SARSOP-style (docs/point-solvers.md).
add_library(ipomdpc_solve_point STATIC
  belief.cpp
  bounds.cpp
  alpha_set.cpp
  sawtooth.cpp
  belief_tree.cpp
  belief_set.cpp
  point_common.cpp
  pbvi.cpp
  perseus.cpp
  hsvi2.cpp
  sarsop.cpp
  point_solvers.cpp
  improve.cpp
)
target_link_libraries(ipomdpc_solve_point PUBLIC ipomdpc_core PRIVATE fmt::fmt ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(solve_point_test SOURCES point_solvers_test.cpp LIBS ipomdpc_solve ipomdpc_solve_point ipomdpc_test_support)
  ipomdpc_add_test(solve_point_sparse_kernels_test SOURCES sparse_kernels_test.cpp
    LIBS ipomdpc_solve ipomdpc_solve_point ipomdpc_test_support)
  ipomdpc_add_test(solve_point_alpha_set_test SOURCES alpha_set_test.cpp LIBS ipomdpc_solve_point ipomdpc_test_support)
  ipomdpc_add_test(solve_point_sawtooth_test SOURCES sawtooth_test.cpp LIBS ipomdpc_solve_point ipomdpc_test_support)
endif()
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(solve_point_benchmarks_test SOURCES point_benchmarks_test.cpp improve_test.cpp
    LIBS ipomdpc_solve ipomdpc_solve_point ipomdpc_policy ipomdpc_test_support)
endif()
