# hs_render: headless static figures, slides (figures with the animated servo) and animations
# (QImage + QPainter, SVG through QSvgGenerator, PDF through QPdfWriter). Qt Gui and
# Qt Svg only, no Widgets and no Charts, so that hydroservo-cli can draw without a display; built
# with HYDROSERVO_BUILD_GUI=OFF too. It sits below ui/: nothing here includes a ui/ header.
add_library(hs_render STATIC
  qtext.hpp
  figurestyle.hpp
  decimate.cpp decimate.hpp
  figurerenderer.cpp figurerenderer.hpp figureencode.cpp
  mapfigure.cpp mapfigure.hpp
  figurewindow.cpp figurewindow.hpp
  slide.cpp slide.hpp
  xyfigure.cpp xyfigure.hpp
  animation.cpp animation.hpp
  # The animated servo's scene and picture, headless too (slides, animation frames; the GUI's
  # servo view, ui/servo/servoview, draws with them).
  servomaps.cpp servomaps.hpp
  servoscene.cpp servoscene.hpp
  servopainter.cpp servopainter.hpp
)
# Its own include root, like model/: headers are included by bare name ("slide.hpp"), and a user
# of hs_render reaches render/ and model/ only (no widget header).
target_include_directories(hs_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hs_render
  PUBLIC hs_model Qt6::Gui
  PRIVATE Qt6::Svg Threads::Threads hs_warnings)
