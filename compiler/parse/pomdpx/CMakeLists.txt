# The POMDPX front end (APPL's factored XML): pugixml, then dense factor tables flattened into ir::Model.
# XML text with file offsets (also read by the SARSOP .policy reader in policy/).
add_library(ipomdpc_xml STATIC xml_text.cpp)
target_include_directories(ipomdpc_xml PUBLIC ${PROJECT_SOURCE_DIR}/compiler)
target_link_libraries(ipomdpc_xml PUBLIC pugixml::pugixml PRIVATE ipomdpc_warnings)
add_library(ipomdpc_parse_pomdpx STATIC reader.cpp)
target_link_libraries(ipomdpc_parse_pomdpx PUBLIC ipomdpc_ir PRIVATE ipomdpc_xml ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(parse_pomdpx_reader_test SOURCES reader_test.cpp LIBS ipomdpc_parse_pomdpx ipomdpc_parse_cassandra)
endif()
