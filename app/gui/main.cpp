// preylab-gui: the desktop front end of preylab (same engine as the `preylab` CLI).
#include <QApplication>
#include <QCommandLineParser>

#include "app/gui/main_window.hpp"
#include "preylab/version.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("preylab"));
  QApplication::setApplicationName(QStringLiteral("preylab-gui"));
  QApplication::setApplicationVersion(
      QStringLiteral("%1 (git %2)")
          .arg(QString::fromLatin1(preylab::kVersion), QString::fromLatin1(preylab::kGitHash)));
  QApplication::setDesktopFileName(QStringLiteral("preylab"));

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("preylab desktop application: import lab sessions, browse a study."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("study"), QStringLiteral("study file to open"));
  parser.process(app);

  preylab::gui::MainWindow window;
  const QStringList positional = parser.positionalArguments();
  if (!positional.isEmpty()) {
    QString error;
    if (!window.openStudy(positional.front(), false, &error)) {
      qWarning("%s", qPrintable(error));
      return 2;  // the CLI's "input rejected" exit code
    }
  }
  window.show();
  return QApplication::exec();
}
