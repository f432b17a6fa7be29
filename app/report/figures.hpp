#pragma once
// Figures of the analysis and validation reports, painted with QPainter. One painter serves SVG
// (QSvgGenerator), PNG (QImage) and PDF (QPdfWriter), so the three formats always agree.
// A figure is a plain description built from analysis results; painting reads it only.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/validation.hpp"
#include "core/table.hpp"

class QPainter;

namespace preylab::report {

// The part of a figure's axis that is drawn, in the axis' unit (the desktop app's zoom; the
// CLI's --time-window, --efficiency-window, --captured-prey-window). Only the drawing changes:
// bins, statistics and tables are the same with or without a window.
struct AxisWindow {
  double low = 0.0;
  double high = 0.0;
  friend bool operator==(const AxisWindow&, const AxisWindow&) = default;
};

struct BoxGroup {  // one x position, e.g. "p = 0.01": a box per series (NaN-free BoxStats)
  std::string label;
  core::Setup setup{};                                   // the setup the boxes are of
  std::vector<std::optional<analysis::BoxStats>> boxes;  // empty optional = no data
};
struct BoxPanel {
  std::string title;  // e.g. "4 robots"
  std::vector<BoxGroup> groups;
};
struct BoxPlotFigure {
  std::string title;
  std::string x_label;              // "prey probability (per s)"
  std::string y_label;              // with its unit
  std::vector<std::string> series;  // strategies, one colour each
  std::vector<BoxPanel> panels;
  core::RunSource source = core::RunSource::sim;
  analysis::Metric metric = analysis::Metric::efficiency;
  std::optional<AxisWindow> value_window;  // the y axis drawn; default: every box and outlier
};

struct HistogramPanel {
  std::string title;
  std::vector<int> counts;  // per bin of the figure's axis
  int robots = 0;
  int runs = 0;
  int series = 0;  // colour index
  // What the panel counts (for the figure's table).
  core::RunSource source = core::RunSource::sim;
  core::Setup setup{};
  core::StrategyId strategy{};
};
struct HistogramFigure {
  std::string title;
  std::string x_label = "final time in nest (s)";  // 1/P_l, WINT or Task Time
  analysis::HistogramAxis axis;                    // shared by every panel
  bool relative = false;  // bars as the fraction of robots (sim and real side by side)
  int columns = 1;
  std::vector<HistogramPanel> panels;  // row-major
  // The x axis drawn (s); default: the bins' axis. The y axis fits the bars drawn.
  std::optional<AxisWindow> time_window;
};

using Figure = std::variant<BoxPlotFigure, HistogramFigure>;

// The windows of the CLI's options, applied to every figure they concern.
struct FigureWindows {
  std::optional<AxisWindow> time_s;         // every histogram (--time-window)
  std::optional<AxisWindow> efficiency;     // efficiency box plots (--efficiency-window)
  std::optional<AxisWindow> captured_prey;  // captured-prey box plots (--captured-prey-window)
};
void apply_windows(Figure& figure, const FigureWindows& windows);

// The axis the desktop app zooms and pans: a histogram's time axis (x), a box plot's value
// axis (y). full_window: the whole axis as drawn without a window; shown_window: as drawn.
[[nodiscard]] bool zooms_horizontally(const Figure& figure);
[[nodiscard]] AxisWindow full_window(const Figure& figure);
[[nodiscard]] AxisWindow shown_window(const Figure& figure);
[[nodiscard]] std::optional<AxisWindow> window_of(const Figure& figure);
void set_window(Figure& figure, std::optional<AxisWindow> window);
// The plot rectangles of the panels, in the figure's CSS-pixel canvas (the painter's layout).
struct PlotRect {
  double x = 0, y = 0, width = 0, height = 0;
};
[[nodiscard]] std::vector<PlotRect> plot_rects(const Figure& figure);

// The numbers a figure draws as a tidy table (docs/formats.md, "Tidy tables"): a histogram
// figure as histograms.csv (`preylab histogram --format csv`, one row per panel and bin); a box
// plot one row per box (source, emulated, setup, ..., strategy, runs, then q1_, median_, q3_,
// whisker_low_, whisker_high_, outliers_ + the run_metrics.csv column of the metric). Windows
// are not applied: the table is the data behind the drawing.
[[nodiscard]] core::Table figure_table(const Figure& figure, const analysis::StudyData& data);

// Size in CSS pixels (1/96 inch).
[[nodiscard]] std::pair<int, int> figure_size(const Figure& figure);
void paint_figure(QPainter& painter, const Figure& figure);
// One bar or box as painted, in the figure's CSS-pixel canvas, with what it shows in words
// (the desktop app's hover values).
struct FigureMark {
  double x = 0, y = 0, width = 0, height = 0;
  std::string text;
};
// As above, also listing every bar and box painted into `marks`.
void paint_figure(QPainter& painter, const Figure& figure, std::vector<FigureMark>* marks);

enum class ImageFormat { svg, png, pdf };
// Writes the figure; returns an error message, empty on success. Needs ensure_rendering().
[[nodiscard]] std::string write_figure(const Figure& figure, const std::string& path,
                                       ImageFormat format);
// The figure as an SVG document (for inlining into HTML), without the XML declaration.
[[nodiscard]] std::string figure_svg(const Figure& figure);

// Creates the QGuiApplication that fonts and painting need, headless: QT_QPA_PLATFORM is set to
// "offscreen" when unset. Safe to call more than once.
void ensure_rendering();

// How a source is named wherever a person reads it: "sim"; for real runs "real", "emulated" when
// every real run of the study is emulated (the simulator's lab profile), or "real + emulated"
// when some are. Machine-readable output (results.json, CSV) keeps source = real.
[[nodiscard]] std::string source_label(core::RunSource source, const analysis::StudyData& data);
// The study's real-source runs and how many of them are emulated.
struct LabRunCount {
  int real = 0;
  int emulated = 0;
};
[[nodiscard]] LabRunCount count_lab_runs(const analysis::StudyData& data);

// Builders from results.
[[nodiscard]] BoxPlotFigure metric_boxplots(const analysis::AnalysisResult& analysis,
                                            analysis::Metric metric,
                                            const std::string& source_label);
// Size × prey-probability grid of one strategy.
[[nodiscard]] HistogramFigure specialization_grid(const analysis::AnalysisResult& analysis,
                                                  const core::StrategyId& strategy,
                                                  const analysis::HistogramAxis& axis,
                                                  const std::string& source_label);
// The strategies side by side for one setup.
[[nodiscard]] HistogramFigure strategy_comparison(const analysis::AnalysisResult& analysis,
                                                  const core::Setup& setup,
                                                  const analysis::HistogramAxis& axis,
                                                  const std::string& source_label);
// Sim and real side by side (one row per strategy) for one setup, as fractions of robots;
// `real_label` names the real runs (source_label).
[[nodiscard]] HistogramFigure sim_real_histograms(const analysis::ValidationResult& result,
                                                  const core::Setup& setup,
                                                  const std::string& real_label);
// One axis for every rest-equivalent sample of the given analyses.
[[nodiscard]] analysis::HistogramAxis analysis_axis(
    const std::vector<const analysis::AnalysisResult*>& analyses,
    const analysis::HistogramOptions& options);

}  // namespace preylab::report
