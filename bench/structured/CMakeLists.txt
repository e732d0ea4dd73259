# Structured (factored) models: flat against factored kernels (docs/point-solvers.md, "Factored
# models"): build/bench/structured/factored_kernels MODEL.ipomdp [-D name=value ...].
if(TARGET ipomdpc_sema)
  add_executable(factored_kernels factored_kernels.cpp)
  target_link_libraries(factored_kernels PRIVATE ipomdpc_sema ipomdpc_warnings)
endif()
