# Cross-stage tests of the POMDPX path: the shared Tiger.pomdpx and APPL's POMDPX files (when
# IPOMDPC_PEER_MODELS names a folder holding pomdp/ and pomdpx/) against their .POMDP versions
# (bounds, exact value), and export --format pomdpx round trips (model hash; pomdpsol when
# SARSOP_POMDPSOL names it).
ipomdpc_add_test(pomdpx_test SOURCES pomdpx_test.cpp
  LIBS ipomdpc_parse_pomdpx ipomdpc_parse_cassandra ipomdpc_sema ipomdpc_emit_pomdp ipomdpc_solve)
# SARSOP .policy files and saved policies through the CLI (pomdpsol/pomdpeval when
# SARSOP_POMDPSOL/SARSOP_POMDPEVAL name them).
ipomdpc_add_test(sarsop_cli_test SOURCES sarsop_cli_test.cpp LIBS nlohmann_json::nlohmann_json ipomdpc_test_support)
target_compile_definitions(sarsop_cli_test PRIVATE IPOMDPC_BINARY="$<TARGET_FILE:ipomdpc>")
add_dependencies(sarsop_cli_test ipomdpc)
