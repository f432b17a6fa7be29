#include "app/gui/run_timeline_widget.hpp"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace preylab::gui {

namespace {
constexpr double kMsPerMinute = 60'000.0;

// A "nice" tick step (1, 2 or 5 × 10^n) so that about `target` ticks cover `span`.
double tick_step(double span, int target) {
  if (!(span > 0.0))
    return 1.0;
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= factor * magnitude)
      return factor * magnitude;
  }
  return 10.0 * magnitude;
}
}  // namespace

RunTimelineWidget::RunTimelineWidget(QWidget* parent) : QWidget(parent) {
  setAccessibleName(tr("Run timeline"));
  setAccessibleDescription(
      tr("Per-robot controller states over time and the parameter trajectory of each robot"));
  setBackgroundRole(QPalette::Base);
  setAutoFillBackground(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void RunTimelineWidget::setRun(const core::Run& run) {
  timelines_ = build_timelines(run);
  duration_ms_ = run.duration_ms;
  for (const RobotTimeline& timeline : timelines_) {
    if (!timeline.spans.empty())
      duration_ms_ = std::max(duration_ms_, timeline.spans.back().end_ms);
  }
  parameter_label_ = run.parameter_kind == core::ParameterKind::leave_probability_per_s
                         ? tr("rest equivalent 1/P_l (s)")
                         : tr("rest time (s)");
  update();
}

void RunTimelineWidget::clear() {
  timelines_.clear();
  duration_ms_ = 0;
  update();
}

QSize RunTimelineWidget::sizeHint() const {
  return {640, 480};
}
QSize RunTimelineWidget::minimumSizeHint() const {
  return {320, 240};
}

QColor RunTimelineWidget::stateColor(RobotState state) {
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

QColor RunTimelineWidget::robotColor(std::size_t index) {
  // Colour-blind-safe palette (Okabe & Ito 2008).
  static const QColor palette[] = {QColor(0x00, 0x72, 0xB2), QColor(0xE6, 0x9F, 0x00),
                                   QColor(0x00, 0x9E, 0x73), QColor(0xCC, 0x79, 0xA7),
                                   QColor(0x56, 0xB4, 0xE9), QColor(0xD5, 0x5E, 0x00),
                                   QColor(0xF0, 0xE4, 0x42), QColor(0x00, 0x00, 0x00)};
  return palette[index % (sizeof palette / sizeof palette[0])];
}

void RunTimelineWidget::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  const QFontMetrics metrics = fontMetrics();
  const int line = metrics.height();
  const QColor text_color = palette().color(QPalette::Text);
  painter.setPen(text_color);

  if (timelines_.empty() || duration_ms_ <= 0) {
    painter.drawText(rect(), Qt::AlignCenter, tr("Select a run to see its timeline"));
    return;
  }

  const int left = metrics.horizontalAdvance(QStringLiteral("robot 00 ")) + line;
  const int right = width() - line;
  const int plot_width = std::max(right - left, 10);
  auto x_of = [&](core::Millis t_ms) {
    return left + static_cast<double>(t_ms) / static_cast<double>(duration_ms_) * plot_width;
  };

  // Legend.
  int y = line / 2;
  int legend_x = left;
  for (RobotState state :
       {RobotState::rest, RobotState::search, RobotState::retrieve, RobotState::give_up}) {
    painter.fillRect(QRectF(legend_x, y + line * 0.2, line * 0.8, line * 0.6), stateColor(state));
    legend_x += line;
    const QString name = QString::fromStdString(to_string(state));
    painter.drawText(QPointF(legend_x, y + metrics.ascent()), name);
    legend_x += metrics.horizontalAdvance(name) + line;
  }
  y += line * 2;

  // State strips: at most a third of the height, so the trajectory keeps room.
  const int strip_count = static_cast<int>(timelines_.size());
  const int strip_height =
      std::clamp((height() / 3 - line) / std::max(strip_count, 1), line / 2, line * 2);
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    const RobotTimeline& timeline = timelines_[i];
    const QRectF label_rect(0, y, left - line / 2, strip_height);
    painter.setPen(text_color);
    painter.drawText(label_rect, Qt::AlignRight | Qt::AlignVCenter,
                     tr("robot %1").arg(timeline.robot));
    for (const StateSpan& span : timeline.spans) {
      const double x0 = x_of(span.begin_ms);
      const double x1 = std::max(x_of(span.end_ms), x0 + 0.5);
      painter.fillRect(QRectF(x0, y + 1, x1 - x0, strip_height - 2), stateColor(span.state));
    }
    y += strip_height;
  }

  // Time axis (minutes), shared by strips and trajectory.
  const double duration_min = static_cast<double>(duration_ms_) / kMsPerMinute;
  const double step_min = tick_step(duration_min, 8);
  auto draw_time_axis = [&](int axis_y) {
    painter.setPen(text_color);
    painter.drawLine(QPointF(left, axis_y), QPointF(left + plot_width, axis_y));
    for (double t = 0.0; t <= duration_min + 1e-9; t += step_min) {
      const double x = x_of(static_cast<core::Millis>(t * kMsPerMinute));
      painter.drawLine(QPointF(x, axis_y), QPointF(x, axis_y + line / 4));
      const QString label = QString::number(t, 'g', 4);
      painter.drawText(
          QPointF(x - metrics.horizontalAdvance(label) / 2.0, axis_y + line / 4 + metrics.ascent()),
          label);
    }
  };
  draw_time_axis(y + 2);
  y += line * 2;
  painter.drawText(QPointF(left + plot_width - metrics.horizontalAdvance(tr("time (min)")),
                           y + metrics.ascent() - line / 2),
                   tr("time (min)"));
  y += line;

  // Parameter trajectory: rest equivalent in seconds, step plot per robot.
  const int plot_top = y + line;
  const int plot_bottom = height() - line * 3;
  if (plot_bottom - plot_top < line * 3)
    return;
  double max_rest_s = 0.0;
  for (const RobotTimeline& timeline : timelines_) {
    for (const ParameterPoint& point : timeline.parameter) {
      if (std::isfinite(point.rest_equivalent_s)) {
        max_rest_s = std::max(max_rest_s, point.rest_equivalent_s);
      }
    }
  }
  painter.drawText(QPointF(left, plot_top - line / 3), parameter_label_);
  if (max_rest_s <= 0.0) {
    painter.drawText(QRectF(left, plot_top, plot_width, plot_bottom - plot_top), Qt::AlignCenter,
                     tr("no parameter events in this run"));
    return;
  }
  const double y_step = tick_step(max_rest_s, 5);
  const double y_max = std::ceil(max_rest_s / y_step) * y_step;
  auto y_of = [&](double rest_s) {
    return plot_bottom - rest_s / y_max * (plot_bottom - plot_top);
  };
  painter.setPen(text_color);
  painter.drawLine(QPointF(left, plot_top), QPointF(left, plot_bottom));
  for (double v = 0.0; v <= y_max + 1e-9; v += y_step) {
    const double yy = y_of(v);
    painter.setPen(palette().color(QPalette::Mid));
    painter.drawLine(QPointF(left, yy), QPointF(left + plot_width, yy));
    painter.setPen(text_color);
    const QString label = QString::number(v, 'g', 4);
    painter.drawText(
        QPointF(left - metrics.horizontalAdvance(label) - line / 3, yy + metrics.ascent() / 2.0),
        label);
  }
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    const RobotTimeline& timeline = timelines_[i];
    if (timeline.parameter.empty())
      continue;
    QPainterPath path;
    bool started = false;
    double last_y = 0.0;
    for (const ParameterPoint& point : timeline.parameter) {
      if (!std::isfinite(point.rest_equivalent_s))
        continue;
      const double x = x_of(point.t_ms);
      const double yy = y_of(point.rest_equivalent_s);
      if (!started) {
        path.moveTo(x, yy);
        started = true;
      } else {
        path.lineTo(x, last_y);  // the parameter holds until the next update
        path.lineTo(x, yy);
      }
      last_y = yy;
    }
    if (!started)
      continue;
    path.lineTo(x_of(duration_ms_), last_y);
    painter.setPen(QPen(robotColor(i), 2.0));
    painter.drawPath(path);
  }
  draw_time_axis(plot_bottom);
  // Robot colour key of the trajectory.
  int key_x = left;
  const int key_y = plot_bottom + line * 2;
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    painter.setPen(QPen(robotColor(i), 3.0));
    painter.drawLine(QPointF(key_x, key_y + line / 2.0), QPointF(key_x + line, key_y + line / 2.0));
    key_x += line + line / 3;
    painter.setPen(text_color);
    const QString name = tr("robot %1").arg(timelines_[i].robot);
    painter.drawText(QPointF(key_x, key_y + metrics.ascent()), name);
    key_x += metrics.horizontalAdvance(name) + line;
  }
}

}  // namespace preylab::gui
