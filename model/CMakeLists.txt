# Plain C++20: no Qt. The CLI and the model tests link this library.
add_library(hs_model STATIC
  parameters.cpp parameters.hpp
  units.cpp units.hpp
  servo_model.cpp servo_model.hpp
  signals.cpp signals.hpp
  simulator.cpp simulator_types.cpp simulator.hpp
  integrator.cpp integrator.hpp
  stiff_stepper.cpp stiff_stepper.hpp
  analysis.cpp analysis.hpp
  scenario.cpp scenario.hpp
  json_read.cpp json_read.hpp
  lesson.cpp lesson.hpp lesson_verify.cpp
  atomic_file.cpp atomic_file.hpp
  csv.cpp csv.hpp
  text.cpp text.hpp
  presets.cpp presets.hpp
  linear.cpp linear.hpp
  run.cpp run.hpp
  study.cpp study.hpp
  study_io.cpp study_io.hpp
  measurement.cpp measurement_read.cpp measurement.hpp measurement_columns.cpp measurement_columns.hpp
  fit.cpp fit.hpp fit_plan.cpp fit_plan.hpp fit_profile.cpp fit_profile.hpp fit_records.cpp fit_records.hpp fit_statistics.cpp fit_stickslip.cpp
  record_run.cpp record_run.hpp
  fit_units.cpp fit_units.hpp
  memory_budget.cpp memory_budget.hpp
  cost_estimate.cpp cost_estimate.hpp
  run_summary.cpp run_summary.hpp
  batch.cpp batch.hpp
  regime_map.cpp regime_map.hpp
  map_overlay.cpp map_overlay.hpp
  map_table.cpp map_table.hpp
)
target_include_directories(hs_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Position-independent: the Python module (python/) links it into a shared object.
set_target_properties(hs_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Boost (Odeint, Math), Eigen and NLopt are used inside model/ only: no public header includes them.
target_link_libraries(hs_model
  PUBLIC Threads::Threads
  PRIVATE Boost::headers Eigen3::Eigen nlohmann_json::nlohmann_json ${HS_NLOPT} hs_warnings)
# Boost 1.74's ublas (under odeint's rosenbrock4) calls std::allocator::construct, gone in C++20:
# its one file is compiled as C++17 (stiff_stepper.hpp).
set_source_files_properties(stiff_stepper.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
