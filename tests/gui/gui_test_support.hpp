#pragma once
// Helpers shared by the preylab-gui end-to-end tests (offscreen platform, no display needed).
#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QLineEdit>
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

// Answers the next modal QFileDialog (the interactive New/Open/Export paths) with `path`. The
// dialog is answered on the second timer tick that finds it visible: timer ticks run only in a
// running event loop, so by then the dialog's exec() loop has started (accepting a dialog before
// its loop starts would leave exec() waiting on a hidden dialog). Keeps answering until the
// dialog closes.
inline void answer_next_file_dialog(const QString& path) {
  struct State {
    QTimer timer;
    QPointer<QFileDialog> dialog;
    int ticks_seen = 0;
  };
  auto* state = new State;
  state->timer.setInterval(20);
  QObject::connect(&state->timer, &QTimer::timeout, [state, path] {
    if (state->dialog.isNull()) {
      if (state->ticks_seen > 0) {  // it was found and is gone: done
        state->timer.stop();
        QTimer::singleShot(0, [state] { delete state; });
        return;
      }
      state->dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (state->dialog.isNull())
        return;
    }
    if (!state->dialog->isVisible()) {
      if (state->ticks_seen > 1) {
        state->timer.stop();
        QTimer::singleShot(0, [state] { delete state; });
      }
      return;
    }
    if (++state->ticks_seen < 2)
      return;
    // Type the path into Qt's dialog as a user would (selectFile() leaves a focused file-name
    // field alone); the native dialog has no such field and takes selectFile().
    if (auto* name = state->dialog->findChild<QLineEdit*>(QStringLiteral("fileNameEdit")))
      name->setText(path);
    else
      state->dialog->selectFile(path);
    QMetaObject::invokeMethod(state->dialog.data(), "accept");  // a protected slot
  });
  state->timer.start();
}

}  // namespace preylab::gui::testing
