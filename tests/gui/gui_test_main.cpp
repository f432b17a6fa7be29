// Test main for Qt widget tests: forces the offscreen platform (no display needed), a scratch
// QSettings location, and one QApplication shared by every test of the binary.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("preylab-tests"));
  QApplication::setApplicationName(QStringLiteral("preylab-gui-tests"));
  // Recent studies etc. go to a scratch folder, never the user's settings.
  const QTemporaryDir settings_dir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir.path());
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
