# A program that uses an installed morphkit, as a new user's project would (tests/consumer/run.sh
# configures it against a prefix). The sources are the examples of docs/library.md and README.md,
# cut out of the Markdown by run.sh, so the documented code is the code that is compiled and run.
cmake_minimum_required(VERSION 3.25)
project(morphkit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(morphkit 0.1 CONFIG REQUIRED)

set(EXAMPLES_DIR "" CACHE PATH "Folder holding the extracted examples (library_example.cpp, readme_example.cpp)")
foreach(name library_example readme_example)
  add_executable(${name} ${EXAMPLES_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE morphkit::morphkit)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
endforeach()
# Not a documentation example: Draco's encoder and our tinygltf's Draco decoding in one process.
add_executable(draco_check draco_check.cpp)
target_link_libraries(draco_check PRIVATE morphkit::morphkit)
