#pragma once
// Paints one run: a strip of controller states per robot (rest, search, retrieve, give up) over
// the run's time, and below it every robot's parameter trajectory as its time-in-nest equivalent
// in seconds (the unit of the specialization histograms). Interactive: one time cursor spans the
// strips and the trajectory plot (pointer or Left/Right) and reads out every shown robot's state
// and parameter at that time; the wheel or +/- zooms the time axis, dragging pans, 0 shows the
// whole run; clicking a robot in the key (or setRobotVisible) hides or shows that robot.
// The picture is app/report's timeline figure (report::TimelineFigure), the one `preylab
// timeline` draws: the widget keeps its time window and shown robots, and exporting writes that
// figure, byte for byte the command's with --time-window and --robot.
#include <QTransform>
#include <QWidget>
#include <optional>
#include <vector>

#include "app/report/figures.hpp"

namespace preylab::gui {

using report::ParameterPoint;
using report::RobotState;
using report::RobotTimeline;
using report::StateSpan;

class RunTimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit RunTimelineWidget(QWidget* parent = nullptr);

  void setRun(const core::Run& run);
  void clear();
  [[nodiscard]] const std::vector<RobotTimeline>& timelines() const { return figure_.robots; }
  // The figure as shown: its time window (none when the whole run is shown) and shown robots.
  [[nodiscard]] const report::TimelineFigure& figure() const { return figure_; }
  [[nodiscard]] bool hasRun() const { return !figure_.robots.empty(); }
  // The time window shown in seconds, as --time-window takes it; nullopt = the whole run.
  void setTimeWindow(std::optional<report::AxisWindow> window_s);
  // Writes the figure as shown (SVG, PNG, PDF or CSV by the extension); an error, empty on
  // success. PNG at the Preferences' scale and dpi (the default is the CLI's).
  [[nodiscard]] QString exportTo(const QString& path) const;
  void exportInteractive();
  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;

  void setRobotVisible(std::size_t index, bool visible);
  [[nodiscard]] bool robotVisible(std::size_t index) const;
  // Where robot `index`'s entry of the key is painted (a click there toggles it).
  [[nodiscard]] QRectF keyRect(std::size_t index) const;
  // The time cursor, shared by the state strips and the parameter plot.
  void setCursorTime(std::optional<core::Millis> t_ms);
  [[nodiscard]] std::optional<core::Millis> cursorTime() const { return cursor_ms_; }
  // The state interval painted under a widget point ("robot 1: search 10-20 s"; empty when
  // none), shown as the pointer's tooltip: the painter's marks (report::FigureMark).
  [[nodiscard]] QString markAt(QPointF point) const;
  // Robot `index`'s state strip in widget coordinates.
  [[nodiscard]] QRectF stripRect(std::size_t index) const;
  // "t = 12.5 min — robot 1: search, 1/P_l 26.3 s; robot 2: rest, ..." (empty without cursor).
  [[nodiscard]] QString cursorText() const;
  // The time window shown, [begin, end) in ms of run time.
  [[nodiscard]] core::Millis viewBegin() const;
  [[nodiscard]] core::Millis viewEnd() const;
  void zoomTime(double factor, core::Millis anchor_ms);  // factor > 1 magnifies
  void panTime(core::Millis delta_ms);
  void resetView();
  // Run time at a widget x (clamped to the window shown); the inverse of the painter's axis.
  [[nodiscard]] core::Millis timeAtX(double x) const;
  [[nodiscard]] double xAtTime(core::Millis t_ms) const;

 signals:
  void cursorMoved(const QString& text);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  // Figure canvas (CSS px) to widget: scaled to fit, centred horizontally.
  [[nodiscard]] QTransform toWidget() const;
  // The state strips' rectangle in widget coordinates (the parameter plot shares its x axis).
  [[nodiscard]] QRectF stripsRect() const;
  // Sets the window [begin, end) in ms, the whole run as no window.
  void setView(core::Millis begin_ms, core::Millis end_ms);

  report::TimelineFigure figure_;
  std::vector<report::FigureMark> marks_;  // as last painted, in figure coordinates
  std::optional<core::Millis> cursor_ms_;
  std::optional<double> drag_from_x_;
  bool dragged_ = false;
};

}  // namespace preylab::gui
