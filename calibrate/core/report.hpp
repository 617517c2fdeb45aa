// `entrain-calibrate report`: the figures a reader of the seed looks for, from the saved
// results (never rerunning anything), as CSV (always) and PNG via gnuplot (when installed;
// missing gnuplot is a warning), and a Markdown summary with the fitted scheme as Table 3.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/core/store.hpp"
#include "calibrate/fit/scheme_fit.hpp"

namespace entrain::cal {

struct ReportSummary {
  std::string summary_path;
  std::size_t csv_written = 0;
  std::size_t png_written = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> figures;  // base names (fig2_threshold_vs_diameter, ...)
};

// The gnuplot program: $ENTRAIN_GNUPLOT if set, else "gnuplot" on PATH.
std::string gnuplot_program();

/// `scheme` null: the results determine no scheme (a threshold study); the report then has the
/// thresholds, figures and cost, without Table 3's rate and the scheme-vs-DEM comparison.
ReportSummary write_report(const ResultStore& store, const fit::SchemeFit& fit,
                           const nlohmann::json& scheme, const std::string& dir);

}  // namespace entrain::cal
