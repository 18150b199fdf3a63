# What the CLI's commands share (options, outputs, runs, interrupts), compiled once for
# hydroservo-cli and hydroservo-figures. QtCore only.
add_library(hs_cli_common STATIC cli_common.cpp cli_common.hpp cli.hpp
  # The map command, also in hydroservo-figures (map --png).
  cli_map.cpp cli_commands.hpp)
target_include_directories(hs_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hs_cli_common PUBLIC hs_model Qt6::Core PRIVATE hs_warnings)

# hydroservo-cli: headless, links the model and QtCore only (command-line parsing).
add_executable(hydroservo-cli cli_main.cpp cli.cpp cli.hpp cli_commands.hpp cli_sweep.cpp cli_batch.cpp cli_freqresp.cpp cli_fit.cpp cli_lesson.cpp)
target_compile_definitions(hydroservo-cli PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")
target_link_libraries(hydroservo-cli PRIVATE hs_cli_common hs_model Qt6::Core nlohmann_json::nlohmann_json hs_warnings)
add_dependencies(hydroservo-cli hs_presets hs_lessons hydroservo-figures)
install(TARGETS hydroservo-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# hydroservo-figures: `hydroservo-cli figures` and `hydroservo-cli animate` (Qt Gui on the offscreen platform, no Widgets), a
# separate executable so that the CLI's other commands do not load Qt Gui.
add_executable(hydroservo-figures figures_main.cpp cli_figures.cpp cli_animate.cpp cli_mapfigure.cpp cli_render.hpp cli_commands.hpp)
target_compile_definitions(hydroservo-figures PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")
target_link_libraries(hydroservo-figures PRIVATE hs_cli_common hs_model hs_render Qt6::Core Qt6::Gui
  nlohmann_json::nlohmann_json hs_warnings)
add_dependencies(hydroservo-figures hs_presets)
install(TARGETS hydroservo-figures RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# hydroservo: the GUI.
if(HYDROSERVO_BUILD_GUI)
  add_executable(hydroservo gui_main.cpp gui_script.cpp gui_script.hpp)
  target_compile_definitions(hydroservo PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")
  target_link_libraries(hydroservo PRIVATE hs_ui Qt6::Widgets hs_warnings)
  add_dependencies(hydroservo hs_presets hs_lessons)
  install(TARGETS hydroservo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/resources/hydroservo.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/hydroservo.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
