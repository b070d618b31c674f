# morphkit-headgen: procedural generic head with FACS action units, ARKit shapes and the six
# Ekman expressions (writes OBJs + PNG renders). Expects glm (and Catch2 for
# the tests) to have been found by the parent project.

find_path(MORPHKIT_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

add_library(morphkit_headgen STATIC head.cpp arkit.cpp render.cpp)
target_include_directories(morphkit_headgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(morphkit_headgen SYSTEM PRIVATE ${MORPHKIT_STB_INCLUDE_DIR})
target_link_libraries(morphkit_headgen PUBLIC glm::glm)
target_compile_features(morphkit_headgen PUBLIC cxx_std_17)

add_executable(morphkit-headgen main.cpp)
target_link_libraries(morphkit-headgen PRIVATE morphkit_headgen)

set(_headgen_warn_targets morphkit_headgen morphkit-headgen)

set(MORPHKIT_HEADGEN_SAMPLES ${CMAKE_CURRENT_SOURCE_DIR}/../../samples/head)
get_filename_component(MORPHKIT_HEADGEN_SAMPLES ${MORPHKIT_HEADGEN_SAMPLES} ABSOLUTE)
get_filename_component(MORPHKIT_HEADGEN_IMAGES ${CMAKE_CURRENT_SOURCE_DIR}/../../docs/images ABSOLUTE)

# Regenerate the committed samples in the source tree. The pictures in docs/images come from the
# viewer (tools/viewer/render.mjs, docs/viewer.md "Pictures"), which draws the eyes' texture; the
# generator's own rasteriser (morphkit-headgen --render DIR) draws flat material colours only.
add_custom_target(headgen-update-samples
  COMMAND morphkit-headgen ${MORPHKIT_HEADGEN_SAMPLES}
  COMMENT "Regenerating samples/head"
  VERBATIM)

# Regenerate into the build tree and compare byte-for-byte with samples/head.
set(_headgen_check_cmd ${CMAKE_COMMAND}
  -DGENERATOR=$<TARGET_FILE:morphkit-headgen>
  -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/headgen-check
  -DSAMPLES_DIR=${MORPHKIT_HEADGEN_SAMPLES}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_samples.cmake)
add_custom_target(headgen-check-samples COMMAND ${_headgen_check_cmd} VERBATIM)

if(BUILD_TESTING)
  add_executable(headgen_test ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/headgen_test.cpp)
  target_link_libraries(headgen_test PRIVATE morphkit_headgen Catch2::Catch2)
  list(APPEND _headgen_warn_targets headgen_test)
  add_test(NAME headgen_test COMMAND headgen_test)
  add_test(NAME headgen_samples_up_to_date COMMAND ${_headgen_check_cmd})
endif()

foreach(_t IN LISTS _headgen_warn_targets)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${_t} PRIVATE -Wall -Wextra -Wshadow)
  endif()
endforeach()
