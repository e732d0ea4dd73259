# Point-based solver benchmarks (docs/point-solvers.md): bounds over time, time to a 1% gap,
# peak memory; side by side with SARSOP's pomdpsol when SARSOP_POMDPSOL is set (run_bench.sh).
# point_bench also reads .ipomdp models with -D parameters (bench/structured/run.sh).
add_executable(point_bench point_bench.cpp)
target_link_libraries(point_bench PRIVATE ipomdpc_pipeline nlohmann_json::nlohmann_json ipomdpc_warnings)

# gen_rocksample.py against zmdp's RockSample_4_4.pomdp (model hash) and SARSOP's RockSample_7_8
# sensor figures (check_gen_rocksample.sh).
find_package(Python3 COMPONENTS Interpreter)
if(IPOMDPC_BUILD_TESTS AND Python3_Interpreter_FOUND AND TARGET ipomdpc)
  add_test(NAME bench_gen_rocksample
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_gen_rocksample.sh $<TARGET_FILE:ipomdpc>
                   ${Python3_EXECUTABLE} ${IPOMDPC_SHARED_DIR}/benchmarks)
endif()
