# Integration tests: each subfolder with a CMakeLists.txt adds its own CTest entries.

# The runtime headers, each alone and instantiated, with the firmware flags, for g++, clang++
# and arm-none-eabi-g++ (runtime/tests/check_headers.sh).
find_program(IPOMDPC_BASH bash REQUIRED)
add_test(NAME runtime_headers_standalone
  COMMAND ${IPOMDPC_BASH} ${PROJECT_SOURCE_DIR}/runtime/tests/check_headers.sh
          ${PROJECT_SOURCE_DIR}/runtime/include ${PROJECT_SOURCE_DIR}/runtime/tests/instantiate.cpp)
ipomdpc_add_test(runtime_test SOURCES ${PROJECT_SOURCE_DIR}/runtime/tests/runtime_test.cpp LIBS ipomdpc_runtime)
# The same tests with IPOMDP_FALLBACK_KEEP_ACTION: both runtimes keep the current action on a failed step.
ipomdpc_add_test(runtime_keep_action_test SOURCES ${PROJECT_SOURCE_DIR}/runtime/tests/runtime_test.cpp LIBS ipomdpc_runtime)
target_compile_definitions(runtime_keep_action_test PRIVATE IPOMDP_FALLBACK_KEEP_ACTION)

file(GLOB IPOMDPC_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS IPOMDPC_TEST_SUBDIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
