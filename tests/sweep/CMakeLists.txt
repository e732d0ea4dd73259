# ipomdpc sweep end to end: the CLI (values against `ipomdpc solve`, failed points, resume), and
# with MPI, 2 ranks against one process and resumption after a kill.
add_test(NAME sweep_cli COMMAND ${IPOMDPC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh $<TARGET_FILE:ipomdpc>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sweep_cli PROPERTIES TIMEOUT 300)
if(MPI_C_FOUND AND IPOMDPC_MPIEXEC)
  add_test(NAME sweep_mpi COMMAND ${IPOMDPC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi_test.sh $<TARGET_FILE:ipomdpc>
           ${IPOMDPC_MPIEXEC} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi)
  set_tests_properties(sweep_mpi PROPERTIES TIMEOUT 600)
endif()
