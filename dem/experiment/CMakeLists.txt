# entrain_dem_experiment: the seed's entrainment experiment (Sec. 2.4): case, wind run and its
# observers, take-off detection, threshold search, rate measurement.
entrain_part_library(entrain_dem_experiment dem/experiment
  SOURCES
    case_spec.cpp case_json.cpp
    wind_run.cpp aero_drag.cpp bed_height.cpp
    step_motion.cpp bond_tally.cpp path_lengths.cpp trajectory_recorder.cpp trajectories.cpp
    takeoff.cpp takeoff_launch.cpp takeoff_detector.cpp deep_grains.cpp run_stops.cpp wind_progress.cpp
    rest_detector.cpp adaptive_step.cpp
    sleeping_grains.cpp
    threshold_guess.cpp threshold_search.cpp rate_measurement.cpp steadiness.cpp
  DEPENDS entrain_dem_bed entrain_dem_fluid entrain_dem_core entrain_common
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
entrain_dem_options(entrain_dem_experiment)
entrain_sanitize_io_sources_at_O0(case_json.cpp)
