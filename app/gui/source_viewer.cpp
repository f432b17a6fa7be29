#include "app/gui/source_viewer.hpp"

#include <QDialogButtonBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFontDatabase>
#include <QLabel>
#include <QPlainTextEdit>
#include <QTextBlock>
#include <QVBoxLayout>

namespace preylab::gui {

namespace {
constexpr qint64 kMaxBytes = 32 * 1024 * 1024;  // larger logs are shown up to here
}

SourceViewer::SourceViewer(QWidget* parent) : QDialog(parent) {
  setObjectName(QStringLiteral("sourceViewer"));
  where_ = new QLabel;
  where_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  text_ = new QPlainTextEdit;
  text_->setObjectName(QStringLiteral("sourceText"));
  text_->setReadOnly(true);
  text_->setLineWrapMode(QPlainTextEdit::NoWrap);
  text_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(where_);
  layout->addWidget(text_, 1);
  layout->addWidget(buttons);
  resize(900, 600);
}

bool SourceViewer::showFile(const QString& path, int line) {
  path_ = path;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    where_->setText(tr("Cannot read %1: %2").arg(path, file.errorString()));
    text_->clear();
    return false;
  }
  text_->setPlainText(QString::fromUtf8(file.read(kMaxBytes)));
  setWindowTitle(tr("%1 — read-only").arg(QFileInfo(path).fileName()));
  where_->setText(line > 0 ? tr("%1, line %2").arg(QDir::toNativeSeparators(path)).arg(line)
                           : QDir::toNativeSeparators(path));
  const QTextBlock block = text_->document()->findBlockByNumber(std::max(line - 1, 0));
  QTextCursor cursor(block);
  text_->setTextCursor(cursor);
  if (line > 0 && block.isValid()) {
    QTextEdit::ExtraSelection highlight;
    highlight.format.setBackground(QColor(0xFF, 0xF0, 0xB0));
    highlight.format.setProperty(QTextFormat::FullWidthSelection, true);
    highlight.cursor = cursor;
    text_->setExtraSelections({highlight});
  }
  text_->centerCursor();
  return true;
}

int SourceViewer::currentLine() const {
  return text_->textCursor().blockNumber() + 1;
}

}  // namespace preylab::gui
