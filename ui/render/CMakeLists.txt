# hs_render: headless static figures (QImage + QPainter, SVG through QSvgGenerator). Qt Gui and
# Qt Svg only, no Widgets and no Charts, so that hydroservo-cli can draw without a display.
add_library(hs_render STATIC
  figurestyle.hpp
  decimate.cpp decimate.hpp
  figurerenderer.cpp figurerenderer.hpp
  figurewindow.cpp figurewindow.hpp
)
# Included by path from ui/: "render/figurerenderer.hpp".
target_include_directories(hs_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hs_render
  PUBLIC hs_model Qt6::Gui
  PRIVATE Qt6::Svg hs_warnings)
