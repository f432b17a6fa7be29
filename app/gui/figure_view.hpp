#pragma once
// Shows one report figure, painted by app/report's painter (the drawing the SVG/PNG/PDF exports
// and the CLI's reports contain), interactively: mouse wheel or +/- zooms the figure's axis
// about the pointer (a histogram's time axis, a box plot's value axis), dragging or the arrow
// keys pan it, 0 or a double click shows the whole axis again, and hovering a bar or box shows
// its values (the painter lists what it drew, report::FigureMark).
// The zoom is an axis window of the figure itself (report::AxisWindow), not a magnifier: the
// view is always a figure the CLI draws with --time-window / --efficiency-window /
// --captured-prey-window, so exporting the view exports exactly what is on screen.
// Own widget rather than Qt Charts: the view must be the very painting the CLI exports, which a
// chart library would re-draw differently.
#include <QWidget>
#include <optional>
#include <vector>

#include "app/report/figures.hpp"

namespace preylab::gui {

class FigureView : public QWidget {
  Q_OBJECT
 public:
  explicit FigureView(QWidget* parent = nullptr);
  // Keeps the window when the new figure zooms the same axis (a histogram's time, or the same
  // metric), so live options and figure changes keep the view.
  void setFigure(const report::Figure& figure);
  void clear();
  [[nodiscard]] bool hasFigure() const { return figure_.has_value(); }
  // The figure as shown: the one given, with the view's window.
  [[nodiscard]] const std::optional<report::Figure>& figure() const { return figure_; }
  [[nodiscard]] QSize sizeHint() const override { return {720, 480}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {320, 240}; }

  // 1 = the whole axis; 2 = half of it; up to 20.
  [[nodiscard]] double zoom() const;
  void setZoom(double zoom, QPointF anchor);  // the axis value under `anchor` (widget) stays put
  void zoomBy(double factor);                 // about the middle of the window
  void panBy(QPointF delta_px);               // as a drag by this many widget pixels
  void resetView();
  // The window of the zoomed axis, in its unit; nullopt: the whole axis.
  [[nodiscard]] const std::optional<report::AxisWindow>& window() const { return window_; }
  void setWindow(std::optional<report::AxisWindow> window);
  // The CLI option that draws the shown window ("--time-window 120 340"); empty when none.
  [[nodiscard]] QString windowOption() const;
  // What the hover readout says at a widget point (empty where no bar or box is).
  [[nodiscard]] QString valueAt(QPointF widget_point) const;
  [[nodiscard]] QString hoverText() const { return hover_text_; }

 signals:
  void hoverChanged(const QString& text);
  void viewChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  [[nodiscard]] QTransform transform() const;  // figure canvas → widget
  // The zoomed axis' value at a widget point; nullopt outside every panel.
  [[nodiscard]] std::optional<double> axisValueAt(QPointF widget_point) const;
  // Widget pixels per unit of the zoomed axis.
  [[nodiscard]] double pixelsPerUnit() const;
  void showWindow();  // figure_ = base_ with window_; marks and repaint
  void collectMarks();

  std::optional<report::Figure> base_;    // as given
  std::optional<report::Figure> figure_;  // as shown
  std::optional<report::AxisWindow> window_;
  std::vector<report::FigureMark> marks_;
  std::optional<QPointF> drag_from_;
  QString hover_text_;
  QPointF hover_at_;
};

}  // namespace preylab::gui
