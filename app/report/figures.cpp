#include "app/report/figures.hpp"

#include <QBuffer>
#include <QDir>
#include <QFile>
#include <QFont>
#include <QFontMetricsF>
#include <QGuiApplication>
#include <QImage>
#include <QPageSize>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>
#include <QSvgGenerator>

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <set>

#include "analysis/results.hpp"
#include "core/files.hpp"

namespace preylab::report {

namespace {

// Okabe–Ito palette: distinguishable with the common colour-vision deficiencies.
const QColor kPalette[] = {QColor(0x00, 0x72, 0xB2), QColor(0xD5, 0x5E, 0x00),
                           QColor(0x00, 0x9E, 0x73), QColor(0xCC, 0x79, 0xA7),
                           QColor(0xE6, 0x9F, 0x00), QColor(0x56, 0xB4, 0xE9),
                           QColor(0x99, 0x99, 0x99)};
QColor colour(int i) {
  return kPalette[static_cast<std::size_t>(i) % std::size(kPalette)];
}

constexpr double kBoxPanelWidth = 300.0;
constexpr double kBoxPanelHeight = 300.0;
constexpr double kHistPanelWidth = 250.0;
constexpr double kHistPanelHeight = 170.0;
constexpr double kMarginLeft = 64.0;
constexpr double kMarginRight = 16.0;
constexpr double kTitleHeight = 56.0;  // figure title + legend
constexpr double kPanelTitle = 20.0;
constexpr double kAxisBelow = 40.0;
constexpr double kGap = 24.0;

QFont font(double point_size, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setPixelSize(static_cast<int>(std::lround(point_size)));
  f.setBold(bold);
  return f;
}

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

// Tick positions at 1, 2 or 5 × 10^k covering [low, high].
std::vector<double> nice_ticks(double low, double high, int target = 5) {
  std::vector<double> ticks;
  if (!(high > low))
    return {low};
  const double raw = (high - low) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw)
      break;
  }
  for (double t = std::ceil(low / step - 1e-9) * step; t <= high + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

QString tick_text(double v) {
  return QString::number(v, 'g', 6);
}

void draw_text(QPainter& p, const QRectF& r, int flags, const QString& text) {
  p.drawText(r, flags, text);
}

void draw_title_and_legend(QPainter& p, double width, const std::string& title,
                           const std::vector<std::string>& series) {
  p.setPen(Qt::black);
  p.setFont(font(15, true));
  draw_text(p, QRectF(0, 4, width, 22), Qt::AlignHCenter | Qt::AlignVCenter, q(title));
  if (series.empty())
    return;
  p.setFont(font(12));
  const QFontMetricsF metrics(p.font());
  double total = 0;
  for (const auto& s : series)
    total += 22 + metrics.horizontalAdvance(q(s)) + 16;
  double x = std::max(4.0, (width - total) / 2);
  for (std::size_t i = 0; i < series.size(); ++i) {
    p.fillRect(QRectF(x, 33, 14, 14), colour(static_cast<int>(i)));
    p.setPen(Qt::black);
    const double w = metrics.horizontalAdvance(q(series[i]));
    draw_text(p, QRectF(x + 20, 30, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, q(series[i]));
    x += 22 + w + 16;
  }
}

void draw_y_axis(QPainter& p, const QRectF& plot, double low, double high,
                 const std::vector<double>& ticks, bool labels) {
  p.setFont(font(11));
  for (double t : ticks) {
    const double y = plot.bottom() - (t - low) / (high - low) * plot.height();
    p.setPen(QPen(QColor(225, 225, 225), 1));
    p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    p.setPen(Qt::black);
    p.drawLine(QPointF(plot.left() - 4, y), QPointF(plot.left(), y));
    if (labels)
      draw_text(p, QRectF(plot.left() - 48, y - 8, 42, 16), Qt::AlignRight | Qt::AlignVCenter,
                tick_text(t));
  }
}

void draw_rotated_label(QPainter& p, double x, double y_centre, const std::string& text) {
  p.save();
  p.setFont(font(12));
  p.translate(x, y_centre);
  p.rotate(-90);
  draw_text(p, QRectF(-200, -10, 400, 20), Qt::AlignCenter, q(text));
  p.restore();
}

std::pair<int, int> box_size(const BoxPlotFigure& f) {
  const double w =
      kMarginLeft +
      static_cast<double>(std::max<std::size_t>(1, f.panels.size())) * (kBoxPanelWidth + kGap) +
      kMarginRight;
  return {static_cast<int>(w),
          static_cast<int>(kTitleHeight + kPanelTitle + kBoxPanelHeight + kAxisBelow + 20)};
}

std::pair<int, int> hist_size(const HistogramFigure& f) {
  const int columns = std::max(1, f.columns);
  const int rows =
      std::max(1, static_cast<int>((f.panels.size() + static_cast<std::size_t>(columns) - 1) /
                                   static_cast<std::size_t>(columns)));
  const double w = kMarginLeft + columns * (kHistPanelWidth + kGap) + kMarginRight;
  const double h = 34.0 + rows * (kPanelTitle + kHistPanelHeight + kAxisBelow) + 24;
  return {static_cast<int>(w), static_cast<int>(h)};
}

QRectF box_plot_rect(std::size_t panel) {
  return {kMarginLeft + static_cast<double>(panel) * (kBoxPanelWidth + kGap),
          kTitleHeight + kPanelTitle, kBoxPanelWidth, kBoxPanelHeight};
}

QRectF hist_plot_rect(const HistogramFigure& f, std::size_t panel) {
  const int columns = std::max(1, f.columns);
  const int row = static_cast<int>(panel) / columns;
  const int col = static_cast<int>(panel) % columns;
  return {kMarginLeft + col * (kHistPanelWidth + kGap),
          34.0 + kPanelTitle + row * (kPanelTitle + kHistPanelHeight + kAxisBelow), kHistPanelWidth,
          kHistPanelHeight};
}

// The value axis of a box plot without a window: every whisker and outlier, 5 % padding.
AxisWindow box_full_range(const BoxPlotFigure& f) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& panel : f.panels) {
    for (const auto& group : panel.groups) {
      for (const auto& box : group.boxes) {
        if (!box || box->n == 0)
          continue;
        low = std::min(low, box->whisker_low);
        high = std::max(high, box->whisker_high);
        for (double o : box->outliers) {
          low = std::min(low, o);
          high = std::max(high, o);
        }
      }
    }
  }
  if (!std::isfinite(low)) {
    low = 0;
    high = 1;
  }
  if (high <= low)
    high = low + 1;
  const double pad = 0.05 * (high - low);
  return {low - pad, high + pad};
}

AxisWindow hist_full_range(const HistogramFigure& f) {
  return {f.axis.low_s, f.axis.high_s};
}

void paint_boxes(QPainter& p, const BoxPlotFigure& f, std::vector<FigureMark>* marks) {
  const auto [width, height] = box_size(f);
  p.fillRect(QRectF(0, 0, width, height), Qt::white);
  draw_title_and_legend(p, width, f.title, f.series);
  const AxisWindow range = f.value_window.value_or(box_full_range(f));
  const double low = range.low;
  const double high = range.high;
  const std::vector<double> ticks = nice_ticks(low, high);
  draw_rotated_label(p, 14, kTitleHeight + kPanelTitle + kBoxPanelHeight / 2, f.y_label);
  for (std::size_t pi = 0; pi < f.panels.size(); ++pi) {
    const BoxPanel& panel = f.panels[pi];
    const QRectF plot = box_plot_rect(pi);
    p.setPen(Qt::black);
    p.setFont(font(13, true));
    draw_text(p, QRectF(plot.left(), plot.top() - kPanelTitle, plot.width(), kPanelTitle),
              Qt::AlignCenter, q(panel.title));
    draw_y_axis(p, plot, low, high, ticks, pi == 0);
    auto y_of = [&](double v) { return plot.bottom() - (v - low) / (high - low) * plot.height(); };
    const double group_width =
        plot.width() / static_cast<double>(std::max<std::size_t>(1, panel.groups.size()));
    for (std::size_t gi = 0; gi < panel.groups.size(); ++gi) {
      const BoxGroup& group = panel.groups[gi];
      const double gx = plot.left() + static_cast<double>(gi) * group_width;
      const double slot =
          group_width * 0.8 / static_cast<double>(std::max<std::size_t>(1, group.boxes.size()));
      for (std::size_t bi = 0; bi < group.boxes.size(); ++bi) {
        if (!group.boxes[bi] || group.boxes[bi]->n == 0)
          continue;
        const analysis::BoxStats& b = *group.boxes[bi];
        const double cx = gx + group_width * 0.1 + (static_cast<double>(bi) + 0.5) * slot;
        const double half = slot * 0.35;
        const QColor c = colour(static_cast<int>(bi));
        if (f.value_window) {
          // A window cuts boxes at the plot's edges (only then: without one every box fits).
          if (b.whisker_high < low &&
              std::all_of(b.outliers.begin(), b.outliers.end(), [&](double o) { return o < low; }))
            continue;
          if (b.whisker_low > high &&
              std::all_of(b.outliers.begin(), b.outliers.end(), [&](double o) { return o > high; }))
            continue;
          p.save();
          p.setClipRect(plot);
        }
        p.setPen(QPen(Qt::black, 1));
        p.drawLine(QPointF(cx, y_of(b.whisker_low)), QPointF(cx, y_of(b.q1)));
        p.drawLine(QPointF(cx, y_of(b.q3)), QPointF(cx, y_of(b.whisker_high)));
        p.drawLine(QPointF(cx - half / 2, y_of(b.whisker_low)),
                   QPointF(cx + half / 2, y_of(b.whisker_low)));
        p.drawLine(QPointF(cx - half / 2, y_of(b.whisker_high)),
                   QPointF(cx + half / 2, y_of(b.whisker_high)));
        QColor fill = c;
        fill.setAlpha(170);
        p.setBrush(fill);
        p.drawRect(QRectF(QPointF(cx - half, y_of(b.q3)), QPointF(cx + half, y_of(b.q1))));
        p.setPen(QPen(Qt::black, 2));
        p.drawLine(QPointF(cx - half, y_of(b.median)), QPointF(cx + half, y_of(b.median)));
        p.setPen(QPen(c.darker(140), 1));
        p.setBrush(Qt::NoBrush);
        for (double o : b.outliers)
          p.drawEllipse(QPointF(cx, y_of(o)), 2.5, 2.5);
        if (f.value_window)
          p.restore();
        const double top = std::max(plot.top(), y_of(b.whisker_high));
        const double bottom = std::min(plot.bottom(), y_of(b.whisker_low));
        if (marks != nullptr && bottom >= top) {
          marks->push_back({cx - half, top, 2 * half, bottom - top,
                            panel.title + ", " + group.label + ", " +
                                (bi < f.series.size() ? f.series[bi] : "") + ": median " +
                                tick_text(b.median).toStdString() + ", quartiles " +
                                tick_text(b.q1).toStdString() + "–" +
                                tick_text(b.q3).toStdString() + ", n = " + std::to_string(b.n)});
        }
      }
      p.setPen(Qt::black);
      p.setFont(font(11));
      draw_text(p, QRectF(gx, plot.bottom() + 4, group_width, 16), Qt::AlignCenter, q(group.label));
    }
    p.setPen(Qt::black);
    p.setBrush(Qt::NoBrush);
    p.drawRect(plot);
    p.setFont(font(12));
    draw_text(p, QRectF(plot.left(), plot.bottom() + 20, plot.width(), 18), Qt::AlignCenter,
              q(f.x_label));
  }
}

void paint_histograms(QPainter& p, const HistogramFigure& f, std::vector<FigureMark>* marks) {
  const auto [width, height] = hist_size(f);
  p.fillRect(QRectF(0, 0, width, height), Qt::white);
  p.setPen(Qt::black);
  p.setFont(font(15, true));
  draw_text(p, QRectF(0, 4, width, 24), Qt::AlignCenter, q(f.title));
  const int columns = std::max(1, f.columns);
  const int bins = f.axis.bins();
  const AxisWindow shown = f.time_window.value_or(hist_full_range(f));
  // Bin b is drawn when it reaches into the window; the y axis fits the bars drawn.
  auto bin_shown = [&](int b) {
    return f.axis.edge(b) < shown.high && std::min(f.axis.edge(b + 1), f.axis.high_s) > shown.low;
  };
  double top = 0;
  for (const auto& panel : f.panels) {
    for (int b = 0; b < static_cast<int>(panel.counts.size()); ++b) {
      if (!bin_shown(b))
        continue;
      const int c = panel.counts[static_cast<std::size_t>(b)];
      const double v =
          f.relative ? (panel.robots > 0 ? static_cast<double>(c) / panel.robots : 0.0) : c;
      top = std::max(top, v);
    }
  }
  if (top <= 0)
    top = 1;
  top *= 1.08;
  const std::vector<double> y_ticks = nice_ticks(0, top, 4);
  const std::vector<double> x_ticks = nice_ticks(shown.low, shown.high, 5);
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const HistogramPanel& panel = f.panels[i];
    const int row = static_cast<int>(i) / columns;
    const int col = static_cast<int>(i) % columns;
    const QRectF plot = hist_plot_rect(f, i);
    p.setPen(Qt::black);
    p.setFont(font(12, true));
    draw_text(
        p, QRectF(plot.left() - 10, plot.top() - kPanelTitle, plot.width() + 20, kPanelTitle),
        Qt::AlignCenter,
        q(panel.title) + QStringLiteral(" (%1 robots, %2 runs)").arg(panel.robots).arg(panel.runs));
    draw_y_axis(p, plot, 0, top, y_ticks, col == 0);
    const double span = shown.high - shown.low;
    QColor fill = colour(panel.series);
    fill.setAlpha(200);
    p.setPen(QPen(fill.darker(130), 0.5));
    p.setBrush(fill);
    for (int b = 0; b < bins && b < static_cast<int>(panel.counts.size()); ++b) {
      const int c = panel.counts[static_cast<std::size_t>(b)];
      if (c == 0 || !bin_shown(b))
        continue;
      const double v =
          f.relative ? (panel.robots > 0 ? static_cast<double>(c) / panel.robots : 0.0) : c;
      // A bar cut by the window ends at the plot's edge.
      const double x0 =
          plot.left() + (std::max(f.axis.edge(b), shown.low) - shown.low) / span * plot.width();
      const double x1 =
          plot.left() + (std::min({f.axis.edge(b + 1), f.axis.high_s, shown.high}) - shown.low) /
                            span * plot.width();
      const double y = plot.bottom() - v / top * plot.height();
      p.drawRect(QRectF(QPointF(x0, y), QPointF(x1, plot.bottom())));
      if (marks != nullptr) {
        marks->push_back({x0, y, x1 - x0, plot.bottom() - y,
                          panel.title + ": " + tick_text(f.axis.edge(b)).toStdString() + "–" +
                              tick_text(f.axis.edge(b + 1)).toStdString() + " s, " +
                              std::to_string(c) + " of " + std::to_string(panel.robots) +
                              " robots"});
      }
    }
    p.setPen(Qt::black);
    p.setBrush(Qt::NoBrush);
    p.drawRect(plot);
    p.setFont(font(10));
    for (double t : x_ticks) {
      const double x = plot.left() + (t - shown.low) / span * plot.width();
      p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
      draw_text(p, QRectF(x - 24, plot.bottom() + 5, 48, 14), Qt::AlignCenter, tick_text(t));
    }
    if (row == (static_cast<int>(f.panels.size()) - 1) / columns) {
      p.setFont(font(11));
      draw_text(p, QRectF(plot.left() - 20, plot.bottom() + 19, plot.width() + 40, 16),
                Qt::AlignCenter, q(f.x_label));
    }
  }
  draw_rotated_label(p, 14, height / 2.0, f.relative ? "fraction of robots" : "robots");
}

// ---- run timeline --------------------------------------------------------------------------

constexpr double kTimelineWidth = 760.0;
constexpr double kTimelineLeft = 72.0;  // room for "robot 12" and the y axis' tick labels
constexpr double kStripHeight = 18.0;
constexpr double kStripsTop = 56.0;         // below the title and the state legend
constexpr double kTimeAxisBelow = 44.0;     // tick labels and "time (min)"
constexpr double kParameterHeight = 200.0;  // the trajectory plot
constexpr double kKeyHeight = 28.0;
constexpr double kSecondsPerMinute = 60.0;

QColor state_colour(RobotState state) {
  switch (state) {
    case RobotState::rest:
      return QColor(0xC8, 0xC8, 0xC8);
    case RobotState::search:
      return QColor(0x3B, 0x7D, 0xD8);
    case RobotState::retrieve:
      return QColor(0x2E, 0xA0, 0x43);
    case RobotState::give_up:
      return QColor(0xD6, 0x3A, 0x2F);
  }
  return Qt::gray;
}

QRectF timeline_strips_rect(const TimelineFigure& f) {
  return {kTimelineLeft, kStripsTop, kTimelineWidth - kTimelineLeft - kMarginRight,
          kStripHeight * static_cast<double>(std::max<std::size_t>(f.robots.size(), 1))};
}

QRectF timeline_parameter_rect(const TimelineFigure& f) {
  const QRectF strips = timeline_strips_rect(f);
  return {strips.left(), strips.bottom() + kTimeAxisBelow + kPanelTitle, strips.width(),
          kParameterHeight};
}

std::pair<int, int> timeline_size(const TimelineFigure& f) {
  const double key_top = timeline_parameter_rect(f).bottom() + kTimeAxisBelow;
  return {static_cast<int>(kTimelineWidth), static_cast<int>(std::ceil(key_top + kKeyHeight))};
}

AxisWindow timeline_full_range(const TimelineFigure& f) {
  return {0.0, static_cast<double>(std::max<core::Millis>(f.duration_ms, 1)) / 1000.0};
}

QString robot_name(const RobotTimeline& robot) {
  return QStringLiteral("robot %1").arg(robot.robot);
}

bool robot_shown(const TimelineFigure& f, std::size_t i) {
  return i >= f.shown.size() || f.shown[i];
}

// The key entries: a line in the robot's colour and its name, left to right.
std::vector<QRectF> timeline_key_rects(const TimelineFigure& f) {
  const QFontMetricsF metrics(font(12));
  std::vector<QRectF> rects;
  double x = kTimelineLeft;
  const double y = timeline_parameter_rect(f).bottom() + kTimeAxisBelow;
  for (const RobotTimeline& robot : f.robots) {
    const double width = 24.0 + metrics.horizontalAdvance(robot_name(robot));
    rects.emplace_back(x, y, width, 20.0);
    x += width + 16.0;
  }
  return rects;
}

// The time axis under a plot: ticks in minutes over the window drawn (s).
void draw_time_axis(QPainter& p, const QRectF& plot, const AxisWindow& window) {
  p.setPen(Qt::black);
  p.drawLine(QPointF(plot.left(), plot.bottom()), QPointF(plot.right(), plot.bottom()));
  p.setFont(font(11));
  const double low_min = window.low / kSecondsPerMinute;
  const double high_min = window.high / kSecondsPerMinute;
  for (double t : nice_ticks(low_min, high_min, 8)) {
    const double x = plot.left() + (t - low_min) / (high_min - low_min) * plot.width();
    p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
    draw_text(p, QRectF(x - 30, plot.bottom() + 5, 60, 16), Qt::AlignCenter, tick_text(t));
  }
  p.setFont(font(12));
  draw_text(p, QRectF(plot.left(), plot.bottom() + 21, plot.width(), 18),
            Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("time (min)"));
}

// The state legend and the run's key, under the title.
void paint_timeline_legend(QPainter& p, const TimelineFigure& f, double width) {
  // The state legend.
  p.setFont(font(12));
  const QFontMetricsF metrics(p.font());
  double legend_x = kTimelineLeft;
  for (RobotState state :
       {RobotState::rest, RobotState::search, RobotState::retrieve, RobotState::give_up}) {
    p.fillRect(QRectF(legend_x, 33, 14, 14), state_colour(state));
    const QString name = q(to_string(state));
    const double w = metrics.horizontalAdvance(name);
    p.setPen(Qt::black);
    draw_text(p, QRectF(legend_x + 20, 30, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, name);
    legend_x += 20 + w + 16;
  }
  // The run's key beside the legend, elided: setup, strategy, instance (and seed) without the
  // leading source, which the title names in words ("emulated", never the key's "real"). Any
  // part of a key selects the run, so the shown text still works as `timeline`'s RUN.
  p.setFont(font(11));
  const QRectF run_key(legend_x, 30, width - kMarginRight - legend_x, 20);
  const std::string source_prefix = core::to_string(f.source) + ":";
  const std::string shown_key =
      f.run_id.rfind(source_prefix, 0) == 0 ? f.run_id.substr(source_prefix.size()) : f.run_id;
  draw_text(
      p, run_key, Qt::AlignRight | Qt::AlignVCenter,
      QFontMetricsF(p.font()).elidedText(q("run " + shown_key), Qt::ElideMiddle, run_key.width()));
}

// One strip of controller states per robot (a hidden robot keeps its label).
void paint_state_strips(QPainter& p, const TimelineFigure& f, const AxisWindow& window,
                        std::vector<FigureMark>* marks) {
  const double span_s = window.high - window.low;
  const QRectF strips = timeline_strips_rect(f);
  auto x_of = [&](double t_s) {
    return strips.left() + (t_s - window.low) / span_s * strips.width();
  };
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const RobotTimeline& robot = f.robots[i];
    const double y = strips.top() + kStripHeight * static_cast<double>(i);
    p.setPen(Qt::black);
    p.setFont(font(11));
    draw_text(p, QRectF(0, y, kTimelineLeft - 8, kStripHeight), Qt::AlignRight | Qt::AlignVCenter,
              robot_name(robot));
    if (!robot_shown(f, i))
      continue;
    p.save();
    p.setClipRect(strips);
    for (const StateSpan& span : robot.spans) {
      const double begin_s = static_cast<double>(span.begin_ms) / 1000.0;
      const double end_s = static_cast<double>(span.end_ms) / 1000.0;
      if (end_s < window.low || begin_s > window.high)
        continue;
      const double x0 = x_of(begin_s);
      const double x1 = std::max(x_of(end_s), x0 + 0.5);
      p.fillRect(QRectF(x0, y + 1, x1 - x0, kStripHeight - 2), state_colour(span.state));
      if (marks != nullptr) {
        marks->push_back({x0, y + 1, x1 - x0, kStripHeight - 2,
                          robot_name(robot).toStdString() + ": " + to_string(span.state) + " " +
                              core::number_text(begin_s) + "-" + core::number_text(end_s) + " s"});
      }
    }
    p.restore();
  }
  draw_time_axis(p, strips, window);
}

void paint_parameter_plot(QPainter& p, const TimelineFigure& f, const AxisWindow& window) {
  const double span_s = window.high - window.low;
  const QRectF strips = timeline_strips_rect(f);
  auto x_of = [&](double t_s) {
    return strips.left() + (t_s - window.low) / span_s * strips.width();
  };
  // Parameter trajectory (rest equivalent, s): the value holds until the next update.
  const QRectF plot = timeline_parameter_rect(f);
  p.setPen(Qt::black);
  p.setFont(font(12));
  draw_text(p, QRectF(plot.left(), plot.top() - kPanelTitle, plot.width(), kPanelTitle),
            Qt::AlignLeft | Qt::AlignVCenter,
            f.parameter_kind == core::ParameterKind::leave_probability_per_s
                ? QStringLiteral("parameter as its rest equivalent 1/P_l (s)")
                : QStringLiteral("parameter: rest time (s)"));
  double max_rest_s = 0.0;
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    if (!robot_shown(f, i))
      continue;
    for (const ParameterPoint& point : f.robots[i].parameter) {
      if (std::isfinite(point.rest_equivalent_s))
        max_rest_s = std::max(max_rest_s, point.rest_equivalent_s);
    }
  }
  if (max_rest_s > 0.0) {
    const std::vector<double> ticks = nice_ticks(0.0, max_rest_s);
    const double y_max = std::max(ticks.back(), max_rest_s);
    draw_y_axis(p, plot, 0.0, y_max, ticks, true);
    draw_rotated_label(p, 14, plot.center().y(), "rest equivalent (s)");
    auto y_of = [&](double rest_s) { return plot.bottom() - rest_s / y_max * plot.height(); };
    p.save();
    p.setClipRect(plot.adjusted(0, -2, 0, 2));
    for (std::size_t i = 0; i < f.robots.size(); ++i) {
      if (!robot_shown(f, i))
        continue;
      QPainterPath path;
      bool started = false;
      double last_y = 0.0;
      for (const ParameterPoint& point : f.robots[i].parameter) {
        if (!std::isfinite(point.rest_equivalent_s))
          continue;
        const double x = x_of(static_cast<double>(point.t_ms) / 1000.0);
        const double y = y_of(point.rest_equivalent_s);
        if (!started) {
          path.moveTo(x, y);
          started = true;
        } else {
          path.lineTo(x, last_y);
          path.lineTo(x, y);
        }
        last_y = y;
      }
      if (!started)
        continue;
      path.lineTo(x_of(static_cast<double>(f.duration_ms) / 1000.0), last_y);
      p.setPen(QPen(colour(static_cast<int>(i)), 2.0));
      p.setBrush(Qt::NoBrush);
      p.drawPath(path);
    }
    p.restore();
  } else {
    p.setPen(Qt::black);
    draw_text(p, plot, Qt::AlignCenter, QStringLiteral("no parameter events in this run"));
  }
  p.setPen(Qt::black);
  p.drawLine(QPointF(plot.left(), plot.top()), QPointF(plot.left(), plot.bottom()));
  draw_time_axis(p, plot, window);
}

void paint_robot_key(QPainter& p, const TimelineFigure& f) {
  // The robot key; a hidden robot's entry faded and struck through.
  const std::vector<QRectF> keys = timeline_key_rects(f);
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const QRectF& key = keys[i];
    QColor line_colour = colour(static_cast<int>(i));
    QColor name_colour = Qt::black;
    QFont name_font = font(12);
    if (!robot_shown(f, i)) {
      line_colour.setAlpha(60);
      name_colour = QColor(150, 150, 150);
      name_font.setStrikeOut(true);
    }
    p.setPen(QPen(line_colour, 3.0));
    p.drawLine(QPointF(key.left(), key.center().y()), QPointF(key.left() + 18, key.center().y()));
    p.setPen(name_colour);
    p.setFont(name_font);
    draw_text(p, QRectF(key.left() + 24, key.top(), key.width() - 24, key.height()),
              Qt::AlignLeft | Qt::AlignVCenter, robot_name(f.robots[i]));
  }
}

void paint_timeline(QPainter& p, const TimelineFigure& f, std::vector<FigureMark>* marks) {
  const auto [width, height] = timeline_size(f);
  p.fillRect(QRectF(0, 0, width, height), Qt::white);
  draw_title_and_legend(p, width, f.title, {});
  paint_timeline_legend(p, f, width);
  const AxisWindow window = f.time_window.value_or(timeline_full_range(f));
  paint_state_strips(p, f, window, marks);
  paint_parameter_plot(p, f, window);
  paint_robot_key(p, f);
}

// ---- confidence sequences against the margin -----------------------------------------------

constexpr double kSequencePanelWidth = 380.0;
constexpr double kSequencePanelHeight = 300.0;
constexpr double kSequenceGap = 84.0;        // room for the next panel's y axis and its label
constexpr double kSequenceTop = 82.0;        // title, series legend, band legend, panel title
constexpr double kSequenceAxisBelow = 44.0;  // tick labels and the x label
constexpr double kSequenceNote = 22.0;       // the note under the panels

QColor series_colour(int index) {
  return index < 0 ? QColor(0x22, 0x22, 0x22) : colour(index);
}

QRectF sequence_plot_rect(std::size_t panel) {
  return {kMarginLeft + static_cast<double>(panel) * (kSequencePanelWidth + kSequenceGap),
          kSequenceTop + kPanelTitle, kSequencePanelWidth, kSequencePanelHeight};
}

std::pair<int, int> sequence_size(const SequenceFigure& f) {
  const double panels = static_cast<double>(std::max<std::size_t>(1, f.panels.size()));
  const double w = kMarginLeft + panels * kSequencePanelWidth + (panels - 1.0) * kSequenceGap +
                   kMarginRight + 8.0;
  const double h =
      kSequenceTop + kPanelTitle + kSequencePanelHeight + kSequenceAxisBelow + kSequenceNote + 8.0;
  return {static_cast<int>(std::ceil(std::max(w, 560.0))), static_cast<int>(std::ceil(h))};
}

AxisWindow sequence_full_range(const SequenceFigure& f) {
  double last = 0.0;
  for (const auto& panel : f.panels) {
    for (const auto& series : panel.series) {
      for (const auto& mark : series.marks) {
        if (std::isfinite(mark.lab_runs_per_cell))
          last = std::max(last, mark.lab_runs_per_cell);
      }
    }
  }
  return {0.0, last > 0.0 ? last * 1.2 : 1.0};
}

// The panel's value axis: the margins and every estimate, and the interval ends that are not
// too far beyond them (an end beyond is clipped with an arrowhead, as an unbounded one).
AxisWindow sequence_value_range(const SequencePanel& panel) {
  double margin = 0.0, largest_estimate = 0.0;
  for (const auto& series : panel.series) {
    if (std::isfinite(series.margin))
      margin = std::max(margin, std::abs(series.margin));
    for (const auto& mark : series.marks) {
      if (std::isfinite(mark.estimate))
        largest_estimate = std::max(largest_estimate, std::abs(mark.estimate));
    }
  }
  const double limit = std::max({3.0 * margin, 1.5 * largest_estimate, 1e-9});
  double low = -margin, high = margin;
  for (const auto& series : panel.series) {
    for (const auto& mark : series.marks) {
      for (double v : {mark.estimate, mark.low, mark.high}) {
        if (!std::isfinite(v))
          continue;
        v = std::clamp(v, -limit, limit);
        low = std::min(low, v);
        high = std::max(high, v);
      }
    }
  }
  if (!(high > low)) {
    low = -1.0;
    high = 1.0;
  }
  const double pad = 0.08 * (high - low);
  return {low - pad, high + pad};
}

// An arrowhead at (x, y) pointing up (`up`) or down: the end lies beyond the panel.
void draw_arrowhead(QPainter& p, double x, double y, bool up, const QColor& c) {
  QPainterPath head;
  const double dy = up ? 7.0 : -7.0;
  head.moveTo(x, y);
  head.lineTo(x - 4.0, y + dy);
  head.lineTo(x + 4.0, y + dy);
  head.closeSubpath();
  p.fillPath(head, c);
}

std::string people_number(double v) {
  return core::people_number(v, 3);
}

// The title, the series legend and what the band, the bars and the arrowheads are.
void paint_sequence_legend(QPainter& p, const SequenceFigure& f, double width) {
  p.setPen(Qt::black);
  p.setFont(font(15, true));
  draw_text(p, QRectF(0, 4, width, 22), Qt::AlignHCenter | Qt::AlignVCenter, q(f.title));
  // The series legend (the first panel's series; every panel has the same members).
  std::vector<std::pair<std::string, int>> legend;
  for (const auto& panel : f.panels) {
    for (const auto& series : panel.series) {
      if (std::none_of(legend.begin(), legend.end(),
                       [&](const auto& l) { return l.first == series.label; }))
        legend.emplace_back(series.label, series.colour);
    }
  }
  p.setFont(font(12));
  const QFontMetricsF metrics(p.font());
  double total = 0;
  for (const auto& [label, c] : legend)
    total += 22 + metrics.horizontalAdvance(q(label)) + 16;
  double x = std::max(4.0, (width - total) / 2);
  for (const auto& [label, c] : legend) {
    const QColor shade = series_colour(c);
    p.setPen(QPen(shade, 2));
    p.drawLine(QPointF(x + 7, 32), QPointF(x + 7, 48));
    p.setBrush(shade);
    p.drawEllipse(QPointF(x + 7, 40), 3.5, 3.5);
    p.setBrush(Qt::NoBrush);
    p.setPen(Qt::black);
    const double w = metrics.horizontalAdvance(q(label));
    draw_text(p, QRectF(x + 20, 30, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, q(label));
    x += 22 + w + 16;
  }
  // What the band, the bars and the arrowheads are.
  p.setFont(font(11));
  const QString key = QStringLiteral(
                          "shaded: ±margin · bar: %1 at each look · dot: estimate · "
                          "arrowhead: the interval goes on beyond the panel (unbounded)")
                          .arg(q(f.interval_name));
  draw_text(p, QRectF(4, 52, width - 8, 16), Qt::AlignHCenter | Qt::AlignVCenter, key);
}

// Panel `pi`: its margin bands, the 0 line and each member's intervals at every look.
void paint_sequence_panel(QPainter& p, const SequenceFigure& f, std::size_t pi,
                          const AxisWindow& runs, std::vector<FigureMark>* marks) {
  const double runs_span = runs.high - runs.low;
  const SequencePanel& panel = f.panels[pi];
  const QRectF plot = sequence_plot_rect(pi);
  const AxisWindow values = sequence_value_range(panel);
  auto y_of = [&](double v) {
    return plot.bottom() - (v - values.low) / (values.high - values.low) * plot.height();
  };
  auto x_of = [&](double r) { return plot.left() + (r - runs.low) / runs_span * plot.width(); };
  p.setPen(Qt::black);
  p.setFont(font(13, true));
  draw_text(p, QRectF(plot.left(), plot.top() - kPanelTitle, plot.width(), kPanelTitle),
            Qt::AlignCenter, q(panel.title));
  draw_y_axis(p, plot, values.low, values.high, nice_ticks(values.low, values.high), true);
  draw_rotated_label(p, plot.left() - 54, plot.center().y(), "lab − sim (" + panel.unit + ")");
  p.save();
  p.setClipRect(plot);
  // The ±margin band (one per distinct margin; members of a panel normally share one).
  std::vector<double> margins;
  for (const auto& series : panel.series) {
    if (std::isfinite(series.margin) && series.margin > 0.0 &&
        std::none_of(margins.begin(), margins.end(), [&](double m) {
          return std::abs(m - series.margin) <= 1e-9 * std::max(1.0, m);
        }))
      margins.push_back(series.margin);
  }
  for (double m : margins) {
    p.fillRect(QRectF(QPointF(plot.left(), y_of(m)), QPointF(plot.right(), y_of(-m))),
               QColor(0x00, 0x9E, 0x73, margins.size() > 1 ? 30 : 45));
    p.setPen(QPen(QColor(0x00, 0x9E, 0x73), 1, Qt::DashLine));
    p.drawLine(QPointF(plot.left(), y_of(m)), QPointF(plot.right(), y_of(m)));
    p.drawLine(QPointF(plot.left(), y_of(-m)), QPointF(plot.right(), y_of(-m)));
  }
  p.setPen(QPen(QColor(0x55, 0x55, 0x55), 1.2));
  p.drawLine(QPointF(plot.left(), y_of(0.0)), QPointF(plot.right(), y_of(0.0)));
  const double dodge = 8.0;
  const double middle = (static_cast<double>(panel.series.size()) - 1.0) / 2.0;
  for (std::size_t si = 0; si < panel.series.size(); ++si) {
    const SequenceSeries& series = panel.series[si];
    const QColor c = series_colour(series.colour);
    const double offset = (static_cast<double>(si) - middle) * dodge;
    // The estimates joined look to look.
    if (series.marks.size() > 1) {
      QPainterPath line;
      for (std::size_t k = 0; k < series.marks.size(); ++k) {
        const QPointF point(x_of(series.marks[k].lab_runs_per_cell) + offset,
                            y_of(series.marks[k].estimate));
        if (k == 0)
          line.moveTo(point);
        else
          line.lineTo(point);
      }
      QColor faint = c;
      faint.setAlpha(110);
      p.setPen(QPen(faint, 1, Qt::DotLine));
      p.setBrush(Qt::NoBrush);
      p.drawPath(line);
    }
    for (const SequenceMark& mark : series.marks) {
      const double cx = x_of(mark.lab_runs_per_cell) + offset;
      const bool low_clipped = !(mark.low >= values.low);
      const bool high_clipped = !(mark.high <= values.high);
      const double y_low = low_clipped ? plot.bottom() : y_of(mark.low);
      const double y_high = high_clipped ? plot.top() : y_of(mark.high);
      p.setPen(QPen(c, 2));
      p.drawLine(QPointF(cx, y_low), QPointF(cx, y_high));
      if (low_clipped)
        draw_arrowhead(p, cx, plot.bottom(), false, c);
      else
        p.drawLine(QPointF(cx - 3, y_low), QPointF(cx + 3, y_low));
      if (high_clipped)
        draw_arrowhead(p, cx, plot.top(), true, c);
      else
        p.drawLine(QPointF(cx - 3, y_high), QPointF(cx + 3, y_high));
      p.setPen(QPen(Qt::white, 1));
      p.setBrush(c);
      p.drawEllipse(QPointF(cx, std::clamp(y_of(mark.estimate), plot.top(), plot.bottom())), 3.5,
                    3.5);
      p.setBrush(Qt::NoBrush);
      if (marks != nullptr) {
        marks->push_back(
            {cx - 4, y_high, 8, y_low - y_high,
             panel.title + ", " + series.label + ", look " + std::to_string(mark.look) + " (" +
                 people_number(mark.lab_runs_per_cell) + " lab runs per cell, " +
                 std::to_string(mark.cells) + " cells): estimate " + people_number(mark.estimate) +
                 ", " + f.interval_name + " " + people_number(mark.low) + " to " +
                 people_number(mark.high) + " " + panel.unit + ", margin ±" +
                 people_number(series.margin) + " (" + series.claim + ")"});
      }
    }
  }
  p.restore();
  p.setPen(Qt::black);
  p.setBrush(Qt::NoBrush);
  p.drawRect(plot);
  p.setFont(font(11));
  for (double t : nice_ticks(runs.low, runs.high, 6)) {
    const double tx = x_of(t);
    p.drawLine(QPointF(tx, plot.bottom()), QPointF(tx, plot.bottom() + 4));
    draw_text(p, QRectF(tx - 24, plot.bottom() + 5, 48, 14), Qt::AlignCenter, tick_text(t));
  }
  p.setFont(font(12));
  draw_text(p, QRectF(plot.left(), plot.bottom() + 21, plot.width(), 18), Qt::AlignCenter,
            QStringLiteral("lab runs per cell (cumulative, at each look)"));
  if (panel.series.empty()) {
    p.setFont(font(12));
    draw_text(p, plot, Qt::AlignCenter, QStringLiteral("no member with lab runs yet"));
  }
}

void paint_sequences(QPainter& p, const SequenceFigure& f, std::vector<FigureMark>* marks) {
  const auto [width, height] = sequence_size(f);
  p.fillRect(QRectF(0, 0, width, height), Qt::white);
  paint_sequence_legend(p, f, width);
  const AxisWindow runs = f.runs_window.value_or(sequence_full_range(f));
  for (std::size_t pi = 0; pi < f.panels.size(); ++pi)
    paint_sequence_panel(p, f, pi, runs, marks);
  p.setFont(font(11));
  p.setPen(QColor(0x44, 0x44, 0x44));
  draw_text(p, QRectF(4, height - kSequenceNote - 4, width - 8, kSequenceNote), Qt::AlignCenter,
            f.design == "fixed"
                ? QStringLiteral("fixed-N design: one 95 % CI, valid for one look")
                : QStringLiteral("anytime design: the running 95 % confidence sequence stays "
                                 "valid however often the study is validated"));
}
}  // namespace

bool zooms_horizontally(const Figure& figure) {
  return !std::holds_alternative<BoxPlotFigure>(figure);
}

AxisWindow full_window(const Figure& figure) {
  if (const auto* boxes = std::get_if<BoxPlotFigure>(&figure))
    return box_full_range(*boxes);
  if (const auto* timeline = std::get_if<TimelineFigure>(&figure))
    return timeline_full_range(*timeline);
  if (const auto* sequences = std::get_if<SequenceFigure>(&figure))
    return sequence_full_range(*sequences);
  return hist_full_range(std::get<HistogramFigure>(figure));
}

std::optional<AxisWindow> window_of(const Figure& figure) {
  if (const auto* boxes = std::get_if<BoxPlotFigure>(&figure))
    return boxes->value_window;
  if (const auto* timeline = std::get_if<TimelineFigure>(&figure))
    return timeline->time_window;
  if (const auto* sequences = std::get_if<SequenceFigure>(&figure))
    return sequences->runs_window;
  return std::get<HistogramFigure>(figure).time_window;
}

AxisWindow shown_window(const Figure& figure) {
  return window_of(figure).value_or(full_window(figure));
}

void set_window(Figure& figure, std::optional<AxisWindow> window) {
  if (auto* boxes = std::get_if<BoxPlotFigure>(&figure)) {
    boxes->value_window = window;
  } else if (auto* timeline = std::get_if<TimelineFigure>(&figure)) {
    timeline->time_window = window;
  } else if (auto* sequences = std::get_if<SequenceFigure>(&figure)) {
    sequences->runs_window = window;
  } else {
    std::get<HistogramFigure>(figure).time_window = window;
  }
}

void apply_windows(Figure& figure, const FigureWindows& windows) {
  if (auto* boxes = std::get_if<BoxPlotFigure>(&figure)) {
    const auto& window =
        boxes->metric == analysis::Metric::efficiency ? windows.efficiency : windows.captured_prey;
    if (window)
      boxes->value_window = window;
  } else if (std::holds_alternative<SequenceFigure>(figure)) {
    return;  // its axis is lab runs per cell: no CLI window draws it
  } else if (windows.time_s) {
    set_window(figure, windows.time_s);
  }
}

std::vector<PlotRect> plot_rects(const Figure& figure) {
  std::vector<PlotRect> rects;
  auto add = [&](const QRectF& r) { rects.push_back({r.x(), r.y(), r.width(), r.height()}); };
  if (const auto* boxes = std::get_if<BoxPlotFigure>(&figure)) {
    for (std::size_t i = 0; i < boxes->panels.size(); ++i)
      add(box_plot_rect(i));
  } else if (const auto* timeline = std::get_if<TimelineFigure>(&figure)) {
    add(timeline_strips_rect(*timeline));
    add(timeline_parameter_rect(*timeline));
  } else if (const auto* sequences = std::get_if<SequenceFigure>(&figure)) {
    for (std::size_t i = 0; i < sequences->panels.size(); ++i)
      add(sequence_plot_rect(i));
  } else {
    const auto& histograms = std::get<HistogramFigure>(figure);
    for (std::size_t i = 0; i < histograms.panels.size(); ++i)
      add(hist_plot_rect(histograms, i));
  }
  return rects;
}

std::pair<int, int> figure_size(const Figure& figure) {
  return std::visit(
      [](const auto& f) {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, BoxPlotFigure>) {
          return box_size(f);
        } else if constexpr (std::is_same_v<std::decay_t<decltype(f)>, TimelineFigure>) {
          return timeline_size(f);
        } else if constexpr (std::is_same_v<std::decay_t<decltype(f)>, SequenceFigure>) {
          return sequence_size(f);
        } else {
          return hist_size(f);
        }
      },
      figure);
}

void paint_figure(QPainter& painter, const Figure& figure) {
  paint_figure(painter, figure, nullptr);
}

void paint_figure(QPainter& painter, const Figure& figure, std::vector<FigureMark>* marks) {
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setRenderHint(QPainter::TextAntialiasing, true);
  if (const auto* boxes = std::get_if<BoxPlotFigure>(&figure)) {
    paint_boxes(painter, *boxes, marks);
  } else if (const auto* timeline = std::get_if<TimelineFigure>(&figure)) {
    paint_timeline(painter, *timeline, marks);
  } else if (const auto* sequences = std::get_if<SequenceFigure>(&figure)) {
    paint_sequences(painter, *sequences, marks);
  } else {
    paint_histograms(painter, std::get<HistogramFigure>(figure), marks);
  }
}

void ensure_rendering() {
  if (QGuiApplication::instance() != nullptr)
    return;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
    // Qt warns on stderr without one; a private folder (0700, as the spec wants) keeps logs clean.
    const QString runtime = QDir::tempPath() + QStringLiteral("/runtime-preylab-%1").arg(getuid());
    QDir().mkpath(runtime);
    QFile::setPermissions(runtime,
                          QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    qputenv("XDG_RUNTIME_DIR", runtime.toLocal8Bit());
  }
  static int argc = 1;
  static char name[] = "preylab";
  static char* argv[] = {name, nullptr};
  static std::unique_ptr<QGuiApplication> app = std::make_unique<QGuiApplication>(argc, argv);
}

namespace {
std::string figure_title(const Figure& figure) {
  return std::visit([](const auto& f) { return f.title; }, figure);
}

void render_svg(const Figure& figure, QSvgGenerator& generator) {
  const auto [w, h] = figure_size(figure);
  generator.setSize(QSize(w, h));
  generator.setViewBox(QRect(0, 0, w, h));
  generator.setResolution(96);
  // QSvgGenerator writes the title unescaped (text items it escapes itself).
  generator.setTitle(q(figure_title(figure)).toHtmlEscaped());
  generator.setDescription(QStringLiteral("preylab figure"));
  QPainter painter(&generator);
  paint_figure(painter, figure);
  painter.end();
}
}  // namespace

std::string figure_svg(const Figure& figure) {
  ensure_rendering();
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator generator;
  generator.setOutputDevice(&buffer);
  render_svg(figure, generator);
  std::string svg = buffer.data().toStdString();
  const auto start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

namespace {
// libpng directly rather than QImage::save: Qt's writer leaves libpng's adaptive filtering on,
// which tries all five row filters on every row and took half of the encoding time; these
// figures are flat colour on white, where no filter compresses within ~6 % of it at half the
// time (measured on the report's figures, docs/benchmarks.md). `image` is Format_RGB32; written
// as 8-bit RGB with its resolution. Locals are plain values because libpng reports errors by
// longjmp.
void png_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}
void png_flush_stream(png_structp png) {
  static_cast<std::ostream*>(png_get_io_ptr(png))->flush();
}
bool write_png(const QImage& image, std::ostream& out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  volatile bool written = false;
  if (png != nullptr && info != nullptr && setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, &out, png_to_stream, png_flush_stream);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()),
                 static_cast<png_uint_32>(image.height()), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_pHYs(png, info, static_cast<png_uint_32>(image.dotsPerMeterX()),
                 static_cast<png_uint_32>(image.dotsPerMeterY()), PNG_RESOLUTION_METER);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_write_info(png, info);
    // A pixel of Format_RGB32 is the 32-bit word 0xffRRGGBB in native byte order.
    if constexpr (Q_BYTE_ORDER == Q_LITTLE_ENDIAN) {
      png_set_bgr(png);
      png_set_filler(png, 0, PNG_FILLER_AFTER);
    } else {
      png_set_filler(png, 0, PNG_FILLER_BEFORE);
    }
    for (int y = 0; y < image.height(); ++y)
      png_write_row(png, image.constScanLine(y));
    png_write_end(png, info);
    written = true;
  }
  png_destroy_write_struct(&png, &info);
  return written && out.good();
}

bool write_buffer(const QBuffer& buffer, std::ostream& out) {
  const QByteArray& bytes = buffer.data();
  out.write(bytes.constData(), bytes.size());
  return out.good();
}

// Renders the figure into `out`; false when it cannot be written.
bool render_to_stream(const Figure& figure, std::ostream& out, ImageFormat format) {
  const auto [w, h] = figure_size(figure);
  switch (format) {
    case ImageFormat::svg: {
      QBuffer buffer;
      buffer.open(QIODevice::WriteOnly);
      QSvgGenerator generator;
      generator.setOutputDevice(&buffer);
      render_svg(figure, generator);
      return write_buffer(buffer, out);
    }
    case ImageFormat::png: {
      constexpr int kScale = 2;  // crisp on high-density screens
      // Opaque (white background): no alpha channel, so the PNG is RGB — a quarter less data to
      // filter and compress than RGBA, and the same picture.
      QImage image(w * kScale, h * kScale, QImage::Format_RGB32);
      image.setDotsPerMeterX(96 * kScale * 10000 / 254);
      image.setDotsPerMeterY(96 * kScale * 10000 / 254);
      image.fill(Qt::white);
      QPainter painter(&image);
      painter.scale(kScale, kScale);
      paint_figure(painter, figure);
      painter.end();
      return write_png(image, out);
    }
    case ImageFormat::pdf: {
      QBuffer buffer;
      buffer.open(QIODevice::WriteOnly);
      QPdfWriter writer(&buffer);
      writer.setResolution(96);
      writer.setPageSize(QPageSize(QSizeF(w * 72.0 / 96.0, h * 72.0 / 96.0), QPageSize::Point));
      writer.setPageMargins(QMarginsF(0, 0, 0, 0));
      writer.setTitle(q(figure_title(figure)));
      writer.setCreator(QStringLiteral("preylab"));
      QPainter painter;
      if (!painter.begin(&writer))
        return false;
      paint_figure(painter, figure);
      painter.end();
      return write_buffer(buffer, out);
    }
  }
  return false;
}
}  // namespace

std::string write_figure(const Figure& figure, std::ostream& out, ImageFormat format) {
  ensure_rendering();
  return render_to_stream(figure, out, format) ? "" : "cannot write the figure";
}

// Through a temporary and a rename (core/files.hpp), as every output: an interrupted write never
// leaves a half-written figure under its name.
std::string write_figure(const Figure& figure, const std::string& path, ImageFormat format) {
  ensure_rendering();
  const bool written = core::write_through_temporary(path, [&](const std::filesystem::path& temp) {
    std::ofstream file(temp, std::ios::binary);
    const bool rendered = file && render_to_stream(figure, file, format);
    file.close();
    return rendered && !file.fail();
  });
  return written ? "" : "cannot write " + path;
}

namespace {
std::string probability_label(double p) {
  QString text = QString::number(p, 'g', 6);
  return "p = " + text.toStdString();
}
std::string source_suffix(const std::string& source_label) {
  return source_label.empty() ? "" : " (" + source_label + ")";
}
}  // namespace

namespace {
// The colony sizes, prey probabilities and strategies an analysis has cells of (sorted).
struct CellGrid {
  std::set<int> sizes;
  std::set<double> probabilities;
  std::set<std::string> strategies;
};
CellGrid cell_grid(const analysis::AnalysisResult& analysis) {
  CellGrid grid;
  for (const auto& c : analysis.cells) {
    grid.sizes.insert(c.setup.colony_size);
    grid.probabilities.insert(c.setup.prey_probability);
    grid.strategies.insert(c.strategy);
  }
  return grid;
}
}  // namespace

BoxPlotFigure metric_boxplots(const analysis::AnalysisResult& analysis, analysis::Metric metric,
                              const std::string& source_label) {
  BoxPlotFigure f;
  f.title = (metric == analysis::Metric::efficiency ? "Efficiency" : "Captured prey") +
            source_suffix(source_label);
  f.x_label = "prey probability (per s)";
  f.y_label = metric == analysis::Metric::efficiency ? "efficiency (prey per hour of duty time)"
                                                     : "captured prey per run";
  const auto [sizes, probabilities, strategies] = cell_grid(analysis);
  f.series.assign(strategies.begin(), strategies.end());
  f.metric = metric;
  if (!analysis.cells.empty())
    f.source = analysis.cells.front().source;
  for (int size : sizes) {
    BoxPanel panel;
    panel.title = std::to_string(size) + (size == 1 ? " robot" : " robots");
    for (double p : probabilities) {
      BoxGroup group;
      group.label = probability_label(p);
      group.setup = core::Setup{size, p};
      for (const auto& s : f.series) {
        std::optional<analysis::BoxStats> box;
        for (const auto& c : analysis.cells) {
          if (c.setup.colony_size == size && c.setup.prey_probability == p && c.strategy == s) {
            box = analysis::box_stats(metric == analysis::Metric::efficiency ? c.efficiency
                                                                             : c.captured_prey);
          }
        }
        group.boxes.push_back(box);
      }
      panel.groups.push_back(std::move(group));
    }
    f.panels.push_back(std::move(panel));
  }
  return f;
}

analysis::HistogramAxis analysis_axis(const std::vector<const analysis::AnalysisResult*>& analyses,
                                      const analysis::HistogramOptions& options) {
  std::vector<std::vector<double>> samples;
  for (const auto* a : analyses) {
    for (const auto& c : a->cells)
      samples.push_back(c.rest_equivalents_s);
  }
  return analysis::shared_axis(samples, options);
}

namespace {
HistogramPanel panel_of(const analysis::CellSample& c, const analysis::HistogramAxis& axis,
                        std::string title, int series) {
  const analysis::Histogram h = analysis::bin_values(c.rest_equivalents_s, axis);
  return HistogramPanel{std::move(title), h.counts, h.robots, c.runs,
                        series,           c.source, c.setup,  c.strategy};
}
}  // namespace

HistogramFigure specialization_grid(const analysis::AnalysisResult& analysis,
                                    const core::StrategyId& strategy,
                                    const analysis::HistogramAxis& axis,
                                    const std::string& source_label) {
  HistogramFigure f;
  f.title = "Specialization: " + strategy + source_suffix(source_label) +
            ", colony size × prey probability";
  f.axis = axis;
  const auto [sizes, probabilities, strategies] = cell_grid(analysis);
  const int series = static_cast<int>(std::distance(strategies.begin(), strategies.find(strategy)));
  f.columns = static_cast<int>(probabilities.size());
  for (int size : sizes) {
    for (double p : probabilities) {
      const std::string title = std::to_string(size) + " robots, " + probability_label(p);
      const auto it =
          std::find_if(analysis.cells.begin(), analysis.cells.end(), [&](const auto& c) {
            return c.setup.colony_size == size && c.setup.prey_probability == p &&
                   c.strategy == strategy;
          });
      if (it == analysis.cells.end()) {
        f.panels.push_back(HistogramPanel{
            title + ": no runs", std::vector<int>(static_cast<std::size_t>(axis.bins()), 0), 0, 0,
            series, analysis.cells.empty() ? core::RunSource::sim : analysis.cells.front().source,
            core::Setup{size, p}, strategy});
      } else {
        f.panels.push_back(panel_of(*it, axis, title, series));
      }
    }
  }
  return f;
}

HistogramFigure strategy_comparison(const analysis::AnalysisResult& analysis,
                                    const core::Setup& setup, const analysis::HistogramAxis& axis,
                                    const std::string& source_label) {
  HistogramFigure f;
  f.title = "Specialization by strategy, setup " + setup.key() + source_suffix(source_label);
  f.axis = axis;
  int series = 0;
  std::set<std::string> strategies;
  for (const auto& c : analysis.cells)
    strategies.insert(c.strategy);
  for (const auto& s : strategies) {
    for (const auto& c : analysis.cells) {
      if (c.setup == setup && c.strategy == s)
        f.panels.push_back(panel_of(c, axis, s, series));
    }
    ++series;
  }
  f.columns = std::max(1, static_cast<int>(f.panels.size()));
  return f;
}

LabRunCount count_lab_runs(const analysis::StudyData& data) {
  LabRunCount count;
  for (const auto& run : data.runs) {
    if (run.source == core::RunSource::real) {
      ++count.real;
      count.emulated += run.emulated ? 1 : 0;
    }
  }
  return count;
}

std::string source_label(core::RunSource source, const analysis::StudyData& data) {
  if (source == core::RunSource::sim)
    return "sim";
  const LabRunCount count = count_lab_runs(data);
  if (count.emulated == 0)
    return "real";
  return count.emulated == count.real ? "emulated" : "real + emulated";
}

HistogramFigure sim_real_histograms(const analysis::ValidationResult& result,
                                    const core::Setup& setup, const std::string& real_label) {
  HistogramFigure f;
  f.title =
      "Specialization, sim vs " + real_label + ", setup " + setup.key() + " (fraction of robots)";
  f.relative = true;
  f.columns = 2;
  std::map<std::string, int> series;
  for (const auto& h : result.histograms)
    series.try_emplace(h.strategy, static_cast<int>(series.size()));
  for (const auto& h : result.histograms) {
    if (h.setup != setup)
      continue;
    f.axis = h.axis;
    f.panels.push_back(HistogramPanel{
        h.strategy + " " + (h.source == core::RunSource::sim ? std::string("sim") : real_label),
        h.counts, h.robots, h.runs, series[h.strategy], h.source, h.setup, h.strategy});
  }
  return f;
}

SequenceFigure sequence_figure(const analysis::ValidationResult& result,
                               const std::vector<analysis::LookSummary>& looks,
                               const std::string& scope) {
  namespace v = analysis;
  SequenceFigure f;
  f.scope = scope;
  f.design = v::to_string(result.design);
  const bool anytime = result.design == v::ValidationDesign::anytime && result.anytime;
  f.interval_name = anytime ? "95 % confidence sequence" : "95 % CI";
  f.title = (scope == "all" ? std::string("All setups pooled") : "Setup " + scope) +
            (anytime ? ": confidence sequences against the margin"
                     : ": 95 % confidence intervals against the margin (fixed-N)");
  // The members with their marks, in the metric's unit.
  struct Member {
    const v::MemberEvidence* evidence;
    std::vector<SequenceMark> marks;
  };
  std::vector<Member> members;
  if (anytime) {
    for (const v::SequenceMember& m : result.anytime->members) {
      std::vector<SequenceMark> marks;
      for (const v::SequencePoint& point : m.path)
        marks.push_back({point.look, point.lab_runs_per_cell, point.cells, point.estimate,
                         point.low, point.high});
      members.push_back({&m.evidence, std::move(marks)});
    }
  } else {
    for (const v::MemberEvidence& m : result.fixed_members) {
      const v::SequencePoint point = v::fixed_member_point(m, looks);
      members.push_back({&m,
                         {{point.look, point.lab_runs_per_cell, point.cells, point.estimate,
                           point.low, point.high}}});
    }
  }
  // One colour per strategy, in the order of the other figures (alphabetical).
  std::set<core::StrategyId> strategies;
  for (const Member& m : members) {
    if (m.evidence->strategy)
      strategies.insert(*m.evidence->strategy);
  }
  for (v::Metric metric : v::kMetrics) {
    SequencePanel panel;
    panel.metric = metric;
    panel.title = metric == v::Metric::efficiency ? "efficiency" : "captured prey";
    std::vector<const Member*> levels;
    for (const Member& m : members) {
      if (m.evidence->scope == scope && m.evidence->metric == metric &&
          m.evidence->kind == v::MemberKind::level)
        levels.push_back(&m);
    }
    std::stable_sort(levels.begin(), levels.end(), [](const Member* a, const Member* b) {
      return !a->evidence->strategy && b->evidence->strategy;  // pooled first
    });
    // % of sim when every member's margin is relative to a sim mean it has.
    panel.percent = !levels.empty() && std::all_of(levels.begin(), levels.end(), [](auto* m) {
      return m->evidence->margin_rule.relative && std::isfinite(m->evidence->sim_reference) &&
             m->evidence->sim_reference != 0.0;
    });
    panel.unit = panel.percent                     ? "% of sim"
                 : metric == v::Metric::efficiency ? "prey per duty hour"
                                                   : "prey per run";
    for (const Member* m : levels) {
      const v::MemberEvidence& e = *m->evidence;
      SequenceSeries series;
      series.label = v::member_label(e);
      series.colour =
          e.strategy
              ? static_cast<int>(std::distance(strategies.begin(), strategies.find(*e.strategy)))
              : -1;
      series.claim = v::to_string(v::claim_of(e));
      const double scale = panel.percent ? 100.0 / std::abs(e.sim_reference) : 1.0;
      series.margin = e.margin * scale;
      for (SequenceMark mark : m->marks) {
        mark.estimate *= scale;
        mark.low *= scale;
        mark.high *= scale;
        series.marks.push_back(mark);
      }
      panel.series.push_back(std::move(series));
    }
    f.panels.push_back(std::move(panel));
  }
  return f;
}

TimelineFigure run_timeline(const core::Run& run) {
  const std::string source_label = run.emulated ? "emulated" : core::to_string(run.source);
  TimelineFigure f;
  f.run_id = run.id;
  f.source = run.source;
  f.emulated = run.emulated;
  f.title =
      "Robot states and parameter, " + run.setup.key() + ", " + run.strategy + ", " + source_label;
  f.parameter_kind = run.parameter_kind;
  f.robots = build_timelines(run);
  f.duration_ms = run.duration_ms;
  for (const RobotTimeline& robot : f.robots) {
    if (!robot.spans.empty())
      f.duration_ms = std::max(f.duration_ms, robot.spans.back().end_ms);
  }
  f.shown.assign(f.robots.size(), true);
  return f;
}

PlotRect timeline_key_rect(const TimelineFigure& figure, std::size_t index) {
  ensure_rendering();  // font metrics
  const std::vector<QRectF> keys = timeline_key_rects(figure);
  if (index >= keys.size())
    return {};
  return {keys[index].x(), keys[index].y(), keys[index].width(), keys[index].height()};
}

namespace {
// The timeline's table (docs/formats.md, "Timeline table"): every interval of a shown robot.
core::Table timeline_table(const TimelineFigure& f) {
  using core::Cell;
  const std::string parameter_column = core::to_string(f.parameter_kind);
  core::Table table({"source", "emulated", "run_id", "robot", "record", "state", "start_s", "end_s",
                     parameter_column, "rest_equivalent_s"});
  auto row_start = [&](const RobotTimeline& robot, const char* record) {
    return std::vector<Cell>{Cell::of(core::to_string(f.source)), Cell::of_bool(f.emulated),
                             Cell::of(f.run_id), Cell::of_int(robot.robot), Cell::of(record)};
  };
  const double end_of_run_s = static_cast<double>(f.duration_ms) / 1000.0;
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    if (!robot_shown(f, i))
      continue;
    const RobotTimeline& robot = f.robots[i];
    for (const StateSpan& span : robot.spans) {
      std::vector<Cell> row = row_start(robot, "state");
      row.push_back(Cell::of(to_string(span.state)));
      row.push_back(Cell::of(static_cast<double>(span.begin_ms) / 1000.0));
      row.push_back(Cell::of(static_cast<double>(span.end_ms) / 1000.0));
      row.push_back(Cell::missing());
      row.push_back(Cell::missing());
      table.add(std::move(row));
    }
    for (std::size_t k = 0; k < robot.parameter.size(); ++k) {
      const ParameterPoint& point = robot.parameter[k];
      std::vector<Cell> row = row_start(robot, "parameter");
      row.push_back(Cell::missing());
      row.push_back(Cell::of(static_cast<double>(point.t_ms) / 1000.0));
      row.push_back(Cell::of(k + 1 < robot.parameter.size()
                                 ? static_cast<double>(robot.parameter[k + 1].t_ms) / 1000.0
                                 : end_of_run_s));
      row.push_back(Cell::of(point.value));
      row.push_back(Cell::of(point.rest_equivalent_s));
      table.add(std::move(row));
    }
  }
  return table;
}

// The sequences figure's table: one row per member and look, in the panel's unit.
core::Table sequence_table(const SequenceFigure& f) {
  using core::Cell;
  core::Table table({"scope", "metric", "member", "look", "lab_runs_per_cell", "cells", "unit",
                     "estimate", "low", "high", "margin"});
  const auto finite = [](double v) { return std::isfinite(v) ? Cell::of(v) : Cell::missing(); };
  for (const SequencePanel& panel : f.panels) {
    const std::string unit = panel.percent                                  ? "percent_of_sim"
                             : panel.metric == analysis::Metric::efficiency ? "prey_per_duty_h"
                                                                            : "prey_per_run";
    for (const SequenceSeries& series : panel.series) {
      for (const SequenceMark& mark : series.marks) {
        table.add({Cell::of(f.scope), Cell::of(analysis::metric_name(panel.metric)),
                   Cell::of(series.label), Cell::of_int(mark.look), finite(mark.lab_runs_per_cell),
                   Cell::of_int(mark.cells), Cell::of(unit), finite(mark.estimate),
                   finite(mark.low), finite(mark.high), finite(series.margin)});
      }
    }
  }
  return table;
}

// The run_metrics.csv column of a metric: its name with its unit.
std::string metric_column(analysis::Metric metric) {
  return metric == analysis::Metric::efficiency ? "efficiency_prey_per_duty_h" : "retrieved_prey";
}
}  // namespace

core::Table figure_table(const Figure& figure, const analysis::StudyData& data) {
  using core::Cell;
  if (const auto* timeline = std::get_if<TimelineFigure>(&figure))
    return timeline_table(*timeline);
  if (const auto* sequences = std::get_if<SequenceFigure>(&figure))
    return sequence_table(*sequences);
  if (const auto* histograms = std::get_if<HistogramFigure>(&figure)) {
    std::vector<analysis::Histogram> rows;
    for (const HistogramPanel& panel : histograms->panels) {
      analysis::Histogram h;
      h.source = panel.source;
      h.setup = panel.setup;
      h.strategy = panel.strategy;
      h.axis = histograms->axis;
      h.counts = panel.counts;
      h.robots = panel.robots;
      h.runs = panel.runs;
      rows.push_back(std::move(h));
    }
    return analysis::histogram_table(data, rows);
  }
  const auto& boxes = std::get<BoxPlotFigure>(figure);
  const std::string column = metric_column(boxes.metric);
  std::vector<std::string> columns{
      "source", "emulated", "setup", "colony_size", "prey_probability_per_s", "strategy", "runs"};
  for (const char* statistic :
       {"q1_", "median_", "q3_", "whisker_low_", "whisker_high_", "outliers_"})
    columns.push_back(statistic + column);
  core::Table table(std::move(columns));
  for (const BoxPanel& panel : boxes.panels) {
    for (const BoxGroup& group : panel.groups) {
      for (std::size_t s = 0; s < group.boxes.size() && s < boxes.series.size(); ++s) {
        const auto& box = group.boxes[s];
        std::vector<Cell> row{
            Cell::of(core::to_string(boxes.source)),
            Cell::of_bool(analysis::emulated_in(data, boxes.source, group.setup, boxes.series[s])),
            Cell::of(group.setup.key()),
            Cell::of_int(group.setup.colony_size),
            Cell::of(group.setup.prey_probability),
            Cell::of(boxes.series[s]),
            Cell::of_int(box ? box->n : 0)};
        if (!box || box->n == 0) {
          row.insert(row.end(), 6, Cell::missing());
        } else {
          std::string outliers;  // the values beyond the whiskers, in increasing order
          for (double v : box->outliers)
            outliers += (outliers.empty() ? "" : " ") + core::number_text(v);
          for (double v : {box->q1, box->median, box->q3, box->whisker_low, box->whisker_high})
            row.push_back(Cell::of(v));
          row.push_back(Cell::of(outliers));
        }
        table.add(std::move(row));
      }
    }
  }
  return table;
}

}  // namespace preylab::report
