# The Cassandra .POMDP front end: a streaming hand-written lexer and a recursive-descent parser.
add_library(ipomdpc_parse_cassandra STATIC
  lexer.cpp
  parser.cpp
  reward_patterns.cpp
  sparse_builder.cpp
)
target_link_libraries(ipomdpc_parse_cassandra PUBLIC ipomdpc_ir PRIVATE ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  foreach(t lexer parser sparse_builder bad_inputs)
    ipomdpc_add_test(parse_cassandra_${t}_test SOURCES ${t}_test.cpp LIBS ipomdpc_parse_cassandra ipomdpc_test_support)
  endforeach()
endif()
