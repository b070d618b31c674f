cmake_minimum_required(VERSION 3.25)
project(morphkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Hidden visibility keeps our tinygltf copy from binding to the one Debian's libdraco exports.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Package names live in tools/packages.txt; the CMake names here are the ones that work on Debian 12.
find_package(glm CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)  # no version: Debian's reads "2rc10"
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
function(morphkit_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow)
endfunction()

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 CONFIG REQUIRED)
  include(Catch)
endif()

add_subdirectory(lib)
add_subdirectory(tools)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
