configure_file(include/morphkit/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/version.hpp @ONLY)

# tinygltf alone in its own library: it takes ~20 s to compile and rarely changes.
add_library(morphkit_tinygltf OBJECT src/tinygltf_impl.cpp)
target_include_directories(morphkit_tinygltf PRIVATE /usr/include/stb)
target_link_libraries(morphkit_tinygltf PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(morphkit_tinygltf PROPERTIES POSITION_INDEPENDENT_CODE ON)

# One source file per pipeline stage; every .cpp in src/ except the tinygltf unit belongs here.
file(GLOB MORPHKIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM MORPHKIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/tinygltf_impl.cpp)
add_library(morphkit STATIC ${MORPHKIT_SOURCES}
  $<TARGET_OBJECTS:morphkit_tinygltf>)
add_library(morphkit::morphkit ALIAS morphkit)
target_include_directories(morphkit
  PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include
  PRIVATE src /usr/include/stb)
target_link_libraries(morphkit
  PUBLIC glm::glm
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json Threads::Threads)
morphkit_warnings(morphkit)
