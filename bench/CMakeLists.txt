# Google Benchmark programs: integration speed, output sampling and CSV writing.
find_package(benchmark REQUIRED)
add_executable(hs_bench bench_simulator.cpp)
target_link_libraries(hs_bench PRIVATE hs_model benchmark::benchmark hs_warnings)

# The fit's accuracy table and timings (docs/performance.md); a plain program, not a Google Benchmark.
add_executable(hs_fit_accuracy fit_accuracy.cpp ../tests/fit_case.hpp)
target_link_libraries(hs_fit_accuracy PRIVATE hs_model hs_warnings)

# The GUI thread's longest block while a sweep's family arrives and its CSVs are exported
# (docs/performance.md); a plain Qt program, built with the GUI.
if(HYDROSERVO_BUILD_GUI)
  add_executable(hs_gui_family_block gui_family_block.cpp)
  target_link_libraries(hs_gui_family_block PRIVATE hs_ui Qt6::Charts hs_warnings)
endif()

# How long a window takes to answer _NET_WM_PING (docs/performance.md): run by hand under X with a
# window manager, beside hs_gui_family_block; not a test.
if(HYDROSERVO_BUILD_GUI)
  find_library(HS_XCB_LIBRARY xcb)
  find_path(HS_XCB_INCLUDE xcb/xcb.h)
  if(HS_XCB_LIBRARY AND HS_XCB_INCLUDE)
    add_executable(hs_wm_ping_probe wm_ping_probe.cpp)
    target_include_directories(hs_wm_ping_probe PRIVATE ${HS_XCB_INCLUDE})
    target_link_libraries(hs_wm_ping_probe PRIVATE ${HS_XCB_LIBRARY} hs_warnings)
  endif()
endif()

# The stick-slip regime of the fit (docs/fitting.md): the cost about the truth on a heavily stuck
# record of the independent reference model, and the fit from 30 % off.
add_executable(hs_fit_stickslip fit_stickslip.cpp ../tests/reference_servo.hpp)
target_link_libraries(hs_fit_stickslip PRIVATE hs_model hs_warnings)

# The per-frame cost of the exact stuck shading (digest, then snapRuns to the events; issue 20).
if(TARGET hs_render)
  add_executable(hs_bench_shading bench_shading.cpp)
  target_link_libraries(hs_bench_shading PRIVATE hs_render benchmark::benchmark hs_warnings)
endif()
