# hs_render: headless static figures, slides (figures with the animated servo) and animations
# (QImage + QPainter, SVG through QSvgGenerator, PDF through QPdfWriter). Qt Gui and
# Qt Svg only, no Widgets and no Charts, so that hydroservo-cli can draw without a display.
add_library(hs_render STATIC
  figurestyle.hpp
  decimate.cpp decimate.hpp
  figurerenderer.cpp figurerenderer.hpp figureencode.cpp
  mapfigure.cpp mapfigure.hpp
  figurewindow.cpp figurewindow.hpp
  slide.cpp slide.hpp
  xyfigure.cpp xyfigure.hpp
  animation.cpp animation.hpp
  # The animated servo's scene and picture, headless too (slides, animation frames).
  ../servo/servomaps.cpp ../servo/servomaps.hpp
  ../servo/servoscene.cpp ../servo/servoscene.hpp
  ../servo/servopainter.cpp ../servo/servopainter.hpp
)
# Included by path from ui/: "render/figurerenderer.hpp".
target_include_directories(hs_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hs_render
  PUBLIC hs_model Qt6::Gui
  PRIVATE Qt6::Svg Threads::Threads hs_warnings)
