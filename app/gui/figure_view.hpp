#pragma once
// Shows one report figure, painted by app/report's painter (the drawing the SVG/PNG/PDF exports
// and the CLI's reports contain), interactively: mouse wheel or +/- zooms about the pointer,
// dragging or the arrow keys pan, 0 or a double click fits the figure again, and hovering a bar
// or box shows its values (the painter lists what it drew, report::FigureMark).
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
  void setFigure(const report::Figure& figure);
  void clear();
  [[nodiscard]] bool hasFigure() const { return figure_.has_value(); }
  [[nodiscard]] const std::optional<report::Figure>& figure() const { return figure_; }
  [[nodiscard]] QSize sizeHint() const override { return {720, 480}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {320, 240}; }

  // 1 = the figure fits the widget; larger magnifies.
  [[nodiscard]] double zoom() const { return zoom_; }
  void setZoom(double zoom, QPointF anchor);  // anchor in widget coordinates stays put
  void zoomBy(double factor);                 // about the centre
  void panBy(QPointF delta_px);
  void resetView();
  [[nodiscard]] QPointF pan() const { return pan_; }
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
  void collectMarks();

  std::optional<report::Figure> figure_;
  std::vector<report::FigureMark> marks_;
  double zoom_ = 1.0;
  QPointF pan_;  // widget pixels
  std::optional<QPointF> drag_from_;
  QString hover_text_;
  QPointF hover_at_;
};

}  // namespace preylab::gui
