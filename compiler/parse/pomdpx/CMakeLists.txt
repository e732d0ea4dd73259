# The POMDPX front end (APPL's factored XML): pugixml, then dense factor tables flattened into ir::Model.
add_library(ipomdpc_parse_pomdpx STATIC reader.cpp)
target_link_libraries(ipomdpc_parse_pomdpx PUBLIC ipomdpc_ir PRIVATE pugixml::pugixml ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(parse_pomdpx_reader_test SOURCES reader_test.cpp LIBS ipomdpc_parse_pomdpx ipomdpc_parse_cassandra)
endif()
