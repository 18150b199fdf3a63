cmake_minimum_required(VERSION 3.25)
project(HydroServo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simulator of a hydraulic servo system with stick-slip friction")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)

# Compiler cache (Debian's ccache), used when it is installed (docs/testing.md, "The compiler
# cache"). Absolute paths under the source tree are rewritten relative to it and the working
# directory is left out of the hash, so every clone and build folder of the same sources (a
# developer's tree, CI's clean clone, the fresh-machine chroot, a second worktree) shares one
# cache. The price: a cached object's debug info names the folder that first compiled it.
option(HYDROSERVO_CCACHE "Compile through ccache when it is installed" ON)
if(HYDROSERVO_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(HS_CCACHE_PROGRAM ccache)
  if(HS_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${HS_CCACHE_PROGRAM})
  endif()
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HYDROSERVO_BUILD_GUI "Build the Qt Widgets GUI" ON)
option(HYDROSERVO_BUILD_TESTS "Build the tests" ON)
option(HYDROSERVO_BUILD_BENCH "Build the benchmarks" ON)
# The Python module (python/): on by default where pybind11 and Python's headers are installed;
# off in the sanitizer builds (a sanitized extension cannot load into a plain interpreter).
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(HS_PYTHON_DEFAULT OFF)
else()
  set(HS_PYTHON_DEFAULT ON)
endif()
option(HYDROSERVO_BUILD_PYTHON "Build the Python module hydroservo (needs pybind11-dev and python3-dev)" ${HS_PYTHON_DEFAULT})
option(HYDROSERVO_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang++ only; see the fuzz preset)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
# NLopt (Debian's libnlopt-cxx-dev: nlopt.hpp and NLopt::nlopt_cxx), for the fit (model/fit.cpp).
# Debian ships two NLoptConfig.cmake (cmake/nlopt and cmake/nlopt_cxx); either target carries the
# C API that nlopt.hpp wraps inline.
find_package(NLopt 2.7 REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(HS_NLOPT NLopt::nlopt_cxx)
else()
  set(HS_NLOPT NLopt::nlopt)
endif()
set(HS_QT_COMPONENTS Core Gui Svg Test) # Gui and Svg for the headless figures (render/)
if(HYDROSERVO_BUILD_GUI)
  list(APPEND HS_QT_COMPONENTS Widgets Charts)
endif()
find_package(Qt6 6.4 REQUIRED COMPONENTS ${HS_QT_COMPONENTS})

# Warnings, per target.
add_library(hs_warnings INTERFACE)
target_compile_options(hs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# Data files (resources/presets/*.json, resources/lessons/*.json): copied beside the built
# executables (<build>/share/hydroservo/KIND, target hs_KIND), installed beside the installed ones.
function(hs_data_files kind)
  set(build_dir ${CMAKE_BINARY_DIR}/share/hydroservo/${kind})
  file(GLOB files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/resources/${kind}/*.json)
  set(copy)
  if(files)
    set(copy COMMAND ${CMAKE_COMMAND} -E copy_if_different ${files} ${build_dir})
  endif()
  add_custom_target(hs_${kind} ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${build_dir}
    ${copy}
    DEPENDS ${files}
    COMMENT "Copying ${kind}")
  install(FILES ${files} DESTINATION ${CMAKE_INSTALL_DATADIR}/hydroservo/${kind})
endfunction()
set(HS_PRESET_BUILD_DIR ${CMAKE_BINARY_DIR}/share/hydroservo/presets)
set(HS_LESSON_BUILD_DIR ${CMAKE_BINARY_DIR}/share/hydroservo/lessons)
hs_data_files(presets)
hs_data_files(lessons)

if(HYDROSERVO_BUILD_TESTS)
  enable_testing()   # before python/, which adds tst_python
endif()
add_subdirectory(model)
add_subdirectory(render)
add_subdirectory(app)
set(HS_PYTHON_BUILT OFF)
if(HYDROSERVO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(HYDROSERVO_BUILD_GUI)
  add_subdirectory(ui)
endif()
if(HYDROSERVO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HYDROSERVO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HYDROSERVO_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
