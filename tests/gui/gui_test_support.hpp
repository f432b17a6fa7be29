#pragma once
// Helpers shared by the preylab-gui end-to-end tests (offscreen platform, no display needed).
#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QString>
#include <QTest>
#include <QTimer>
#include <QWidget>
#include <functional>
#include <string>

namespace preylab::gui::testing {

// Where screenshots go: <build>/tests/gui/screenshots (the test artifacts).
inline QString artifact_dir() {
  const QString dir = QStringLiteral(PREYLAB_GUI_ARTIFACT_DIR);
  QDir().mkpath(dir);
  return dir;
}

// Saves `widget` as <artifact_dir>/<name>.png and returns the image (for assertions).
inline QImage save_screenshot(QWidget* widget, const QString& name) {
  const QImage image = widget->grab().toImage();
  image.save(artifact_dir() + QLatin1Char('/') + name + QStringLiteral(".png"));
  return image;
}

// Waits (processing events) until `done` holds; false after `timeout_ms`.
inline bool wait_until(const std::function<bool()>& done, int timeout_ms = 30'000) {
  return QTest::qWaitFor(done, timeout_ms);
}

// Answers the next modal QFileDialog (the interactive New/Open paths) with `path`.
inline void answer_next_file_dialog(const QString& path) {
  auto* timer = new QTimer;
  timer->setInterval(20);
  QObject::connect(timer, &QTimer::timeout, [timer, path] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    if (dialog == nullptr)
      return;
    timer->stop();
    timer->deleteLater();
    dialog->selectFile(path);
    QMetaObject::invokeMethod(dialog, "accept", Qt::QueuedConnection);  // a protected slot
  });
  timer->start();
}

}  // namespace preylab::gui::testing
