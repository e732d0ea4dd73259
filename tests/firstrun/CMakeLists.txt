# First-run scenarios (issue 16), on the ipomdpc executable: firstrun_test.cpp, and the "first
# policy in five minutes" walkthrough that README.md and docs/cli.md copy (first_policy.sh).
if(TARGET ipomdpc)
  ipomdpc_add_test(firstrun_test SOURCES firstrun_test.cpp LIBS ipomdpc_test_support)
  target_compile_definitions(firstrun_test PRIVATE IPOMDPC_EXE="$<TARGET_FILE:ipomdpc>")
  add_dependencies(firstrun_test ipomdpc)
  add_test(NAME firstrun_first_policy
    COMMAND ${IPOMDPC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/first_policy.sh $<TARGET_FILE:ipomdpc> ${PROJECT_SOURCE_DIR})
  set_tests_properties(firstrun_first_policy PROPERTIES TIMEOUT 300)
endif()
