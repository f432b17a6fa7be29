#pragma once
// Shows one report figure, painted by app/report's painter scaled to the widget (the same
// drawing the SVG/PNG/PDF exports contain).
#include <QWidget>
#include <optional>

#include "app/report/figures.hpp"

namespace preylab::gui {

class FigureView : public QWidget {
  Q_OBJECT
 public:
  explicit FigureView(QWidget* parent = nullptr);
  void setFigure(const report::Figure& figure);
  void clear();
  [[nodiscard]] bool hasFigure() const { return figure_.has_value(); }
  [[nodiscard]] QSize sizeHint() const override { return {720, 480}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {320, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::optional<report::Figure> figure_;
};

}  // namespace preylab::gui
