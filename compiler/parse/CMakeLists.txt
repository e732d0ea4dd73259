# Front ends: each produces an ir::Model (or an ast handed to sema).
foreach(frontend cassandra ipomdp pomdpx)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${frontend}/CMakeLists.txt)
    add_subdirectory(${frontend})
  endif()
endforeach()
