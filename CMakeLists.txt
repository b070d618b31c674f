cmake_minimum_required(VERSION 3.25)
project(morphkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Hidden visibility keeps our tinygltf copy from binding to the one Debian's libdraco exports.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
include(GNUInstallDirs)

# Embedding (docs/library.md): libmorphkit static (default) or shared, the CLI, the install rules and
# the Python module can each be switched off.
option(MORPHKIT_SHARED "Build libmorphkit as a shared library (libmorphkit.so.MAJOR.MINOR)" ${BUILD_SHARED_LIBS})
option(MORPHKIT_CLI "Build the morphkit command-line tool and the sample generator" ON)
option(MORPHKIT_INSTALL "Generate install rules (library, headers, CMake package, pkg-config, CLI, viewer)" ON)
option(MORPHKIT_PYTHON "Build the Python module (pybind11; needs pybind11-dev and python3-dev)" ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Sanitizer and fuzz builds (docs/testing.md; tools/test.sh builds build-asan, tools/fuzz.sh builds build-fuzz).
# Every target, the library included, gets the same flags; any report is fatal (no recovery).
option(MORPHKIT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer, reports fatal" OFF)
option(MORPHKIT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies MORPHKIT_SANITIZE)" OFF)
if(MORPHKIT_SANITIZE OR MORPHKIT_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MORPHKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MORPHKIT_FUZZ needs clang++ (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++ ...")
  endif()
  # Coverage instrumentation for the library; the fuzz executables link libFuzzer (-fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link)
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

if(BUILD_TESTING AND NOT MORPHKIT_CLI)
  message(FATAL_ERROR "the tests run the CLI: configure with -DBUILD_TESTING=OFF when -DMORPHKIT_CLI=OFF")
endif()

add_subdirectory(lib)
if(MORPHKIT_CLI)
  add_subdirectory(tools)
endif()
if(MORPHKIT_PYTHON)
  add_subdirectory(python)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(MORPHKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
