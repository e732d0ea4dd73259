# The .ipomdp front end: grammars/ipomdp_grammar.hpp (PEGTL, included directly) -> ast::File.
add_library(ipomdpc_parse_ipomdp STATIC parser.cpp ast_dump.cpp)
target_include_directories(ipomdpc_parse_ipomdp PUBLIC ${PROJECT_SOURCE_DIR}/compiler
                           PRIVATE ${PROJECT_SOURCE_DIR}/grammars)
target_link_libraries(ipomdpc_parse_ipomdp PUBLIC ipomdpc_diag PRIVATE taocpp::pegtl ipomdpc_warnings)
if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(parse_ipomdp_test SOURCES parser_test.cpp LIBS ipomdpc_parse_ipomdp)
endif()
