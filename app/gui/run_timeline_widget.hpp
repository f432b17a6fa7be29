#pragma once
// Paints one run: a strip of controller states per robot (rest, search, retrieve, give up) over
// the run's time, and below it every robot's parameter trajectory as its time-in-nest equivalent
// in seconds (the unit of the specialization histograms).
#include <QWidget>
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

  // Colours shared by the painter and the legend (also used by tests via the legend text).
  [[nodiscard]] static QColor stateColor(RobotState state);
  [[nodiscard]] static QColor robotColor(std::size_t index);

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<RobotTimeline> timelines_;
  core::Millis duration_ms_ = 0;
  QString parameter_label_;
};

}  // namespace preylab::gui
