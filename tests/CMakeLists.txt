# Unit tests: one file per stage, tiny fixtures built in code.
add_executable(morphkit_tests
  test_main.cpp
  obj_import_test.cpp)
target_link_libraries(morphkit_tests PRIVATE morphkit::morphkit Catch2::Catch2)
target_include_directories(morphkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
morphkit_warnings(morphkit_tests)
catch_discover_tests(morphkit_tests)
