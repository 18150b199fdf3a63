# hs_ui: the Qt Widgets GUI as a static library (the hydroservo executable and the GUI tests link
# it). Every Qt Charts include stays inside plot/.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# hs_jobs: BackgroundJob (sim/backgroundjob.hpp) on Qt Core alone, so that its test builds without the
# GUI (and quickly under ThreadSanitizer).
add_library(hs_jobs STATIC sim/backgroundjob.cpp sim/backgroundjob.hpp)
target_include_directories(hs_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hs_jobs PUBLIC Qt6::Core PRIVATE hs_warnings)

add_library(hs_ui STATIC
  appsettings.cpp appsettings.hpp
  mainwindow.cpp mainwindow_build.cpp mainwindow.hpp docknames.hpp
  screenfit.cpp screenfit.hpp scenarioloader.cpp scenarioloader.hpp
  sim/history.cpp sim/history.hpp sim/pagewarmer.cpp sim/pagewarmer.hpp
  sim/eventlog.cpp sim/eventlog.hpp
  sim/samplechannel.cpp sim/samplechannel.hpp
  sim/simworker.cpp sim/simworker.hpp
  sim/simcontroller.cpp sim/simcontroller.hpp
  units/displayunits.cpp units/displayunits.hpp
  units/figureunits.cpp units/figureunits.hpp
  params/valuespinbox.cpp params/valuespinbox.hpp
  params/parameterpanel.cpp params/parameterpanel.hpp
  params/parametereditor.cpp params/parametereditor.hpp
  params/parameterdock.cpp params/parameterdock.hpp
  plot/historydigest.hpp
  plot/axisticks.cpp plot/axisticks.hpp
  plot/windowdigest.cpp plot/windowdigest.hpp
  plot/staticlayer.cpp plot/staticlayer.hpp
  plot/layeredchartview.cpp plot/layeredchartview.hpp
  plot/band.hpp plot/signalchart.cpp plot/signalchart_input.cpp plot/signalchart.hpp
  plot/frozencurves.cpp plot/frozencurves.hpp
  plot/plotpanel.cpp plot/plotpanel.hpp
  plot/xychart.cpp plot/xychart.hpp
  plot/referenceoverlay.cpp plot/referenceoverlay.hpp
  plot/measurementoverlay.cpp plot/measurementoverlay.hpp
  measured/measureddata.cpp measured/measureddata.hpp
  params/physicalbasepanel.cpp params/physicalbasepanel.hpp
  friction/frictionviews.cpp friction/frictionviews.hpp
  present/presentmode.cpp present/presentmode.hpp
  servo/servoview.cpp servo/servoview.hpp
  timeline/seekoptions.cpp timeline/seekoptions.hpp
  timeline/statestrip.cpp timeline/statestrip.hpp
  timeline/timecursor.cpp timeline/timecursor.hpp
  timeline/timelinewidget.cpp timeline/timelinewidget.hpp
  reference/referencerun.cpp reference/referencerun.hpp
  controls/controlbar.cpp controls/controlbar.hpp
  controls/statusview.cpp controls/statusview.hpp
  controls/readoutpanel.cpp controls/readoutpanel.hpp
  controls/marksreadout.cpp controls/marksreadout.hpp
  io/exporter.cpp io/exporter.hpp
  io/csvexport.cpp io/csvexport.hpp
  io/csvexportprogress.cpp io/csvexportprogress.hpp
  io/exportdialog.cpp io/exportdialog.hpp
  io/slidedialog.cpp io/slidedialog.hpp
  io/slideexport.cpp io/slideexport.hpp
  plot/familyoverlay.cpp plot/familyoverlay.hpp
  plot/frequencychart.cpp plot/frequencychart.hpp
  study/studyrunner.cpp study/studyrunner.hpp
  study/family.cpp study/family.hpp
  study/studypanel.cpp study/studypanel.hpp
  study/sweepdialog.cpp study/sweepdialog.hpp
  study/fitdialog.cpp study/fitdialog.hpp study/fitdialog_profile.cpp study/fitplot.cpp study/fitplot.hpp
  study/fitreport.cpp study/fitreport.hpp
  study/maprunner.cpp study/maprunner.hpp
  study/mapview.cpp study/mapview.hpp
  study/mapdialog.cpp study/mapdialog.hpp
  study/frequencywindow.cpp study/frequencywindow.hpp
  study/studywindows.cpp study/studywindows.hpp
  study/runbar.cpp study/runbar.hpp
  lesson/lessontext.cpp lesson/lessontext.hpp
  lesson/lessonsession.cpp lesson/lessonsession.hpp
  lesson/lessonpanel.cpp lesson/lessonpanel.hpp
  lesson/lessonreport.cpp lesson/lessonreport.hpp
  lesson/lessonui.cpp lesson/lessonui.hpp
  hydroservo.qrc
)
# One include root: a header is named by its layer ("plot/signalchart.hpp", "sim/history.hpp").
target_include_directories(hs_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hs_ui
  PUBLIC hs_model hs_render hs_jobs Qt6::Widgets # hs_render: the decimator and the plot colours, in public headers
  PRIVATE Qt6::Charts Qt6::Svg hs_warnings)
