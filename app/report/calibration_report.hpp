#pragma once
// The calibration's HTML report (`preylab calibrate`, OUT/report.html): the generation table
// with figures of the tolerance, ESS, acceptance and smallest distance per generation, the
// posterior marginals with the chosen value, the chosen set and the held-out check. calibration/
// returns the data (calibration::CalibrationOutcome); this file draws it with QPainter, as every
// other figure of the tool is drawn (app/report/figures.hpp). One self-contained file.
#include <string>

#include "calibration/run.hpp"

namespace preylab::report {

// Needs no QGuiApplication of the caller's: it calls ensure_rendering() (figures.hpp).
[[nodiscard]] std::string calibration_report_html(const calibration::CalibrationSetup& setup,
                                                  const calibration::CalibrationOutcome& outcome);

}  // namespace preylab::report
