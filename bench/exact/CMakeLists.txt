# Exact solvers: time to converge and peak memory per model and solver; side by side with
# pomdp-solve (run_exact_bench.sh).
add_executable(exact_bench exact_bench.cpp)
target_link_libraries(exact_bench PRIVATE ipomdpc_pipeline ipomdpc_warnings)
