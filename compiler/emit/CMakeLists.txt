# emit/: text in, text out. The policy graph (and model) -> C++/C headers, JSON, DOT.
add_library(ipomdpc_emit STATIC
  depfile.cpp
  emitters.cpp
  golden_check.cpp
  graph_emitters.cpp
  header_emitter.cpp
  names.cpp
  table_layout.cpp
  trace_emitter.cpp
)
target_link_libraries(ipomdpc_emit
  PUBLIC ipomdpc_ir ipomdpc_core ipomdpc_policy
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json ipomdpc_warnings)
# The canonical Cassandra .POMDP writer (model -> text), small and separate from the policy emitters.
add_library(ipomdpc_emit_pomdp STATIC pomdp_writer.cpp pomdpx_writer.cpp)  # and the POMDPX writer
target_link_libraries(ipomdpc_emit_pomdp PUBLIC ipomdpc_ir PRIVATE ipomdpc_warnings)

if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(emit_test SOURCES emit_test.cpp LIBS ipomdpc_emit ipomdpc_runtime ipomdpc_test_support)
  ipomdpc_add_test(emit_depfile_test SOURCES depfile_test.cpp LIBS ipomdpc_emit)
endif()

# Writers for solved value functions: pomdp-solve's .alpha/.pg and JSON (ipomdpc solve -o).
add_library(ipomdpc_emit_alpha STATIC alpha_writer.cpp)
target_link_libraries(ipomdpc_emit_alpha
  PUBLIC ipomdpc_ir ipomdpc_core nlohmann_json::nlohmann_json PRIVATE ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(emit_alpha_test SOURCES alpha_writer_test.cpp LIBS ipomdpc_emit_alpha)
endif()
