# The Python module (docs/library.md): pybind11 from Debian (pybind11-dev), built against this tree's
# libmorphkit. build/python/morphkit is importable as it is (PYTHONPATH=build/python); `cmake --install`
# puts it into PREFIX/lib/pythonX.Y/site-packages (MORPHKIT_PYTHON_DIR).
# Debian's python3: pybind11, numpy and pytest come from Debian's packages (tools/packages.txt), not
# from another Python first on PATH (pyenv, a venv). -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "morphkit: no Python module (pybind11-dev or python3-dev missing; tools/setup.sh installs them)")
  return()
endif()

pybind11_add_module(morphkit_python MODULE module.cpp)
set_target_properties(morphkit_python PROPERTIES
  OUTPUT_NAME _morphkit
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/morphkit
  # site-packages/morphkit -> PREFIX/lib, where a shared libmorphkit is installed
  INSTALL_RPATH "$ORIGIN/../../..")
target_link_libraries(morphkit_python PRIVATE morphkit::morphkit)
morphkit_warnings(morphkit_python)
# The pure-Python part, next to the extension in the build tree.
add_custom_command(TARGET morphkit_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/morphkit/__init__.py
          ${CMAKE_CURRENT_BINARY_DIR}/morphkit/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/morphkit/dask.py
          ${CMAKE_CURRENT_BINARY_DIR}/morphkit/dask.py
  VERBATIM)

set(MORPHKIT_PYTHON_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the morphkit package, relative to the prefix")
if(MORPHKIT_INSTALL)
  install(TARGETS morphkit_python LIBRARY DESTINATION ${MORPHKIT_PYTHON_DIR}/morphkit)
  install(FILES morphkit/__init__.py morphkit/dask.py DESTINATION ${MORPHKIT_PYTHON_DIR}/morphkit)
endif()

# pytest (python/tests), from ctest: the README's test command runs it.
if(BUILD_TESTING)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MORPHKIT_BIN=$<TARGET_FILE:morphkit_cli>")
endif()
