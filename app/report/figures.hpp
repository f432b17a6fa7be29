#pragma once
// Figures of the analysis and validation reports, painted with QPainter. One painter serves SVG
// (QSvgGenerator), PNG (QImage) and PDF (QPdfWriter), so the three formats always agree.
// A figure is a plain description built from analysis results; painting reads it only.
#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/validation.hpp"
#include "app/report/robot_timeline.hpp"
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

// A rectangle in a figure's CSS-pixel canvas.
struct PlotRect {
  double x = 0, y = 0, width = 0, height = 0;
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

// One run over time (`preylab timeline`, the desktop app's Run dock): a strip of controller
// states per robot, and below it every robot's parameter trajectory as its time-in-nest
// equivalent in seconds (the unit of the specialization histograms). A hidden robot keeps its
// strip label and key entry (struck through) so the layout does not move when robots are toggled.
struct TimelineFigure {
  std::string title;
  std::string run_id;
  core::RunSource source = core::RunSource::sim;
  bool emulated = false;
  core::ParameterKind parameter_kind = core::ParameterKind::leave_probability_per_s;
  core::Millis duration_ms = 0;
  std::vector<RobotTimeline> robots;
  std::vector<bool> shown;                // per entry of robots; drawn when true
  std::optional<AxisWindow> time_window;  // the time axis drawn (s); default: the whole run
};
// The figure of a run with every robot shown, titled with its source: "sim", "real", or
// "emulated" for a run of the simulator's lab profile (never "real").
[[nodiscard]] TimelineFigure run_timeline(const core::Run& run);
// The key entry of robot `index` as painted (a click there toggles it in the desktop app).
[[nodiscard]] PlotRect timeline_key_rect(const TimelineFigure& figure, std::size_t index);

// Confidence sequences against the margin (`validate`'s figures/sequences_<scope>): per metric a
// panel, per level member (all strategies pooled, then each strategy) its running 95 %
// confidence sequence at every look over the cumulative lab runs per cell, with the estimate,
// against the shaded ±margin band and the 0 line. The fixed design draws its one 95 % CI per
// member the same way, in the file of the same name. Unbounded ends, and ends beyond the panel,
// are clipped to it with an arrowhead.
struct SequenceMark {
  int look = 0;
  double lab_runs_per_cell = 0.0;  // x: the scope's lab runs per strategy × setup cell
  int cells = 0;                   // units in the sequence at this look
  double estimate = 0.0;           // y: lab − sim in the panel's unit
  double low = 0.0, high = 0.0;    // the interval, the panel's unit; ±infinity = unbounded
};
struct SequenceSeries {
  std::string label;    // "all strategies", "labella"
  int colour = -1;      // palette index (the strategy's, as in the other figures); -1 = black
  double margin = 0.0;  // ±margin, the panel's unit
  std::string claim;    // at the latest look (analysis::to_string(Claim))
  std::vector<SequenceMark> marks;  // one per look with units, ascending
};
struct SequencePanel {
  std::string title;  // "efficiency", "captured prey"
  analysis::Metric metric = analysis::Metric::efficiency;
  bool percent = false;  // y in % of sim's mean (a relative margin), else the metric's unit
  std::string unit;      // "% of sim", "prey per duty hour", "prey per run"
  std::vector<SequenceSeries> series;
};
struct SequenceFigure {
  std::string title;
  std::string scope;          // setup key or "all"
  std::string design;         // "anytime" or "fixed"
  std::string interval_name;  // "95 % confidence sequence" or "95 % CI"
  std::vector<SequencePanel> panels;
  // The x axis drawn (lab runs per cell); default: 0 to past the last look.
  std::optional<AxisWindow> runs_window;
};

using Figure = std::variant<BoxPlotFigure, HistogramFigure, TimelineFigure, SequenceFigure>;

// The windows of the CLI's options, applied to every figure they concern.
struct FigureWindows {
  std::optional<AxisWindow> time_s;         // every histogram and timeline (--time-window)
  std::optional<AxisWindow> efficiency;     // efficiency box plots (--efficiency-window)
  std::optional<AxisWindow> captured_prey;  // captured-prey box plots (--captured-prey-window)
};
void apply_windows(Figure& figure, const FigureWindows& windows);

// The axis the desktop app zooms and pans: a histogram's time axis (x), a box plot's value
// axis (y), a sequences figure's lab runs per cell (x). full_window: the whole axis as drawn
// without a window; shown_window: as drawn.
[[nodiscard]] bool zooms_horizontally(const Figure& figure);
[[nodiscard]] AxisWindow full_window(const Figure& figure);
[[nodiscard]] AxisWindow shown_window(const Figure& figure);
[[nodiscard]] std::optional<AxisWindow> window_of(const Figure& figure);
void set_window(Figure& figure, std::optional<AxisWindow> window);
// The plot rectangles of the panels, in the figure's CSS-pixel canvas (the painter's layout);
// a timeline's are its state strips and its parameter plot, which share the time axis.
[[nodiscard]] std::vector<PlotRect> plot_rects(const Figure& figure);

// The numbers a figure draws as a tidy table (docs/formats.md, "Tidy tables"): a histogram
// figure as histograms.csv (`preylab histogram --format csv`, one row per panel and bin); a box
// plot one row per box (source, emulated, setup, ..., strategy, runs, then q1_, median_, q3_,
// whisker_low_, whisker_high_, outliers_ + the run_metrics.csv column of the metric). Windows
// are not applied: the table is the data behind the drawing. A timeline: one row per state
// interval and per parameter interval (the value holds until the next update) of every shown
// robot (docs/formats.md, "Timeline table"). A sequences figure: one row per member and look
// (scope, metric, member, look, lab_runs_per_cell, cells, unit, estimate, low, high, margin;
// NA for an unbounded end).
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
// The same bytes to any stream (stdout, a buffer): no temporary file.
[[nodiscard]] std::string write_figure(const Figure& figure, std::ostream& out, ImageFormat format);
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
// The sequences figure of one validation scope from the design that decided: the anytime
// design's level members and their paths, or the fixed design's level members at its one look
// (`looks`: analysis::validation_looks). Empty panels when the scope has no level member.
[[nodiscard]] SequenceFigure sequence_figure(const analysis::ValidationResult& result,
                                             const std::vector<analysis::LookSummary>& looks,
                                             const std::string& scope);
// One axis for every rest-equivalent sample of the given analyses.
[[nodiscard]] analysis::HistogramAxis analysis_axis(
    const std::vector<const analysis::AnalysisResult*>& analyses,
    const analysis::HistogramOptions& options);

}  // namespace preylab::report
