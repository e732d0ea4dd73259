# Cross-stage tests of the .POMDP path: parse -> write -> parse round trips on every shared
# benchmark, and the `ipomdpc check/info/export` commands run as a user would.
ipomdpc_add_test(pomdp_roundtrip_test SOURCES roundtrip_test.cpp LIBS ipomdpc_parse_cassandra ipomdpc_emit_pomdp)
ipomdpc_add_test(cli_pomdp_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json ipomdpc_test_support)
target_compile_definitions(cli_pomdp_test PRIVATE IPOMDPC_BINARY="$<TARGET_FILE:ipomdpc>")
add_dependencies(cli_pomdp_test ipomdpc)
