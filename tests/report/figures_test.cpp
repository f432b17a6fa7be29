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
