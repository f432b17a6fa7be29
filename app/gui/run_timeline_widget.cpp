#include "app/gui/run_timeline_widget.hpp"

#include <QFileDialog>
#include <QKeyEvent>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "app/gui/figure_export.hpp"
#include "app/gui/preferences.hpp"

namespace preylab::gui {

namespace {
constexpr double kMsPerMinute = 60'000.0;
constexpr double kMsPerSecond = 1'000.0;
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
  figure_ = report::run_timeline(run);
  cursor_ms_.reset();
  resetView();
}

void RunTimelineWidget::clear() {
  figure_ = {};
  cursor_ms_.reset();
  resetView();
}

void RunTimelineWidget::setRobotVisible(std::size_t index, bool visible) {
  if (index < figure_.shown.size()) {
    figure_.shown[index] = visible;
    update();
    emit cursorMoved(cursorText());
  }
}

bool RunTimelineWidget::robotVisible(std::size_t index) const {
  return index < figure_.shown.size() && figure_.shown[index];
}

QRectF RunTimelineWidget::keyRect(std::size_t index) const {
  if (!hasRun())
    return {};
  const report::PlotRect key = report::timeline_key_rect(figure_, index);
  return toWidget().mapRect(QRectF(key.x, key.y, key.width, key.height));
}

QString RunTimelineWidget::markAt(QPointF point) const {
  const QPointF at = toWidget().inverted().map(point);
  for (const report::FigureMark& mark : marks_) {
    if (QRectF(mark.x, mark.y, mark.width, mark.height).contains(at))
      return QString::fromStdString(mark.text);
  }
  return {};
}

void RunTimelineWidget::setCursorTime(std::optional<core::Millis> t_ms) {
  if (t_ms)
    t_ms = std::clamp<core::Millis>(*t_ms, 0, figure_.duration_ms);
  cursor_ms_ = t_ms;
  update();
  emit cursorMoved(cursorText());
}

QString RunTimelineWidget::cursorText() const {
  if (!cursor_ms_ || !hasRun())
    return {};
  const core::Millis t = *cursor_ms_;
  QStringList robots;
  for (std::size_t i = 0; i < figure_.robots.size(); ++i) {
    if (!robotVisible(i))
      continue;
    const RobotTimeline& timeline = figure_.robots[i];
    QString state;
    for (const StateSpan& span : timeline.spans) {
      if (span.begin_ms <= t && (t < span.end_ms || &span == &timeline.spans.back()))
        state = QString::fromStdString(report::to_string(span.state));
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

core::Millis RunTimelineWidget::viewBegin() const {
  return figure_.time_window ? std::llround(figure_.time_window->low * kMsPerSecond) : 0;
}

core::Millis RunTimelineWidget::viewEnd() const {
  return figure_.time_window ? std::llround(figure_.time_window->high * kMsPerSecond)
                             : figure_.duration_ms;
}

void RunTimelineWidget::setView(core::Millis begin_ms, core::Millis end_ms) {
  if (begin_ms <= 0 && end_ms >= figure_.duration_ms) {
    figure_.time_window.reset();  // the whole run: the figure the CLI draws without a window
  } else {
    figure_.time_window = report::AxisWindow{static_cast<double>(begin_ms) / kMsPerSecond,
                                             static_cast<double>(end_ms) / kMsPerSecond};
  }
  update();
}

void RunTimelineWidget::setTimeWindow(std::optional<report::AxisWindow> window_s) {
  figure_.time_window = window_s;
  update();
}

void RunTimelineWidget::resetView() {
  figure_.time_window.reset();
  update();
}

void RunTimelineWidget::zoomTime(double factor, core::Millis anchor_ms) {
  const core::Millis duration = figure_.duration_ms;
  if (duration <= 0 || !(factor > 0.0))
    return;
  const core::Millis view_begin = viewBegin();
  const core::Millis view_end = viewEnd();
  // At most 1 s of run time across the plot; never beyond the run.
  const double span = static_cast<double>(view_end - view_begin);
  const double new_span = std::clamp(span / factor, 1'000.0, static_cast<double>(duration));
  const double share = span > 0 ? static_cast<double>(anchor_ms - view_begin) / span : 0.5;
  double begin = static_cast<double>(anchor_ms) - share * new_span;
  begin = std::clamp(begin, 0.0, static_cast<double>(duration) - new_span);
  const core::Millis begin_ms = std::llround(begin);
  setView(begin_ms, begin_ms + std::llround(new_span));
}

void RunTimelineWidget::panTime(core::Millis delta_ms) {
  const core::Millis span = viewEnd() - viewBegin();
  const core::Millis begin =
      std::clamp<core::Millis>(viewBegin() + delta_ms, 0, figure_.duration_ms - span);
  setView(begin, begin + span);
}

QTransform RunTimelineWidget::toWidget() const {
  const auto [w, h] = report::figure_size(report::Figure(figure_));
  const double scale =
      std::max(std::min(width() / static_cast<double>(w), height() / static_cast<double>(h)), 0.1);
  QTransform transform;
  transform.translate(std::max((width() - w * scale) / 2.0, 0.0), 0.0);
  transform.scale(scale, scale);
  return transform;
}

QRectF RunTimelineWidget::stripsRect() const {
  const report::PlotRect strips = report::plot_rects(report::Figure(figure_)).front();
  return toWidget().mapRect(QRectF(strips.x, strips.y, strips.width, strips.height));
}

QRectF RunTimelineWidget::stripRect(std::size_t index) const {
  const QRectF strips = stripsRect();
  const double height =
      strips.height() / static_cast<double>(std::max<std::size_t>(figure_.robots.size(), 1));
  return {strips.left(), strips.top() + height * static_cast<double>(index), strips.width(),
          height};
}

double RunTimelineWidget::xAtTime(core::Millis t_ms) const {
  const QRectF strips = stripsRect();
  const double span = static_cast<double>(std::max<core::Millis>(viewEnd() - viewBegin(), 1));
  return strips.left() + static_cast<double>(t_ms - viewBegin()) / span * strips.width();
}

core::Millis RunTimelineWidget::timeAtX(double x) const {
  const QRectF strips = stripsRect();
  const double share = std::clamp((x - strips.left()) / strips.width(), 0.0, 1.0);
  return viewBegin() + static_cast<core::Millis>(
                           std::llround(share * static_cast<double>(viewEnd() - viewBegin())));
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
  if (drag_from_x_ && std::abs(x - *drag_from_x_) >= 2.0 && hasRun()) {
    const double ms_per_px =
        static_cast<double>(viewEnd() - viewBegin()) / std::max(stripsRect().width(), 1.0);
    panTime(static_cast<core::Millis>(std::llround((*drag_from_x_ - x) * ms_per_px)));
    drag_from_x_ = x;
    dragged_ = true;
  }
  if (hasRun()) {
    const QRectF strips = stripsRect();
    if (x >= strips.left() && x <= strips.right())
      setCursorTime(timeAtX(x));
    const QString mark = markAt(event->position());
    if (mark.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(event->globalPosition().toPoint(), mark, this);
  }
  QWidget::mouseMoveEvent(event);
}

void RunTimelineWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && !dragged_) {
    for (std::size_t i = 0; i < figure_.robots.size(); ++i) {
      if (keyRect(i).contains(event->position()))
        setRobotVisible(i, !robotVisible(i));
    }
  }
  drag_from_x_.reset();
  QWidget::mouseReleaseEvent(event);
}

void RunTimelineWidget::keyPressEvent(QKeyEvent* event) {
  const core::Millis step = std::max<core::Millis>((viewEnd() - viewBegin()) / 100, 1);
  const core::Millis at = cursor_ms_.value_or((viewBegin() + viewEnd()) / 2);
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

QString RunTimelineWidget::exportTo(const QString& path) const {
  if (!hasRun())
    return tr("no run to export");
  const Preferences preferences = Preferences::load();
  // The timeline's table needs no study data (every column comes from the run).
  return export_figure(report::Figure(figure_), analysis::StudyData{}, path,
                       export_format_for(path), preferences.png_scale, preferences.png_dpi);
}

void RunTimelineWidget::exportInteractive() {
  if (!hasRun())
    return;
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export timeline"), QStringLiteral("timeline.svg"),
                                   tr("SVG (*.svg);;PNG (*.png);;PDF (*.pdf);;CSV data (*.csv)"));
  if (path.isEmpty())
    return;
  const QString error = exportTo(path);
  if (!error.isEmpty())
    QMessageBox::warning(this, tr("Export timeline"), error);
}

void RunTimelineWidget::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  if (!hasRun() || figure_.duration_ms <= 0) {
    painter.setPen(palette().color(QPalette::Text));
    painter.drawText(rect(), Qt::AlignCenter, tr("Select a run to see its timeline"));
    return;
  }
  painter.save();
  painter.setTransform(toWidget());
  marks_.clear();
  report::paint_figure(painter, report::Figure(figure_), &marks_);
  painter.restore();
  // The time cursor: one line through the strips and the trajectory plot (not exported).
  if (cursor_ms_ && *cursor_ms_ >= viewBegin() && *cursor_ms_ <= viewEnd()) {
    const std::vector<report::PlotRect> plots = report::plot_rects(report::Figure(figure_));
    const QRectF parameter = toWidget().mapRect(
        QRectF(plots.back().x, plots.back().y, plots.back().width, plots.back().height));
    const double x = xAtTime(*cursor_ms_);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.0, Qt::DashLine));
    painter.drawLine(QPointF(x, stripsRect().top()), QPointF(x, parameter.bottom()));
  }
}

}  // namespace preylab::gui
