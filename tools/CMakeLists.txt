add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/headgen/CMakeLists.txt)
  add_subdirectory(headgen)
endif()
