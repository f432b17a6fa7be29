#include "app/gui/study_matrix.hpp"

#include <algorithm>

namespace preylab::gui {

int StudyMatrix::total_runs() const {
  int total = 0;
  for (const auto& row : cells) {
    for (const MatrixCell& cell : row)
      total += cell.valid_runs + cell.discarded_runs;
  }
  return total;
}

StudyMatrix build_study_matrix(const std::vector<core::RunSummary>& runs) {
  StudyMatrix matrix;
  for (const core::RunSummary& run : runs) {
    if (std::find(matrix.setups.begin(), matrix.setups.end(), run.setup) == matrix.setups.end()) {
      matrix.setups.push_back(run.setup);
    }
    const MatrixColumn column{run.strategy, run.source};
    if (std::find(matrix.columns.begin(), matrix.columns.end(), column) == matrix.columns.end()) {
      matrix.columns.push_back(column);
    }
  }
  std::sort(matrix.setups.begin(), matrix.setups.end());
  std::sort(matrix.columns.begin(), matrix.columns.end(),
            [](const MatrixColumn& a, const MatrixColumn& b) {
              if (a.strategy != b.strategy)
                return a.strategy < b.strategy;
              return a.source == core::RunSource::sim && b.source == core::RunSource::real;
            });
  matrix.cells.assign(matrix.setups.size(), std::vector<MatrixCell>(matrix.columns.size()));
  for (const core::RunSummary& run : runs) {
    const auto row = static_cast<std::size_t>(
        std::find(matrix.setups.begin(), matrix.setups.end(), run.setup) - matrix.setups.begin());
    const auto column =
        static_cast<std::size_t>(std::find(matrix.columns.begin(), matrix.columns.end(),
                                           MatrixColumn{run.strategy, run.source}) -
                                 matrix.columns.begin());
    MatrixCell& cell = matrix.cells[row][column];
    if (run.status == core::RunStatus::valid) {
      ++cell.valid_runs;
    } else {
      ++cell.discarded_runs;
    }
    if (run.emulated)
      ++cell.emulated_runs;
  }
  return matrix;
}

std::string cell_text(const MatrixCell& cell) {
  if (cell.valid_runs == 0 && cell.discarded_runs == 0)
    return "";
  std::string text = std::to_string(cell.valid_runs);
  if (cell.discarded_runs > 0)
    text += " + " + std::to_string(cell.discarded_runs) + " discarded";
  if (cell.emulated_runs > 0) {
    text += cell.emulated_runs == cell.valid_runs + cell.discarded_runs
                ? " emulated"
                : " (" + std::to_string(cell.emulated_runs) + " emulated)";
  }
  return text;
}

}  // namespace preylab::gui
