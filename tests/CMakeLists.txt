# Qt Test executables registered with CTest; run headless (QT_QPA_PLATFORM=offscreen, QT_SCALE_FACTOR=1).
set(CMAKE_AUTOMOC ON)
set(HS_TEST_ENV "QT_QPA_PLATFORM=offscreen;QT_SCALE_FACTOR=1;HYDROSERVO_PRESET_DIR=${HS_PRESET_BUILD_DIR}")

function(hs_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${ARG_LIBS} hs_warnings)
  target_compile_definitions(${name} PRIVATE
    HS_PRESET_DIR="${HS_PRESET_BUILD_DIR}"
    HS_LESSON_DIR="${HS_LESSON_BUILD_DIR}"
    HS_CLI_PATH="$<TARGET_FILE:hydroservo-cli>")
  add_dependencies(${name} hs_presets hs_lessons)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${HS_TEST_ENV}" TIMEOUT 600)
endfunction()

# --- model and physics (no Qt Widgets) ---
hs_add_test(tst_parameters SOURCES tst_parameters.cpp LIBS hs_model)
hs_add_test(tst_physics SOURCES tst_physics.cpp LIBS hs_model)
hs_add_test(tst_events SOURCES tst_events.cpp LIBS hs_model)
hs_add_test(tst_analysis SOURCES tst_analysis.cpp LIBS hs_model)
hs_add_test(tst_paper SOURCES tst_paper.cpp LIBS hs_model)
hs_add_test(tst_linear SOURCES tst_linear.cpp LIBS hs_model)
hs_add_test(tst_friction SOURCES tst_friction.cpp LIBS hs_model)
hs_add_test(tst_friction_ladder SOURCES tst_friction_ladder.cpp model_support.hpp cli_support.hpp LIBS hs_model)
add_dependencies(tst_friction_ladder hydroservo-cli)
hs_add_test(tst_lugre SOURCES tst_lugre.cpp LIBS hs_model)
hs_add_test(tst_study SOURCES tst_study.cpp LIBS hs_model)
hs_add_test(tst_frequency_response SOURCES tst_frequency_response.cpp LIBS hs_model)

# --- scenario files, CSV, units, CLI ---
hs_add_test(tst_scenario SOURCES tst_scenario.cpp LIBS hs_model)
hs_add_test(tst_units SOURCES tst_units.cpp LIBS hs_model)
hs_add_test(tst_lesson SOURCES tst_lesson.cpp cli_support.hpp LIBS hs_model)
add_dependencies(tst_lesson hydroservo-cli)
hs_add_test(tst_physical SOURCES tst_physical.cpp LIBS hs_model)
hs_add_test(tst_measurement SOURCES tst_measurement.cpp model_support.hpp LIBS hs_model)
hs_add_test(tst_fit SOURCES tst_fit.cpp fit_case.hpp LIBS hs_model)
hs_add_test(tst_csv SOURCES tst_csv.cpp LIBS hs_model)
hs_add_test(tst_atomic_file SOURCES tst_atomic_file.cpp small_disk.hpp LIBS hs_model)
hs_add_test(tst_cli SOURCES tst_cli.cpp LIBS hs_model)
add_dependencies(tst_cli hydroservo-cli)
hs_add_test(tst_cli_outputs SOURCES tst_cli_outputs.cpp cli_support.hpp small_disk.hpp LIBS hs_model)
target_compile_definitions(tst_cli_outputs PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_cli_outputs hydroservo-cli)
hs_add_test(tst_cli_physical SOURCES tst_cli_physical.cpp LIBS hs_model)
add_dependencies(tst_cli_physical hydroservo-cli)
hs_add_test(tst_cli_study SOURCES tst_cli_study.cpp LIBS hs_model Qt6::Gui)
add_dependencies(tst_cli_study hydroservo-cli)
hs_add_test(tst_render SOURCES tst_render.cpp LIBS hs_render Qt6::Gui)
hs_add_test(tst_slides SOURCES tst_slides.cpp image_support.hpp LIBS hs_render Qt6::Gui)
hs_add_test(tst_slides_xy SOURCES tst_slides_xy.cpp image_support.hpp LIBS hs_render Qt6::Gui)

# --- installation: the installed programs, run from elsewhere, find their presets ---
add_test(NAME tst_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
  ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} $<BOOL:${HYDROSERVO_BUILD_GUI}>)
set_tests_properties(tst_install PROPERTIES TIMEOUT 600)

# --- the README's own commands: every command of its sh blocks run headless (or skipped by the
# script's list, with the reason), exit status 0 and the outputs it names present. Not in the
# sanitizer builds: it checks the README against the programs, which the default build does, and
# its renders, animation and fit would take minutes there.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME tst_readme COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE_DIR:hydroservo-cli>)
  set_tests_properties(tst_readme PROPERTIES ENVIRONMENT "${HS_TEST_ENV}" TIMEOUT 600)
endif()

# --- GUI --- (only when the GUI is built)
if(NOT HYDROSERVO_BUILD_GUI)
  return()
endif()
hs_add_test(tst_gui SOURCES tst_gui.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_model SOURCES tst_gui_model.cpp LIBS hs_ui)
add_dependencies(tst_gui_model hydroservo-cli)
hs_add_test(tst_gui_perf SOURCES tst_gui_perf.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_responsive SOURCES tst_gui_responsive.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_study SOURCES tst_gui_study.cpp LIBS hs_ui Qt6::Widgets Qt6::Charts)
add_dependencies(tst_gui_study hydroservo-cli)
hs_add_test(tst_gui_friction SOURCES tst_gui_friction.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_charts SOURCES tst_gui_charts.cpp LIBS hs_ui Qt6::Widgets Qt6::Charts)
hs_add_test(tst_gui_layout SOURCES tst_gui_layout.cpp LIBS hs_ui Qt6::Widgets Qt6::Charts)
hs_add_test(tst_gui_input SOURCES tst_gui_input.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_window_digest SOURCES tst_window_digest.cpp LIBS hs_ui)
hs_add_test(tst_servo_maps SOURCES tst_servo_maps.cpp LIBS hs_ui)
hs_add_test(tst_gui_servo SOURCES tst_gui_servo.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_timeline SOURCES tst_timeline.cpp gui_support.hpp LIBS hs_ui Qt6::Widgets)
target_compile_definitions(tst_timeline PRIVATE HS_GUI_PATH="$<TARGET_FILE:hydroservo>")
add_dependencies(tst_timeline hydroservo)
hs_add_test(tst_timeline_strip SOURCES tst_timeline_strip.cpp gui_support.hpp LIBS hs_ui Qt6::Widgets)
target_compile_definitions(tst_timeline_strip PRIVATE HS_GUI_PATH="$<TARGET_FILE:hydroservo>")
add_dependencies(tst_timeline_strip hydroservo)
hs_add_test(tst_gui_measured SOURCES tst_gui_measured.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_slides SOURCES tst_gui_slides.cpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_gui_fit SOURCES tst_gui_fit.cpp gui_support.hpp model_support.hpp LIBS hs_ui Qt6::Widgets)
hs_add_test(tst_lesson_gui SOURCES tst_lesson_gui.cpp gui_support.hpp LIBS hs_ui Qt6::Widgets)
target_compile_definitions(tst_lesson_gui PRIVATE HS_GUI_PATH="$<TARGET_FILE:hydroservo>")
add_dependencies(tst_lesson_gui hydroservo)
