configure_file(include/morphkit/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/version.hpp @ONLY)

# tinygltf alone in its own library: it takes ~20 s to compile and rarely changes.
add_library(morphkit_tinygltf OBJECT src/tinygltf_impl.cpp)
target_include_directories(morphkit_tinygltf PRIVATE /usr/include/stb)
target_link_libraries(morphkit_tinygltf PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(morphkit_tinygltf PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(morphkit STATIC
  src/obj_import.cpp
  src/triangulate.cpp
  src/mesh_build.cpp
  src/normals.cpp
  src/morph.cpp
  src/pipeline.cpp
  src/gltf_build.cpp
  src/gltf_write.cpp
  src/gltf_read.cpp
  src/inspect.cpp
  src/file_io.cpp
  $<TARGET_OBJECTS:morphkit_tinygltf>)
add_library(morphkit::morphkit ALIAS morphkit)
target_include_directories(morphkit
  PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include
  PRIVATE src /usr/include/stb)
target_link_libraries(morphkit
  PUBLIC glm::glm
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json Threads::Threads)
morphkit_warnings(morphkit)
