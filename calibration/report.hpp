#pragma once
// The calibration's HTML report: per-generation diagnostics (tolerance, ESS, acceptance) as
// inline SVG plots, the posterior marginals, the chosen set and the held-out check. One
// self-contained file; the plots are written as SVG text here because calibration/ must not
// depend on app/ (where the Qt figure renderer lives).
#include <string>

#include "calibration/run.hpp"

namespace preylab::calibration {

[[nodiscard]] std::string report_html(const CalibrationSetup& setup,
                                      const CalibrationOutcome& outcome);

}  // namespace preylab::calibration
