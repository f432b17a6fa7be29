// preylab-gui: the desktop front end of preylab (same engine as the `preylab` CLI).
#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <memory>

#include "app/gui/main_window.hpp"
#include "preylab/version.hpp"

namespace {

void set_application_names() {
  QCoreApplication::setOrganizationName(QStringLiteral("preylab"));
  QCoreApplication::setApplicationName(QStringLiteral("preylab-gui"));
  QCoreApplication::setApplicationVersion(
      QStringLiteral("%1 (git %2)")
          .arg(QString::fromLatin1(preylab::kVersion), QString::fromLatin1(preylab::kGitHash)));
}

// The command line, read with a display-free QCoreApplication: --help, --version and a usage
// error print and exit (0, 0, 1) before any window system is contacted, so they work over ssh
// and in scripts without a display. Returns the study argument (may be empty).
QStringList parse_arguments(int argc, char** argv) {
  QCoreApplication core(argc, argv);
  set_application_names();
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "preylab desktop application: import lab sessions, browse a study, compare strategies "
      "and validate the simulator (the engine of the preylab CLI)."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("study"),
                               QStringLiteral("study file to open (optional)"), "[study]");
  parser.process(core);  // exits for --help, --version and unknown options
  return parser.positionalArguments();
}

}  // namespace

int main(int argc, char** argv) {
  const QStringList positional = parse_arguments(argc, argv);
  QApplication app(argc, argv);
  set_application_names();
  QApplication::setDesktopFileName(QStringLiteral("preylab"));

  preylab::gui::MainWindow window;
  window.applyPreferences();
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
