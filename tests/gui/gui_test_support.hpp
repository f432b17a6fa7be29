#pragma once
// Helpers shared by the preylab-gui end-to-end tests (offscreen platform, no display needed).
#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QPointer>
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
  QTest::qWait(50);  // let posted layout requests run so the grab shows the final geometry
  const QImage image = widget->grab().toImage();
  image.save(artifact_dir() + QLatin1Char('/') + name + QStringLiteral(".png"));
  return image;
}

// Waits (processing events) until `done` holds; false after `timeout_ms`.
inline bool wait_until(const std::function<bool()>& done, int timeout_ms = 30'000) {
  return QTest::qWaitFor(done, timeout_ms);
}

// Answers the next modal QFileDialog (the interactive New/Open/Export paths) with `path`. Keeps
// answering the same dialog until it closes: selectFile() can lag behind the dialog's model.
inline void answer_next_file_dialog(const QString& path) {
  struct State {
    QTimer timer;
    QPointer<QFileDialog> dialog;
    bool claimed = false;  // a dialog was found; stop once it is gone (static dialogs delete it)
  };
  auto* state = new State;
  state->timer.setInterval(20);
  QObject::connect(&state->timer, &QTimer::timeout, [state, path] {
    if (state->claimed) {
      if (!state->dialog.isNull() && state->dialog->isVisible()) {
        state->dialog->selectFile(path);
        QMetaObject::invokeMethod(state->dialog.data(), "accept");  // a protected slot
        return;
      }
      state->timer.stop();
      QTimer::singleShot(0, [state] { delete state; });
      return;
    }
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    if (dialog == nullptr)
      return;
    state->claimed = true;
    state->dialog = dialog;
    dialog->selectFile(path);
    QMetaObject::invokeMethod(dialog, "accept", Qt::QueuedConnection);
  });
  state->timer.start();
}

}  // namespace preylab::gui::testing
