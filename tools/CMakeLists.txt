add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/headgen/CMakeLists.txt)
  add_subdirectory(headgen)
endif()
# assimp's view of our files (tests/e2e/engines.test.mjs, docs/engines.md): built when Debian's
# libassimp-dev is installed (tools/packages.txt); the test skips without it.
find_package(assimp CONFIG QUIET)
if(assimp_FOUND)
  add_executable(morphkit_assimp_weights assimp/assimp_weights.cpp)
  target_link_libraries(morphkit_assimp_weights PRIVATE assimp::assimp)
  set_target_properties(morphkit_assimp_weights PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
