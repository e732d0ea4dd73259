# Resource limits, determinism and degenerate models, run on the ipomdpc executable.
if(TARGET ipomdpc)
  ipomdpc_add_test(hardening_test SOURCES hardening_test.cpp LIBS ipomdpc_test_support)
  target_compile_definitions(hardening_test PRIVATE IPOMDPC_EXE="$<TARGET_FILE:ipomdpc>")
  add_dependencies(hardening_test ipomdpc)
endif()
