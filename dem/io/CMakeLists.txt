# entrain_dem_io: VTK, CSV and JSON writers of grains, contacts and broken bonds.
entrain_part_library(entrain_dem_io dem/io
  SOURCES output.cpp
  DEPENDS entrain_dem_core nlohmann_json::nlohmann_json)
entrain_dem_options(entrain_dem_io)
