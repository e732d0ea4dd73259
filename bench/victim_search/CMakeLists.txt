# victim_search_trace: where the intermediate operator's victims go (docs/victim_search.md).
# The example's targets are defined after bench/ (examples/ comes later), which target_link_libraries
# resolves at generation time.
if(IPOMDPC_BUILD_EXAMPLES AND EXISTS ${PROJECT_SOURCE_DIR}/examples/victim_search/CMakeLists.txt)
  add_executable(victim_search_trace trace_intermediate.cpp)
  target_link_libraries(victim_search_trace PRIVATE victim_search_sweep CLI11::CLI11 ipomdpc_warnings)
  set_target_properties(victim_search_trace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
