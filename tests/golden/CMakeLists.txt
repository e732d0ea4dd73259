# Golden files: one CTest entry per case folder under cases/ (ctest -R golden_<case>). A case pins
# the emitted files (expected.hpp, .h, .json, .dot), or the diagnostics, and the canonical texts
# of the middle stages it lists (expected.ast, expected.ir, expected.policy: --dump). Every model
# in models/ has a case with its syntax tree and IR.
# Each case's checked-in expected.hpp / expected.h is also compiled into a replay program that
# must reproduce the compiler's actions on sampled observations (run_golden.sh), and with the
# firmware flags by runtime_golden_headers (g++, clang++, arm-none-eabi-g++).
# Regenerate with scripts/update-golden.
if(NOT TARGET ipomdpc)
  return()
endif()
find_program(IPOMDPC_BASH bash REQUIRED)
file(GLOB cases LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/cases/*)
list(SORT cases)
set(freestanding_tus "")
set(json_headers "")
set(json_cases "")
foreach(case_dir IN LISTS cases)
  if(NOT EXISTS ${case_dir}/args)
    continue()
  endif()
  get_filename_component(case ${case_dir} NAME)
  set(replays "")
  if(EXISTS ${case_dir}/expected.hpp)
    file(STRINGS ${case_dir}/expected.hpp ns_line REGEX "^namespace [A-Za-z0-9_:]+ {$" LIMIT_COUNT 1)
    string(REGEX REPLACE "^namespace ([A-Za-z0-9_:]+) {$" "\\1" ns "${ns_line}")
    add_executable(golden_replay_${case} replay.cpp)
    target_compile_definitions(golden_replay_${case} PRIVATE
      IPOMDPC_REPLAY_HEADER="${case_dir}/expected.hpp" IPOMDPC_REPLAY_NS=${ns})
    target_link_libraries(golden_replay_${case} PRIVATE ipomdpc_runtime ipomdpc_warnings)
    file(STRINGS ${case_dir}/expected.hpp belief_line REGEX "^using BeliefRuntime" LIMIT_COUNT 1)
    if(belief_line)
      target_compile_definitions(golden_replay_${case} PRIVATE IPOMDPC_REPLAY_BELIEF=1)
    endif()
    target_compile_options(golden_replay_${case} PRIVATE -Werror -fno-exceptions -fno-rtti)
    list(APPEND replays $<TARGET_FILE:golden_replay_${case}>)
    if(EXISTS ${case_dir}/expected.json)
      string(APPEND json_headers "#include \"${case_dir}/expected.hpp\"\n")
      string(APPEND json_cases "IPOMDPC_CASE(${case}, ${ns}, \"${case_dir}\")\n")
    endif()
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/freestanding_${case}.cpp)
    file(WRITE ${tu} "#include \"${case_dir}/expected.hpp\"\n")
    list(APPEND freestanding_tus ${tu})
  endif()
  if(EXISTS ${case_dir}/expected.h)
    file(STRINGS ${case_dir}/expected.h num_line REGEX "^#define [A-Za-z0-9_]+_NUM_NODES " LIMIT_COUNT 1)
    string(REGEX REPLACE "^#define ([A-Za-z0-9_]+)_NUM_NODES .*$" "\\1" upper "${num_line}")
    file(STRINGS ${case_dir}/expected.h fn_line REGEX "^static inline [A-Za-z0-9_]+ [A-Za-z0-9_]+_action_of[(]" LIMIT_COUNT 1)
    string(REGEX REPLACE "^static inline [A-Za-z0-9_]+ ([A-Za-z0-9_]+)_action_of[(].*$" "\\1" prefix "${fn_line}")
    add_executable(golden_replay_c_${case} replay.c)
    target_compile_definitions(golden_replay_c_${case} PRIVATE
      IPOMDPC_REPLAY_HEADER="${case_dir}/expected.h" IPOMDPC_REPLAY_PREFIX=${prefix} IPOMDPC_REPLAY_PREFIX_UPPER=${upper})
    set_target_properties(golden_replay_c_${case} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(golden_replay_c_${case} PRIVATE -Wall -Wextra -Wpedantic -Werror)
    list(APPEND replays $<TARGET_FILE:golden_replay_c_${case}>)
  endif()
  add_test(NAME golden_${case}
    COMMAND ${IPOMDPC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.sh $<TARGET_FILE:ipomdpc> ${case_dir}
            ${IPOMDPC_SHARED_DIR}/benchmarks ${PROJECT_SOURCE_DIR} ${replays})
  set_tests_properties(golden_${case} PROPERTIES TIMEOUT 300 LABELS golden)
endforeach()

# Every expected.json read back by the policy-graph JSON reader: the same graph as the case's
# expected.hpp, and its exact evaluation equal to the certified value it states.
if(json_cases AND IPOMDPC_BUILD_TESTS)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/json_roundtrip)
  file(CONFIGURE OUTPUT ${gen}/json_roundtrip_headers.inc CONTENT "${json_headers}")
  file(CONFIGURE OUTPUT ${gen}/json_roundtrip_cases.inc CONTENT "${json_cases}")
  ipomdpc_add_test(golden_json_roundtrip_test SOURCES json_roundtrip_test.cpp
                   LIBS ipomdpc_policy ipomdpc_runtime ipomdpc_test_support nlohmann_json::nlohmann_json LABELS golden)
  target_include_directories(golden_json_roundtrip_test PRIVATE ${gen} ${PROJECT_SOURCE_DIR}/compiler)
endif()

# docs/images/victim_search_policy.svg is the Graphviz rendering of the victim_search golden DOT
# file (scripts/update-golden renders it); checked where Graphviz is installed.
find_program(IPOMDPC_DOT dot)
if(IPOMDPC_DOT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cases/victim_search/expected.dot)
  add_test(NAME golden_docs_victim_search_svg
    COMMAND ${IPOMDPC_BASH} -c "\"$0\" -Tsvg \"$1\" | cmp - \"$2\" || { echo 'docs/images/victim_search_policy.svg is out of date (scripts/update-golden)' >&2; exit 1; }"
            ${IPOMDPC_DOT} ${CMAKE_CURRENT_SOURCE_DIR}/cases/victim_search/expected.dot
            ${PROJECT_SOURCE_DIR}/docs/images/victim_search_policy.svg)
  set_tests_properties(golden_docs_victim_search_svg PROPERTIES LABELS golden)
endif()

# Every golden header alone with the firmware flags, as the runtime headers.
if(freestanding_tus)
  add_test(NAME runtime_golden_headers
    COMMAND ${IPOMDPC_BASH} ${PROJECT_SOURCE_DIR}/runtime/tests/check_headers.sh
            ${PROJECT_SOURCE_DIR}/runtime/include ${freestanding_tus})
endif()
