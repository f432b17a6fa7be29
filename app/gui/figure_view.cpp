#include "app/gui/figure_view.hpp"

#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "core/table.hpp"

namespace preylab::gui {

namespace {
constexpr double kMaxZoom = 20.0;
constexpr double kZoomStep = 1.25;  // per wheel notch or key press
constexpr double kPanStep = 40.0;   // px per arrow key

// A window edge rounded to 4 significant digits of the window's span, so the CLI option that
// draws it is short to type (--time-window 120.5 340 rather than 120.49999…).
double rounded_edge(double value, double span) {
  const int decimals =
      span > 0.0 ? std::max(0, 3 - static_cast<int>(std::floor(std::log10(span)))) : 3;
  return QString::number(value, 'f', decimals).toDouble();
}

// The same zoomed axis: every histogram zooms time; box plots zoom their metric's values.
bool same_axis(const report::Figure& a, const report::Figure& b) {
  if (a.index() != b.index())
    return false;
  if (const auto* boxes = std::get_if<report::BoxPlotFigure>(&a))
    return boxes->metric == std::get<report::BoxPlotFigure>(b).metric;
  return true;
}
}  // namespace

FigureView::FigureView(QWidget* parent) : QWidget(parent) {
  setAccessibleName(tr("Figure"));
  setAccessibleDescription(
      tr("Wheel or +/- to zoom the axis, drag or arrow keys to pan, 0 to show it all; hover for "
         "values"));
  setBackgroundRole(QPalette::Base);
  setAutoFillBackground(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
}

void FigureView::setFigure(const report::Figure& figure) {
  const bool keep = base_ && same_axis(*base_, figure);
  base_ = figure;
  // The kept window is fitted into the new figure's axis (other bins may have narrowed it).
  setWindow(keep ? window_ : std::nullopt);
}

void FigureView::clear() {
  base_.reset();
  figure_.reset();
  window_.reset();
  marks_.clear();
  hover_text_.clear();
  update();
}

void FigureView::showWindow() {
  if (!base_)
    return;
  figure_ = base_;
  report::set_window(*figure_, window_);
  collectMarks();
  if (!hover_text_.isEmpty()) {
    // The readout follows the new drawing under the pointer (another figure, window or bins).
    const QString text = valueAt(hover_at_);
    if (text != hover_text_) {
      hover_text_ = text;
      emit hoverChanged(text);
    }
  }
  update();
  emit viewChanged();
}

void FigureView::collectMarks() {
  marks_.clear();
  if (!figure_)
    return;
  // The painter reports what it draws; paint once into a 1×1 image to learn the marks.
  QImage scratch(1, 1, QImage::Format_ARGB32);
  QPainter painter(&scratch);
  report::paint_figure(painter, *figure_, &marks_);
}

QTransform FigureView::transform() const {
  QTransform t;
  if (!figure_)
    return t;
  const auto [figure_width, figure_height] = report::figure_size(*figure_);
  if (figure_width <= 0 || figure_height <= 0)
    return t;
  // Fit, centred, keeping the aspect ratio.
  const double scale = std::min(static_cast<double>(width()) / figure_width,
                                static_cast<double>(height()) / figure_height);
  t.translate((width() - figure_width * scale) / 2.0, (height() - figure_height * scale) / 2.0);
  t.scale(scale, scale);
  return t;
}

double FigureView::zoom() const {
  if (!figure_ || !window_)
    return 1.0;
  const report::AxisWindow full = report::full_window(*base_);
  return (full.high - full.low) / (window_->high - window_->low);
}

std::optional<double> FigureView::axisValueAt(QPointF widget_point) const {
  if (!figure_)
    return std::nullopt;
  const QPointF p = transform().inverted().map(widget_point);
  const bool horizontal = report::zooms_horizontally(*figure_);
  const report::AxisWindow shown = report::shown_window(*figure_);
  for (const report::PlotRect& r : report::plot_rects(*figure_)) {
    const bool inside = horizontal ? p.x() >= r.x && p.x() <= r.x + r.width
                                   : p.y() >= r.y && p.y() <= r.y + r.height;
    if (!inside)
      continue;
    const double fraction =
        horizontal ? (p.x() - r.x) / r.width : (r.y + r.height - p.y()) / r.height;
    return shown.low + fraction * (shown.high - shown.low);
  }
  return std::nullopt;
}

double FigureView::pixelsPerUnit() const {
  if (!figure_)
    return 0.0;
  const std::vector<report::PlotRect> rects = report::plot_rects(*figure_);
  if (rects.empty())
    return 0.0;
  const report::AxisWindow shown = report::shown_window(*figure_);
  const double length =
      report::zooms_horizontally(*figure_) ? rects.front().width : rects.front().height;
  return length * transform().m11() / (shown.high - shown.low);
}

void FigureView::setWindow(std::optional<report::AxisWindow> window) {
  if (!base_)
    return;
  if (window) {
    // Inside the whole axis, at most kMaxZoom times narrower.
    const report::AxisWindow full = report::full_window(*base_);
    const double full_span = full.high - full.low;
    double span = std::clamp(window->high - window->low, full_span / kMaxZoom, full_span);
    double low = std::clamp(window->low, full.low, full.high - span);
    low = rounded_edge(low, span);
    const double high = rounded_edge(low + span, span);
    if (high - low >= full_span * (1.0 - 1e-9)) {
      window.reset();
    } else {
      window = report::AxisWindow{low, high};
    }
  }
  window_ = window;
  showWindow();
}

void FigureView::setZoom(double zoom, QPointF anchor) {
  if (!base_)
    return;
  zoom = std::clamp(zoom, 1.0, kMaxZoom);
  if (zoom == 1.0) {
    setWindow(std::nullopt);
    return;
  }
  const report::AxisWindow full = report::full_window(*base_);
  const report::AxisWindow shown = report::shown_window(*figure_);
  // The value under the pointer keeps its place in the window.
  const double value = axisValueAt(anchor).value_or((shown.low + shown.high) / 2.0);
  const double place = (value - shown.low) / (shown.high - shown.low);
  const double span = (full.high - full.low) / zoom;
  setWindow(report::AxisWindow{value - place * span, value - place * span + span});
}

void FigureView::zoomBy(double factor) {
  if (!figure_)
    return;
  const report::AxisWindow shown = report::shown_window(*figure_);
  const report::AxisWindow full = report::full_window(*base_);
  const double span = (full.high - full.low) / std::clamp(zoom() * factor, 1.0, kMaxZoom);
  const double middle = (shown.low + shown.high) / 2.0;
  setWindow(report::AxisWindow{middle - span / 2.0, middle + span / 2.0});
}

void FigureView::panBy(QPointF delta_px) {
  if (!window_ || pixelsPerUnit() <= 0.0)
    return;  // the whole axis is on screen
  // Dragging moves the drawing with the pointer: right shows earlier times, down higher values.
  const double along = report::zooms_horizontally(*figure_) ? -delta_px.x() : delta_px.y();
  const double shift = along / pixelsPerUnit();
  setWindow(report::AxisWindow{window_->low + shift, window_->high + shift});
}

void FigureView::resetView() {
  setWindow(std::nullopt);
}

QString FigureView::windowOption() const {
  if (!figure_ || !window_)
    return {};
  QString option = QStringLiteral("--time-window");
  if (const auto* boxes = std::get_if<report::BoxPlotFigure>(&*figure_)) {
    option = boxes->metric == analysis::Metric::efficiency
                 ? QStringLiteral("--efficiency-window")
                 : QStringLiteral("--captured-prey-window");
  }
  return QStringLiteral("%1 %2 %3")
      .arg(option, QString::fromStdString(core::number_text(window_->low)),
           QString::fromStdString(core::number_text(window_->high)));
}

QString FigureView::valueAt(QPointF widget_point) const {
  if (!figure_)
    return {};
  const QPointF p = transform().inverted().map(widget_point);
  for (const report::FigureMark& mark : marks_) {
    // Thin bars and boxes get a 2-pixel margin so they can be hit.
    const QRectF r = QRectF(mark.x, mark.y, mark.width, mark.height).adjusted(-2, -2, 2, 2);
    if (r.contains(p))
      return QString::fromStdString(mark.text);
  }
  return {};
}

void FigureView::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  if (!figure_) {
    painter.drawText(rect(), Qt::AlignCenter, tr("No figure"));
    return;
  }
  painter.fillRect(rect(), Qt::white);  // figures are designed on white, as in the reports
  painter.setTransform(transform());
  painter.setRenderHint(QPainter::Antialiasing);
  report::paint_figure(painter, *figure_);
  painter.resetTransform();
  if (window_) {
    // What is shown, as the option that exports it from the CLI.
    painter.setPen(QColor(0x55, 0x55, 0x55));
    painter.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignRight | Qt::AlignTop,
                     tr("zoom %1×: %2 (0 shows all)").arg(zoom(), 0, 'f', 1).arg(windowOption()));
  }
  if (!hover_text_.isEmpty()) {
    // The readout in a box next to the pointer, kept inside the widget.
    const QFontMetrics metrics = fontMetrics();
    QRectF box(hover_at_ + QPointF(14, 14),
               QSizeF(metrics.horizontalAdvance(hover_text_) + 12, metrics.height() + 8));
    if (box.right() > width())
      box.moveRight(hover_at_.x() - 8);
    if (box.bottom() > height())
      box.moveBottom(hover_at_.y() - 8);
    painter.setPen(QColor(0x33, 0x33, 0x33));
    painter.setBrush(QColor(255, 255, 225, 240));
    painter.drawRect(box);
    painter.drawText(box, Qt::AlignCenter, hover_text_);
  }
}

void FigureView::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0.0)
    setZoom(zoom() * std::pow(kZoomStep, notches), event->position());
  event->accept();
}

void FigureView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    drag_from_ = event->position();
    setCursor(Qt::ClosedHandCursor);
  }
  QWidget::mousePressEvent(event);
}

void FigureView::mouseMoveEvent(QMouseEvent* event) {
  if (drag_from_) {
    panBy(event->position() - *drag_from_);
    drag_from_ = event->position();
  }
  const QString text = valueAt(event->position());
  hover_at_ = event->position();
  if (text != hover_text_) {
    hover_text_ = text;
    emit hoverChanged(text);
  }
  update();
  QWidget::mouseMoveEvent(event);
}

void FigureView::mouseReleaseEvent(QMouseEvent* event) {
  drag_from_.reset();
  unsetCursor();
  QWidget::mouseReleaseEvent(event);
}

void FigureView::mouseDoubleClickEvent(QMouseEvent* /*event*/) {
  resetView();
}

void FigureView::leaveEvent(QEvent* event) {
  if (!hover_text_.isEmpty()) {
    hover_text_.clear();
    emit hoverChanged({});
    update();
  }
  QWidget::leaveEvent(event);
}

void FigureView::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      zoomBy(kZoomStep);
      break;
    case Qt::Key_Minus:
      zoomBy(1.0 / kZoomStep);
      break;
    case Qt::Key_0:
      resetView();
      break;
    case Qt::Key_Left:  // earlier times, or lower values
    case Qt::Key_Down:
      panBy({kPanStep, -kPanStep});
      break;
    case Qt::Key_Right:  // later times, or higher values
    case Qt::Key_Up:
      panBy({-kPanStep, kPanStep});
      break;
    default:
      QWidget::keyPressEvent(event);
  }
}

}  // namespace preylab::gui
