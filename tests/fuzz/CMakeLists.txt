# Fuzz targets (libFuzzer), one per front-end stage / reader / runtime, and their replay tests.
#
# IPOMDPC_FUZZ=ON (clang only): the targets link libFuzzer (-fsanitize=fuzzer); scripts/fuzz runs
# each for a while from its corpus and seeds. Build the rest of the project with
# -fsanitize=fuzzer-no-link for coverage feedback (scripts/sanitize does, with ASan + UBSan).
# Without it (every other build) each target is linked with fuzz_main.cpp, a replay driver.
# Either way CTest replays, per target, its regression inputs (tests/fuzz/regressions/<target>/,
# one file per crash or hang found and fixed), its minimised corpus (tests/fuzz/corpus/<target>/,
# from scripts/fuzz --long and --merge) and its seeds.
if(NOT TARGET ipomdpc::ipomdpc OR NOT TARGET ipomdpc_sema OR NOT TARGET ipomdpc_policy)
  return()  # the runtime target needs the compiler to emit its tables
endif()
option(IPOMDPC_FUZZ "Link the fuzz targets with libFuzzer (clang; use with scripts/sanitize)" OFF)

set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_bench ${IPOMDPC_SHARED_DIR}/benchmarks)

# Emitted tables for fuzz_runtime: two models, each as graph tables in both layouts and as
# float and fixed-point belief tables.
set(_fuzz_models ${_bench}/pomdp/tiger.95.POMDP ${_bench}/pomdp/cheese.95.POMDP)
set(_i 0)
set(_fuzz_policy_targets "")
foreach(model IN LISTS _fuzz_models)
  ipomdpc_compile(TARGET fuzz_model${_i}_a MODELS ${model} OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model${_i}_a
                  OPTIONS --namespace fuzz_model${_i}_a --layout packed --runtime belief --belief-scalar float)
  ipomdpc_compile(TARGET fuzz_model${_i}_b MODELS ${model} OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model${_i}_b
                  OPTIONS --namespace fuzz_model${_i}_b --layout aligned --runtime belief --belief-scalar fixed)
  list(APPEND _fuzz_policy_targets fuzz_model${_i}_a fuzz_model${_i}_b)
  math(EXPR _i "${_i} + 1")
endforeach()

# ipomdpc_fuzz_target(NAME SOURCE LIBS... SEEDS...): the target and its replay test, which runs
# its regression inputs, its committed corpus (tests/fuzz/corpus/<target>/, when present) and the
# given seeds (folders or files).
function(ipomdpc_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "LIBS;SEEDS" ${ARGN})
  if(IPOMDPC_FUZZ)
    add_executable(${name} ${source})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${source} ${_fuzz_dir}/fuzz_main.cpp)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} ipomdpc_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  file(MAKE_DIRECTORY ${_fuzz_dir}/regressions/${name})
  set(_corpus "")
  if(EXISTS ${_fuzz_dir}/corpus/${name})
    set(_corpus ${_fuzz_dir}/corpus/${name})
  endif()
  # -runs=0: libFuzzer executes the given corpora once and stops (the replay driver ignores it).
  add_test(NAME ${name}_replay COMMAND ${name} -runs=0 ${_fuzz_dir}/regressions/${name} ${_corpus} ${ARG_SEEDS})
  set_tests_properties(${name}_replay PROPERTIES TIMEOUT 300)
endfunction()

# One target per front-end stage, so each execution costs only the stage under test: the .POMDP
# tokenizer (in memory and streamed), the .POMDP parser, the .ipomdp parser, the .ipomdp sema.
ipomdpc_fuzz_target(fuzz_cassandra_lex ${_fuzz_dir}/fuzz_cassandra_lex.cpp LIBS ipomdpc_parse_cassandra
                    SEEDS ${_bench}/pomdp ${PROJECT_SOURCE_DIR}/tests/bad/pomdp)
ipomdpc_fuzz_target(fuzz_cassandra ${_fuzz_dir}/fuzz_cassandra.cpp LIBS ipomdpc_parse_cassandra
                    SEEDS ${_bench}/pomdp ${PROJECT_SOURCE_DIR}/tests/bad/pomdp)
set(_ipomdp_seeds ${_fuzz_dir}/seeds/ipomdp ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/bad/ipomdp)
ipomdpc_fuzz_target(fuzz_ipomdp_parse ${_fuzz_dir}/fuzz_ipomdp_parse.cpp LIBS ipomdpc_parse_ipomdp
                    SEEDS ${_ipomdp_seeds})
ipomdpc_fuzz_target(fuzz_ipomdp_sema ${_fuzz_dir}/fuzz_ipomdp_sema.cpp LIBS ipomdpc_sema
                    SEEDS ${_ipomdp_seeds})
if(IPOMDPC_FUZZ)
  # fuzz_ipomdp_sema parses with its own copy of the parser, built without coverage feedback
  # (still under ASan and UBSan): new paths through the parser would otherwise fill its corpus
  # with inputs that never reach sema (finding those is fuzz_ipomdp_parse's job), and the copy
  # parses faster. Its object file comes before libipomdpc_parse_ipomdp.a on the link line, so
  # the archive's parser.o is never pulled in.
  add_library(fuzz_ipomdp_parser_nocov OBJECT ${PROJECT_SOURCE_DIR}/compiler/parse/ipomdp/parser.cpp)
  target_include_directories(fuzz_ipomdp_parser_nocov PRIVATE ${PROJECT_SOURCE_DIR}/compiler
                             ${PROJECT_SOURCE_DIR}/grammars)
  target_link_libraries(fuzz_ipomdp_parser_nocov PRIVATE taocpp::pegtl ipomdpc_diag ipomdpc_warnings)
  target_compile_options(fuzz_ipomdp_parser_nocov PRIVATE -fno-sanitize=fuzzer-no-link)
  target_sources(fuzz_ipomdp_sema PRIVATE $<TARGET_OBJECTS:fuzz_ipomdp_parser_nocov>)
endif()
ipomdpc_fuzz_target(fuzz_policy_readers ${_fuzz_dir}/fuzz_policy_readers.cpp
                    LIBS ipomdpc_policy ipomdpc_parse_cassandra SEEDS ${_fuzz_dir}/seeds/policy)
# APPL's XML formats: POMDPX models and SARSOP .policy files (each input read both ways).
if(TARGET ipomdpc_parse_pomdpx)
  ipomdpc_fuzz_target(fuzz_pomdpx ${_fuzz_dir}/fuzz_pomdpx.cpp LIBS ipomdpc_parse_pomdpx ipomdpc_policy
                      SEEDS ${_bench}/pomdpx ${PROJECT_SOURCE_DIR}/tests/pomdpx ${PROJECT_SOURCE_DIR}/tests/bad/pomdpx
                            ${_fuzz_dir}/seeds/sarsop)
endif()
ipomdpc_fuzz_target(fuzz_runtime ${_fuzz_dir}/fuzz_runtime.cpp LIBS ${_fuzz_policy_targets}
                    SEEDS ${_fuzz_dir}/seeds/runtime)
