#pragma once
// A read-only view of an input file opened at a line: what a diagnostic's file:line leads to
// from the import preview. The line is selected and highlighted; nothing can be edited (raw
// input files are kept as they are).
#include <QDialog>

class QLabel;
class QPlainTextEdit;

namespace preylab::gui {

class SourceViewer : public QDialog {
  Q_OBJECT
 public:
  explicit SourceViewer(QWidget* parent = nullptr);
  // Loads `path` and shows `line` (1-based; 0 = the top). False with a message when unreadable.
  bool showFile(const QString& path, int line);
  [[nodiscard]] QPlainTextEdit* text() const { return text_; }
  [[nodiscard]] int currentLine() const;  // 1-based line of the cursor
  [[nodiscard]] QString path() const { return path_; }

 private:
  QLabel* where_;
  QPlainTextEdit* text_;
  QString path_;
};

}  // namespace preylab::gui
