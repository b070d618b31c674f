add_executable(morphkit_cli main.cpp cmd_build.cpp cmd_inspect.cpp report.cpp)
set_target_properties(morphkit_cli PROPERTIES OUTPUT_NAME morphkit RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(morphkit_cli PRIVATE morphkit::morphkit CLI11::CLI11 nlohmann_json::nlohmann_json)
morphkit_warnings(morphkit_cli)
