# entrain_dem_scene: plain DEM scenes from JSON (engine settings, grains, duration, outputs).
entrain_part_library(entrain_dem_scene dem/scene
  SOURCES scene.cpp json_fields.cpp generator.cpp
  DEPENDS entrain_dem_core entrain_common)
entrain_dem_options(entrain_dem_scene)
entrain_sanitize_io_sources_at_O0(scene.cpp json_fields.cpp)
