# cmake -DGENERATOR=... -DOUT_DIR=... -DSAMPLES_DIR=... -P check_samples.cmake
# Regenerates the head samples into OUT_DIR and compares them byte-for-byte
# with the committed SAMPLES_DIR (same file set, same contents), subfolders
# included: the action units in au/ and the ARKit shapes in arkit/.
foreach(v GENERATOR OUT_DIR SAMPLES_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_samples.cmake: ${v} not set")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT_DIR}")
execute_process(COMMAND "${GENERATOR}" "${OUT_DIR}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "morphkit-headgen failed (${rc})")
endif()
file(GLOB_RECURSE generated RELATIVE "${OUT_DIR}" "${OUT_DIR}/*")
file(GLOB_RECURSE committed RELATIVE "${SAMPLES_DIR}" "${SAMPLES_DIR}/*.obj" "${SAMPLES_DIR}/*.mtl"
     "${SAMPLES_DIR}/*.png")
list(SORT generated)
list(SORT committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "samples/head file set differs.\n generated: ${generated}\n committed: ${committed}\n"
                      "Run: cmake --build <build> --target headgen-update-samples")
endif()
set(bad "")
foreach(f IN LISTS generated)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT_DIR}/${f}" "${SAMPLES_DIR}/${f}"
                  RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    list(APPEND bad "${f}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "samples/head out of date: ${bad}\n"
                      "Run: cmake --build <build> --target headgen-update-samples")
endif()
list(LENGTH generated n)
message(STATUS "samples/head up to date (${n} files)")
