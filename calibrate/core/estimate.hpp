// `entrain-calibrate estimate`: the wall time of a campaign projected from the measured cases of
// a sample run (docs/calibration.md).
#pragma once

#include "calibrate/core/campaign.hpp"
#include "calibrate/core/store.hpp"

namespace entrain::cal {

// Prints the projection (a Markdown table per case of repeat 0 and the totals) on stdout;
// returns the exit status (1 when the sample has no finished case).
int estimate_campaign(const ResultStore& sample, const Campaign& target, int cores);

}  // namespace entrain::cal
