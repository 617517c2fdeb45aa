// One entrainment case of a campaign (seed Sec. 2.2-2.4), the stable API the calibration
// driver (calibrate/) calls: the case spec, the cached bed, the threshold search and the rate
// run. The library never prints: long work reports through the progress callback.
//
//   CaseSpec spec;                      // sand 200 um, Table 1 defaults
//   spec.bond_strength_G = 10;
//   PreparedBed bed = prepare_bed(spec, "/path/to/cache", progress);
//   ThresholdResult t = find_threshold(spec, bed, {}, progress);
//   RateResult r = measure_rate(spec, bed, 0.5, progress);
#pragma once

#include "dem/experiment/case_spec.hpp"         // CaseSpec, PreparedBed, prepare_bed
#include "dem/experiment/rate_measurement.hpp"  // RateResult, measure_rate
#include "dem/experiment/threshold_guess.hpp"   // threshold_guess_m_s, shao_lu_threshold_m_s
#include "dem/experiment/threshold_search.hpp"  // ThresholdSearch, find_threshold
#include "dem/experiment/wind_run.hpp"          // WindRun, run_wind
