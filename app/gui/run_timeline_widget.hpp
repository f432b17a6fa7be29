#pragma once
// Paints one run: a strip of controller states per robot (rest, search, retrieve, give up) over
// the run's time, and below it every robot's parameter trajectory as its time-in-nest equivalent
// in seconds (the unit of the specialization histograms). Interactive: one time cursor spans the
// strips and the trajectory plot (pointer or Left/Right) and reads out every shown robot's state
// and parameter at that time; the wheel or +/- zooms the time axis, dragging pans, 0 shows the
// whole run; clicking a robot in the key (or setRobotVisible) hides or shows that robot.
#include <QWidget>
#include <optional>
#include <vector>

#include "app/gui/robot_timeline.hpp"

namespace preylab::gui {

class RunTimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit RunTimelineWidget(QWidget* parent = nullptr);

  void setRun(const core::Run& run);
  void clear();
  [[nodiscard]] const std::vector<RobotTimeline>& timelines() const { return timelines_; }
  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;

  void setRobotVisible(std::size_t index, bool visible);
  [[nodiscard]] bool robotVisible(std::size_t index) const;
  // The time cursor, shared by the state strips and the parameter plot.
  void setCursorTime(std::optional<core::Millis> t_ms);
  [[nodiscard]] std::optional<core::Millis> cursorTime() const { return cursor_ms_; }
  // "t = 12.5 min — robot 1: search, 1/P_l 26.3 s; robot 2: rest, ..." (empty without cursor).
  [[nodiscard]] QString cursorText() const;
  // The time window shown, [begin, end) in ms of run time.
  [[nodiscard]] core::Millis viewBegin() const { return view_begin_ms_; }
  [[nodiscard]] core::Millis viewEnd() const { return view_end_ms_; }
  void zoomTime(double factor, core::Millis anchor_ms);  // factor > 1 magnifies
  void panTime(core::Millis delta_ms);
  void resetView();
  // Run time at a widget x (clamped to the window shown); the inverse of the painter's axis.
  [[nodiscard]] core::Millis timeAtX(double x) const;
  [[nodiscard]] double xAtTime(core::Millis t_ms) const;

  // Colours shared by the painter and the legend (also used by tests via the legend text).
  [[nodiscard]] static QColor stateColor(RobotState state);
  [[nodiscard]] static QColor robotColor(std::size_t index);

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
  [[nodiscard]] int plotLeft() const;
  [[nodiscard]] int plotWidth() const;

  std::vector<RobotTimeline> timelines_;
  std::vector<bool> visible_;
  core::Millis duration_ms_ = 0;
  core::Millis view_begin_ms_ = 0;
  core::Millis view_end_ms_ = 0;
  std::optional<core::Millis> cursor_ms_;
  std::optional<double> drag_from_x_;
  bool dragged_ = false;
  std::vector<QRectF> key_rects_;  // robot key entries as last painted (click toggles)
  QString parameter_label_;
};

}  // namespace preylab::gui
