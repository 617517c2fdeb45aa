// The experiment tests' small bed: 600 grains inserted over 8 d x 8 d (491 after the trims),
// sand 200 um, the bed of tests/dem/bed's small_spec(), built once per test build tree.
#pragma once

#include "dem/experiment/entrainment_case.hpp"

namespace entrain::dem::experiment::test_beds {

inline CaseSpec small_case() {
  CaseSpec s;  // sand 200 um, Table 1
  s.box_x_d = 8.0;
  s.box_y_d = 8.0;
  s.box_z_d = 20.0;
  s.grain_count = 600;
  s.insert_height_d = 18.0;
  s.bed_seed = 7;  // the bed of test_bed.cpp's small_spec()
  return s;
}

inline const PreparedBed& small_bed() {
  static const PreparedBed b = prepare_bed(small_case(), ENTRAIN_EXP_TEST_CACHE);
  return b;
}

/// The threshold search the tests run on it: a short window (0.01 s), the deep layer frozen at
/// 3 d, a 10% bracket.
inline CaseSpec small_threshold_case() {
  CaseSpec s = small_case();
  s.threshold_window_s = 0.01;
  s.frozen_depth_d = 3.0;
  return s;
}
inline ThresholdSearch coarse_search() {
  ThresholdSearch q;
  q.relative_tolerance = 0.1;
  return q;
}

}  // namespace entrain::dem::experiment::test_beds
