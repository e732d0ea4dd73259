# The .ipomdp half of the bad-input corpus (tests/bad/ipomdp/); the .POMDP half (tests/bad/pomdp/)
# is checked by compiler/parse/cassandra/bad_inputs_test.cpp.
if(TARGET ipomdpc_sema)
  ipomdpc_add_test(bad_ipomdp_test SOURCES bad_inputs_test.cpp LIBS ipomdpc_sema ipomdpc_test_support)
endif()
# The POMDPX half (tests/bad/pomdpx/): malformed XML and bad tables.
if(TARGET ipomdpc_parse_pomdpx)
  ipomdpc_add_test(bad_pomdpx_test SOURCES bad_pomdpx_test.cpp LIBS ipomdpc_parse_pomdpx ipomdpc_test_support)
endif()
