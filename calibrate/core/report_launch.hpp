// The report's "Launch at last contact" and "How bonded beds fail" sections (report_launch.cpp).
#pragma once

#include <sstream>

#include "calibrate/core/report_kit.hpp"

namespace entrain::cal::report_parts {

/// Fig. 7-8 analogues of both launch records (nothing when no take-off carries the launch at
/// last contact).
void figure_launch(Writer& w, const ReportData& r);
void summary_launch(std::ostringstream& md, const ReportData& r);
void summary_bond_failures(std::ostringstream& md, const ReportData& r);

}  // namespace entrain::cal::report_parts
