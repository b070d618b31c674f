# Unit tests: one file per stage, tiny fixtures built in code.
# Every tests/*_test.cpp is a unit test file of the library (headgen_test.cpp belongs to tools/headgen).
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM UNIT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/headgen_test.cpp)
add_executable(morphkit_tests test_main.cpp ${UNIT_TESTS})
target_link_libraries(morphkit_tests PRIVATE morphkit_internal Catch2::Catch2)
target_compile_definitions(morphkit_tests PRIVATE MORPHKIT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
morphkit_warnings(morphkit_tests)
catch_discover_tests(morphkit_tests)

# End-to-end tests: the CLI on real files, every output through the Khronos validator and three.js.
find_program(NODE node REQUIRED)
function(morphkit_node_test name file)
  add_test(NAME ${name} COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${file}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "MORPHKIT_BIN=$<TARGET_FILE:morphkit_cli>" TIMEOUT 900)
endfunction()
# Every tests/e2e/*.test.mjs is one ctest test.
file(GLOB E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.test.mjs)
foreach(file ${E2E_TESTS})
  get_filename_component(stem ${file} NAME_WE)
  morphkit_node_test(e2e_${stem} ${stem}.test.mjs)
endforeach()
# The raw-stream codec runner that e2e_meshopt_v1 compares with npm meshoptimizer 1.3.0.
add_executable(meshopt_v1_tool meshopt_v1_tool.cpp)
target_link_libraries(meshopt_v1_tool PRIVATE morphkit_internal)
morphkit_warnings(meshopt_v1_tool)
set_tests_properties(e2e_meshopt_v1 PROPERTIES ENVIRONMENT
  "MORPHKIT_BIN=$<TARGET_FILE:morphkit_cli>;MESHOPT_V1_TOOL=$<TARGET_FILE:meshopt_v1_tool>")
add_test(NAME js_tools COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/tools/js/selftest.test.mjs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The hostile-input catalogue (tests/hostile, docs/testing.md) against this build's CLI: every
# case under 20 s and the memory bound (1 GB). Under ASan both are wider: its shadow memory counts
# in RSS (3 GB), and it runs 2-3x slower (60 s: the million-material MTL took 20 s under load).
if(MORPHKIT_SANITIZE OR MORPHKIT_FUZZ)
  set(MORPHKIT_HOSTILE_RSS_MB 3072)
  set(MORPHKIT_HOSTILE_TIMEOUT 60)
else()
  set(MORPHKIT_HOSTILE_RSS_MB 1024)
  set(MORPHKIT_HOSTILE_TIMEOUT 20)
endif()
add_test(NAME hostile COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.test.mjs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(hostile PROPERTIES
  ENVIRONMENT "MORPHKIT_BIN=$<TARGET_FILE:morphkit_cli>;MORPHKIT_HOSTILE_RSS_MB=${MORPHKIT_HOSTILE_RSS_MB};MORPHKIT_HOSTILE_TIMEOUT=${MORPHKIT_HOSTILE_TIMEOUT}"
  TIMEOUT 3000)

# The installed package (tests/consumer/run.sh, docs/library.md): this build and a library-only build
# of the other linkage installed into prefixes; the docs' and README's examples built against each
# with find_package and with pkg-config, run, their .glb files validated; `nm -D` of the shared library.
if(MORPHKIT_INSTALL)
  add_test(NAME consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(consumer PROPERTIES TIMEOUT 3600 PROCESSORS 2)
endif()
