# Exact solvers: value iteration over alpha-vector sets (enum, witness, incprune) with LP pruning,
# and value iteration on the states of a fully observable model (mdp).
# CGAL is confined to one translation unit in its own library (ipomdpc_lp_exact).
add_library(ipomdpc_lp_exact STATIC cgal_dominance_lp.cpp)
target_link_libraries(ipomdpc_lp_exact PUBLIC ipomdpc_diag Eigen3::Eigen PRIVATE CGAL::CGAL ipomdpc_warnings)

add_library(ipomdpc_solve_exact STATIC
  dominance_lp.cpp
  clp_dominance_lp.cpp
  dense_dominance_lp.cpp
  prune.cpp
  backup.cpp
  value_iteration.cpp
  enumeration.cpp
  incremental_pruning.cpp
  witness.cpp
  mdp.cpp
  exact_solvers.cpp
)
target_link_libraries(ipomdpc_solve_exact
  PUBLIC ipomdpc_core
  PRIVATE ipomdpc_lp_exact PkgConfig::CLP fmt::fmt Threads::Threads ipomdpc_warnings)

if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(solve_exact_test SOURCES
    prune_test.cpp
    exact_solvers_test.cpp
    LIBS ipomdpc_solve ipomdpc_solve_exact ipomdpc_test_support)
  ipomdpc_add_test(solve_exact_benchmarks_test SOURCES exact_benchmarks_test.cpp backup_test.cpp
    LIBS ipomdpc_solve ipomdpc_test_support)
  ipomdpc_add_test(solve_exact_victim_search_test SOURCES victim_search_test.cpp LIBS ipomdpc_solve ipomdpc_test_support)
endif()
