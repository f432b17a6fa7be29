#include "app/gui/figure_view.hpp"

#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace preylab::gui {

namespace {
constexpr double kMaxZoom = 20.0;
constexpr double kZoomStep = 1.25;  // per wheel notch or key press
constexpr double kPanStep = 40.0;   // px per arrow key
}  // namespace

FigureView::FigureView(QWidget* parent) : QWidget(parent) {
  setAccessibleName(tr("Figure"));
  setAccessibleDescription(
      tr("Wheel or +/- to zoom, drag or arrow keys to pan, 0 to fit; hover for values"));
  setBackgroundRole(QPalette::Base);
  setAutoFillBackground(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
}

void FigureView::setFigure(const report::Figure& figure) {
  const bool same_kind = figure_ && figure_->index() == figure.index();
  figure_ = figure;
  if (!same_kind)
    resetView();
  collectMarks();
  update();
}

void FigureView::clear() {
  figure_.reset();
  marks_.clear();
  hover_text_.clear();
  update();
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
  // Fit, centred, keeping the aspect ratio; then the user's zoom and pan.
  const double fit = std::min(static_cast<double>(width()) / figure_width,
                              static_cast<double>(height()) / figure_height);
  const double scale = fit * zoom_;
  t.translate((width() - figure_width * scale) / 2.0 + pan_.x(),
              (height() - figure_height * scale) / 2.0 + pan_.y());
  t.scale(scale, scale);
  return t;
}

void FigureView::setZoom(double zoom, QPointF anchor) {
  zoom = std::clamp(zoom, 1.0, kMaxZoom);
  // Keep the figure point under `anchor` where it is.
  const QPointF figure_point = transform().inverted().map(anchor);
  zoom_ = zoom;
  if (zoom_ == 1.0) {
    pan_ = {};
  } else {
    pan_ += anchor - transform().map(figure_point);
  }
  update();
  emit viewChanged();
}

void FigureView::zoomBy(double factor) {
  setZoom(zoom_ * factor, QPointF(width() / 2.0, height() / 2.0));
}

void FigureView::panBy(QPointF delta_px) {
  if (zoom_ <= 1.0)
    return;  // the whole figure is on screen
  pan_ += delta_px;
  update();
  emit viewChanged();
}

void FigureView::resetView() {
  zoom_ = 1.0;
  pan_ = {};
  update();
  emit viewChanged();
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
  if (zoom_ > 1.0) {
    painter.setPen(QColor(0x55, 0x55, 0x55));
    painter.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignRight | Qt::AlignTop,
                     tr("zoom %1× (0 to fit)").arg(zoom_, 0, 'f', 1));
  }
}

void FigureView::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0.0)
    setZoom(zoom_ * std::pow(kZoomStep, notches), event->position());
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
    case Qt::Key_Left:
      panBy({kPanStep, 0});
      break;
    case Qt::Key_Right:
      panBy({-kPanStep, 0});
      break;
    case Qt::Key_Up:
      panBy({0, kPanStep});
      break;
    case Qt::Key_Down:
      panBy({0, -kPanStep});
      break;
    default:
      QWidget::keyPressEvent(event);
  }
}

}  // namespace preylab::gui
