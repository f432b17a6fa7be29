#include "app/gui/figure_view.hpp"

#include <QPainter>
#include <algorithm>

namespace preylab::gui {

FigureView::FigureView(QWidget* parent) : QWidget(parent) {
  setAccessibleName(tr("Figure"));
  setBackgroundRole(QPalette::Base);
  setAutoFillBackground(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void FigureView::setFigure(const report::Figure& figure) {
  figure_ = figure;
  update();
}

void FigureView::clear() {
  figure_.reset();
  update();
}

void FigureView::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  if (!figure_) {
    painter.drawText(rect(), Qt::AlignCenter, tr("No figure"));
    return;
  }
  painter.fillRect(rect(), Qt::white);  // figures are designed on white, as in the reports
  const auto [figure_width, figure_height] = report::figure_size(*figure_);
  if (figure_width <= 0 || figure_height <= 0)
    return;
  // Scale the figure's CSS-pixel canvas to fit, centred, keeping its aspect ratio.
  const double scale = std::min(static_cast<double>(width()) / figure_width,
                                static_cast<double>(height()) / figure_height);
  painter.translate((width() - figure_width * scale) / 2.0,
                    (height() - figure_height * scale) / 2.0);
  painter.scale(scale, scale);
  painter.setRenderHint(QPainter::Antialiasing);
  report::paint_figure(painter, *figure_);
}

}  // namespace preylab::gui
