# sweep/: independent jobs over a grid of settings, on local threads or MPI ranks (runner.hpp),
# and `ipomdpc sweep`'s job: a model compiled, certified and simulated per -D point
# (model_sweep.hpp). The runner depends on nothing of the compiler but diag/, so the examples
# link it alone (victim_search_experiment --sweep).
set(_transport no_mpi.cpp)
if(MPI_C_FOUND)
  set(_transport mpi_jobs.cpp)
endif()
add_library(ipomdpc_sweep_runner STATIC grid.cpp runner.cpp ${_transport})
target_include_directories(ipomdpc_sweep_runner PUBLIC ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc_sweep_runner PUBLIC ipomdpc_diag Threads::Threads
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json ipomdpc_warnings)
if(MPI_C_FOUND)
  target_link_libraries(ipomdpc_sweep_runner PRIVATE MPI::MPI_C)
  # The C API from C++: without these mpi.h pulls in the deprecated C++ bindings (libmpi_cxx).
  target_compile_definitions(ipomdpc_sweep_runner PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_compile_definitions(ipomdpc_sweep_runner PUBLIC IPOMDPC_HAVE_MPI=1)
endif()

add_library(ipomdpc_sweep STATIC model_sweep.cpp)
target_link_libraries(ipomdpc_sweep PUBLIC ipomdpc_sweep_runner ipomdpc_pipeline
  PRIVATE fmt::fmt ipomdpc_warnings)

if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(sweep_test SOURCES grid_test.cpp runner_test.cpp LIBS ipomdpc_sweep_runner nlohmann_json::nlohmann_json)
endif()
