configure_file(include/morphkit/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/version.hpp @ONLY)

# tinygltf alone in its own library: it takes ~20 s to compile and rarely changes.
add_library(morphkit_tinygltf OBJECT src/gltf/tinygltf_impl.cpp)
target_include_directories(morphkit_tinygltf PRIVATE /usr/include/stb)
find_package(draco CONFIG REQUIRED)  # TINYGLTF_ENABLE_DRACO (reading Draco files); see below
target_link_libraries(morphkit_tinygltf PRIVATE nlohmann_json::nlohmann_json draco::draco)
set_target_properties(morphkit_tinygltf PROPERTIES POSITION_INDEPENDENT_CODE ON)

# One source file per pipeline stage, grouped by stage family (src/obj, src/mesh, src/anim, src/gltf,
# src/compress, src/io; docs/design.md); every .cpp under src/ except the tinygltf unit belongs here.
# They are compiled once, position-independent, into an object library: libmorphkit (static or
# shared, MORPHKIT_SHARED) is made of these objects, and so is morphkit_internal, the static
# library the unit tests and fuzz targets link (they call internal functions a shared build hides).
file(GLOB_RECURSE MORPHKIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM MORPHKIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/gltf/tinygltf_impl.cpp)
add_library(morphkit_objects OBJECT ${MORPHKIT_SOURCES})
set_target_properties(morphkit_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(morphkit_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  PRIVATE src /usr/include/stb)
# Compression (docs/compression.md): meshoptimizer 0.18 from Debian (CMake config, no pkg-config).
# Draco 1.5.5 from Debian: only its bitstream encoder/decoder (lib/src/draco_encode.cpp). Our tinygltf is
# compiled with hidden visibility, so Draco's own exported tinygltf copy never clashes with it.
find_package(meshoptimizer CONFIG REQUIRED)
set(MORPHKIT_PRIVATE_DEPS tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json Threads::Threads
    meshoptimizer::meshoptimizer draco::draco)
target_link_libraries(morphkit_objects PUBLIC glm::glm PRIVATE ${MORPHKIT_PRIVATE_DEPS})
morphkit_warnings(morphkit_objects)
# validate's default tools/js/validate.mjs (ValidateRequest::validatorScript): this checkout's.
set_source_files_properties(src/gltf/validate.cpp PROPERTIES COMPILE_DEFINITIONS MORPHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The public API is marked MORPHKIT_API (morphkit/export.hpp); everything else, tinygltf above all,
# stays hidden (CMAKE_CXX_VISIBILITY_PRESET hidden), so a shared libmorphkit exports the API only.
if(MORPHKIT_SHARED)
  set(MORPHKIT_KIND SHARED)
  set(MORPHKIT_SHARED_BOOL ON)
  set(MORPHKIT_API_DEFINITION "#define MORPHKIT_API __attribute__((visibility(\"default\")))")
else()
  set(MORPHKIT_KIND STATIC)
  set(MORPHKIT_SHARED_BOOL OFF)
  set(MORPHKIT_API_DEFINITION "#define MORPHKIT_API")
endif()
configure_file(include/morphkit/export.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/export.hpp @ONLY)

add_library(morphkit ${MORPHKIT_KIND} $<TARGET_OBJECTS:morphkit_objects> $<TARGET_OBJECTS:morphkit_tinygltf>)
add_library(morphkit::morphkit ALIAS morphkit)
# 0.x: any minor release may change the ABI, so the SONAME carries major.minor (libmorphkit.so.0.1).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(MORPHKIT_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(MORPHKIT_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(morphkit PROPERTIES LINKER_LANGUAGE CXX
  POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION ${MORPHKIT_SOVERSION} EXPORT_NAME morphkit)
target_include_directories(morphkit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(morphkit PUBLIC glm::glm PRIVATE ${MORPHKIT_PRIVATE_DEPS})
if(MORPHKIT_SHARED AND NOT (MORPHKIT_SANITIZE OR MORPHKIT_FUZZ))
  # No undefined symbols left for the consumer to supply (clang leaves the sanitizer runtime's to the executable).
  target_link_options(morphkit PRIVATE -Wl,--no-undefined)
endif()

# What tests, fuzz targets and benchmarks link: every symbol, and the internal headers (lib/src).
if(MORPHKIT_SHARED)
  add_library(morphkit_internal STATIC $<TARGET_OBJECTS:morphkit_objects> $<TARGET_OBJECTS:morphkit_tinygltf>)
  target_link_libraries(morphkit_internal PUBLIC glm::glm PRIVATE ${MORPHKIT_PRIVATE_DEPS})
  target_include_directories(morphkit_internal PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include)
else()
  add_library(morphkit_internal INTERFACE)
  target_link_libraries(morphkit_internal INTERFACE morphkit)
endif()
target_include_directories(morphkit_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# JSON Schemas compiled in from schema/ (one source of truth; editing a schema re-runs CMake):
# generated/<HEADER> defines morphkit::<CONSTANT> as the file's text. valijson is header-only
# (Debian libvalijson-dev).
function(morphkit_embed_schema schema header constant)
  set(file ${PROJECT_SOURCE_DIR}/schema/${schema})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} MORPHKIT_SCHEMA_TEXT)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/${header}
    CONTENT "// Generated by lib/CMakeLists.txt from schema/${schema}: do not edit.\n#pragma once\nnamespace morphkit {\ninline constexpr const char* ${constant} = R\"morphkit_schema(@MORPHKIT_SCHEMA_TEXT@)morphkit_schema\";\n}\n"
    @ONLY)
endfunction()
morphkit_embed_schema(timeline.schema.json timeline_schema.hpp kTimelineSchema)          # docs/timeline.md
morphkit_embed_schema(capture-map.schema.json capture_map_schema.hpp kCaptureMapSchema)  # docs/capture.md
morphkit_embed_schema(speech-map.schema.json speech_map_schema.hpp kSpeechMapSchema)     # docs/speech.md
morphkit_embed_schema(materials.schema.json materials_schema.hpp kMaterialsSchema)       # docs/materials.md
morphkit_embed_schema(rig.schema.json rig_schema.hpp kRigSchema)                         # docs/rig.md
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
target_include_directories(morphkit_objects SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${VALIJSON_INCLUDE_DIR})

# Installed: the library, its public headers (the generated version.hpp and export.hpp too), the
# exported CMake package morphkit::morphkit and a pkg-config file (docs/library.md).
if(MORPHKIT_INSTALL)
  install(TARGETS morphkit EXPORT morphkitTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/morphkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/version.hpp
                ${CMAKE_CURRENT_BINARY_DIR}/include/morphkit/export.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/morphkit)
  set(MORPHKIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/morphkit)
  install(EXPORT morphkitTargets NAMESPACE morphkit:: DESTINATION ${MORPHKIT_CMAKE_DIR})
  include(CMakePackageConfigHelpers)
  configure_package_config_file(morphkitConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/morphkitConfig.cmake
    INSTALL_DESTINATION ${MORPHKIT_CMAKE_DIR})
  # 0.x: only the same minor version is compatible (as the SONAME says).
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(MORPHKIT_COMPATIBILITY SameMinorVersion)
  else()
    set(MORPHKIT_COMPATIBILITY SameMajorVersion)
  endif()
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/morphkitConfigVersion.cmake
    COMPATIBILITY ${MORPHKIT_COMPATIBILITY})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/morphkitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/morphkitConfigVersion.cmake
          DESTINATION ${MORPHKIT_CMAKE_DIR})
  # pkg-config: a static library needs its dependencies on every link, so the static install names
  # them in Requires/Libs and a plain `pkg-config --libs morphkit` links (issue 25); the shared one
  # keeps them to itself.
  if(MORPHKIT_SHARED)
    set(MORPHKIT_PC_REQUIRES "glm")
    set(MORPHKIT_PC_LIBS "")
  else()
    set(MORPHKIT_PC_REQUIRES "glm tinyobjloader draco")
    set(MORPHKIT_PC_LIBS " -lmeshoptimizer -pthread")  # meshoptimizer has no .pc file on Debian 12
  endif()
  configure_file(morphkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/morphkit.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/morphkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
