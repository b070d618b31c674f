# The morphkit CLI: one file per command over the library; messages and exit codes live here.
add_executable(morphkit_cli
  main.cpp
  huge_pages.cpp        # build/sample re-run with glibc.malloc.hugetlb=1 (docs/benchmarks.md)
  report.cpp
  terminal.cpp          # control characters escaped on a terminal (names from files)
  output_options.cpp    # --quiet, --verbose, --warnings-as-errors (README "Output for scripts and CI")
  cmd_build.cpp
  build_report.cpp      # build --report FILE.json (schema/build-report.schema.json)
  table_options.cpp     # every option of the table (morphkit/options.hpp) as a flag; the limit flags
  build_summary.cpp     # the size and capture lines after a build
  rig_options.cpp       # --rig, --write-rig and the rig report (docs/rig.md)
  engine_options.cpp    # --target-engine of build and inspect (docs/engines.md)
  cmd_inspect.cpp
  cmd_sample.cpp        # the spec evaluator of weight animations (docs/timeline.md)
  cmd_view.cpp          # runs tools/viewer/serve.mjs from the source tree (env MORPHKIT_VIEWER overrides)
  cmd_extract.cpp       # the editing commands (docs/editing.md)
  cmd_animate.cpp
  cmd_targets.cpp
  cmd_validate.cpp      # the pinned Khronos validator, run by node (tools/js/validate.mjs)
  cmd_options.cpp       # the option table as JSON
  cmd_batch.cpp)        # manifests of requests, in parallel child processes (docs/batch.md)
set_target_properties(morphkit_cli PROPERTIES OUTPUT_NAME morphkit RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(morphkit_cli PRIVATE MORPHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(morphkit_cli PRIVATE morphkit::morphkit CLI11::CLI11 nlohmann_json::nlohmann_json)
morphkit_warnings(morphkit_cli)

# Installed: bin/morphkit (finding a shared libmorphkit in ../lib), and the viewer with the three.js
# it serves under share/morphkit (cmd_view.cpp looks there first, relative to the executable).
set_target_properties(morphkit_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(MORPHKIT_INSTALL)
  install(TARGETS morphkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/viewer DESTINATION ${CMAKE_INSTALL_DATADIR}/morphkit/tools)
  # npm's copy (tools/setup.sh: npm ci); Babylon.js (babylon.html, 110 MB) stays in the source tree.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/node_modules/three/build ${PROJECT_SOURCE_DIR}/node_modules/three/examples
          DESTINATION ${CMAKE_INSTALL_DATADIR}/morphkit/node_modules/three OPTIONAL)
endif()
