# entrain_dem_bed: the bed builder (deposition, trim, calm), its metrics and the bed cache.
entrain_part_library(entrain_dem_bed dem/bed
  SOURCES bed_builder.cpp bed_cache.cpp bed_metrics.cpp
  DEPENDS entrain_dem_core entrain_common)
entrain_dem_options(entrain_dem_bed)
entrain_sanitize_io_sources_at_O0(bed_cache.cpp)
