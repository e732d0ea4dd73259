# The compiler is a pipeline of stages, one folder each:
#   parse (front ends) -> sema (checks, lowering) -> ir::Model -> solve -> policy -> emit -> driver.
# diag/ holds the diagnostics every stage reports through; core/ the types and kernels that solve/
# and policy/ share. Folders are listed lowest layer first (docs/architecture.md; an include may
# only point down this list, which scripts/check-layers checks).
foreach(stage diag ir parse sema core solve policy emit pipeline sweep driver)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

if(IPOMDPC_BUILD_TESTS)
  # Every header under compiler/ compiles on its own (as ETL's syntax checks): one translation
  # unit per header, built with the tests; a header that needs an include it does not have
  # fails the build. (The runtime's headers have their own check: runtime_headers_standalone.)
  file(GLOB_RECURSE _headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS *.hpp)
  list(SORT _headers)
  set(_tus "")
  foreach(h IN LISTS _headers)
    string(MAKE_C_IDENTIFIER "${h}" id)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${h}\"  // alone: the header compiles by itself\n")
    list(APPEND _tus ${tu})
  endforeach()
  add_library(ipomdpc_headers_standalone OBJECT ${_tus})
  target_compile_options(ipomdpc_headers_standalone PRIVATE -O0)
  target_link_libraries(ipomdpc_headers_standalone PRIVATE
    ipomdpc_pipeline ipomdpc_sweep ipomdpc_solve_controller ipomdpc_emit_alpha ipomdpc_emit_pomdp ipomdpc_lp_exact
    CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ipomdpc_warnings)

  # No include points up the layer order (scripts/check-layers, docs/architecture.md).
  find_program(IPOMDPC_BASH bash REQUIRED)
  add_test(NAME compiler_layers COMMAND ${IPOMDPC_BASH} ${PROJECT_SOURCE_DIR}/scripts/check-layers ${PROJECT_SOURCE_DIR})
endif()
