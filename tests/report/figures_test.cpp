// Figures and HTML pieces of app/report, rendered headless (QT_QPA_PLATFORM=offscreen is set by
// ensure_rendering when unset).
#include <gtest/gtest.h>
#include <QFile>
#include <QImage>
#include <QXmlStreamReader>

#include <QPainter>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "app/report/figures.hpp"
#include "app/report/html_report.hpp"
#include "tests/report/two_robot_run.hpp"

namespace r = preylab::report;
namespace v = preylab::analysis;

namespace {

r::BoxPlotFigure sample_boxes() {
  r::BoxPlotFigure f;
  f.title = "Efficiency <&> \"test\"";
  f.y_label = "prey per duty hour";
  f.x_label = "prey probability (per s)";
  f.series = {"alliance", "<script>labella</script>"};
  r::BoxPanel panel;
  panel.title = "4 robots";
  panel.groups.push_back(
      {"p = 0.01", {4, 0.01}, {v::box_stats({1, 2, 3, 4, 50}), v::box_stats({2, 3, 4})}});
  panel.groups.push_back({"p = 0.02", {4, 0.02}, {std::nullopt, v::box_stats({5, 6})}});
  f.panels.push_back(panel);
  return f;
}

r::HistogramFigure sample_histograms() {
  r::HistogramFigure f;
  f.title = "Specialization";
  f.axis = v::HistogramAxis{};
  f.columns = 2;
  for (int i = 0; i < 4; ++i) {
    const v::Histogram h = v::bin_values({20.0 * i, 300.0, 667.0}, f.axis);
    f.panels.push_back({"panel " + std::to_string(i),
                        h.counts,
                        h.robots,
                        1,
                        i,
                        preylab::core::RunSource::sim,
                        {4, 0.01},
                        "labella"});
  }
  return f;
}

// Parses an SVG document; returns the number of elements, or -1 on a parse error.
int parse_svg(const std::string& svg, int* text_elements = nullptr) {
  QXmlStreamReader xml(QByteArray::fromStdString(svg));
  int elements = 0;
  bool root_is_svg = false;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isStartElement()) {
      if (elements == 0)
        root_is_svg = xml.name() == QStringLiteral("svg");
      ++elements;
      if (text_elements && xml.name() == QStringLiteral("text"))
        ++*text_elements;
    }
  }
  if (xml.hasError() || !root_is_svg)
    return -1;
  return elements;
}

TEST(Figures, SvgOfBoxPlotsAndHistogramsParses) {
  r::ensure_rendering();
  for (const r::Figure& figure : {r::Figure{sample_boxes()}, r::Figure{sample_histograms()}}) {
    const std::string svg = r::figure_svg(figure);
    int texts = 0;
    EXPECT_GT(parse_svg(svg, &texts), 10) << svg.substr(0, 300);
    EXPECT_GT(texts, 3);  // titles, ticks and labels are text, not paths
    EXPECT_EQ(svg.find("<?xml"), std::string::npos);  // ready to inline in HTML
  }
  // The user-controlled strings are escaped inside the SVG, never raw markup.
  const std::string svg = r::figure_svg(r::Figure{sample_boxes()});
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;"), std::string::npos);
}

TEST(Figures, PngAndPdfFromTheSamePainter) {
  r::ensure_rendering();
  const auto dir = std::filesystem::temp_directory_path() / "preylab_figures_test";
  std::filesystem::create_directories(dir);
  const r::Figure figure{sample_histograms()};
  const auto [w, h] = r::figure_size(figure);
  const std::string png = (dir / "h.png").string();
  const std::string pdf = (dir / "h.pdf").string();
  const std::string svg = (dir / "h.svg").string();
  ASSERT_EQ(r::write_figure(figure, png, r::ImageFormat::png), "");
  ASSERT_EQ(r::write_figure(figure, pdf, r::ImageFormat::pdf), "");
  ASSERT_EQ(r::write_figure(figure, svg, r::ImageFormat::svg), "");
  QImage image;
  ASSERT_TRUE(image.load(QString::fromStdString(png)));
  EXPECT_EQ(image.width(), 2 * w);  // rendered at twice the CSS pixel size
  EXPECT_EQ(image.height(), 2 * h);
  // Not blank: the bars' colour (first Okabe–Ito colour, alpha-blended on white) appears.
  bool coloured = false;
  for (int y = 0; y < image.height() && !coloured; y += 3) {
    for (int x = 0; x < image.width() && !coloured; x += 3) {
      const QColor c = image.pixelColor(x, y);
      coloured = c.blue() > 150 && c.red() < 100;
    }
  }
  EXPECT_TRUE(coloured);
  std::ifstream in(pdf, std::ios::binary);
  std::string head(5, '\0');
  in.read(head.data(), 5);
  EXPECT_EQ(head, "%PDF-");
  std::ifstream svg_in(svg);
  std::stringstream svg_text;
  svg_text << svg_in.rdbuf();
  EXPECT_GT(parse_svg(svg_text.str().substr(svg_text.str().find("<svg"))), 10);
}

TEST(Figures, SpecializationHistogramsShareOneAxis) {
  v::AnalysisResult analysis;
  v::CellSample a;
  a.setup = {4, 0.01};
  a.strategy = "alliance";
  a.rest_equivalents_s = {250, 300, 350};
  a.runs = 1;
  v::CellSample b = a;
  b.strategy = "labella";
  b.rest_equivalents_s = {20, 667, 900};
  analysis.cells = {a, b};
  const v::HistogramAxis axis = r::analysis_axis({&analysis}, {});
  EXPECT_DOUBLE_EQ(axis.high_s, 900.0);
  const r::HistogramFigure side = r::strategy_comparison(analysis, {4, 0.01}, axis, "sim");
  ASSERT_EQ(side.panels.size(), 2u);
  EXPECT_EQ(side.panels[0].counts.size(), side.panels[1].counts.size());
  EXPECT_EQ(side.panels[1].counts.back(), 1);  // 900 s sits in the last bin of the shared axis
  const r::HistogramFigure grid = r::specialization_grid(analysis, "labella", axis, "sim");
  EXPECT_EQ(grid.panels.size(), 1u);
  EXPECT_EQ(grid.panels[0].robots, 3);
}

TEST(Html, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(r::html_escape("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
}

}  // namespace

using preylab::testing::two_robot_run;

TEST(Figures, TimelineTableListsEveryIntervalOfTheShownRobots) {
  r::TimelineFigure timeline = r::run_timeline(two_robot_run());
  EXPECT_EQ(timeline.title, "Robot states and parameter, 2x0.01, labella, sim");
  timeline.shown = {true, false};                    // robot 2 hidden
  timeline.time_window = r::AxisWindow{15.0, 45.0};  // the table ignores the window
  const std::string csv =
      preylab::core::csv_text(r::figure_table(r::Figure{timeline}, v::StudyData{}));
  const std::string run = ",sim:2x0.01:labella:p0.01-s0000:seed=1,";
  EXPECT_EQ(csv,
            "source,emulated,run_id,robot,record,state,start_s,end_s,leave_probability_per_s,"
            "rest_equivalent_s\n"
            "sim,FALSE" +
                run + "1,state,rest,0,10,NA,NA\n" + "sim,FALSE" + run +
                "1,state,search,10,20,NA,NA\n" + "sim,FALSE" + run +
                "1,state,retrieve,20,30,NA,NA\n" + "sim,FALSE" + run +
                "1,state,rest,30,100,NA,NA\n" + "sim,FALSE" + run + "1,parameter,NA,30,100,0.038," +
                preylab::core::number_text(1.0 / 0.038) + "\n");
}

TEST(Figures, TimelineWindowIsItsTimeAxisAndCutsWhatIsPainted) {
  r::ensure_rendering();
  r::Figure figure{r::run_timeline(two_robot_run())};
  EXPECT_TRUE(r::zooms_horizontally(figure));
  EXPECT_EQ(r::full_window(figure), (r::AxisWindow{0.0, 100.0}));  // the run, in s
  EXPECT_EQ(r::plot_rects(figure).size(), 2U);  // the strips and the parameter plot
  r::apply_windows(figure, {r::AxisWindow{12.0, 25.0}, std::nullopt, std::nullopt});
  EXPECT_EQ(r::shown_window(figure), (r::AxisWindow{12.0, 25.0}));
  // Painted: only the spans that overlap 12-25 s (robot 1 search and retrieve, robot 2 search).
  QImage image(10, 10, QImage::Format_RGB32);
  QPainter painter(&image);
  std::vector<r::FigureMark> marks;
  r::paint_figure(painter, figure, &marks);
  painter.end();
  std::vector<std::string> texts;
  for (const r::FigureMark& mark : marks)
    texts.push_back(mark.text);
  EXPECT_EQ(texts, (std::vector<std::string>{"robot 1: search 10-20 s", "robot 1: retrieve 20-30 s",
                                             "robot 2: search 5-60 s"}));
  // The exports differ from the whole run's.
  const std::string zoomed = r::figure_svg(figure);
  r::set_window(figure, std::nullopt);
  EXPECT_NE(zoomed, r::figure_svg(figure));
}

// Emulated data are never called real: an emulated lab run's timeline names it "emulated" in the
// title and shows its key without the stored "real:" source prefix.
TEST(Figures, EmulatedTimelineNeverSaysReal) {
  r::ensure_rendering();
  preylab::core::Run run = two_robot_run();
  run.source = preylab::core::RunSource::real;
  run.emulated = true;
  run.id = "real:2x0.01:labella:p0.01-s0000";
  const r::Figure figure{r::run_timeline(run)};
  EXPECT_EQ(std::get<r::TimelineFigure>(figure).title,
            "Robot states and parameter, 2x0.01, labella, emulated");
  const std::string svg = r::figure_svg(figure);
  EXPECT_NE(svg.find("run 2x0.01:labella:p0.01-s0000"), std::string::npos);
  EXPECT_EQ(svg.find("real"), std::string::npos);
}

namespace {

// A validation result by hand: scope 4x0.01, efficiency levels with a relative margin (10 % of
// sim's mean 10), a captured-prey level with an absolute one (±3 prey per run).
v::ValidationResult sequence_result() {
  const double inf = std::numeric_limits<double>::infinity();
  v::ValidationResult result;
  result.design = v::ValidationDesign::anytime;
  result.anytime = v::AnytimeResult{};
  const auto member = [&](v::Metric metric, std::optional<std::string> strategy, v::Margin rule,
                          double margin, double reference) {
    v::SequenceMember m;
    m.evidence.scope = "4x0.01";
    m.evidence.metric = metric;
    m.evidence.kind = v::MemberKind::level;
    m.evidence.strategy = std::move(strategy);
    m.evidence.margin_rule = rule;
    m.evidence.margin = margin;
    m.evidence.sim_reference = reference;
    m.evidence.estimate = 0.4;
    m.evidence.low = -0.8;
    m.evidence.high = 1.6;
    m.path.push_back({1, 15, 5.0, 0.5, -inf, inf, 0.0, 0.0, 0.0});
    m.path.push_back({2, 30, 10.0, 0.4, -0.8, 1.6, 0.0, 0.0, 0.0});
    return m;
  };
  // The strategy first: the figure puts the pooled level first whatever the order.
  result.anytime->members.push_back(
      member(v::Metric::efficiency, "labella", {0.10, true}, 1.0, 10.0));
  result.anytime->members.push_back(
      member(v::Metric::efficiency, std::nullopt, {0.10, true}, 1.0, 10.0));
  result.anytime->members.push_back(
      member(v::Metric::captured_prey, std::nullopt, {3.0, false}, 3.0, 20.0));
  return result;
}

}  // namespace

TEST(Figures, SequencesAgainstTheMarginInPercentOrTheMetricsUnit) {
  r::ensure_rendering();
  const v::ValidationResult result = sequence_result();
  const r::SequenceFigure f = r::sequence_figure(result, {}, "4x0.01");
  EXPECT_EQ(f.title, "Setup 4x0.01: confidence sequences against the margin");
  ASSERT_EQ(f.panels.size(), 2U);
  const r::SequencePanel& efficiency = f.panels[0];
  EXPECT_TRUE(efficiency.percent);
  EXPECT_EQ(efficiency.unit, "% of sim");
  ASSERT_EQ(efficiency.series.size(), 2U);
  EXPECT_EQ(efficiency.series[0].label, "all strategies");
  EXPECT_EQ(efficiency.series[0].colour, -1);
  EXPECT_EQ(efficiency.series[1].label, "labella");
  EXPECT_DOUBLE_EQ(efficiency.series[0].margin, 10.0);  // ±10 % of sim
  ASSERT_EQ(efficiency.series[0].marks.size(), 2U);
  EXPECT_DOUBLE_EQ(efficiency.series[0].marks[0].estimate, 5.0);  // 0.5 of 10, in %
  EXPECT_TRUE(std::isinf(efficiency.series[0].marks[0].low));
  EXPECT_DOUBLE_EQ(efficiency.series[0].marks[1].high, 16.0);
  const r::SequencePanel& captured = f.panels[1];
  EXPECT_FALSE(captured.percent);
  EXPECT_EQ(captured.unit, "prey per run");
  EXPECT_DOUBLE_EQ(captured.series[0].margin, 3.0);
  EXPECT_DOUBLE_EQ(captured.series[0].marks[1].estimate, 0.4);

  // Unbounded ends are NA in the table and clipped to the panel when painted.
  const std::string csv = preylab::core::csv_text(r::figure_table(r::Figure{f}, v::StudyData{}));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "scope,metric,member,look,lab_runs_per_cell,cells,unit,estimate,low,high,margin");
  EXPECT_NE(csv.find("4x0.01,efficiency,all strategies,1,5,15,percent_of_sim,5,NA,NA,10\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("4x0.01,captured_prey,all strategies,2,10,30,prey_per_run,0.4,-0.8,1.6,3\n"),
            std::string::npos)
      << csv;
  r::Figure figure{f};
  const std::vector<r::PlotRect> plots = r::plot_rects(figure);
  ASSERT_EQ(plots.size(), 2U);
  QImage image(10, 10, QImage::Format_RGB32);
  QPainter painter(&image);
  std::vector<r::FigureMark> marks;
  r::paint_figure(painter, figure, &marks);
  painter.end();
  ASSERT_EQ(marks.size(), 6U);  // 3 members x 2 looks
  // The first look's unbounded interval spans the whole panel.
  EXPECT_DOUBLE_EQ(marks[0].y, plots[0].y);
  EXPECT_DOUBLE_EQ(marks[0].y + marks[0].height, plots[0].y + plots[0].height);
  EXPECT_NE(marks[0].text.find("efficiency, all strategies, look 1 (5 lab runs per cell, 15 "
                               "cells): estimate 5, 95 % confidence sequence −∞ to ∞ % of sim"),
            std::string::npos)
      << marks[0].text;
  // The second look's interval is inside the panel.
  EXPECT_GT(marks[1].y, plots[0].y);
  // The desktop app zooms its x axis (lab runs per cell); the CLI's time window is not for it.
  EXPECT_TRUE(r::zooms_horizontally(figure));
  EXPECT_EQ(r::full_window(figure), (r::AxisWindow{0.0, 12.0}));
  r::apply_windows(figure, {r::AxisWindow{1.0, 2.0}, std::nullopt, std::nullopt});
  EXPECT_FALSE(r::window_of(figure));
  r::set_window(figure, r::AxisWindow{4.0, 11.0});
  EXPECT_EQ(r::shown_window(figure), (r::AxisWindow{4.0, 11.0}));
  int texts = 0;
  EXPECT_GT(parse_svg(r::figure_svg(figure), &texts), 0);
  EXPECT_GT(texts, 5);
}

TEST(Figures, FixedDesignDrawsItsOneIntervalPerMember) {
  v::ValidationResult result = sequence_result();
  result.design = v::ValidationDesign::fixed;
  for (const auto& m : result.anytime->members)
    result.fixed_members.push_back(m.evidence);
  result.anytime.reset();
  v::LookSummary look;
  look.look = 1;
  look.design = "fixed";
  look.lab_runs_per_cell = 5.0;
  look.is_new = true;
  const r::SequenceFigure f = r::sequence_figure(result, {look}, "4x0.01");
  EXPECT_EQ(f.interval_name, "95 % CI");
  EXPECT_EQ(f.title, "Setup 4x0.01: 95 % confidence intervals against the margin (fixed-N)");
  ASSERT_EQ(f.panels[0].series.size(), 2U);
  ASSERT_EQ(f.panels[0].series[0].marks.size(), 1U);
  EXPECT_DOUBLE_EQ(f.panels[0].series[0].marks[0].lab_runs_per_cell, 5.0);
  EXPECT_DOUBLE_EQ(f.panels[0].series[0].marks[0].low, -8.0);  // −0.8 of 10, in %
}
