# The Python module `hydroservo` (pybind11 from Debian): the C++ part `hydroservo._core` and the
# package's Python files, laid out in <build>/python/hydroservo so that PYTHONPATH=<build>/python
# imports it from the build tree, and installed into the site directory of the interpreter it was
# built for (HYDROSERVO_PYTHON_INSTALL_DIR, under the install prefix: /usr/local/lib/python3.11/dist-packages
# with Debian's /usr/bin/python3 and the default prefix).
#
# The interpreter: Python3_EXECUTABLE when given, else Debian's /usr/bin/python3 when it exists
# (these machines put another python3 first on PATH, without Debian's numpy and pandas), else the
# first python3 found.
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the hydroservo module")
elseif(DEFINED Python3_EXECUTABLE AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "The Python interpreter of the hydroservo module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: not built (needs python3-dev and pybind11-dev: tools/install-deps.sh)")
  set(HS_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "Python module: built for ${Python_EXECUTABLE} (${Python_VERSION})")
set(HS_PYTHON_BUILT ON PARENT_SCOPE)
set(HS_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

set(HS_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hydroservo)
pybind11_add_module(hs_python_core MODULE src/module.cpp src/convert.cpp src/convert.hpp src/map.cpp src/map.hpp
  src/watch.hpp)
set_target_properties(hs_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${HS_PYTHON_PACKAGE_DIR})
target_link_libraries(hs_python_core PRIVATE hs_model hs_warnings)
target_compile_definitions(hs_python_core PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied beside the extension (hs_python ALL).
file(GLOB HS_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hydroservo/*.py)
add_custom_target(hs_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HS_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${HS_PYTHON_FILES} ${HS_PYTHON_PACKAGE_DIR}
  DEPENDS ${HS_PYTHON_FILES} hs_python_core
  COMMENT "Copying the hydroservo Python package")
add_dependencies(hs_python hs_presets)

# Where the package is installed: the interpreter's platform site directory for the install prefix.
if(NOT HYDROSERVO_PYTHON_INSTALL_DIR)
  # Debian's default scheme (posix_local) for the prefix /usr/local, where /usr/bin/python3 looks;
  # the plain prefix scheme for any other prefix (then PYTHONPATH names it).
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sys, sysconfig; p = sys.argv[1].rstrip('/'); d = sysconfig.get_path('platlib'); print(d if d.startswith(p + '/lib/') else sysconfig.get_path('platlib', 'posix_prefix', vars={'base': p, 'platbase': p}))"
      ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE HS_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  # Relative to the prefix, so that `cmake --install --prefix P` puts it under P too.
  file(RELATIVE_PATH HS_PYTHON_SITE_RELATIVE ${CMAKE_INSTALL_PREFIX} ${HS_PYTHON_SITE})
  set(HYDROSERVO_PYTHON_INSTALL_DIR ${HS_PYTHON_SITE_RELATIVE} CACHE STRING
      "Where cmake --install puts the hydroservo package (relative: under the install prefix)")
endif()
set(HS_PYTHON_SITE_DIR ${HYDROSERVO_PYTHON_INSTALL_DIR} PARENT_SCOPE)
install(TARGETS hs_python_core LIBRARY DESTINATION ${HYDROSERVO_PYTHON_INSTALL_DIR}/hydroservo)
install(FILES ${HS_PYTHON_FILES} DESTINATION ${HYDROSERVO_PYTHON_INSTALL_DIR}/hydroservo)

# The pytest suite (python/tests), run by ctest with the build tree's package first on the path.
if(HYDROSERVO_BUILD_TESTS)
  add_test(NAME tst_python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(tst_python PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HYDROSERVO_PRESET_DIR=${HS_PRESET_BUILD_DIR};HS_CLI=$<TARGET_FILE:hydroservo-cli>;PYTHONDONTWRITEBYTECODE=1")
endif()
