cmake_minimum_required(VERSION 3.25)
project(HydroServo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simulator of a hydraulic servo system with stick-slip friction")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HYDROSERVO_BUILD_GUI "Build the Qt Widgets GUI" ON)
option(HYDROSERVO_BUILD_TESTS "Build the tests" ON)
option(HYDROSERVO_BUILD_BENCH "Build the benchmarks" ON)
option(HYDROSERVO_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang++ only; see the fuzz preset)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
set(HS_QT_COMPONENTS Core Gui Svg Test) # Gui and Svg for the headless figures (ui/render)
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

add_subdirectory(model)
add_subdirectory(ui/render)
add_subdirectory(app)
if(HYDROSERVO_BUILD_GUI)
  add_subdirectory(ui)
endif()
if(HYDROSERVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HYDROSERVO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HYDROSERVO_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
