#include "app/gui/run_timeline_widget.hpp"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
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
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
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
  visible_.assign(timelines_.size(), true);
  cursor_ms_.reset();
  resetView();
}

void RunTimelineWidget::clear() {
  timelines_.clear();
  visible_.clear();
  duration_ms_ = 0;
  cursor_ms_.reset();
  resetView();
}

void RunTimelineWidget::setRobotVisible(std::size_t index, bool visible) {
  if (index < visible_.size()) {
    visible_[index] = visible;
    update();
    emit cursorMoved(cursorText());
  }
}

bool RunTimelineWidget::robotVisible(std::size_t index) const {
  return index < visible_.size() && visible_[index];
}

void RunTimelineWidget::setCursorTime(std::optional<core::Millis> t_ms) {
  if (t_ms)
    t_ms = std::clamp<core::Millis>(*t_ms, 0, duration_ms_);
  cursor_ms_ = t_ms;
  update();
  emit cursorMoved(cursorText());
}

QString RunTimelineWidget::cursorText() const {
  if (!cursor_ms_ || timelines_.empty())
    return {};
  const core::Millis t = *cursor_ms_;
  QStringList robots;
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    if (!visible_[i])
      continue;
    const RobotTimeline& timeline = timelines_[i];
    QString state;
    for (const StateSpan& span : timeline.spans) {
      if (span.begin_ms <= t && (t < span.end_ms || &span == &timeline.spans.back()))
        state = QString::fromStdString(to_string(span.state));
      if (span.begin_ms > t)
        break;
    }
    QString text = tr("robot %1: %2").arg(timeline.robot).arg(state);
    const ParameterPoint* last = nullptr;
    for (const ParameterPoint& point : timeline.parameter) {
      if (point.t_ms > t)
        break;
      if (std::isfinite(point.rest_equivalent_s))
        last = &point;
    }
    if (last != nullptr)
      text += tr(", %1 s").arg(last->rest_equivalent_s, 0, 'f', 1);
    robots << text;
  }
  return tr("t = %1 min — %2")
      .arg(static_cast<double>(t) / kMsPerMinute, 0, 'f', 2)
      .arg(robots.join(QStringLiteral("; ")));
}

void RunTimelineWidget::resetView() {
  view_begin_ms_ = 0;
  view_end_ms_ = duration_ms_;
  update();
}

void RunTimelineWidget::zoomTime(double factor, core::Millis anchor_ms) {
  if (duration_ms_ <= 0 || !(factor > 0.0))
    return;
  // At most 1 s of run time across the plot; never beyond the run.
  const double span = static_cast<double>(view_end_ms_ - view_begin_ms_);
  const double new_span = std::clamp(span / factor, 1'000.0, static_cast<double>(duration_ms_));
  const double share = span > 0 ? static_cast<double>(anchor_ms - view_begin_ms_) / span : 0.5;
  double begin = static_cast<double>(anchor_ms) - share * new_span;
  begin = std::clamp(begin, 0.0, static_cast<double>(duration_ms_) - new_span);
  view_begin_ms_ = static_cast<core::Millis>(std::llround(begin));
  view_end_ms_ = view_begin_ms_ + static_cast<core::Millis>(std::llround(new_span));
  update();
}

void RunTimelineWidget::panTime(core::Millis delta_ms) {
  const core::Millis span = view_end_ms_ - view_begin_ms_;
  view_begin_ms_ = std::clamp<core::Millis>(view_begin_ms_ + delta_ms, 0, duration_ms_ - span);
  view_end_ms_ = view_begin_ms_ + span;
  update();
}

int RunTimelineWidget::plotLeft() const {
  const QFontMetrics metrics = fontMetrics();
  return metrics.horizontalAdvance(QStringLiteral("robot 00 ")) + metrics.height();
}

int RunTimelineWidget::plotWidth() const {
  return std::max(width() - fontMetrics().height() - plotLeft(), 10);
}

double RunTimelineWidget::xAtTime(core::Millis t_ms) const {
  const double span = static_cast<double>(std::max<core::Millis>(view_end_ms_ - view_begin_ms_, 1));
  return plotLeft() + static_cast<double>(t_ms - view_begin_ms_) / span * plotWidth();
}

core::Millis RunTimelineWidget::timeAtX(double x) const {
  const double share = std::clamp((x - plotLeft()) / plotWidth(), 0.0, 1.0);
  return view_begin_ms_ + static_cast<core::Millis>(std::llround(
                              share * static_cast<double>(view_end_ms_ - view_begin_ms_)));
}

void RunTimelineWidget::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0.0)
    zoomTime(std::pow(1.25, notches), timeAtX(event->position().x()));
  event->accept();
}

void RunTimelineWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    drag_from_x_ = event->position().x();
    dragged_ = false;
  }
  QWidget::mousePressEvent(event);
}

void RunTimelineWidget::mouseMoveEvent(QMouseEvent* event) {
  const double x = event->position().x();
  if (drag_from_x_ && std::abs(x - *drag_from_x_) >= 2.0) {
    const double ms_per_px =
        static_cast<double>(view_end_ms_ - view_begin_ms_) / std::max(plotWidth(), 1);
    panTime(static_cast<core::Millis>(std::llround((*drag_from_x_ - x) * ms_per_px)));
    drag_from_x_ = x;
    dragged_ = true;
  }
  if (!timelines_.empty() && x >= plotLeft() && x <= plotLeft() + plotWidth())
    setCursorTime(timeAtX(x));
  QWidget::mouseMoveEvent(event);
}

void RunTimelineWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && !dragged_) {
    for (std::size_t i = 0; i < key_rects_.size(); ++i) {
      if (key_rects_[i].contains(event->position()))
        setRobotVisible(i, !robotVisible(i));
    }
  }
  drag_from_x_.reset();
  QWidget::mouseReleaseEvent(event);
}

void RunTimelineWidget::keyPressEvent(QKeyEvent* event) {
  const core::Millis step = std::max<core::Millis>((view_end_ms_ - view_begin_ms_) / 100, 1);
  const core::Millis at = cursor_ms_.value_or((view_begin_ms_ + view_end_ms_) / 2);
  switch (event->key()) {
    case Qt::Key_Left:
      setCursorTime(at - step);
      break;
    case Qt::Key_Right:
      setCursorTime(at + step);
      break;
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      zoomTime(1.25, at);
      break;
    case Qt::Key_Minus:
      zoomTime(0.8, at);
      break;
    case Qt::Key_0:
      resetView();
      break;
    default:
      QWidget::keyPressEvent(event);
  }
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

  const int left = plotLeft();
  const int plot_width = plotWidth();
  auto x_of = [&](core::Millis t_ms) { return xAtTime(t_ms); };
  const QRectF plot_columns(left, 0, plot_width, height());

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
    if (visible_[i]) {
      painter.save();
      painter.setClipRect(plot_columns);
      for (const StateSpan& span : timeline.spans) {
        if (span.end_ms < view_begin_ms_ || span.begin_ms > view_end_ms_)
          continue;
        const double x0 = x_of(span.begin_ms);
        const double x1 = std::max(x_of(span.end_ms), x0 + 0.5);
        painter.fillRect(QRectF(x0, y + 1, x1 - x0, strip_height - 2), stateColor(span.state));
      }
      painter.restore();
    }
    y += strip_height;
  }

  // Time axis (minutes), shared by strips and trajectory.
  const double begin_min = static_cast<double>(view_begin_ms_) / kMsPerMinute;
  const double end_min = static_cast<double>(view_end_ms_) / kMsPerMinute;
  const double step_min = tick_step(end_min - begin_min, 8);
  const int strips_bottom = y;
  auto draw_time_axis = [&](int axis_y) {
    painter.setPen(text_color);
    painter.drawLine(QPointF(left, axis_y), QPointF(left + plot_width, axis_y));
    for (double t = std::ceil(begin_min / step_min - 1e-9) * step_min; t <= end_min + 1e-9;
         t += step_min) {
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
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    if (!visible_[i])
      continue;
    for (const ParameterPoint& point : timelines_[i].parameter) {
      if (std::isfinite(point.rest_equivalent_s)) {
        max_rest_s = std::max(max_rest_s, point.rest_equivalent_s);
      }
    }
  }
  painter.drawText(QPointF(left, plot_top - line / 3), parameter_label_);
  // The time cursor: one line through the strips and the trajectory plot.
  auto draw_cursor = [&](int bottom) {
    if (!cursor_ms_ || *cursor_ms_ < view_begin_ms_ || *cursor_ms_ > view_end_ms_)
      return;
    const double x = x_of(*cursor_ms_);
    painter.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.0, Qt::DashLine));
    painter.drawLine(QPointF(x, line * 2.0), QPointF(x, bottom));
    painter.setPen(text_color);
  };
  if (max_rest_s <= 0.0) {
    painter.drawText(QRectF(left, plot_top, plot_width, plot_bottom - plot_top), Qt::AlignCenter,
                     tr("no parameter events in this run"));
    draw_cursor(strips_bottom);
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
  painter.save();
  painter.setClipRect(QRectF(left, 0, plot_width, height()));
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    const RobotTimeline& timeline = timelines_[i];
    if (timeline.parameter.empty() || !visible_[i])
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
  painter.restore();
  draw_time_axis(plot_bottom);
  draw_cursor(plot_bottom);
  // Robot colour key of the trajectory.
  int key_x = left;
  const int key_y = plot_bottom + line * 2;
  key_rects_.clear();
  for (std::size_t i = 0; i < timelines_.size(); ++i) {
    const int entry_x = key_x;
    // A hidden robot's key entry is drawn faded and struck through.
    QColor colour = robotColor(i);
    QColor name_colour = text_color;
    if (!visible_[i]) {
      colour.setAlpha(60);
      name_colour.setAlpha(110);
    }
    painter.setPen(QPen(colour, 3.0));
    painter.drawLine(QPointF(key_x, key_y + line / 2.0), QPointF(key_x + line, key_y + line / 2.0));
    key_x += line + line / 3;
    painter.setPen(name_colour);
    const QString name = tr("robot %1").arg(timelines_[i].robot);
    QFont font = painter.font();
    font.setStrikeOut(!visible_[i]);
    painter.setFont(font);
    painter.drawText(QPointF(key_x, key_y + metrics.ascent()), name);
    font.setStrikeOut(false);
    painter.setFont(font);
    key_x += metrics.horizontalAdvance(name) + line;
    key_rects_.emplace_back(entry_x, key_y, key_x - entry_x - line / 2, line);
  }
}

}  // namespace preylab::gui
